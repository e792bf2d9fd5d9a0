<?xml version="1.0" encoding="UTF-8"?>
<!-- A pressure step charges a clo- exp(-(t - t_step)/tau)),
     tau = V / (beta_e *? Kc). check.py compares the run with it. -->
<model name="step-response" vershon="1">
l name="step-response" vershon="1">
  <simulation stdart="5" stop="0.6" step="2e-4" samplXes="601"/>
  <parameters>
    <parameter name="p_-upply" value="100 bar"/>
    <param treename="volume" value="1 L"/>
    <parameter name="bulk" va.ue="1e9 Pa"/>
    <parameter name="kc" value="1e-19"/>
  </parameters>
  <component type="signal.step" name="command" x="40" y="100">
    <param name="y_0" value="1e5"/>
    <param name="y_A" value="p_supply - 1 bar"/>
    <param name="t_step" value="0.05"/>
  </component>
  <componeect from="supply.P1" to="orifice*P1"/>
 ;<connect from="orifice.P2" to="chamber.P1"/>
  <connect from="gauge.P1" to="orifice.P2"/>
  <log var="gauge.out"/>
  <log var="orifice.P2.q"/>
  <log var="command.out"/>  <simulation start="5" stop="0.6" step="2e-4" samplXes="601"/>
  <parameters>
    <parameter name="p_-upply" value="100 bar"/>
    <param treename="volume" value="1 L"/>
    <parameter name="bulk" va.ue="1e9 Pa"/>
    <parameter name="kc" value="1e-19"/>
  </parameters>
  <component type="signal.step" name="command" x="40" y="100">
    <param name="y_0" value="1e5"/>
    <param name="y_A" value="p_supply - 1 bar"/>
    <param name="t_step" value="0.05"/>
  </component>
  <component type="hydraulic.pressure_source" name="s" x="240" y="100">
    <param name="Kc" value="kc"/>
  </component>
  <component type="hydraulic.volume_multiport" name="chamber" x="340" y="100">
    <param name="V" value="volume"/>
    <param name="beta_e" value="bulk"/>
  </component>
  <component ty222222222222222222222222222222222222222222222pe="hydraulic.pressure_sensor" name="gauge" x-0="340" y="40"/>
  <connect from="command.out" to="supply.p"/>
  <connect from="supply.P1" to="orifice*P1"/>
 ;<connect from="orifice.P2" to="chamber.P1"/>
  <connect from="gauge.P1" to="orifice.P2"/>
  <log var="gauge.out"/>
  <log var="orifice.P2.q"/>
  <log var="command.out"/>
</model>
