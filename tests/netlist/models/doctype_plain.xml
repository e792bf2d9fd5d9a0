<?xml version="1.0"?>
<!DOCTYPE model [
  <!ELEMENT model ANY>
]>
<!-- A DOCTYPE without entities or an external DTD is harmless and accepted. -->
<model version="1">
  <component type="hydraulic.tank" name="tank"/>
</model>
