<?xml version="1.0" encoding="UTF-8"?>
<!-- The relief's return joined to the tank through the pump's inlet (issue 24): the tank
     takes any number of connections, but this one would put two Q ports on the tank's node.
     The message names that node, both Q ports and where the first was connected, and says
     to connect relief.P2 to tank.P1 itself. -->
<model name="bad-tank-through" version="1">
  <simulation start="0" stop="0.01" step="1e-4" samples="11"/>
  <component type="hydraulic.tank" name="tank"/>
  <component type="hydraulic.fixed_pump" name="pump"/>
  <component type="hydraulic.volume_multiport" name="pline"/>
  <component type="hydraulic.relief_valve" name="relief"/>
  <connect from="tank.P1" to="pump.P1"/>
  <connect from="pump.P2" to="pline.P1"/>
  <connect from="pline.P1" to="relief.P1"/>
  <connect from="relief.P2" to="pump.P1"/>
</model>
