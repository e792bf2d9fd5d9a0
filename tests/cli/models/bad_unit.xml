<?xml version="1.0" encoding="UTF-8"?>
<!-- Error on line 8: a volume given in bar. -->
<model name="bad_unit" version="1">
  <simulation start="0" stop="0.01" step="1e-4" samples="11"/>
  <component type="hydraulic.flow_source" name="pump"/>
  <component type="hydraulic.volume" name="volume">
    <param name="beta_e" value="1e9 Pa"/>
    <param name="V" value="3 bar"/>
  </component>
  <component type="hydraulic.laminar_orifice" name="orifice"/>
  <component type="hydraulic.tank" name="tank"/>
  <connect from="pump.P1" to="volume.P1"/>
  <connect from="volume.P2" to="orifice.P1"/>
  <connect from="orifice.P2" to="tank.P1"/>
</model>
