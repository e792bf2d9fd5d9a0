<?xml version="1.0" encoding="UTF-8"?>
<model name="future" version="2">
  <component type="hydraulic.tank" name="tank"/>
</model>
