<?xml version="1.0" encoding="UTF-8"?>
<!-- The first circuit of docs/tutorial.md: a crane's lift cylinder. A fixed pump
     (10 cm3/rev at 1500 rpm, 15 L/min) feeds a 4/3 closed-centre valve through a 200 bar
     relief valve; the valve drives a 50/30 mm cylinder, 0.5 m stroke, lifting 500 kg
     straight up. The spool opens fully at 0.5 s (lift), closes at 2.5 s (hold: the pump
     blows off over the relief valve) and opens the other way at 3.5 s (lower). -->
<model name="crane" version="1">
  <simulation start="0" stop="5" step="1e-4" samples="1001"/>
  <parameters>
    <parameter name="p_atm" value="1 bar"/>
    <parameter name="x_spool" value="1 mm"/>
  </parameters>

  <!-- supply: pump, pump line, relief valve -->
  <component type="hydraulic.tank" name="tank"/>
  <component type="hydraulic.fixed_pump" name="pump">
    <param name="D_p" value="10 cm3/rev"/>
    <param name="n_p" value="1500 rpm"/>
  </component>
  <component type="hydraulic.volume_multiport" name="pline">
    <param name="V" value="0.5 L"/>
  </component>
  <component type="hydraulic.relief_valve" name="relief">
    <!-- pressures are absolute: 200 bar gauge cracks at 200 bar + 1 bar -->
    <param name="p_max" value="200 bar + p_atm"/>
    <param name="q_nom" value="30 L/min"/>
  </component>

  <!-- the valve: 2 mm spool, 1 mm travel, about 20 L/min at 35 bar per edge -->
  <component type="signal.pulse" name="lift">
    <param name="y_A" value="x_spool"/>
    <param name="t_start" value="0.5"/>
    <param name="t_end" value="2.5"/>
  </component>
  <component type="signal.pulse" name="lower">
    <param name="y_A" value="-x_spool"/>
    <param name="t_start" value="3.5"/>
    <param name="t_end" value="5"/>
  </component>
  <component type="signal.add" name="command"/>
  <component type="hydraulic.valve_43" name="valve">
    <param name="d" value="2 mm"/>
    <param name="x_vmax" value="x_spool"/>
    <param name="omega_h" value="200"/>
  </component>

  <!-- the actuator and its load -->
  <component type="hydraulic.cylinder" name="cyl">
    <param name="A_1" value="pi*(50 mm)^2/4"/>
    <param name="A_2" value="pi*((50 mm)^2 - (30 mm)^2)/4"/>
    <param name="s_l" value="0.5 m"/>
    <param name="V_1" value="0.05 L"/>
    <param name="V_2" value="0.05 L"/>
    <param name="c_leak" value="0"/>
  </component>
  <component type="mechanic.mass" name="load">
    <param name="m" value="500 kg"/>
    <param name="theta" value="90 deg"/>
    <param name="B" value="100"/>
  </component>
  <component type="mechanic.force_source" name="free_end"/>

  <connect from="tank.P1" to="pump.P1"/>
  <connect from="pump.P2" to="pline.P1"/>
  <connect from="pline.P1" to="relief.P1"/>
  <connect from="relief.P2" to="tank.P1"/>
  <connect from="pline.P1" to="valve.PP"/>
  <connect from="valve.PT" to="tank.P1"/>
  <connect from="valve.PA" to="cyl.P1"/>
  <connect from="valve.PB" to="cyl.P2"/>
  <connect from="lift.out" to="command.in1"/>
  <connect from="lower.out" to="command.in2"/>
  <connect from="command.out" to="valve.in"/>
  <connect from="cyl.P3" to="load.P1"/>
  <connect from="load.P2" to="free_end.P1"/>

  <log var="load.P2.x"/>
  <log var="pline.P1[1].p"/>
  <log var="cyl.P1[1].p"/>
  <log var="pump.P2.q"/>
  <log var="relief.P2.q"/>
  <log var="valve.xv"/>
</model>
