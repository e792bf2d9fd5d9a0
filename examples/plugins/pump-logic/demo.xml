<?xml version="1.0" encoding="UTF-8"?>
<!-- The forklift's accumulator charging circuit (thesis section 3.1 and 5), driven by the
     forklift.pump_logic plug-in: a fixed pump (1560 rpm, 7.885 cm3/rev: 12.30 L/min)
     charges a 1.4 L gas accumulator (precharge 67 bar, kappa 1.5) while a consumer
     orifice drains it. The logic starts the pump below p_low (130 bar) and stops it at
     p_high (230 bar); its 0/1 command times the pump speed through a gain.
     Build the plug-in first (make, or the project's build: see README.md); the <plugin>
     path is relative to this file. -->
<model name="pump-logic-demo" version="1">
  <simulation start="0" stop="30" step="1e-4" samples="6001"/>
  <parameters>
    <parameter name="n_pump" value="1560 rpm"/>
    <parameter name="D_pump" value="7.885 cm3/rev"/>
    <!-- the consumer: about 6 L/min at 180 bar -->
    <parameter name="Kc_consumer" value="(6 L/min)/(180 bar - 1 bar)"/>
  </parameters>
  <plugin path="libpump_logic.so"/>

  <component type="hydraulic.tank" name="tank_in"/>
  <component type="hydraulic.fixed_pump" name="pump">
    <param name="D_p" value="D_pump"/>
    <!-- no leakage: the 12.3 L/min are delivered whatever the pressure -->
    <param name="C_lp" value="0"/>
  </component>
  <!-- the hoses between pump, accumulator and consumer -->
  <component type="hydraulic.volume_multiport" name="hoses">
    <param name="V" value="0.5 L"/>
    <param name="beta_e" value="1e9 Pa"/>
  </component>
  <component type="hydraulic.accumulator" name="acc">
    <param name="V0" value="1.4 L"/>
    <param name="p0" value="67 bar"/>
    <param name="kappa" value="1.5"/>
  </component>
  <component type="hydraulic.laminar_orifice" name="consumer">
    <param name="Kc" value="Kc_consumer"/>
  </component>
  <component type="hydraulic.tank" name="tank_out"/>

  <component type="hydraulic.pressure_sensor" name="p_acc"/>
  <component type="forklift.pump_logic" name="logic">
    <param name="p_low" value="130 bar"/>
    <param name="p_high" value="230 bar"/>
  </component>
  <component type="signal.gain" name="speed">
    <param name="k" value="n_pump"/>
  </component>

  <connect from="tank_in.P1" to="pump.P1"/>
  <connect from="pump.P2" to="hoses.P1"/>
  <connect from="acc.P1" to="hoses.P1"/>
  <connect from="consumer.P1" to="hoses.P1"/>
  <connect from="consumer.P2" to="tank_out.P1"/>
  <connect from="p_acc.P1" to="acc.P1"/>
  <connect from="p_acc.out" to="logic.in"/>
  <connect from="logic.out" to="speed.in"/>
  <connect from="speed.out" to="pump.n_p"/>

  <log var="acc.P1.p"/>
  <log var="logic.out"/>
  <log var="pump.P2.q"/>
  <log var="consumer.P2.q"/>
  <log var="acc.V_oil"/>
</model>
