<?xml version="1.0" encoding="UTF-8"?>
<!-- Subsystem file of sub_main.xml. Its <simulation> and <log> are ignored when it is used
     as a subsystem; its plug-in path is relative to this folder. -->
<model name="load_bench" version="1">
  <simulation stop="5" step="1e-3"/>
  <parameters>
    <parameter name="V_load" value="1 L"/>
    <parameter name="Kc_load" value="1e-10"/>
  </parameters>
  <plugin path="../plugins/libload.so"/>
  <plugin path="../plugins/libmain.so"/>
  <port name="P1"/>
  <port name="P2"/>
  <component type="hydraulic.laminar_orifice" name="orif">
    <param name="Kc" value="Kc_load"/>
  </component>
  <subsystem name="vol" file="deeper.xml"/>
  <connect from="P1" to="orif.P1"/>
  <connect from="orif.P2" to="vol.P1"/>
  <connect from="vol.P2" to="P2"/>
  <log var="orif.P2.q"/>
</model>
