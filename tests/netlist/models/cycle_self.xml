<?xml version="1.0" encoding="UTF-8"?>
<!-- Includes itself directly. -->
<model version="1">
  <port name="P1"/>
  <subsystem name="again" file="cycle_self.xml"/>
</model>
