<?xml version="1.0" encoding="UTF-8"?>
<!-- tests/robust: the subsystem file of faults.xml, an orifice into a closed volume. -->
<model name="end" version="1">
  <parameters>
    <parameter name="k" value="1e-11"/>
  </parameters>
  <port name="in"/>
  <component type="hydraulic.laminar_orifice" name="o3"><param name="Kc" value="k"/></component>
  <component type="hydraulic.volume_multiport" name="chamber">
    <param name="V" value="0.5 L"/>
  </component>
  <connect from="in" to="o3.P1"/>
  <connect from="o3.P2" to="chamber.P1"/>
</model>
