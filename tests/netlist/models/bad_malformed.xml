<?xml version="1.0" encoding="UTF-8"?>
<!-- Malformed: the <component> on line 5 is closed by </param>. -->
<model version="1">
  <simulation stop="1"/>
  <component type="hydraulic.tank" name="tank">
  </param>
</model>
