<?xml version="1.0" encoding="UTF-8"?>
<!-- Reader test: one of each top-level element, checked field by field and line by line
     in tests/netlist/test_netlist_read.c (keep the line numbers in step with it). -->
<model name="basic" version="1">
  <simulation start="0" stop="2 ms" step="1e-5" samples="201" log_start="0.5 ms"/>
  <parameters>
    <parameter name="p_sys" value="200 bar"/>
    <parameter name="area" value="pi*(10 mm)^2/4"/>
  </parameters>
  <plugin path="plugins/libdemo.so"/>
  <component type="hydraulic.pressure_source" name="supply" x="10" y="20.5">
    <param name="p" value="p_sys"/>
  </component>
  <component type="hydraulic.laminar_orifice" name="orifice">
    <param name="Kc" value="1e-11"/>
  </component>
  <component type="hydraulic.volume" name="vol" x="-3" y="4e2">
    <param name="V" value="1 L"/>
    <param name="beta_e" value="1.5e9 Pa"/>
    <start port="P1" var="p" value="1 bar"/>
    <start port="P2" var="p" value="2 bar"/>
  </component>
  <component type="hydraulic.tank" name="tank"/>
  <connect from="supply.P1" to="orifice.P1"/>
  <connect from="orifice.P2" to="vol.P1"/>
  <connect from="vol.P2" to="tank.P1"/>
  <log var="vol.P1.p"/>
  <log var="orifice.P2.q"/>
</model>
