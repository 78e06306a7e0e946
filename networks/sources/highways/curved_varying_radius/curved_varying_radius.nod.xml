<?xml version="1.0" encoding="UTF-8"?>
<nodes>
    <node id="west_end" x="0.00" y="0.00" z="0.00" type="dead_end"/>
    <node id="tangent1_e" x="931.92" y="133.71" z="6.16" type="priority"/>
    <node id="tangent1_w" x="930.49" y="137.44" z="6.16" type="priority"/>
    <node id="tangent2_e" x="1607.71" y="140.15" z="-10.05" type="priority"/>
    <node id="tangent2_w" x="1609.08" y="143.91" z="-10.05" type="priority"/>
    <node id="tangent3_e" x="2210.42" y="232.70" z="-3.01" type="priority"/>
    <node id="tangent3_w" x="2207.99" y="235.88" z="-3.01" type="priority"/>
    <node id="east_end" x="3097.90" y="491.53" z="5.85" type="dead_end"/>
</nodes>
