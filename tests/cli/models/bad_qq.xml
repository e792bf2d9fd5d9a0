<?xml version="1.0" encoding="UTF-8"?>
<!-- Error on line 10: a Q port (orifice_a) joined to a Q port (orifice_b). -->
<model name="bad_qq" version="1">
  <simulation start="0" stop="0.01" step="1e-4" samples="11"/>
  <component type="hydraulic.pressure_source" name="supply"/>
  <component type="hydraulic.laminar_orifice" name="orifice_a"/>
  <component type="hydraulic.laminar_orifice" name="orifice_b"/>
  <component type="hydraulic.tank" name="tank"/>
  <connect from="supply.P1" to="orifice_a.P1"/>
  <connect from="orifice_a.P2" to="orifice_b.P1"/>
  <connect from="orifice_b.P2" to="tank.P1"/>
</model>
