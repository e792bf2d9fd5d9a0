<?xml version="1.0"?>
<!DOCTYPE model SYSTEM "file:///etc/passwd">
<model version="1">
  <component type="hydraulic.tank" name="tank"/>
</model>
