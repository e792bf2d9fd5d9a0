<?xml version="1.0" encoding="UTF-8"?>
<model version="1">
  <component type="hydraulic.tank" name="tank"/>
  <subsystem name="load" file="sub/nowhere.xml"/>
</model>
