<?xml version="1.0" encoding="UTF-8"?>
<model version="1">
  <component type="hydraulic.tank" name="tank" colour="red"/>
  <connect from="tank.P1" to="tank.P1" lable="x"/>
  <log var="tank.P1.p" vars="tank.P1.q"/>
</model>
