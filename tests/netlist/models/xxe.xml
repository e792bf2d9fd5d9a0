<?xml version="1.0"?>
<!DOCTYPE model [
  <!ELEMENT model ANY>
  <!ENTITY secret SYSTEM "file:///etc/passwd">
]>
<model version="1">
  <parameters>
    <parameter name="p" value="1"/>
  </parameters>
  <component type="hydraulic.tank" name="&secret;"/>
</model>
