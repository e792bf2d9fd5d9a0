<?xml version="1.0" encoding="UTF-8"?>
<!-- Three connections to one hydraulic.tank's port (issue 24): the pump's inlet and the
     relief's return each get a node of their own, tank.P1[1] and tank.P1[2]. -->
<model name="tank-three" version="1">
  <simulation start="0" stop="0.01" step="1e-4" samples="11"/>
  <component type="hydraulic.tank" name="tank"/>
  <component type="hydraulic.fixed_pump" name="pump"/>
  <component type="hydraulic.volume_multiport" name="pline"/>
  <component type="hydraulic.relief_valve" name="relief"/>
  <connect from="tank.P1" to="pump.P1"/>
  <connect from="pump.P2" to="pline.P1"/>
  <connect from="pline.P1" to="relief.P1"/>
  <connect from="relief.P2" to="tank.P1"/>
</model>
