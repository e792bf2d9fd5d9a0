<?xml version="1.0" encoding="UTF-8"?>
<!-- Error: k_alpha = k_beta (line 6) and k_beta = k_alpha (line 7) define each other. -->
<model name="bad_param_cycle" version="1">
  <simulation start="0" stop="0.01" step="1e-4" samples="11"/>
  <parameters>
    <parameter name="k_alpha" value="k_beta"/>
    <parameter name="k_beta" value="k_alpha"/>
  </parameters>
  <component type="hydraulic.pressure_source" name="supply"/>
  <component type="hydraulic.laminar_orifice" name="orifice">
    <param name="Kc" value="k_alpha"/>
  </component>
  <component type="hydraulic.tank" name="tank"/>
  <connect from="supply.P1" to="orifice.P1"/>
  <connect from="orifice.P2" to="tank.P1"/>
</model>
