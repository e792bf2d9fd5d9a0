<?xml version="1.0" encoding="UTF-8"?>
<model version="1">
  <component type="hydraulic.volume" name="vol">
    <param name="V" value="1 L"/>
    <param name="Vol" value="2 L"/>
  </component>
</model>
