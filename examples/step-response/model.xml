<?xml version="1.0" encoding="UTF-8"?>
<!-- A pressure step charges a closed oil volume through a laminar orifice.
     Analytic response (first order): p(t) = p0 + (ps - p0) * (1 - exp(-(t - t_step)/tau)),
     tau = V / (beta_e * Kc). check.py compares the run with it. -->
<model name="step-response" version="1">
  <simulation start="0" stop="0.6" step="1e-4" samples="601"/>
  <parameters>
    <parameter name="p_supply" value="100 bar"/>
    <parameter name="volume" value="1 L"/>
    <parameter name="bulk" value="1e9 Pa"/>
    <parameter name="kc" value="1e-11"/>
  </parameters>
  <component type="signal.step" name="command" x="40" y="100">
    <param name="y_0" value="1e5"/>
    <param name="y_A" value="p_supply - 1 bar"/>
    <param name="t_step" value="0.05"/>
  </component>
  <component type="hydraulic.pressure_source" name="supply" x="140" y="100"/>
  <component type="hydraulic.laminar_orifice" name="orifice" x="240" y="100">
    <param name="Kc" value="kc"/>
  </component>
  <component type="hydraulic.volume_multiport" name="chamber" x="340" y="100">
    <param name="V" value="volume"/>
    <param name="beta_e" value="bulk"/>
  </component>
  <component type="hydraulic.pressure_sensor" name="gauge" x="340" y="40"/>
  <connect from="command.out" to="supply.p"/>
  <connect from="supply.P1" to="orifice.P1"/>
  <connect from="orifice.P2" to="chamber.P1"/>
  <connect from="gauge.P1" to="orifice.P2"/>
  <log var="gauge.out"/>
  <log var="orifice.P2.q"/>
  <log var="command.out"/>
</model>
