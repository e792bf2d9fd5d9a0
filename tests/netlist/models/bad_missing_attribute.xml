<?xml version="1.0" encoding="UTF-8"?>
<model version="1">
  <component name="tank"/>
  <component type="hydraulic.tank" name="t2"/>
  <connect from="t2.P1"/>
  <parameters>
    <parameter name="p_sys"/>
  </parameters>
</model>
