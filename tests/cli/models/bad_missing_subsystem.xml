<?xml version="1.0" encoding="UTF-8"?>
<!-- Error on line 6: the subsystem file does not exist. -->
<model name="bad_missing_subsystem" version="1">
  <simulation start="0" stop="0.01" step="1e-4" samples="11"/>
  <component type="hydraulic.pressure_source" name="supply"/>
  <subsystem name="load" file="no_such_subsystem.xml"/>
  <connect from="supply.P1" to="load.P1"/>
</model>
