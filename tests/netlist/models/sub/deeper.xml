<?xml version="1.0" encoding="UTF-8"?>
<!-- Second-level subsystem file of sub_main.xml (named by sub/load.xml as "deeper.xml"). -->
<model version="1">
  <port name="P1"/>
  <port name="P2"/>
  <component type="hydraulic.volume" name="v">
    <param name="V" value="0.1 L"/>
  </component>
  <connect from="P1" to="v.P1"/>
  <connect from="v.P2" to="P2"/>
</model>
