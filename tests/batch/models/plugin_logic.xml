<?xml version="1.0" encoding="UTF-8"?>
<!-- The forklift.pump_logic plug-in type (examples/plugins/pump-logic) fed a constant
     150 bar: between its thresholds it keeps its initial state, which is "on" (out = 1)
     when the pressure starts below p_high and "off" (out = 0) when it starts at or above
     it. The netlist names no <plugin>: the type comes from the command line (the plugin option) only. -->
<model name="plugin_logic" version="1">
  <simulation start="0" stop="0.01" step="1e-3" samples="11"/>
  <component type="signal.constant" name="pressure">
    <param name="y" value="150 bar"/>
  </component>
  <component type="forklift.pump_logic" name="logic">
    <param name="p_low" value="130 bar"/>
    <param name="p_high" value="230 bar"/>
  </component>
  <connect from="pressure.out" to="logic.in"/>
  <log var="logic.out"/>
</model>
