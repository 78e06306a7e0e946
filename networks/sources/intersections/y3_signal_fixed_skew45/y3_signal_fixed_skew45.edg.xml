<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="C_L0_C" from="C_L0" to="C" numLanes="2" speed="13.89" priority="3"/>
    <edge id="C_C_L0" from="C" to="C_L0" numLanes="2" speed="13.89" priority="3"/>
    <edge id="C_L1_C" from="C_L1" to="C" numLanes="1" speed="13.89" priority="1"/>
    <edge id="C_C_L1" from="C" to="C_L1" numLanes="1" speed="13.89" priority="1"/>
    <edge id="C_L2_C" from="C_L2" to="C" numLanes="2" speed="13.89" priority="3"/>
    <edge id="C_C_L2" from="C" to="C_L2" numLanes="2" speed="13.89" priority="3"/>
</edges>
