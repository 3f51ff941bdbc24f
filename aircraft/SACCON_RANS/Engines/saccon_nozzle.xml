<?xml version='1.0' encoding='utf-8'?>
<direct name="saccon_nozzle">
  <!-- vectored through propulsion/engine[0]/pitch-angle-rad and yaw-angle-rad -->
</direct>
