<?xml version="1.0" encoding="UTF-8"?>
<!-- Two equal branches from a 100 bar supply to tank, each a laminar orifice, a 1 L volume
     and a turbulent restriction of the same Ks: the plug-in's forklift.rated_orifice in
     one, the built-in hydraulic.turbulent_orifice in the other. Both take their law from
     <hoplite/tlm.h>, so the two branches give the same results bit for bit
     (tests/plugins/user_build checks that, and q = Ks*sqrt(p1 - p2) at every sample).
     The rating is chosen so that Ks is exact in binary for both parametrisations:
       rated:    Ks = q_nom/sqrt(dp_nom) = 2^-9 / sqrt(2048^2) = 2^-20 m^3/(s*Pa^0.5)
       built-in: Ks = Cq*A*sqrt(2/rho)   = 1 * 2^-20 * sqrt(2/2)
     Build the plug-in first (make, or the project's build: see README.md); the <plugin>
     path is relative to this file. -->
<model name="rated-orifice-demo" version="1">
  <simulation start="0" stop="0.05" step="1e-5" samples="501"/>
  <plugin path="librated_orifice.so"/>

  <component type="hydraulic.pressure_source" name="supply">
    <param name="p" value="100 bar"/>
  </component>

  <component type="hydraulic.laminar_orifice" name="feed_a">
    <param name="Kc" value="4e-10"/>
  </component>
  <component type="hydraulic.volume" name="vol_a">
    <param name="V" value="1 L"/>
  </component>
  <component type="forklift.rated_orifice" name="rated">
    <!-- 2^-9 m^3/s (117 L/min) at 2048^2 Pa (41.9 bar) -->
    <param name="q_nom" value="0.001953125"/>
    <param name="dp_nom" value="4194304"/>
  </component>

  <component type="hydraulic.laminar_orifice" name="feed_b">
    <param name="Kc" value="4e-10"/>
  </component>
  <component type="hydraulic.volume" name="vol_b">
    <param name="V" value="1 L"/>
  </component>
  <component type="hydraulic.turbulent_orifice" name="builtin">
    <!-- 2^-20 m^2 -->
    <param name="A" value="9.5367431640625e-7"/>
    <param name="Cq" value="1"/>
    <param name="rho" value="2"/>
  </component>

  <component type="hydraulic.tank" name="tank"/>

  <connect from="supply.P1" to="feed_a.P1"/>
  <connect from="feed_a.P2" to="vol_a.P1"/>
  <connect from="vol_a.P2" to="rated.P1"/>
  <connect from="rated.P2" to="tank.P1"/>
  <connect from="supply.P1" to="feed_b.P1"/>
  <connect from="feed_b.P2" to="vol_b.P1"/>
  <connect from="vol_b.P2" to="builtin.P1"/>
  <connect from="builtin.P2" to="tank.P1"/>

  <log var="rated.P1.p"/>
  <log var="rated.P2.p"/>
  <log var="rated.P2.q"/>
  <log var="builtin.P1.p"/>
  <log var="builtin.P2.p"/>
  <log var="builtin.P2.q"/>
</model>
