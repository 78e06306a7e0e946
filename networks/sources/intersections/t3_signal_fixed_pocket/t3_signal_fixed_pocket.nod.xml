<?xml version="1.0" encoding="UTF-8"?>
<nodes>
    <node id="C" x="0.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="C_L0" x="220.00" y="0.00" z="0.00" type="priority"/>
    <node id="C_L0_C_pocket" x="50.00" y="0.00" z="0.00" type="priority"/>
    <node id="C_L1" x="0.00" y="220.00" z="0.00" type="priority"/>
    <node id="C_L2" x="-220.00" y="0.00" z="0.00" type="priority"/>
</nodes>
