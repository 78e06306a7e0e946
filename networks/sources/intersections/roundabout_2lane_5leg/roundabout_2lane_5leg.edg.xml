<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="C_r0_C_r1" from="C_r0" to="C_r1" numLanes="2" speed="8.33" priority="4" shape="29.54,5.21,0.00 28.19,10.26,0.00 25.98,15.00,0.00 22.98,19.28,0.00 19.28,22.98,0.00 15.00,25.98,0.00 10.26,28.19,0.00 5.21,29.54,0.00"/>
    <edge id="C_r1_C_r2" from="C_r1" to="C_r2" numLanes="2" speed="8.33" priority="4" shape="5.21,29.54,0.00 0.00,30.00,0.00 -5.21,29.54,0.00 -10.26,28.19,0.00 -15.00,25.98,0.00 -19.28,22.98,0.00 -22.98,19.28,0.00 -25.98,15.00,0.00"/>
    <edge id="C_r2_C_r3" from="C_r2" to="C_r3" numLanes="2" speed="8.33" priority="4" shape="-25.98,15.00,0.00 -28.19,10.26,0.00 -29.54,5.21,0.00 -30.00,0.00,0.00 -29.54,-5.21,0.00 -28.19,-10.26,0.00 -25.98,-15.00,0.00 -22.98,-19.28,0.00"/>
    <edge id="C_r3_C_r4" from="C_r3" to="C_r4" numLanes="2" speed="8.33" priority="4" shape="-22.98,-19.28,0.00 -19.28,-22.98,0.00 -15.00,-25.98,0.00 -10.26,-28.19,0.00 -5.21,-29.54,0.00 -0.00,-30.00,0.00 5.21,-29.54,0.00 10.26,-28.19,0.00"/>
    <edge id="C_r4_C_r0" from="C_r4" to="C_r0" numLanes="2" speed="8.33" priority="4" shape="10.26,-28.19,0.00 15.64,-25.60,0.00 20.41,-21.99,0.00 24.36,-17.51,0.00 27.35,-12.34,0.00 29.25,-6.68,0.00 29.99,-0.75,0.00 29.54,5.21,0.00"/>
    <edge id="L0_C_r0" from="L0" to="C_r0" numLanes="2" speed="13.89" priority="3"/>
    <edge id="C_r0_L0" from="C_r0" to="L0" numLanes="2" speed="13.89" priority="3"/>
    <edge id="L1_C_r1" from="L1" to="C_r1" numLanes="2" speed="13.89" priority="3"/>
    <edge id="C_r1_L1" from="C_r1" to="L1" numLanes="2" speed="13.89" priority="3"/>
    <edge id="L2_C_r2" from="L2" to="C_r2" numLanes="2" speed="13.89" priority="3"/>
    <edge id="C_r2_L2" from="C_r2" to="L2" numLanes="2" speed="13.89" priority="3"/>
    <edge id="L3_C_r3" from="L3" to="C_r3" numLanes="2" speed="13.89" priority="3"/>
    <edge id="C_r3_L3" from="C_r3" to="L3" numLanes="2" speed="13.89" priority="3"/>
    <edge id="L4_C_r4" from="L4" to="C_r4" numLanes="2" speed="13.89" priority="3"/>
    <edge id="C_r4_L4" from="C_r4" to="L4" numLanes="2" speed="13.89" priority="3"/>
    <roundabout nodes="C_r0 C_r1 C_r2 C_r3 C_r4" edges="C_r0_C_r1 C_r1_C_r2 C_r2_C_r3 C_r3_C_r4 C_r4_C_r0"/>
</edges>
