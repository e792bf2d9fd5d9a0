<?xml version="1.0" encoding="UTF-8"?>
<!-- Test circuit for `hoplite diagnose`: a fixed pump, switched on from 0.1 to 1.2 s,
     charges a gas accumulator; the oil drains through an orifice to tank. Channels: the
     accumulator pressure and the pump flow. Effects it can hide: accumulator exponent and
     precharge, pump volumetric efficiency, bulk modulus. (cbv.xml adds a counterbalance
     valve; its flow-force solver is slow, so that model is in the long matrix only.) -->
<model name="apc" version="1">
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
  <component type="hydraulic.tank" name="tank"/>
  <component type="hydraulic.pressure_sensor" name="p_acc"/>
  <component type="hydraulic.flow_sensor" name="q_pump"/>
  <connect from="speed.out" to="pump.n_p"/>
  <connect from="sump.P1" to="pump.P1"/>
  <connect from="pump.P2" to="line.P1"/>
  <connect from="acc.P1" to="line.P1"/>
  <connect from="drain.P1" to="line.P1"/>
  <connect from="drain.P2" to="tank.P1"/>
  <connect from="p_acc.P1" to="acc.P1"/>
  <connect from="q_pump.P1" to="pump.P2"/>
  <log var="p_acc.out"/>
  <log var="q_pump.out"/>
</model>
