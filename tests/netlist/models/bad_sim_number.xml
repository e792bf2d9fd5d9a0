<?xml version="1.0" encoding="UTF-8"?>
<model version="1">
  <simulation start="0" stop="three seconds" step="1e-4" samples="1.5"/>
  <component type="hydraulic.tank" name="tank"/>
</model>
