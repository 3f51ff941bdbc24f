<?xml version='1.0' encoding='utf-8'?>
<initialize name="cruise">
  <vt unit="M/S"> 80 </vt>
  <altitude unit="M"> 305 </altitude>
  <latitude unit="DEG"> 52.07 </latitude>
  <longitude unit="DEG"> -0.63 </longitude>
  <alpha unit="DEG"> 5 </alpha>
  <beta unit="DEG"> 0 </beta>
  <gamma unit="DEG"> 0 </gamma>
  <phi unit="DEG"> 0 </phi>
  <psi unit="DEG"> 0 </psi>
  <running> -1 </running>
</initialize>
