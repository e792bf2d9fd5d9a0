<?xml version="1.0" encoding="UTF-8"?>
<!-- Error on line 6: the component element is never closed (</model> on line 8). -->
<model name="bad_malformed" version="1">
  <simulation start="0" stop="0.01" step="1e-4" samples="11"/>
  <component type="hydraulic.pressure_source" name="supply"/>
  <component type="hydraulic.tank" name="tank">
  <connect from="supply.P1" to="tank.P1"/>
</model>
