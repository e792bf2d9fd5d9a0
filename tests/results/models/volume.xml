<?xml version="1.0" encoding="UTF-8"?>
<!-- The subsystem file of inputs.xml: an oil volume closed at one end. -->
<model version="1">
  <port name="P1"/>
  <component type="hydraulic.volume" name="v">
    <param name="V" value="0.1 L"/>
  </component>
  <component type="hydraulic.tank" name="t"/>
  <component type="hydraulic.laminar_orifice" name="leak">
    <param name="Kc" value="1e-13"/>
  </component>
  <connect from="P1" to="v.P1"/>
  <connect from="v.P2" to="leak.P1"/>
  <connect from="leak.P2" to="t.P1"/>
</model>
