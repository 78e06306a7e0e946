<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="C_r0_C_r1" from="C_r0" to="C_r1" numLanes="1" speed="8.33" priority="4" shape="20.00,0.00,0.00 19.37,4.97,0.00 17.53,9.64,0.00 14.58,13.69,0.00 10.72,16.89,0.00 6.18,19.02,0.00"/>
    <edge id="C_r1_C_r2" from="C_r1" to="C_r2" numLanes="1" speed="8.33" priority="4" shape="6.18,19.02,0.00 1.26,19.96,0.00 -3.75,19.65,0.00 -8.52,18.10,0.00 -12.75,15.41,0.00 -16.18,11.76,0.00"/>
    <edge id="C_r2_C_r3" from="C_r2" to="C_r3" numLanes="1" speed="8.33" priority="4" shape="-16.18,11.76,0.00 -18.60,7.36,0.00 -19.84,2.51,0.00 -19.84,-2.51,0.00 -18.60,-7.36,0.00 -16.18,-11.76,0.00"/>
    <edge id="C_r3_C_r4" from="C_r3" to="C_r4" numLanes="1" speed="8.33" priority="4" shape="-16.18,-11.76,0.00 -12.75,-15.41,0.00 -8.52,-18.10,0.00 -3.75,-19.65,0.00 1.26,-19.96,0.00 6.18,-19.02,0.00"/>
    <edge id="C_r4_C_r0" from="C_r4" to="C_r0" numLanes="1" speed="8.33" priority="4" shape="6.18,-19.02,0.00 10.72,-16.89,0.00 14.58,-13.69,0.00 17.53,-9.64,0.00 19.37,-4.97,0.00 20.00,0.00,0.00"/>
    <edge id="L0_C_r0" from="L0" to="C_r0" numLanes="1" speed="13.89" priority="3"/>
    <edge id="C_r0_L0" from="C_r0" to="L0" numLanes="1" speed="13.89" priority="3"/>
    <edge id="L1_C_r1" from="L1" to="C_r1" numLanes="1" speed="13.89" priority="3"/>
    <edge id="C_r1_L1" from="C_r1" to="L1" numLanes="1" speed="13.89" priority="3"/>
    <edge id="L2_C_r2" from="L2" to="C_r2" numLanes="1" speed="13.89" priority="3"/>
    <edge id="C_r2_L2" from="C_r2" to="L2" numLanes="1" speed="13.89" priority="3"/>
    <edge id="L3_C_r3" from="L3" to="C_r3" numLanes="1" speed="13.89" priority="3"/>
    <edge id="C_r3_L3" from="C_r3" to="L3" numLanes="1" speed="13.89" priority="3"/>
    <edge id="L4_C_r4" from="L4" to="C_r4" numLanes="1" speed="13.89" priority="3"/>
    <edge id="C_r4_L4" from="C_r4" to="L4" numLanes="1" speed="13.89" priority="3"/>
    <roundabout nodes="C_r0 C_r1 C_r2 C_r3 C_r4" edges="C_r0_C_r1 C_r1_C_r2 C_r2_C_r3 C_r3_C_r4 C_r4_C_r0"/>
</edges>
