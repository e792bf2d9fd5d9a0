<?xml version="1.0" encoding="UTF-8"?>
<!-- Error on line 9: a C port (pressure source) joined to a C port (volume). -->
<model name="bad_cc" version="1">
  <simulation start="0" stop="0.01" step="1e-4" samples="11"/>
  <component type="hydraulic.pressure_source" name="supply"/>
  <component type="hydraulic.volume" name="volume"/>
  <component type="hydraulic.laminar_orifice" name="orifice"/>
  <component type="hydraulic.tank" name="tank"/>
  <connect from="supply.P1" to="volume.P1"/>
  <connect from="volume.P2" to="orifice.P1"/>
  <connect from="orifice.P2" to="tank.P1"/>
</model>
