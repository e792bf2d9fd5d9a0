<?xml version="1.0" encoding="UTF-8"?>
<!-- charge.xml with a model parameter that nothing uses (the sensitivity tests). The step
     response of examples/step-response, shortened for the batch tests: a pressure
     step charges a closed oil volume through a laminar orifice, a first-order response
     with time constant tau = V / (beta_e * Kc) (examples/step-response/README.md):
     p(t) = p0 + (ps - p0) * (1 - exp(-(t - t_step) / tau)), so p reaches
     p0 + (1 - 1/e) * (ps - p0) at t = t_step + tau. With the defaults tau = 0.1 s. -->
<model name="charge_unused" version="1">
  <simulation start="0" stop="0.3" step="1e-4" samples="301"/>
  <parameters>
    <parameter name="p_supply" value="100 bar"/>
    <parameter name="volume" value="1 L"/>
    <parameter name="bulk" value="1e9 Pa"/>
    <parameter name="kc" value="1e-11"/>
    <!-- used by nothing: a sensitivity study must find it has no effect -->
    <parameter name="unused" value="40"/>
  </parameters>
  <component type="signal.step" name="command">
    <param name="y_0" value="1e5"/>
    <param name="y_A" value="p_supply - 1 bar"/>
    <param name="t_step" value="0.05"/>
  </component>
  <component type="hydraulic.pressure_source" name="supply"/>
  <component type="hydraulic.laminar_orifice" name="orifice">
    <param name="Kc" value="kc"/>
  </component>
  <component type="hydraulic.volume_multiport" name="chamber">
    <param name="V" value="volume"/>
    <param name="beta_e" value="bulk"/>
  </component>
  <component type="hydraulic.pressure_sensor" name="gauge"/>
  <connect from="command.out" to="supply.p"/>
  <connect from="supply.P1" to="orifice.P1"/>
  <connect from="orifice.P2" to="chamber.P1"/>
  <connect from="gauge.P1" to="orifice.P2"/>
  <log var="gauge.out"/>
  <log var="orifice.P2.q"/>
</model>
