<?xml version="1.0" encoding="UTF-8"?>
<!-- Error: port P2 of the orifice (line 6) is not connected. -->
<model name="bad_unconnected" version="1">
  <simulation start="0" stop="0.01" step="1e-4" samples="11"/>
  <component type="hydraulic.pressure_source" name="supply"/>
  <component type="hydraulic.laminar_orifice" name="orifice"/>
  <connect from="supply.P1" to="orifice.P1"/>
</model>
