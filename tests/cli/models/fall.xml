<?xml version="1.0" encoding="UTF-8"?>
<!-- A free body on a vertical axis (theta = 90 deg), nothing holding it: it falls with
     x(t) = -g*t^2/2 (tests/cli/first_hour.py, gravity). -->
<model name="fall" version="1">
  <simulation start="0" stop="1" step="1e-4" samples="11"/>
  <component type="mechanic.force_source" name="top"/>
  <component type="mechanic.mass" name="body">
    <param name="m" value="2 kg"/>
    <param name="B" value="0"/>
    <param name="theta" value="90 deg"/>
  </component>
  <component type="mechanic.force_source" name="bottom"/>
  <connect from="bottom.P1" to="body.P1"/>
  <connect from="body.P2" to="top.P1"/>
  <log var="body.P2.x"/>
</model>
