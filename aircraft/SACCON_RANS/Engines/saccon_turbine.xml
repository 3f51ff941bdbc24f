<?xml version='1.0' encoding='utf-8'?>
<turbine_engine name="saccon_turbine">
  <!-- T_max = 0.71 m g = 13925.4 N, flat in Mach and altitude; no fuel flow -->
  <milthrust unit="N"> 13925.443 </milthrust>
  <bypassratio> 0 </bypassratio>
  <tsfc> 0 </tsfc>
  <idlen1> 30 </idlen1>
  <idlen2> 60 </idlen2>
  <maxn1> 100 </maxn1>
  <maxn2> 100 </maxn2>
  <augmented> 0 </augmented>
  <injected> 0 </injected>
  <function name="IdleThrust">
    <table>
      <independentVar lookup="row">velocities/mach</independentVar>
      <independentVar lookup="column">atmosphere/density-altitude</independentVar>
      <tableData>
            0  40000
  0.0  0  0
  1.0  0  0
</tableData>
    </table>
  </function>
  <function name="MilThrust">
    <table>
      <independentVar lookup="row">velocities/mach</independentVar>
      <independentVar lookup="column">atmosphere/density-altitude</independentVar>
      <tableData>
            0  40000
  0.0  1  1
  1.0  1  1
</tableData>
    </table>
  </function>
</turbine_engine>
