<?xml version="1.0" encoding="UTF-8"?>
<model version="1">
  <component type="hydraulic.volume" name="vol"/>
  <component type="hydraulic.tank" name="tank"/>
  <component type="hydraulic.tank" name="vol"/>
</model>
