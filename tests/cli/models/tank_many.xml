<?xml version="1.0" encoding="UTF-8"?>
<!-- A pressure source and a tank each take three connections (issue 24): three laminar
     orifices in parallel between them, and a pressure sensor on the source's port. Each
     orifice passes q = Kc*(p_s - p_t) (Hopsan HydraulicLaminarOrifice; both ends are C
     components with Zc = 0), and its node holds the source's or the tank's pressure. -->
<model name="tank-many" version="1">
  <simulation start="0" stop="0.01" step="1e-4" samples="11"/>
  <component type="hydraulic.pressure_source" name="src">
    <param name="p" value="101 bar"/>
  </component>
  <component type="hydraulic.tank" name="tank"/>
  <component type="hydraulic.laminar_orifice" name="or1"><param name="Kc" value="1e-11"/></component>
  <component type="hydraulic.laminar_orifice" name="or2"><param name="Kc" value="2e-11"/></component>
  <component type="hydraulic.laminar_orifice" name="or3"><param name="Kc" value="3e-11"/></component>
  <component type="hydraulic.pressure_sensor" name="ps"/>
  <connect from="src.P1" to="or1.P1"/>
  <connect from="src.P1" to="ps.P1"/>
  <connect from="src.P1" to="or2.P1"/>
  <connect from="or3.P1" to="src.P1"/>
  <connect from="or1.P2" to="tank.P1"/>
  <connect from="or2.P2" to="tank.P1"/>
  <connect from="tank.P1" to="or3.P2"/>
</model>
