<?xml version="1.0" encoding="UTF-8"?>
<!-- Error on line 6: no such component type. -->
<model name="bad_unknown_type" version="1">
  <simulation start="0" stop="0.01" step="1e-4" samples="11"/>
  <component type="hydraulic.pressure_source" name="supply"/>
  <component type="hydraulic.no_such_valve" name="valve"/>
  <component type="hydraulic.tank" name="tank"/>
  <connect from="supply.P1" to="valve.P1"/>
  <connect from="valve.P2" to="tank.P1"/>
</model>
