<?xml version="1.0" encoding="UTF-8"?>
<!-- Reader test: a subsystem from a file in a sub-folder (which itself names a file
     subsystem and a plug-in, relative to its own folder) and an inline subsystem. -->
<model version="1">
  <simulation stop="0.01" step="1e-4" samples="11"/>
  <plugin path="plugins/libmain.so"/>
  <component type="hydraulic.pressure_source" name="supply"/>
  <subsystem name="load" file="sub/load.xml" x="100" y="50" step="5e-5">
    <param name="V_load" value="0.5 L"/>
  </subsystem>
  <subsystem name="drain" x="200" y="50">
    <parameters>
      <parameter name="Kc_drain" value="3e-11"/>
    </parameters>
    <port name="P1" x="0" y="10"/>
    <component type="hydraulic.laminar_orifice" name="orif">
      <param name="Kc" value="Kc_drain"/>
    </component>
    <component type="hydraulic.tank" name="tank"/>
    <connect from="P1" to="orif.P1"/>
    <connect from="orif.P2" to="tank.P1"/>
  </subsystem>
  <connect from="supply.P1" to="load.P1"/>
  <connect from="load.P2" to="drain.P1"/>
  <log var="load.vol.v.P1.p"/>
</model>
