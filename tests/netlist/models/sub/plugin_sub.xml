<?xml version="1.0" encoding="UTF-8"?>
<model version="1">
  <plugin path="../plugins/libtwo.so"/>
  <plugin path="../plugins/libone.so"/>
  <component type="hydraulic.tank" name="tank"/>
</model>
