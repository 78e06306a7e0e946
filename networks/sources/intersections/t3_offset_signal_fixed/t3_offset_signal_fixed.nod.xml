<?xml version="1.0" encoding="UTF-8"?>
<nodes>
    <node id="W" x="-30.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="E" x="30.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="W_L0" x="-250.00" y="0.00" z="0.00" type="priority"/>
    <node id="W_L1" x="-30.00" y="220.00" z="0.00" type="priority"/>
    <node id="E_L0" x="250.00" y="0.00" z="0.00" type="priority"/>
    <node id="E_L1" x="30.00" y="-220.00" z="0.00" type="priority"/>
</nodes>
