<?xml version="1.0" encoding="UTF-8"?>
<model version="1">
  <component type="hydraulic.tank" name="tank"/>
  <simulation stop="3 bar" samples="1"/>
</model>
