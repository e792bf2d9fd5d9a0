<?xml version="1.0" encoding="UTF-8"?>
<!-- A valve-controlled cylinder without any x/y hints (automatic layout): one of each symbol family, a
     mechanic load, a signal command and an inline subsystem (tests/render). -->
<model name="render-circuit" version="1">
  <simulation start="0" stop="0.1" step="1e-4" samples="11"/>
  <component type="hydraulic.tank" name="tank"/>
  <component type="hydraulic.fixed_pump" name="pump"/>
  <component type="hydraulic.check_valve" name="check"/>
  <component type="hydraulic.relief_valve" name="relief"/>
  <component type="hydraulic.accumulator" name="accu"/>
  <component type="hydraulic.volume_multiport" name="supply_line"/>
  <component type="hydraulic.valve_43" name="valve"/>
  <component type="hydraulic.laminar_orifice" name="restrictor"/>
  <component type="hydraulic.cylinder" name="cyl"/>
  <component type="mechanic.mass" name="load"/>
  <component type="signal.step" name="command"/>
  <subsystem name="meter">
    <port name="P1"/>
    <component type="hydraulic.pressure_sensor" name="sens"/>
    <component type="signal.gain" name="bar">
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
