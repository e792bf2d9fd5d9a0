<model name="files" version="1">
  <simulation start="0" stop="0.01" step="1e-3" samples="11"/>
  <component type="signal.table" name="trace">
    <param name="file" value="data.csv"/>
    <param name="column" value="2"/>
  </component>
  <component type="signal.lookup" name="lk">
    <param name="filename" value="../secret.csv"/>
  </component>
  <subsystem name="s" file="sub.xml"/>
  <subsystem name="t" file="../m/sub.xml"/>
  <connect from="trace.out" to="s.u"/>
  <connect from="s.y" to="lk.in"/>
  <connect from="trace.out" to="t.u"/>
  <log var="lk.out"/>
</model>
