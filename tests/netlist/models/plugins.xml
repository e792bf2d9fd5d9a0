<?xml version="1.0" encoding="UTF-8"?>
<!-- Plug-in paths: one relative to this folder, one absolute; sub/plugin_sub.xml names
     another relative to sub/ and repeats this file's relative one (listed once). -->
<model name="plugins" version="1">
  <plugin path="plugins/libone.so"/>
  <plugin path="/opt/hoplite/plugins/libabs.so"/>
  <component type="hydraulic.tank" name="tank"/>
  <subsystem name="s" file="sub/plugin_sub.xml"/>
</model>
