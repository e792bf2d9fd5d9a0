<?xml version="1.0" encoding="UTF-8"?>
<!-- A supply pressure of 10 bar / d feeding a laminar orifice to tank, where the divisor d
     is 1 until t = 0.05 s and 1 - dip from then on. dip = 1 divides by zero at 0.05 s: the
     run stops there with a numerical failure naming the divide block; any dip < 1 runs to
     the end. -->
<model name="divide" version="1">
  <simulation start="0" stop="0.1" step="1e-3" samples="11"/>
  <parameters>
    <parameter name="dip" value="0"/>
  </parameters>
  <component type="signal.constant" name="p_set">
    <param name="y" value="1e6"/>
  </component>
  <component type="signal.pulse" name="divisor">
    <param name="y_0" value="1"/>
    <param name="y_A" value="-dip"/>
    <param name="t_start" value="0.05"/>
    <param name="t_end" value="1"/>
  </component>
  <component type="signal.divide" name="div"/>
  <component type="hydraulic.pressure_source" name="supply"/>
  <component type="hydraulic.laminar_orifice" name="orifice">
    <param name="Kc" value="1e-10"/>
  </component>
  <component type="hydraulic.tank" name="tank"/>
  <connect from="p_set.out" to="div.in1"/>
  <connect from="divisor.out" to="div.in2"/>
  <connect from="div.out" to="supply.p"/>
  <connect from="supply.P1" to="orifice.P1"/>
  <connect from="orifice.P2" to="tank.P1"/>
  <log var="div.out"/>
  <log var="orifice.P2.q"/>
</model>
