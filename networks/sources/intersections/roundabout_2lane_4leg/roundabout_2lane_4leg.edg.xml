<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="C_r0_C_r1" from="C_r0" to="C_r1" numLanes="2" speed="8.33" priority="4" shape="25.00,0.00,0.00 24.37,5.56,0.00 22.52,10.85,0.00 19.55,15.59,0.00 15.59,19.55,0.00 10.85,22.52,0.00 5.56,24.37,0.00 0.00,25.00,0.00"/>
    <edge id="C_r1_C_r2" from="C_r1" to="C_r2" numLanes="2" speed="8.33" priority="4" shape="0.00,25.00,0.00 -5.56,24.37,0.00 -10.85,22.52,0.00 -15.59,19.55,0.00 -19.55,15.59,0.00 -22.52,10.85,0.00 -24.37,5.56,0.00 -25.00,0.00,0.00"/>
    <edge id="C_r2_C_r3" from="C_r2" to="C_r3" numLanes="2" speed="8.33" priority="4" shape="-25.00,0.00,0.00 -24.37,-5.56,0.00 -22.52,-10.85,0.00 -19.55,-15.59,0.00 -15.59,-19.55,0.00 -10.85,-22.52,0.00 -5.56,-24.37,0.00 -0.00,-25.00,0.00"/>
    <edge id="C_r3_C_r0" from="C_r3" to="C_r0" numLanes="2" speed="8.33" priority="4" shape="-0.00,-25.00,0.00 5.56,-24.37,0.00 10.85,-22.52,0.00 15.59,-19.55,0.00 19.55,-15.59,0.00 22.52,-10.85,0.00 24.37,-5.56,0.00 25.00,0.00,0.00"/>
    <edge id="L0_C_r0" from="L0" to="C_r0" numLanes="2" speed="13.89" priority="3"/>
    <edge id="C_r0_L0" from="C_r0" to="L0" numLanes="2" speed="13.89" priority="3"/>
    <edge id="L1_C_r1" from="L1" to="C_r1" numLanes="2" speed="13.89" priority="3"/>
    <edge id="C_r1_L1" from="C_r1" to="L1" numLanes="2" speed="13.89" priority="3"/>
    <edge id="L2_C_r2" from="L2" to="C_r2" numLanes="2" speed="13.89" priority="3"/>
    <edge id="C_r2_L2" from="C_r2" to="L2" numLanes="2" speed="13.89" priority="3"/>
    <edge id="L3_C_r3" from="L3" to="C_r3" numLanes="2" speed="13.89" priority="3"/>
    <edge id="C_r3_L3" from="C_r3" to="L3" numLanes="2" speed="13.89" priority="3"/>
    <roundabout nodes="C_r0 C_r1 C_r2 C_r3" edges="C_r0_C_r1 C_r1_C_r2 C_r2_C_r3 C_r3_C_r0"/>
</edges>
