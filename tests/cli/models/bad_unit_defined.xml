<?xml version="1.0" encoding="UTF-8"?>
<!-- Error on line 11 (where kc is used), defined on line 6 in the wrong unit: both lines are
     named (issue 24). -->
<model name="bad-unit-defined" version="1">
  <parameters>
    <parameter name="kc" value="2 bar"/>
  </parameters>
  <simulation start="0" stop="0.01" step="1e-4" samples="11"/>
  <component type="hydraulic.pressure_source" name="supply"/>
  <component type="hydraulic.laminar_orifice" name="orifice">
    <param name="Kc" value="kc"/>
  </component>
  <component type="hydraulic.tank" name="tank"/>
  <connect from="supply.P1" to="orifice.P1"/>
  <connect from="orifice.P2" to="tank.P1"/>
</model>
