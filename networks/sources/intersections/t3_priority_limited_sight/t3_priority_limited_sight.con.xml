<?xml version="1.0" encoding="UTF-8"?>
<connections>
    <connection from="C_L1_C" to="C_C_L2" fromLane="0" toLane="0" visibility="1.00"/>
    <connection from="C_L1_C" to="C_C_L0" fromLane="0" toLane="0" visibility="1.00"/>
</connections>
