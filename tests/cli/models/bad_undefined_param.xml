<?xml version="1.0" encoding="UTF-8"?>
<!-- Error on line 7: the expression uses V_undefined, which no <parameter> defines. -->
<model name="bad_undefined_param" version="1">
  <simulation start="0" stop="0.01" step="1e-4" samples="11"/>
  <component type="hydraulic.flow_source" name="pump"/>
  <component type="hydraulic.volume" name="volume">
    <param name="V" value="2*V_undefined"/>
  </component>
  <component type="hydraulic.laminar_orifice" name="orifice"/>
  <component type="hydraulic.tank" name="tank"/>
  <connect from="pump.P1" to="volume.P1"/>
  <connect from="volume.P2" to="orifice.P1"/>
  <connect from="orifice.P2" to="tank.P1"/>
</model>
