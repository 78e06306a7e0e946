<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="C_r0_C_r1" from="C_r0" to="C_r1" numLanes="1" speed="8.33" priority="4" shape="15.00,0.00,0.00 14.10,5.13,0.00 11.49,9.64,0.00 7.50,12.99,0.00 2.60,14.77,0.00 -2.60,14.77,0.00 -7.50,12.99,0.00"/>
    <edge id="C_r1_C_r2" from="C_r1" to="C_r2" numLanes="1" speed="8.33" priority="4" shape="-7.50,12.99,0.00 -11.49,9.64,0.00 -14.10,5.13,0.00 -15.00,0.00,0.00 -14.10,-5.13,0.00 -11.49,-9.64,0.00 -7.50,-12.99,0.00"/>
    <edge id="C_r2_C_r0" from="C_r2" to="C_r0" numLanes="1" speed="8.33" priority="4" shape="-7.50,-12.99,0.00 -2.60,-14.77,0.00 2.60,-14.77,0.00 7.50,-12.99,0.00 11.49,-9.64,0.00 14.10,-5.13,0.00 15.00,0.00,0.00"/>
    <edge id="L0_C_r0" from="L0" to="C_r0" numLanes="1" speed="13.89" priority="3"/>
    <edge id="C_r0_L0" from="C_r0" to="L0" numLanes="1" speed="13.89" priority="3"/>
    <edge id="L1_C_r1" from="L1" to="C_r1" numLanes="1" speed="13.89" priority="3"/>
    <edge id="C_r1_L1" from="C_r1" to="L1" numLanes="1" speed="13.89" priority="3"/>
    <edge id="L2_C_r2" from="L2" to="C_r2" numLanes="1" speed="13.89" priority="3"/>
    <edge id="C_r2_L2" from="C_r2" to="L2" numLanes="1" speed="13.89" priority="3"/>
    <roundabout nodes="C_r0 C_r1 C_r2" edges="C_r0_C_r1 C_r1_C_r2 C_r2_C_r0"/>
</edges>
