<?xml version="1.0" encoding="UTF-8"?>
<!-- Long-matrix test circuit for `hoplite diagnose`: a fixed pump, switched on from 0.1 to 1.2 s,
     charges a gas accumulator; the oil drains through an orifice and a counterbalance
     valve to tank. Channels: accumulator pressure and the pressure before the
     counterbalance valve. Effects it can hide: accumulator exponent and precharge, pump
     volumetric efficiency, flow force on the counterbalance valve, bulk modulus. -->
<model name="cbv" version="1">
  <simulation start="0" stop="2" step="1e-4" samples="2001"/>
  <component type="signal.pulse" name="speed">
    <param name="y_A" value="150"/>
    <param name="t_start" value="0.1"/>
    <param name="t_end" value="1.2"/>
  </component>
  <component type="hydraulic.tank" name="sump"/>
  <component type="hydraulic.fixed_pump" name="pump">
    <param name="D_p" value="2e-5"/>
    <param name="C_lp" value="1e-13"/>
  </component>
  <component type="hydraulic.volume_multiport" name="line">
    <param name="V" value="0.5 L"/>
  </component>
  <component type="hydraulic.accumulator" name="acc">
    <param name="V0" value="0.5 L"/>
    <param name="p0" value="30 bar"/>
    <param name="kappa" value="1.2"/>
    <param name="Kca" value="1e-9"/>
  </component>
  <component type="hydraulic.laminar_orifice" name="drain">
    <param name="Kc" value="2e-11"/>
  </component>
  <component type="hydraulic.volume_multiport" name="back">
    <param name="V" value="0.2 L"/>
  </component>
  <component type="hydraulic.counterbalance_valve" name="cbv">
    <param name="p_ref" value="15 bar"/>
    <param name="k_ff" value="1e-4"/>
  </component>
  <component type="hydraulic.tank" name="tank"/>
  <component type="hydraulic.pressure_sensor" name="p_acc"/>
  <component type="hydraulic.pressure_sensor" name="p_back"/>
  <connect from="speed.out" to="pump.n_p"/>
  <connect from="sump.P1" to="pump.P1"/>
  <connect from="pump.P2" to="line.P1"/>
  <connect from="acc.P1" to="line.P1"/>
  <connect from="drain.P1" to="line.P1"/>
  <connect from="drain.P2" to="back.P1"/>
  <connect from="cbv.P1" to="back.P1"/>
  <connect from="cbv.P2" to="tank.P1"/>
  <connect from="p_acc.P1" to="acc.P1"/>
  <connect from="p_back.P1" to="cbv.P1"/>
  <log var="p_acc.out"/>
  <log var="p_back.out"/>
</model>
