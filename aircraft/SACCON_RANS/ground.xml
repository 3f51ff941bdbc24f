<?xml version='1.0' encoding='utf-8'?>
<initialize name="ground">
  <vt unit="M/S"> 0 </vt>
  <altitude unit="M"> 0 </altitude>
  <latitude unit="DEG"> 52.07 </latitude>
  <longitude unit="DEG"> -0.63 </longitude>
  <theta unit="DEG"> 0 </theta>
  <psi unit="DEG"> 0 </psi>
  <running> -1 </running>
</initialize>
