<?xml version="1.0" encoding="UTF-8"?>
<!-- Outputs test: a model made of three files, the netlist, a subsystem file (volume.xml)
     and a table (supply.csv): no output of a run may replace any of them. -->
<model version="1">
  <simulation stop="0.01" step="1e-4" samples="11"/>
  <component type="signal.table" name="trace">
    <param name="file" value="supply.csv"/>
    <param name="column" value="p"/>
  </component>
  <component type="hydraulic.pressure_source" name="supply"/>
  <component type="hydraulic.laminar_orifice" name="orifice">
    <param name="Kc" value="1e-11"/>
  </component>
  <subsystem name="load" file="volume.xml"/>
  <connect from="trace.out" to="supply.p"/>
  <connect from="supply.P1" to="orifice.P1"/>
  <connect from="orifice.P2" to="load.P1"/>
  <log var="load.v.P1.p"/>
</model>
