<?xml version="1.0" encoding="UTF-8"?>
<edges>
    <edge id="W_E" from="W" to="E" numLanes="2" speed="13.89" priority="3"/>
    <edge id="E_W" from="E" to="W" numLanes="2" speed="13.89" priority="3"/>
    <edge id="W_L0_W" from="W_L0" to="W" numLanes="2" speed="13.89" priority="3"/>
    <edge id="W_W_L0" from="W" to="W_L0" numLanes="2" speed="13.89" priority="3"/>
    <edge id="W_L1_W" from="W_L1" to="W" numLanes="1" speed="13.89" priority="1"/>
    <edge id="W_W_L1" from="W" to="W_L1" numLanes="1" speed="13.89" priority="1"/>
    <edge id="E_L0_E" from="E_L0" to="E" numLanes="2" speed="13.89" priority="3"/>
    <edge id="E_E_L0" from="E" to="E_L0" numLanes="2" speed="13.89" priority="3"/>
    <edge id="E_L1_E" from="E_L1" to="E" numLanes="1" speed="13.89" priority="1"/>
    <edge id="E_E_L1" from="E" to="E_L1" numLanes="1" speed="13.89" priority="1"/>
</edges>
