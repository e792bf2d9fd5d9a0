<?xml version="1.0" encoding="UTF-8"?>
<!-- A flow source filling a 1 L volume that drains through a laminar orifice to tank.
     Steady state: volume pressure - tank pressure = q_pump / Kc = 1e-4 / 1e-10 = 10 bar;
     time constant V / (beta_e * Kc) = 10 ms, so 0.2 s is well settled. -->
<model name="flow_volume" version="1">
  <simulation start="0" stop="0.2" step="1e-4" samples="101"/>
  <parameters>
    <parameter name="q_pump" value="6 L/min"/>
  </parameters>
  <component type="hydraulic.flow_source" name="pump">
    <param name="q" value="q_pump"/>
  </component>
  <component type="hydraulic.volume" name="volume">
    <param name="V" value="1 L"/>
    <param name="beta_e" value="1e9 Pa"/>
  </component>
  <component type="hydraulic.laminar_orifice" name="orifice">
    <param name="Kc" value="1e-10"/>
  </component>
  <component type="hydraulic.tank" name="tank"/>
  <connect from="pump.P1" to="volume.P1"/>
  <connect from="volume.P2" to="orifice.P1"/>
  <connect from="orifice.P2" to="tank.P1"/>
</model>
