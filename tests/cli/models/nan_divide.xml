<?xml version="1.0" encoding="UTF-8"?>
<!-- The supply pressure is 10 bar / d, where the divisor d is 1 until t = 0.05 s and 0 from
     then on: the run must stop there with a numerical failure naming the divide block. -->
<model name="nan_divide" version="1">
  <simulation start="0" stop="0.1" step="1e-3" samples="11"/>
  <component type="signal.constant" name="p_set">
    <param name="y" value="1e6"/>
  </component>
  <component type="signal.pulse" name="divisor">
    <param name="y_0" value="1"/>
    <param name="y_A" value="-1"/>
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
</model>
