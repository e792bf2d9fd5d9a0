<model name="outside" version="1">
  <component type="signal.table" name="trace">
    <param name="file" value="../secret.csv"/>
  </component>
  <subsystem name="s" file="../secret.csv"/>
</model>
