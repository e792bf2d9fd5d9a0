<?xml version="1.0" encoding="UTF-8"?>
<!-- Error on line 10: the orifice has no port 'kc'; its ports and, apart, its parameters
     that take a signal input (Kc) are listed (issue 24). -->
<model name="bad-port-input" version="1">
  <simulation start="0" stop="0.01" step="1e-4" samples="11"/>
  <component type="hydraulic.pressure_source" name="supply"/>
  <component type="hydraulic.laminar_orifice" name="orifice"/>
  <component type="hydraulic.tank" name="tank"/>
  <connect from="supply.P1" to="orifice.P1"/>
  <connect from="orifice.kc" to="tank.P1"/>
</model>
