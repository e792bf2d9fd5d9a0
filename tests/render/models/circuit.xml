<?xml version="1.0" encoding="UTF-8"?>
<!-- A valve-controlled cylinder drawn with x/y hints: one of each symbol family, a
     mechanic load, a signal command and an inline subsystem (tests/render). -->
<model name="render-circuit" version="1">
  <simulation start="0" stop="0.1" step="1e-4" samples="11"/>
  <component type="hydraulic.tank" name="tank" x="0" y="300"/>
  <component type="hydraulic.fixed_pump" name="pump" x="0" y="200"/>
  <component type="hydraulic.check_valve" name="check" x="100" y="200"/>
  <component type="hydraulic.relief_valve" name="relief" x="100" y="300"/>
  <component type="hydraulic.accumulator" name="accu" x="200" y="300"/>
  <component type="hydraulic.volume_multiport" name="supply_line" x="200" y="200"/>
  <component type="hydraulic.valve_43" name="valve" x="320" y="200"/>
  <component type="hydraulic.laminar_orifice" name="restrictor" x="320" y="100"/>
  <component type="hydraulic.cylinder" name="cyl" x="460" y="60"/>
  <component type="mechanic.mass" name="load" x="600" y="60"/>
  <component type="signal.step" name="command" x="180" y="100"/>
  <subsystem name="meter" x="460" y="200">
    <port name="P1" x="0" y="0"/>
    <component type="hydraulic.pressure_sensor" name="sens" x="0" y="40"/>
    <component type="signal.gain" name="bar" x="100" y="40">
      <param name="k" value="1e-5"/>
    </component>
    <connect from="P1" to="sens.P1"/>
    <connect from="sens.out" to="bar.in"/>
  </subsystem>
  <connect from="tank.P1" to="pump.P1"/>
  <connect from="pump.P2" to="check.P1"/>
  <connect from="check.P2" to="supply_line.P1"/>
  <connect from="relief.P1" to="supply_line.P1"/>
  <connect from="relief.P2" to="tank.P1"/>
  <connect from="accu.P1" to="supply_line.P1"/>
  <connect from="supply_line.P1" to="valve.PP"/>
  <connect from="valve.PA" to="restrictor.P1"/>
  <connect from="restrictor.P2" to="cyl.P1"/>
  <connect from="valve.PB" to="cyl.P2"/>
  <connect from="valve.PT" to="tank.P1"/>
  <connect from="cyl.P3" to="load.P1"/>
  <connect from="command.out" to="valve.in"/>
  <connect from="meter.P1" to="cyl.P2"/>
</model>
