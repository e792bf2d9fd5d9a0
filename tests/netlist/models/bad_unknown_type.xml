<?xml version="1.0" encoding="UTF-8"?>
<model version="1">
  <component type="hydraulic.tank" name="tank"/>
  <component type="hydraulic.volum" name="vol">
    <param name="V" value="1 L"/>
  </component>
</model>
