<?xml version="1.0" encoding="UTF-8"?>
<!-- Subsystem file of full.xml: orifice -> volume -> orifice -> tank behind port P1. -->
<model version="1">
  <parameters>
    <parameter name="V_load" value="1 L"/>
    <parameter name="Kc_load" value="1e-10"/>
  </parameters>
  <port name="P1" x="0" y="5"/>
  <component type="hydraulic.laminar_orifice" name="orif">
    <param name="Kc" value="Kc_load"/>
  </component>
  <component type="hydraulic.volume" name="lvol">
    <param name="V" value="V_load"/>
  </component>
  <component type="hydraulic.laminar_orifice" name="orif_out">
    <param name="Kc" value="Kc_load"/>
  </component>
  <component type="hydraulic.tank" name="tank"/>
  <connect from="P1" to="orif.P1"/>
  <connect from="orif.P2" to="lvol.P1"/>
  <connect from="lvol.P2" to="orif_out.P1"/>
  <connect from="orif_out.P2" to="tank.P1"/>
</model>
