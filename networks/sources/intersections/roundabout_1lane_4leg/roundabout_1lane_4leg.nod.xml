<?xml version="1.0" encoding="UTF-8"?>
<nodes>
    <node id="L0" x="235.00" y="0.00" z="0.00" type="priority"/>
    <node id="L1" x="0.00" y="235.00" z="0.00" type="priority"/>
    <node id="L2" x="-235.00" y="0.00" z="0.00" type="priority"/>
    <node id="L3" x="-0.00" y="-235.00" z="0.00" type="priority"/>
    <node id="C_r0" x="15.00" y="0.00" z="0.00" type="priority"/>
    <node id="C_r1" x="0.00" y="15.00" z="0.00" type="priority"/>
    <node id="C_r2" x="-15.00" y="0.00" z="0.00" type="priority"/>
    <node id="C_r3" x="-0.00" y="-15.00" z="0.00" type="priority"/>
</nodes>
