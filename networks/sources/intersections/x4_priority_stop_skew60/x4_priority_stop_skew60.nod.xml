<?xml version="1.0" encoding="UTF-8"?>
<nodes>
    <node id="C" x="0.00" y="0.00" z="0.00" type="priority_stop"/>
    <node id="C_L0" x="220.00" y="0.00" z="0.00" type="priority"/>
    <node id="C_L1" x="110.00" y="190.53" z="0.00" type="priority"/>
    <node id="C_L2" x="-220.00" y="0.00" z="0.00" type="priority"/>
    <node id="C_L3" x="-110.00" y="-190.53" z="0.00" type="priority"/>
</nodes>
