<?xml version="1.0" encoding="UTF-8"?>
<!-- Several problems on different lines: all are reported in one read. -->
<model version="1">
  <simulation stop="-1" step="0"/>
  <component type="hydraulic.tank" name="tank" size="3"/>
  <component type="hydraulic.volum" name="vol"/>
  <component type="hydraulic.volume" name="vol2">
    <param name="Vol" value="1 L"/>
    some text
  </component>
  <component type="hydraulic.tank" name="tank"/>
  <wire from="a" to="b"/>
  <subsystem name="inl">
    <param name="x" value="1"/>
    <log var="x"/>
  </subsystem>
  <component type="hydraulic.tank" name="t9" x="12"/>
</model>
