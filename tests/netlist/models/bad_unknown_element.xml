<?xml version="1.0" encoding="UTF-8"?>
<model version="1">
  <component type="hydraulic.tank" name="tank"/>
  <componnet type="hydraulic.tank" name="tank2"/>
  <component type="hydraulic.tank" name="tank3">
    <parm name="p" value="1 bar"/>
  </component>
</model>
