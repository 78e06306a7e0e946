<?xml version="1.0" encoding="UTF-8"?>
<connections>
    <connection from="C_L0_C_pocket" to="C_C_L2" fromLane="0" toLane="0"/>
    <connection from="C_L0_C_pocket" to="C_C_L2" fromLane="1" toLane="1"/>
    <connection from="C_L0_C_pocket" to="C_C_L2" fromLane="2" toLane="2"/>
    <connection from="C_L0_C_pocket" to="C_C_L1" fromLane="0" toLane="0"/>
    <connection from="C_L0_C_pocket" to="C_C_L3" fromLane="3" toLane="1"/>
    <connection from="C_L1_C_pocket" to="C_C_L3" fromLane="0" toLane="0"/>
    <connection from="C_L1_C_pocket" to="C_C_L3" fromLane="1" toLane="1"/>
    <connection from="C_L1_C_pocket" to="C_C_L2" fromLane="0" toLane="0"/>
    <connection from="C_L1_C_pocket" to="C_C_L0" fromLane="2" toLane="2"/>
    <connection from="C_L2_C_pocket" to="C_C_L0" fromLane="0" toLane="0"/>
    <connection from="C_L2_C_pocket" to="C_C_L0" fromLane="1" toLane="1"/>
    <connection from="C_L2_C_pocket" to="C_C_L0" fromLane="2" toLane="2"/>
    <connection from="C_L2_C_pocket" to="C_C_L3" fromLane="0" toLane="0"/>
    <connection from="C_L2_C_pocket" to="C_C_L1" fromLane="3" toLane="1"/>
    <connection from="C_L3_C_pocket" to="C_C_L1" fromLane="0" toLane="0"/>
    <connection from="C_L3_C_pocket" to="C_C_L1" fromLane="1" toLane="1"/>
    <connection from="C_L3_C_pocket" to="C_C_L0" fromLane="0" toLane="0"/>
    <connection from="C_L3_C_pocket" to="C_C_L2" fromLane="2" toLane="2"/>
</connections>
