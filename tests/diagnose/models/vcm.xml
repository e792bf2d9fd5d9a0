<?xml version="1.0" encoding="UTF-8"?>
<!-- Test circuit for `hoplite diagnose`: a 4/3 valve drives a double-acting cylinder that
     moves a mass with friction against a constant load force. The valve command moves the
     cylinder out (0.2-0.6 s) and back (1.0-1.4 s) with rests in between, so that the data
     hold every operating regime the effect signatures look at (valve closed, both
     directions of motion, a pause under load). Channels: chamber pressures and position. -->
<model name="vcm" version="1">
  <simulation start="0" stop="2" step="1e-4" samples="2001"/>
  <component type="hydraulic.pressure_source" name="supply">
    <param name="p" value="100 bar"/>
  </component>
  <component type="hydraulic.tank" name="tank"/>
  <component type="signal.pulse" name="cmd_out">
    <param name="y_A" value="0.3 mm"/>
    <param name="t_start" value="0.2"/>
    <param name="t_end" value="0.6"/>
  </component>
  <component type="signal.pulse" name="cmd_in">
    <param name="y_A" value="-0.25 mm"/>
    <param name="t_start" value="1.0"/>
    <param name="t_end" value="1.4"/>
  </component>
  <component type="signal.add" name="cmd"/>
  <component type="hydraulic.valve_43" name="valve">
    <param name="d" value="5 mm"/>
    <param name="x_vmax" value="1 mm"/>
    <param name="x_pa" value="0.01 mm"/>
    <param name="x_pb" value="0.01 mm"/>
    <param name="x_at" value="0.01 mm"/>
    <param name="x_bt" value="0.01 mm"/>
    <param name="omega_h" value="150"/>
    <param name="delta_h" value="0.9"/>
  </component>
  <component type="hydraulic.cylinder" name="cyl">
    <param name="A_1" value="2e-3"/>
    <param name="A_2" value="1e-3"/>
    <param name="s_l" value="0.5"/>
    <param name="V_1" value="2e-4"/>
    <param name="V_2" value="2e-4"/>
    <param name="B_p" value="500"/>
    <param name="c_leak" value="1e-14"/>
  </component>
  <component type="mechanic.mass_friction" name="mass">
    <param name="m" value="200"/>
    <param name="b" value="200"/>
    <param name="f_s" value="100"/>
    <param name="f_k" value="80"/>
    <param name="x_min" value="-10"/>
    <param name="x_max" value="10"/>
  </component>
  <component type="mechanic.force_source" name="load">
    <param name="F" value="2 kN"/>
  </component>
  <component type="hydraulic.pressure_sensor" name="pA"/>
  <component type="hydraulic.pressure_sensor" name="pB"/>
  <component type="mechanic.position_sensor" name="pos"/>
  <connect from="cmd_out.out" to="cmd.in1"/>
  <connect from="cmd_in.out" to="cmd.in2"/>
  <connect from="cmd.out" to="valve.in"/>
  <connect from="supply.P1" to="valve.PP"/>
  <connect from="tank.P1" to="valve.PT"/>
  <connect from="valve.PA" to="cyl.P1"/>
  <connect from="valve.PB" to="cyl.P2"/>
  <connect from="cyl.P3" to="mass.P1"/>
  <connect from="mass.P2" to="load.P1"/>
  <connect from="pA.P1" to="valve.PA"/>
  <connect from="pB.P1" to="valve.PB"/>
  <connect from="pos.P1" to="mass.P2"/>
  <log var="pA.out"/>
  <log var="pB.out"/>
  <log var="pos.out"/>
  <log var="valve.xv"/>
</model>
