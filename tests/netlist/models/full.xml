<?xml version="1.0" encoding="UTF-8"?>
<!-- Round-trip model (tests/netlist/test_netlist_roundtrip.c): every part of the format
     with library types, small enough to run: supply -> orifice -> volume -> the file
     subsystem rt_load.xml (orifice, volume, orifice, tank), and an inline subsystem with a
     finer step that measures the volume's pressure in bar. -->
<model name="full" version="1">
  <simulation start="0" stop="20 ms" step="1e-4" samples="51" log_start="5 ms"/>
  <parameters>
    <parameter name="p_sys" value="100 bar"/>
    <parameter name="Kc_in" value="2e-10"/>
    <parameter name="V_main" value="0.5 L"/>
  </parameters>
  <component type="hydraulic.pressure_source" name="supply" x="10" y="20">
    <param name="p" value="p_sys"/>
  </component>
  <component type="hydraulic.laminar_orifice" name="orif_in" x="60" y="20">
    <param name="Kc" value="Kc_in"/>
  </component>
  <component type="hydraulic.volume" name="vol" x="110.25" y="20">
    <param name="V" value="V_main"/>
    <param name="beta_e" value="1.2e9 Pa"/>
    <start port="P1" var="p" value="1 bar"/>
    <start port="P2" var="p" value="1 bar"/>
  </component>
  <subsystem name="load" file="rt_load.xml" x="160" y="20">
    <param name="V_load" value="0.2 L"/>
  </subsystem>
  <subsystem name="meter" x="110" y="80" step="5e-5">
    <parameters>
      <parameter name="to_bar" value="1e-5"/>
    </parameters>
    <port name="P1" x="0" y="-10"/>
    <component type="hydraulic.pressure_sensor" name="sens"/>
    <component type="signal.gain" name="bar">
      <param name="k" value="to_bar"/>
    </component>
    <connect from="P1" to="sens.P1"/>
    <connect from="sens.out" to="bar.in"/>
  </subsystem>
  <connect from="supply.P1" to="orif_in.P1"/>
  <connect from="orif_in.P2" to="vol.P1"/>
  <connect from="vol.P2" to="load.P1"/>
  <connect from="meter.P1" to="vol.P1"/>
  <log var="vol.P1.p"/>
  <log var="meter.bar.out"/>
  <log var="load.lvol.P1.p"/>
  <display var="p" unit="bar"/>
  <display var="load.lvol.P1.p" unit="MPa"/>
</model>
