<?xml version="1.0" encoding="UTF-8"?>
<!-- tests/robust: a small circuit that uses every component that allocates in init (a
     table read from a CSV file, a lookup from text, a TLM line and a hose with their delay
     buffers) plus parameter expressions, a subsystem file (end.xml), an inline subsystem and log
     requests: the
     allocation-failure walk (test_fault.c) and the kill test (kill_run.py) run it. -->
<model name="faults" version="1">
  <simulation start="0" stop="0.01" step="1e-4" samples="21"/>
  <parameters>
    <parameter name="kc" value="2e-11"/>
  </parameters>
  <component type="signal.table" name="trace">
    <param name="file" value="supply.csv"/>
    <param name="column" value="p"/>
  </component>
  <component type="signal.lookup" name="shape">
    <param name="text" value="0:0, 1e5:1e5, 1e7:1.2e7"/>
  </component>
  <component type="hydraulic.pressure_source" name="supply"/>
  <component type="hydraulic.laminar_orifice" name="o1"><param name="Kc" value="kc"/></component>
  <component type="hydraulic.line" name="pipe"><param name="deltat" value="1e-3"/></component>
  <component type="hydraulic.laminar_orifice" name="o2"><param name="Kc" value="kc"/></component>
  <component type="hydraulic.hose" name="hose"><param name="l" value="0.5 m"/></component>
  <subsystem name="end" file="end.xml">
    <param name="k" value="kc * 2"/>
  </subsystem>
  <subsystem name="probe">
    <port name="at"/>
    <component type="hydraulic.pressure_sensor" name="gauge"/>
    <connect from="at" to="gauge.P1"/>
  </subsystem>
  <connect from="trace.out" to="shape.in"/>
  <connect from="shape.out" to="supply.p"/>
  <connect from="supply.P1" to="o1.P1"/>
  <connect from="o1.P2" to="pipe.P1"/>
  <connect from="pipe.P2" to="o2.P1"/>
  <connect from="o2.P2" to="hose.P1"/>
  <connect from="hose.P2" to="end.in"/>
  <connect from="probe.at" to="o2.P2"/>
  <log var="probe.gauge.out"/>
  <log var="o1.P2.q"/>
  <log var="end.chamber.P1[1].p"/>
</model>
