<?xml version="1.0" encoding="UTF-8"?>
<!-- The hydraulic steering of an articulated very-narrow-aisle forklift (forklift thesis,
     shared/seeds/000_f7aa6aeb4914e9d8.txt). Every value is cited (section) or listed as an
     assumption in README.md. Variants are parameter sets (forklift.py):
       single valve (default)   double = 0
       double valves (7.2.3)    double = 1 (u_split above the wake-up peak)
       linear valve             n_v = 1, h_v = 0
       valve leakage (5.1.3)    ov_p = -2 um
       wider cylinders (7.2.1)  r_cyl = 0.25 m
       weak/no compensator      p_comp = 1000 bar (never throttles)
       wire guidance in closed loop (test 7)  wire = 1 (Y3, Y4 from the controller wg_*)
     Scenarios are input traces (scenarios/*.csv, written by scenarios/make_scenarios.py);
     every table in_* reads the same file, set per run by forklift.py. -->
<model name="forklift-steering" version="1">
  <simulation start="0" stop="30" step="1e-4" samples="3001"/>
  <!-- built by "make -C examples/plugins/pump-logic"; the project build has a copy in
       <build>/examples/plugins/, which run.sh and the tests give hoplite on its command line -->
  <plugin path="../plugins/pump-logic/libpump_logic.so"/>
  <parameters>
    <!-- pump and DC motor: 1560 rpm when charging (4.2.3), 12.3 L/min without losses (7.2.4);
         the other functions' speeds (4.2.3) are in the lookup fn_speed below -->
    <parameter name="n_charge" value="1560*2*pi/60"/>
    <!-- displacement, m^3/rev: 12.3 L/min at 1560 rpm (plain SI numbers: rad/s carry no unit) -->
    <parameter name="D_pump" value="12.3e-3/1560"/>
    <!-- leakage assumed: 8 % of the flow at 200 bar, a volumetric efficiency of 0.92 (the
         catalogue range of small external gear pumps at their rated pressure is about
         0.90..0.95; not chosen from "the pump cannot keep up", which any efficiency
         below 0.986 gives) -->
    <parameter name="C_leak_pump" value="0.08*12.3e-3/60/200e5"/>
    <parameter name="w_motor" value="1/(0.05 s)"/>
    <parameter name="p_relief" value="250 bar"/>
    <!-- accumulator (2.5, 7.2.4): 1.4 L, precharge 67 bar, polytropic exponent 1.5 -->
    <parameter name="V_acc" value="1.4 L"/>
    <parameter name="p0_acc" value="67 bar"/>
    <parameter name="kappa_acc" value="1.5"/>
    <parameter name="p_acc0" value="200 bar"/>
    <!-- start: piston sides at the counterbalance setting; cylinder 1 extended by ext0 -->
    <parameter name="p_cyl0" value="p_cbv"/>
    <parameter name="ext0" value="0 mm"/>
    <!-- pump logic (3.1, Appendix 1): charge below 130 bar, stop at 230 bar -->
    <parameter name="p_low" value="130 bar"/>
    <parameter name="p_high" value="230 bar"/>
    <!-- constant-flow valve (7.2.4): 20 L/min at 12 bar; compensator upstream (1.2.2, 2.2) -->
    <parameter name="q_valve" value="20 L/min"/>
    <parameter name="dp_valve" value="12 bar"/>
    <!-- compensator spring: the model regulates p_ref plus (x_max - x)*b1, about 3 bar with
         these stiffnesses (docs/components/hydraulic.pressure_compensator.md); the spring is set
         so that the drop over the valve is the thesis' 12 bar -->
    <parameter name="p_comp" value="dp_valve - 3 bar"/>
    <parameter name="rho" value="870 kg/m^3"/>
    <parameter name="Cq" value="0.67"/>
    <parameter name="d_spool" value="8 mm"/>
    <parameter name="f_spool" value="0.1"/>
    <parameter name="x_vmax" value="q_valve/(Cq*f_spool*pi*d_spool*sqrt(2*dp_valve/rho))"/>
    <!-- overlaps: zero lap; ov_p < 0 is the P-A/P-B leakage of 5.1.3 -->
    <parameter name="ov_p" value="0 mm"/>
    <parameter name="ov_t" value="0 mm"/>
    <!-- signal path (5.1): Y3 - Y4 (normalised coil currents) through a dead band; the
         maximum signal opens the spool to k_max of its travel (7.2.4: 60 % of the capacity) -->
    <parameter name="db" value="0.1"/>
    <!-- the characteristic past the dead band (5.1.1, 7.2.2; figs. 27 and 43, lost in the
         text): the thesis' validation model is "deadband, an exponent factor and a gain",
         its supplier curves show hysteresis and a steep part next to the dead band. With
         s = (|u| - db)/(1 - db) the opening is s^n_v, steep next to the dead band for
         n_v < 1 (a reading); n_v = 0.5 and the hysteresis h_v = 0.05 of the coil signal
         are assumed (README.md). The variant "linear valve" is n_v = 1, h_v = 0. -->
    <parameter name="n_v" value="0.5"/>
    <parameter name="h_v" value="0.05"/>
    <!-- k_max: the maximum signal (1, rising through the hysteresis to 1 - h_v/2) opens
         12.13/20 of the stroke (a fit, figure V1) -->
    <parameter name="k_max" value="12.13/20/((1 - h_v/2 - db)/(1 - db))^n_v"/>
    <!-- spool as a rate limiter, rise slower than fall (5.1.2); assumed, README.md -->
    <parameter name="t_rise" value="0.2 s"/>
    <parameter name="t_fall" value="0.1 s"/>
    <!-- double valves (7.2.3): the small valve takes |command| up to u_split of the travel
         (saturation), the large one the rest (dead zone); double = 0 is the single-valve
         circuit. The split is a fit: 7 % above the spool command of the wire guidance's
         wake-up peak u_wake (rising through the hysteresis), so that all wire-guidance flow
         passes the small valve (README.md, figure D1). u_wake is the peak of the scenarios'
         wire-guidance signals (scenarios/make_scenarios.py) and of the guidance controller.
         The small valve has a spool 1/k_res as wide moving k_res times as far. -->
    <parameter name="double" value="0"/>
    <parameter name="u_wake" value="0.35"/>
    <parameter name="u_split" value="double*1.07*k_max*((u_wake - h_v/2 - db)/(1 - db))^n_v"/>
    <parameter name="k_res" value="4"/>
    <parameter name="x_split" value="u_split*x_vmax"/>
    <!-- counterbalance valve on the return (5.2) -->
    <parameter name="p_cbv" value="20 bar"/>
    <!-- cylinders (assumed bore 50 mm, rod 30 mm) and geometry (3.2, 7.2.1) -->
    <parameter name="d_bore" value="50 mm"/>
    <parameter name="d_rod" value="30 mm"/>
    <parameter name="A_1" value="pi*d_bore^2/4"/>
    <parameter name="A_2" value="pi*(d_bore^2 - d_rod^2)/4"/>
    <parameter name="r_cyl" value="200 mm"/>
    <parameter name="l_cyl" value="500 mm"/>
    <parameter name="th_max" value="45*pi/180"/>
    <!-- cylinder 1's extension L1 - l at -th_max (the longest) and at +th_max (the shortest,
         negative): equation 21; the cylinders' stroke is twice the longer, the
         articulation's stops put the angle range at exactly +-th_max -->
    <parameter name="e_hi" value="sqrt(l_cyl^2 + 2*r_cyl^2*(1 - cos(th_max)) + 2*l_cyl*r_cyl*sin(th_max)) - l_cyl"/>
    <parameter name="e_lo" value="sqrt(l_cyl^2 + 2*r_cyl^2*(1 - cos(th_max)) - 2*l_cyl*r_cyl*sin(th_max)) - l_cyl"/>
    <parameter name="s_l" value="2*e_hi"/>
    <!-- articulation mechanics (3.1.1, 5.3): equivalent mass at the cylinder, friction, frame spring -->
    <parameter name="m_art" value="4000 kg"/>
    <parameter name="f_k_art" value="4 kN"/>
    <parameter name="f_s_art" value="5 kN"/>
    <parameter name="b_art" value="50000 N*s/m"/>
    <parameter name="k_frame" value="5e6 N/m"/>
    <!-- wire guidance in closed loop (7.1.1, test 7, fig. 41): wire = 1 takes Y3 and Y4 from
         the guidance controller below instead of the scenario's columns. Every value is an
         assumption (README.md, "Test 7 in closed loop"). The vehicle: pivot to front axle
         L_f and to rear axle L_r, the front axle's speed v_truck; it starts parallel to the
         wire, y0_wire to its right. Signs: angles > 0 clockwise (to the right, as
         geom.theta), lateral positions > 0 right of the wire. -->
    <parameter name="wire" value="0"/>
    <parameter name="v_truck" value="1.5 m/s"/>
    <parameter name="L_f" value="1.2 m"/>
    <parameter name="L_r" value="1.2 m"/>
    <parameter name="L_wb" value="L_f + L_r"/>
    <parameter name="y0_wire" value="20 mm"/>
    <!-- the controller's outer loop: the pivot angle wanted from the antennas' lateral
         offsets, theta_ref = -(k_f y_F + k_r y_R), both closed-loop poles at -w_o for the
         linearised kinematics with an ideal steering (README.md: k_f + k_r = w_o^2 L/v^2,
         L_r k_f - L_f k_r = 2 w_o L/v) -->
    <parameter name="w_o" value="0.5 rad/s"/>
    <parameter name="a_o" value="w_o^2*L_wb/v_truck^2"/>
    <parameter name="b_o" value="2*w_o*L_wb/v_truck"/>
    <parameter name="k_f" value="(b_o + L_f*a_o)/L_wb"/>
    <parameter name="k_r" value="(L_r*a_o - b_o)/L_wb"/>
    <!-- the inner loop: a correction while |theta_ref - theta| > e_b (switching band e_h);
         its coil signal: the wake-up peak u_wake for t_w, then the dead-band compensation
         c_db plus K_u per rad of error past the switch-off edge e_b - e_h/2, after it the push-back u_push for t_w on the
         opposite coil (5.1.2). K_u is designed for the linear valve the constant-flow valve
         is meant to be (7.2.2): the maximum signal's 12.13 L/min spread linearly over the
         signal past the dead band, so that the angle error closes in tau_i -->
    <parameter name="e_b" value="0.2*pi/180"/>
    <parameter name="e_h" value="0.1*pi/180"/>
    <parameter name="c_db" value="db"/>
    <parameter name="tau_i" value="0.2 s"/>
    <parameter name="K_u" value="A_1*r_cyl*(1 - db)/(tau_i*12.13 L/min)"/>
    <parameter name="u_push" value="0.3"/>
    <parameter name="t_w" value="40 ms"/>
  </parameters>

  <!-- ===== supply: DC motor, gear pump, pump logic, check and relief valves, accumulator, Y7 ===== -->
  <component type="hydraulic.multi_tank" name="tank" x="400" y="560"/>
  <component type="hydraulic.fixed_pump" name="pump" x="60" y="480">
    <param name="D_p" value="D_pump"/>
    <param name="C_lp" value="C_leak_pump"/>
  </component>
  <component type="hydraulic.volume_multiport" name="v_pump" x="60" y="400">
    <param name="V" value="0.1 L"/>
  </component>
  <component type="hydraulic.relief_valve" name="relief" x="0" y="440">
    <param name="p_max" value="p_relief"/>
    <param name="q_nom" value="1e-3"/>
  </component>
  <component type="hydraulic.check_valve" name="check" x="60" y="340"/>
  <component type="hydraulic.volume_multiport" name="v_acc" x="60" y="280">
    <param name="V" value="0.05 L"/>
    <start port="P1" var="p" value="p_acc0"/>
  </component>
  <component type="hydraulic.accumulator" name="acc" x="0" y="280">
    <param name="V0" value="V_acc"/>
    <param name="p0" value="p0_acc"/>
    <param name="kappa" value="kappa_acc"/>
    <param name="Kca" value="1e-8"/>
    <start port="xmp" var="value" value="1 - (p0_acc/p_acc0)^(1/kappa_acc)"/>
  </component>
  <component type="hydraulic.pressure_sensor" name="acc_gauge" x="0" y="220"/>
  <!-- the pump logic of thesis 3.1 / Appendix 1 as the plug-in of examples/plugins/pump-logic -->
  <component type="forklift.pump_logic" name="logic" x="0" y="160">
    <param name="p_low" value="p_low"/>
    <param name="p_high" value="p_high"/>
  </component>
  <component type="signal.gain" name="charge_speed" x="60" y="160">
    <param name="k" value="n_charge"/>
  </component>
  <!-- the speed each other function runs the pump at (4.2.3, rad/s = rpm*2*pi/60): code
       1 horizontal fork motion 1050 rpm, 2 fork rotation fast 870, 3 fork rotation slow
       500, 4 horizontal + rotation 1560, 5 initial lift 1870 -->
  <component type="signal.lookup" name="fn_speed" x="120" y="160">
    <param name="text" value="0:0, 0.5:0, 0.5001:109.955743, 1.5:109.955743, 1.5001:91.106187, 2.5:91.106187, 2.5001:52.359878, 3.5:52.359878, 3.5001:163.362818, 4.5:163.362818, 4.5001:195.825942, 5:195.825942"/>
  </component>
  <component type="signal.max" name="speed_cmd" x="120" y="220"/>
  <component type="signal.low_pass" name="motor" x="120" y="480">
    <param name="omega" value="w_motor"/>
  </component>
  <component type="hydraulic.valve_22" name="y7" x="120" y="280">
    <param name="proportional" value="0"/>
    <param name="d" value="6 mm"/>
    <param name="x_vmax" value="1 mm"/>
    <param name="rho" value="rho"/>
    <param name="omega_h" value="200"/>
  </component>
  <!-- the other functions (3.1: initial lift, fork rotation, horizontal motion) as one
       circuit, a pressure source (the scenario's p_fn) behind an on/off valve open while
       one of them is on -->
  <component type="hydraulic.valve_22" name="lift_valve" x="0" y="520">
    <param name="proportional" value="0"/>
    <param name="d" value="6 mm"/>
    <param name="x_vmax" value="1 mm"/>
    <param name="rho" value="rho"/>
    <param name="omega_h" value="200"/>
  </component>
  <component type="hydraulic.pressure_source" name="lift_load" x="0" y="600"/>

  <!-- ===== constant-flow valve: compensator + 4/3 proportional valve(s) ===== -->
  <component type="hydraulic.volume_multiport" name="v_sup" x="180" y="280">
    <param name="V" value="0.05 L"/>
    <start port="P1" var="p" value="p_acc0"/>
  </component>
  <component type="hydraulic.pressure_compensator" name="comp" x="240" y="280">
    <param name="p_ref" value="p_comp"/>
    <param name="p_h" value="0"/>
    <param name="q_nom" value="2.8e-3"/>
    <param name="tao" value="0.03 s"/>
    <param name="k_cf" value="1e-7"/>
  </component>
  <component type="hydraulic.volume_multiport" name="v_valve" x="300" y="280">
    <param name="V" value="0.05 L"/>
  </component>
  <component type="hydraulic.volume" name="v_ls" x="300" y="220">
    <param name="V" value="0.01 L"/>
  </component>
  <component type="hydraulic.valve_43_ls" name="valve" x="360" y="280">
    <param name="C_q" value="Cq"/>
    <param name="rho" value="rho"/>
    <param name="d" value="d_spool"/>
    <param name="f_pa" value="f_spool"/>
    <param name="f_pb" value="f_spool"/>
    <param name="f_at" value="f_spool"/>
    <param name="f_bt" value="f_spool"/>
    <param name="x_pa" value="ov_p"/>
    <param name="x_pb" value="ov_p"/>
    <param name="x_at" value="ov_t"/>
    <param name="x_bt" value="ov_t"/>
    <param name="x_vmax" value="x_vmax"/>
    <param name="spool_model" value="1"/>
    <param name="r_rise" value="x_vmax/t_rise"/>
    <param name="r_fall" value="x_vmax/t_fall"/>
    <param name="ls_select" value="1"/>
  </component>
  <component type="hydraulic.valve_43" name="valve_s" x="360" y="200">
    <param name="C_q" value="Cq"/>
    <param name="rho" value="rho"/>
    <param name="d" value="d_spool/k_res"/>
    <param name="f_pa" value="f_spool"/>
    <param name="f_pb" value="f_spool"/>
    <param name="f_at" value="f_spool"/>
    <param name="f_bt" value="f_spool"/>
    <param name="x_pa" value="0 mm"/>
    <param name="x_pb" value="0 mm"/>
    <param name="x_at" value="0 mm"/>
    <param name="x_bt" value="0 mm"/>
    <param name="x_vmax" value="k_res*x_split + 1 nm"/>
    <param name="spool_model" value="1"/>
    <param name="r_rise" value="k_res*x_vmax/t_rise"/>
    <param name="r_fall" value="k_res*x_vmax/t_fall"/>
  </component>
  <component type="hydraulic.volume_multiport" name="v_ret" x="420" y="340">
    <param name="V" value="0.05 L"/>
  </component>
  <component type="hydraulic.counterbalance_valve" name="cbv" x="420" y="440">
    <param name="p_ref" value="p_cbv"/>
    <param name="k_ff" value="7.5e-3"/>
    <param name="rho" value="rho"/>
  </component>

  <!-- ===== cylinders (1 right, 2 left), return-side on/off valve Y31 ===== -->
  <component type="hydraulic.cylinder" name="cyl1" x="480" y="200">
    <param name="A_1" value="A_1"/>
    <param name="A_2" value="A_2"/>
    <param name="s_l" value="s_l"/>
    <param name="V_1" value="0.1 L"/>
    <param name="V_2" value="0.1 L"/>
    <param name="c_leak" value="0"/>
    <start port="P3" var="x" value="-s_l/2 - ext0"/>
    <start port="P1" var="p" value="p_cyl0"/>
  </component>
  <component type="hydraulic.cylinder" name="cyl2" x="480" y="360">
    <param name="A_1" value="A_1"/>
    <param name="A_2" value="A_2"/>
    <param name="s_l" value="s_l"/>
    <param name="V_1" value="0.1 L"/>
    <param name="V_2" value="0.1 L"/>
    <param name="c_leak" value="0"/>
    <start port="P3" var="x" value="-s_l/2 + ext0"/>
    <start port="P1" var="p" value="p_cyl0"/>
  </component>
  <component type="hydraulic.laminar_orifice" name="rod1_line" x="540" y="160">
    <param name="Kc" value="1e-9"/>
  </component>
  <component type="hydraulic.laminar_orifice" name="rod2_line" x="540" y="400">
    <param name="Kc" value="1e-9"/>
  </component>
  <component type="hydraulic.volume_multiport" name="v_rod" x="600" y="280">
    <param name="V" value="0.05 L"/>
  </component>
  <component type="hydraulic.valve_22" name="y31" x="600" y="440">
    <param name="proportional" value="0"/>
    <param name="d" value="6 mm"/>
    <param name="x_vmax" value="1 mm"/>
    <param name="rho" value="rho"/>
    <param name="omega_h" value="200"/>
  </component>

  <!-- ===== articulation mechanics (3.1.1 figure 13, 5.3 figure 31) ===== -->
  <component type="mechanic.mass" name="rod1" x="540" y="220">
    <param name="m" value="10 kg"/>
    <param name="B" value="0"/>
    <start port="P2" var="x" value="0"/>
  </component>
  <!-- the frame's compliance (3.1.1) split in halves on both sides of the articulation, so
       that it acts alike on both cylinders (two springs of 2 k_frame in series: k_frame) -->
  <component type="mechanic.spring" name="frame" x="600" y="220">
    <param name="k" value="2*k_frame"/>
  </component>
  <component type="mechanic.spring" name="frame2" x="600" y="400">
    <param name="k" value="2*k_frame"/>
  </component>
  <component type="mechanic.mass" name="rod2" x="540" y="460">
    <param name="m" value="10 kg"/>
    <param name="B" value="0"/>
    <start port="P1" var="x" value="0"/>
  </component>
  <component type="mechanic.mass_friction" name="artic" x="600" y="340">
    <param name="m" value="m_art"/>
    <param name="b" value="b_art"/>
    <param name="f_s" value="f_s_art"/>
    <param name="f_k" value="f_k_art"/>
    <!-- cylinder 2's position is -s_l/2 + (L1 - l): the stops at cylinder 1's extensions
         at -th_max and +th_max -->
    <param name="x_min" value="-s_l/2 + e_lo"/>
    <param name="x_max" value="-s_l/2 + e_hi"/>
    <start port="P1" var="x" value="0"/>
    <start port="P2" var="x" value="-s_l/2 + ext0"/>
  </component>
  <component type="mechanic.position_sensor" name="x1_gauge" x="660" y="160"/>
  <component type="signal.constant" name="half_stroke" x="720" y="220">
    <param name="y" value="-s_l/2"/>
  </component>
  <component type="signal.add" name="ext1" x="720" y="160"/>
  <component type="signal.gain" name="ext1_sign" x="720" y="100">
    <param name="k" value="-1"/>
  </component>
  <component type="signal.articulation" name="geom" x="780" y="160">
    <param name="r" value="r_cyl"/>
    <param name="l" value="l_cyl"/>
  </component>
  <component type="signal.abs" name="abs_theta" x="780" y="220"/>
  <component type="signal.lookup" name="f_end" x="780" y="280">
    <!-- friction factor over |steering angle| in rad: 1 up to 30 deg, 1.6 at 45 deg (5.3) -->
    <param name="text" value="0:1, 0.5236:1, 0.7854:1.6"/>
  </component>
  <component type="signal.multiply" name="f_total" x="720" y="340"/>

  <!-- ===== signals: scenario traces, Y3 - Y4, dead band, valve split ===== -->
  <component type="signal.table" name="in_y3" x="0" y="0">
    <param name="file" value="scenarios/test1.csv"/><param name="column" value="y3"/>
  </component>
  <component type="signal.table" name="in_y4" x="60" y="0">
    <param name="file" value="scenarios/test1.csv"/><param name="column" value="y4"/>
  </component>
  <component type="signal.table" name="in_y7" x="120" y="0">
    <param name="file" value="scenarios/test1.csv"/><param name="column" value="y7"/>
  </component>
  <component type="signal.table" name="in_y31" x="180" y="0">
    <param name="file" value="scenarios/test1.csv"/><param name="column" value="y31"/>
  </component>
  <component type="signal.table" name="in_fn" x="240" y="0">
    <param name="file" value="scenarios/test1.csv"/><param name="column" value="fn"/>
  </component>
  <component type="signal.table" name="in_p_fn" x="300" y="0">
    <param name="file" value="scenarios/test1.csv"/><param name="column" value="p_fn"/>
  </component>
  <component type="signal.table" name="in_fric" x="360" y="0">
    <param name="file" value="scenarios/test1.csv"/><param name="column" value="fric"/>
  </component>
  <component type="signal.subtract" name="y3_y4" x="60" y="60"/>

  <!-- ===== wire guidance in closed loop (wire = 1): the vehicle and the guidance controller ===== -->
  <!-- the vehicle's lateral kinematics, linearised about the straight path (README.md):
       heading of the front unit psi_f = (v/L) int(theta) + (L_r/L) theta,
       front antenna dy_F/dt = v psi_f, rear antenna y_R = y_F - L psi_f + L_r theta -->
  <component type="signal.gain" name="veh_vl" x="0" y="-460">
    <param name="k" value="v_truck/L_wb"/>
  </component>
  <component type="signal.integrator" name="veh_int" x="60" y="-460"/>
  <component type="signal.gain" name="veh_lr" x="120" y="-460">
    <param name="k" value="L_r/L_wb"/>
  </component>
  <component type="signal.add" name="veh_psi" x="180" y="-460"/>
  <component type="signal.gain" name="veh_v" x="240" y="-460">
    <param name="k" value="v_truck"/>
  </component>
  <component type="signal.integrator" name="veh_yf" x="300" y="-460">
    <start port="out" var="value" value="y0_wire/(1 m)"/>
  </component>
  <component type="signal.gain" name="veh_lpsi" x="360" y="-460">
    <param name="k" value="-L_wb"/>
  </component>
  <component type="signal.gain" name="veh_lrth" x="420" y="-460">
    <param name="k" value="L_r"/>
  </component>
  <component type="signal.add" name="veh_yr1" x="480" y="-460"/>
  <component type="signal.add" name="veh_yr" x="540" y="-460"/>
  <!-- the controller: the pivot angle wanted, its error, the plateau's size -->
  <component type="signal.gain" name="wg_kf" x="0" y="-405">
    <param name="k" value="-k_f"/>
  </component>
  <component type="signal.gain" name="wg_kr" x="60" y="-405">
    <param name="k" value="-k_r"/>
  </component>
  <component type="signal.add" name="wg_ref" x="120" y="-405"/>
  <component type="signal.subtract" name="wg_err" x="180" y="-405"/>
  <!-- the error past the switch-off edge e_b - e_h/2: the plateau is above the dead band
       for as long as a correction is on -->
  <component type="signal.dead_zone" name="wg_dz" x="240" y="-405">
    <param name="u_dstart" value="-(e_b - e_h/2)"/>
    <param name="u_dend" value="e_b - e_h/2"/>
  </component>
  <component type="signal.abs" name="wg_abs" x="300" y="-405"/>
  <component type="signal.gain" name="wg_kp" x="360" y="-405">
    <param name="k" value="K_u"/>
  </component>
  <component type="signal.add" name="wg_plat0" x="420" y="-405">
    <start port="in2" var="value" value="c_db"/>
  </component>
  <component type="signal.saturation" name="wg_plat" x="480" y="-405">
    <param name="y_upper" value="1"/>
    <param name="y_lower" value="0"/>
  </component>
  <!-- right (Y3): wanted while the error is above e_b (wg_want_r); the
       monostable wg_w_r, a first-order lag (ln 2/t_w) of the correction wg_on_r,
       over 0.5 gives the wake-up (the first t_w of a correction) and the push-back (the
       t_w after it). A correction starts only when both monostables are below 0.45 at the
       previous step, so that the coils are off for some 6 ms between a push-back and the
       next correction (the valve's pb_latch releases then); once on it holds while wanted -->
  <component type="signal.compare" name="wg_want_r" x="0" y="-350">
    <param name="x_limit" value="e_b"/><param name="x_h" value="e_h"/>
    <param name="y_on" value="1"/><param name="y_off" value="0"/>
  </component>
  <component type="signal.unit_delay" name="wg_wd_r" x="60" y="-350"/>
  <component type="signal.compare" name="wg_idle_r" x="120" y="-350">
    <param name="x_limit" value="0.45"/><param name="y_on" value="0"/><param name="y_off" value="1"/>
  </component>
  <component type="signal.unit_delay" name="wg_ond_r" x="180" y="-350"/>
  <component type="signal.max" name="wg_go_r" x="240" y="-350"/>
  <component type="signal.multiply" name="wg_on1_r" x="300" y="-350"/>
  <component type="signal.multiply" name="wg_on_r" x="360" y="-350"/>
  <component type="signal.compare" name="wg_off_r" x="420" y="-350">
    <param name="x_limit" value="0.5"/><param name="y_on" value="0"/><param name="y_off" value="1"/>
  </component>
  <component type="signal.low_pass" name="wg_w_r" x="480" y="-350">
    <param name="omega" value="log(2)/t_w"/>
  </component>
  <component type="signal.compare" name="wg_c_r" x="0" y="-295">
    <param name="x_limit" value="0.5"/>
  </component>
  <component type="signal.compare" name="wg_nc_r" x="60" y="-295">
    <param name="x_limit" value="0.5"/><param name="y_on" value="0"/><param name="y_off" value="1"/>
  </component>
  <component type="signal.multiply" name="wg_wake_r" x="120" y="-295"/>
  <component type="signal.multiply" name="wg_push_r" x="180" y="-295"/>
  <component type="signal.multiply" name="wg_pl_r" x="240" y="-295"/>
  <component type="signal.gain" name="wg_wk_r" x="300" y="-295">
    <param name="k" value="u_wake"/>
  </component>
  <component type="signal.gain" name="wg_pb_r" x="360" y="-295">
    <param name="k" value="u_push"/>
  </component>
  <component type="signal.max" name="wg_yra" x="420" y="-295"/>
  <component type="signal.max" name="wg_yr" x="480" y="-295"/>
  <!-- left (Y4): wanted while the error is below -e_b (wg_want_l); the
       monostable wg_w_l, a first-order lag (ln 2/t_w) of the correction wg_on_l,
       over 0.5 gives the wake-up (the first t_w of a correction) and the push-back (the
       t_w after it). A correction starts only when both monostables are below 0.45 at the
       previous step, so that the coils are off for some 6 ms between a push-back and the
       next correction (the valve's pb_latch releases then); once on it holds while wanted -->
  <component type="signal.compare" name="wg_want_l" x="0" y="-240">
    <param name="x_limit" value="-e_b"/><param name="x_h" value="e_h"/>
    <param name="y_on" value="0"/><param name="y_off" value="1"/>
  </component>
  <component type="signal.unit_delay" name="wg_wd_l" x="60" y="-240"/>
  <component type="signal.compare" name="wg_idle_l" x="120" y="-240">
    <param name="x_limit" value="0.45"/><param name="y_on" value="0"/><param name="y_off" value="1"/>
  </component>
  <component type="signal.unit_delay" name="wg_ond_l" x="180" y="-240"/>
  <component type="signal.max" name="wg_go_l" x="240" y="-240"/>
  <component type="signal.multiply" name="wg_on1_l" x="300" y="-240"/>
  <component type="signal.multiply" name="wg_on_l" x="360" y="-240"/>
  <component type="signal.compare" name="wg_off_l" x="420" y="-240">
    <param name="x_limit" value="0.5"/><param name="y_on" value="0"/><param name="y_off" value="1"/>
  </component>
  <component type="signal.low_pass" name="wg_w_l" x="480" y="-240">
    <param name="omega" value="log(2)/t_w"/>
  </component>
  <component type="signal.compare" name="wg_c_l" x="0" y="-185">
    <param name="x_limit" value="0.5"/>
  </component>
  <component type="signal.compare" name="wg_nc_l" x="60" y="-185">
    <param name="x_limit" value="0.5"/><param name="y_on" value="0"/><param name="y_off" value="1"/>
  </component>
  <component type="signal.multiply" name="wg_wake_l" x="120" y="-185"/>
  <component type="signal.multiply" name="wg_push_l" x="180" y="-185"/>
  <component type="signal.multiply" name="wg_pl_l" x="240" y="-185"/>
  <component type="signal.gain" name="wg_wk_l" x="300" y="-185">
    <param name="k" value="u_wake"/>
  </component>
  <component type="signal.gain" name="wg_pb_l" x="360" y="-185">
    <param name="k" value="u_push"/>
  </component>
  <component type="signal.max" name="wg_yla" x="420" y="-185"/>
  <component type="signal.max" name="wg_yl" x="480" y="-185"/>
  <!-- the coil signals: the controller's with wire = 1, else the scenario's -->
  <component type="signal.constant" name="wire_on" x="600" y="-120">
    <param name="y" value="wire"/>
  </component>
  <component type="signal.switch" name="y3_src" x="660" y="-120"/>
  <component type="signal.switch" name="y4_src" x="720" y="-120"/>
  <component type="signal.dead_zone" name="deadband" x="120" y="60">
    <param name="u_dstart" value="-db"/>
    <param name="u_dend" value="db"/>
  </component>
  <!-- the valve characteristic (5.1.1, 7.2.2; figs. 27 and 43, lost in the text): the
       coil signal's hysteresis, the dead band, then s = (|u| - db)/(1 - db) to the power
       n_v with the sign of u (Hopsan's SignalPower drops it: v_sgn, v_odd give it back) -->
  <component type="signal.hysteresis" name="v_hyst" x="90" y="100">
    <param name="y_h" value="h_v"/>
  </component>
  <component type="signal.gain" name="v_norm" x="150" y="100">
    <param name="k" value="1/(1 - db)"/>
  </component>
  <component type="signal.power" name="v_pow" x="180" y="100">
    <param name="x" value="n_v"/>
  </component>
  <component type="signal.compare" name="v_sgn" x="180" y="140">
    <param name="y_off" value="-1"/>
  </component>
  <component type="signal.multiply" name="v_odd" x="210" y="100"/>
  <component type="signal.gain" name="spool_cmd" x="180" y="60">
    <param name="k" value="k_max*x_vmax"/>
  </component>
  <!-- push-back (5.1.2): the opposite coil's short pulse after a correction returns the
       spool to the centre, and no further (the thesis' valve has one coil per direction).
       A command opposite to the side the spool is open on, or to the previous step's
       command, sets the latch; while it is set the spool is commanded to 0; it resets when
       both coils are off (command 0) -->
  <component type="signal.gain" name="xv_small" x="240" y="-60">
    <param name="k" value="1/k_res"/>
  </component>
  <component type="signal.add" name="xv_eq" x="300" y="-60"/>
  <component type="signal.unit_delay" name="cmd_prev" x="300" y="-100"/>
  <component type="signal.add" name="pb_ref" x="330" y="-80"/>
  <component type="signal.multiply" name="pb_side" x="360" y="-60"/>
  <component type="signal.compare" name="pb_set" x="420" y="-60">
    <param name="x_limit" value="-1e-15"/><param name="y_on" value="0"/><param name="y_off" value="1"/>
  </component>
  <component type="signal.abs" name="cmd_abs" x="360" y="-20"/>
  <component type="signal.compare" name="pb_reset" x="420" y="-20">
    <param name="x_limit" value="1 nm"/><param name="y_on" value="0"/><param name="y_off" value="1"/>
  </component>
  <component type="signal.sr_latch" name="pb_latch" x="480" y="-40"/>
  <component type="signal.constant" name="zero" x="480" y="0">
    <param name="y" value="0"/>
  </component>
  <component type="signal.switch" name="pb_clip" x="540" y="0"/>
  <component type="signal.saturation" name="split_small" x="240" y="100">
    <param name="y_upper" value="x_split"/>
    <param name="y_lower" value="-x_split"/>
  </component>
  <component type="signal.gain" name="small_cmd" x="300" y="100">
    <param name="k" value="k_res"/>
  </component>
  <component type="signal.dead_zone" name="split_large" x="240" y="60">
    <param name="u_dstart" value="-x_split"/>
    <param name="u_dend" value="x_split"/>
  </component>

  <!-- supply connections -->
  <connect from="pump.P1" to="tank.MP"/>
  <connect from="pump.P2" to="v_pump.P1"/>
  <connect from="relief.P1" to="v_pump.P1"/>
  <connect from="relief.P2" to="tank.MP"/>
  <connect from="check.P1" to="v_pump.P1"/>
  <connect from="check.P2" to="v_acc.P1"/>
  <connect from="acc.P1" to="v_acc.P1"/>
  <connect from="acc_gauge.P1" to="acc.P1"/>
  <connect from="acc_gauge.out" to="logic.in"/>
  <connect from="logic.out" to="charge_speed.in"/>
  <connect from="in_fn.out" to="fn_speed.in"/>
  <connect from="charge_speed.out" to="speed_cmd.in1"/>
  <connect from="fn_speed.out" to="speed_cmd.in2"/>
  <connect from="speed_cmd.out" to="motor.in"/>
  <connect from="motor.out" to="pump.n_p"/>
  <connect from="lift_valve.PP" to="v_pump.P1"/>
  <connect from="lift_valve.PA" to="lift_load.P1"/>
  <connect from="in_fn.out" to="lift_valve.in"/>
  <connect from="in_p_fn.out" to="lift_load.p"/>
  <connect from="y7.PP" to="v_acc.P1"/>
  <connect from="y7.PA" to="v_sup.P1"/>
  <connect from="in_y7.out" to="y7.in"/>
  <!-- constant-flow valve -->
  <connect from="comp.P1" to="v_sup.P1"/>
  <connect from="comp.P2" to="v_valve.P1"/>
  <connect from="comp.P_OPEN" to="v_valve.P1"/>
  <connect from="comp.P_CLOSE" to="v_ls.P1"/>
  <connect from="valve.PL" to="v_ls.P2"/>
  <connect from="valve.PP" to="v_valve.P1"/>
  <connect from="valve.PT" to="v_ret.P1"/>
  <connect from="valve.PA" to="cyl2.P1"/>
  <connect from="valve.PB" to="cyl1.P1"/>
  <connect from="valve_s.PP" to="v_valve.P1"/>
  <connect from="valve_s.PT" to="v_ret.P1"/>
  <connect from="valve_s.PA" to="cyl2.P1"/>
  <connect from="valve_s.PB" to="cyl1.P1"/>
  <connect from="cbv.P1" to="v_ret.P1"/>
  <connect from="cbv.P2" to="tank.MP"/>
  <!-- return side -->
  <connect from="rod1_line.P1" to="cyl1.P2"/>
  <connect from="rod1_line.P2" to="v_rod.P1"/>
  <connect from="rod2_line.P1" to="cyl2.P2"/>
  <connect from="rod2_line.P2" to="v_rod.P1"/>
  <connect from="y31.PP" to="v_rod.P1"/>
  <connect from="y31.PA" to="tank.MP"/>
  <connect from="in_y31.out" to="y31.in"/>
  <!-- mechanics -->
  <connect from="cyl1.P3" to="rod1.P1"/>
  <connect from="rod1.P2" to="frame.P1"/>
  <connect from="frame.P2" to="artic.P1"/>
  <connect from="artic.P2" to="frame2.P1"/>
  <connect from="frame2.P2" to="rod2.P1"/>
  <connect from="rod2.P2" to="cyl2.P3"/>
  <connect from="x1_gauge.P1" to="rod1.P1"/>
  <connect from="x1_gauge.out" to="ext1_sign.in"/>
  <connect from="ext1_sign.out" to="ext1.in1"/>
  <connect from="half_stroke.out" to="ext1.in2"/>
  <connect from="ext1.out" to="geom.x"/>
  <connect from="geom.theta" to="abs_theta.in"/>
  <connect from="abs_theta.out" to="f_end.in"/>
  <connect from="f_end.out" to="f_total.in1"/>
  <connect from="in_fric.out" to="f_total.in2"/>
  <connect from="f_total.out" to="artic.f_scale"/>
  <!-- valve command -->
  <!-- wire guidance: vehicle -->
  <connect from="geom.theta" to="veh_vl.in"/>
  <connect from="veh_vl.out" to="veh_int.in"/>
  <connect from="geom.theta" to="veh_lr.in"/>
  <connect from="veh_int.out" to="veh_psi.in1"/>
  <connect from="veh_lr.out" to="veh_psi.in2"/>
  <connect from="veh_psi.out" to="veh_v.in"/>
  <connect from="veh_v.out" to="veh_yf.in"/>
  <connect from="veh_psi.out" to="veh_lpsi.in"/>
  <connect from="geom.theta" to="veh_lrth.in"/>
  <connect from="veh_yf.out" to="veh_yr1.in1"/>
  <connect from="veh_lpsi.out" to="veh_yr1.in2"/>
  <connect from="veh_yr1.out" to="veh_yr.in1"/>
  <connect from="veh_lrth.out" to="veh_yr.in2"/>
  <!-- wire guidance: controller -->
  <connect from="veh_yf.out" to="wg_kf.in"/>
  <connect from="veh_yr.out" to="wg_kr.in"/>
  <connect from="wg_kf.out" to="wg_ref.in1"/>
  <connect from="wg_kr.out" to="wg_ref.in2"/>
  <connect from="wg_ref.out" to="wg_err.in1"/>
  <connect from="geom.theta" to="wg_err.in2"/>
  <connect from="wg_err.out" to="wg_dz.in"/>
  <connect from="wg_dz.out" to="wg_abs.in"/>
  <connect from="wg_abs.out" to="wg_kp.in"/>
  <connect from="wg_kp.out" to="wg_plat0.in1"/>
  <connect from="wg_plat0.out" to="wg_plat.in"/>
  <connect from="wg_err.out" to="wg_want_r.in"/>
  <connect from="wg_w_r.out" to="wg_wd_r.in"/>
  <connect from="wg_wd_r.out" to="wg_idle_r.in"/>
  <connect from="wg_on_r.out" to="wg_ond_r.in"/>
  <connect from="wg_idle_r.out" to="wg_go_r.in1"/>
  <connect from="wg_ond_r.out" to="wg_go_r.in2"/>
  <connect from="wg_want_r.out" to="wg_on1_r.in1"/>
  <connect from="wg_go_r.out" to="wg_on1_r.in2"/>
  <connect from="wg_on1_r.out" to="wg_on_r.in1"/>
  <connect from="wg_idle_l.out" to="wg_on_r.in2"/>
  <connect from="wg_on_r.out" to="wg_off_r.in"/>
  <connect from="wg_on_r.out" to="wg_w_r.in"/>
  <connect from="wg_w_r.out" to="wg_c_r.in"/>
  <connect from="wg_w_r.out" to="wg_nc_r.in"/>
  <connect from="wg_on_r.out" to="wg_wake_r.in1"/>
  <connect from="wg_nc_r.out" to="wg_wake_r.in2"/>
  <connect from="wg_off_r.out" to="wg_push_r.in1"/>
  <connect from="wg_c_r.out" to="wg_push_r.in2"/>
  <connect from="wg_on_r.out" to="wg_pl_r.in1"/>
  <connect from="wg_plat.out" to="wg_pl_r.in2"/>
  <connect from="wg_wake_r.out" to="wg_wk_r.in"/>
  <connect from="wg_push_r.out" to="wg_pb_r.in"/>
  <connect from="wg_pl_r.out" to="wg_yra.in1"/>
  <connect from="wg_wk_r.out" to="wg_yra.in2"/>
  <connect from="wg_yra.out" to="wg_yr.in1"/>
  <connect from="wg_pb_l.out" to="wg_yr.in2"/>
  <connect from="wg_err.out" to="wg_want_l.in"/>
  <connect from="wg_w_l.out" to="wg_wd_l.in"/>
  <connect from="wg_wd_l.out" to="wg_idle_l.in"/>
  <connect from="wg_on_l.out" to="wg_ond_l.in"/>
  <connect from="wg_idle_l.out" to="wg_go_l.in1"/>
  <connect from="wg_ond_l.out" to="wg_go_l.in2"/>
  <connect from="wg_want_l.out" to="wg_on1_l.in1"/>
  <connect from="wg_go_l.out" to="wg_on1_l.in2"/>
  <connect from="wg_on1_l.out" to="wg_on_l.in1"/>
  <connect from="wg_idle_r.out" to="wg_on_l.in2"/>
  <connect from="wg_on_l.out" to="wg_off_l.in"/>
  <connect from="wg_on_l.out" to="wg_w_l.in"/>
  <connect from="wg_w_l.out" to="wg_c_l.in"/>
  <connect from="wg_w_l.out" to="wg_nc_l.in"/>
  <connect from="wg_on_l.out" to="wg_wake_l.in1"/>
  <connect from="wg_nc_l.out" to="wg_wake_l.in2"/>
  <connect from="wg_off_l.out" to="wg_push_l.in1"/>
  <connect from="wg_c_l.out" to="wg_push_l.in2"/>
  <connect from="wg_on_l.out" to="wg_pl_l.in1"/>
  <connect from="wg_plat.out" to="wg_pl_l.in2"/>
  <connect from="wg_wake_l.out" to="wg_wk_l.in"/>
  <connect from="wg_push_l.out" to="wg_pb_l.in"/>
  <connect from="wg_pl_l.out" to="wg_yla.in1"/>
  <connect from="wg_wk_l.out" to="wg_yla.in2"/>
  <connect from="wg_yla.out" to="wg_yl.in1"/>
  <connect from="wg_pb_r.out" to="wg_yl.in2"/>
  <connect from="wire_on.out" to="y3_src.ctrl"/>
  <connect from="wire_on.out" to="y4_src.ctrl"/>
  <connect from="wg_yr.out" to="y3_src.in1"/>
  <connect from="in_y3.out" to="y3_src.in2"/>
  <connect from="wg_yl.out" to="y4_src.in1"/>
  <connect from="in_y4.out" to="y4_src.in2"/>
  <connect from="y3_src.out" to="y3_y4.in1"/>
  <connect from="y4_src.out" to="y3_y4.in2"/>
  <connect from="y3_y4.out" to="v_hyst.in"/>
  <connect from="v_hyst.out" to="deadband.in"/>
  <connect from="deadband.out" to="v_norm.in"/>
  <connect from="v_norm.out" to="v_pow.in"/>
  <connect from="v_norm.out" to="v_sgn.in"/>
  <connect from="v_pow.out" to="v_odd.in1"/>
  <connect from="v_sgn.out" to="v_odd.in2"/>
  <connect from="v_odd.out" to="spool_cmd.in"/>
  <connect from="valve.xv" to="xv_eq.in1"/>
  <connect from="valve_s.xv" to="xv_small.in"/>
  <connect from="xv_small.out" to="xv_eq.in2"/>
  <connect from="spool_cmd.out" to="pb_side.in1"/>
  <connect from="pb_clip.out" to="cmd_prev.in"/>
  <connect from="xv_eq.out" to="pb_ref.in1"/>
  <connect from="cmd_prev.out" to="pb_ref.in2"/>
  <connect from="pb_ref.out" to="pb_side.in2"/>
  <connect from="pb_side.out" to="pb_set.in"/>
  <connect from="spool_cmd.out" to="cmd_abs.in"/>
  <connect from="cmd_abs.out" to="pb_reset.in"/>
  <connect from="pb_set.out" to="pb_latch.set"/>
  <connect from="pb_reset.out" to="pb_latch.reset"/>
  <connect from="pb_latch.Q" to="pb_clip.ctrl"/>
  <connect from="zero.out" to="pb_clip.in1"/>
  <connect from="spool_cmd.out" to="pb_clip.in2"/>
  <connect from="pb_clip.out" to="split_small.in"/>
  <connect from="split_small.out" to="small_cmd.in"/>
  <connect from="small_cmd.out" to="valve_s.in"/>
  <connect from="pb_clip.out" to="split_large.in"/>
  <connect from="split_large.out" to="valve.in"/>

  <log var="acc.P1.p"/>
  <log var="pump.P2.p"/>
  <log var="logic.out"/>
  <log var="pump.P2.q"/>
  <log var="acc.V_oil"/>
  <log var="motor.out"/>
  <log var="valve.PA.p"/>
  <log var="valve.PB.p"/>
  <log var="rod1_line.P1.p"/>
  <log var="valve.PA.q"/>
  <log var="valve.PB.q"/>
  <log var="valve_s.PA.q"/>
  <log var="valve_s.PB.q"/>
  <log var="comp.P1.q"/>
  <log var="comp.P_OPEN.p"/>
  <log var="comp.P_CLOSE.p"/>
  <log var="valve.xv"/>
  <log var="valve_s.xv"/>
  <log var="spool_cmd.out"/>
  <log var="artic.P2.x"/>
  <log var="artic.P2.v"/>
  <log var="geom.theta"/>
  <log var="geom.L1"/>
  <log var="in_y3.out"/>
  <log var="in_y4.out"/>
  <log var="y3_y4.out"/>
  <log var="cbv.P1.p"/>
  <log var="cbv.P2.q"/>
  <log var="pb_clip.out"/>
  <log var="valve.PP.p"/>
  <log var="veh_yf.out"/>
  <log var="veh_yr.out"/>
  <log var="veh_psi.out"/>
  <log var="wg_ref.out"/>
  <log var="y3_src.out"/>
  <log var="y4_src.out"/>
  <log var="wg_on_r.out"/>
  <log var="wg_on_l.out"/>
</model>
