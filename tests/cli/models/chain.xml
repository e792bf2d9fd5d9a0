<?xml version="1.0" encoding="UTF-8"?>
<!-- Six volumes in a row, joined by laminar orifices, from a flow source to tank: enough
     components for the thread tests (7 C, 7 Q) and more than 40 logged variables (every
     port's q and p) for the summary test. -->
<model name="chain" version="1">
  <simulation start="0" stop="0.1" step="1e-4" samples="51"/>
  <component type="hydraulic.flow_source" name="pump">
    <param name="q" value="6 L/min"/>
  </component>
  <component type="hydraulic.volume" name="vol1">
    <param name="V" value="1 L"/>
  </component>
  <component type="hydraulic.laminar_orifice" name="orif1">
    <param name="Kc" value="2e-10"/>
  </component>
  <component type="hydraulic.volume" name="vol2">
    <param name="V" value="0.5 L"/>
  </component>
  <component type="hydraulic.laminar_orifice" name="orif2">
    <param name="Kc" value="3e-10"/>
  </component>
  <component type="hydraulic.volume" name="vol3">
    <param name="V" value="2 L"/>
  </component>
  <component type="hydraulic.laminar_orifice" name="orif3">
    <param name="Kc" value="2e-10"/>
  </component>
  <component type="hydraulic.volume" name="vol4">
    <param name="V" value="1 L"/>
  </component>
  <component type="hydraulic.laminar_orifice" name="orif4">
    <param name="Kc" value="4e-10"/>
  </component>
  <component type="hydraulic.volume" name="vol5">
    <param name="V" value="0.25 L"/>
  </component>
  <component type="hydraulic.laminar_orifice" name="orif5">
    <param name="Kc" value="3e-10"/>
  </component>
  <component type="hydraulic.volume" name="vol6">
    <param name="V" value="1.5 L"/>
  </component>
  <component type="hydraulic.laminar_orifice" name="orif6">
    <param name="Kc" value="1e-10"/>
  </component>
  <component type="hydraulic.tank" name="tank"/>
  <connect from="pump.P1" to="vol1.P1"/>
  <connect from="vol1.P2" to="orif1.P1"/>
  <connect from="orif1.P2" to="vol2.P1"/>
  <connect from="vol2.P2" to="orif2.P1"/>
  <connect from="orif2.P2" to="vol3.P1"/>
  <connect from="vol3.P2" to="orif3.P1"/>
  <connect from="orif3.P2" to="vol4.P1"/>
  <connect from="vol4.P2" to="orif4.P1"/>
  <connect from="orif4.P2" to="vol5.P1"/>
  <connect from="vol5.P2" to="orif5.P1"/>
  <connect from="orif5.P2" to="vol6.P1"/>
  <connect from="vol6.P2" to="orif6.P1"/>
  <connect from="orif6.P2" to="tank.P1"/>
</model>
