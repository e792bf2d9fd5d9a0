<?xml version="1.0" encoding="UTF-8"?>
<model version="1">
  <component type="hydraulic.volume" name="vol">
    <start port="P1" var="p" value="1 bar"/>
    <start port="P3" var="p" value="1 bar"/>
  </component>
</model>
