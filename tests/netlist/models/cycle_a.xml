<?xml version="1.0" encoding="UTF-8"?>
<!-- cycle_a.xml -> sub/cycle_b.xml -> cycle_a.xml -->
<model version="1">
  <subsystem name="b" file="sub/cycle_b.xml"/>
</model>
