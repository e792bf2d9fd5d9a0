<?xml version="1.0" encoding="UTF-8"?>
<!-- Error on line 7: "200 bar(g)" is not a unit (issue 24: it read as bar times gram). -->
<model name="bad-gauge" version="1">
  <simulation start="0" stop="0.01" step="1e-4" samples="11"/>
  <parameters>
    <parameter name="kc" value="2 bar"/>
    <parameter name="p_sys" value="200 bar(g)"/>
  </parameters>
  <component type="hydraulic.pressure_source" name="supply">
    <param name="p" value="p_sys"/>
  </component>
  <component type="hydraulic.laminar_orifice" name="orifice"/>
  <component type="hydraulic.tank" name="tank"/>
  <connect from="supply.P1" to="orifice.P1"/>
  <connect from="orifice.P2" to="tank.P1"/>
</model>
