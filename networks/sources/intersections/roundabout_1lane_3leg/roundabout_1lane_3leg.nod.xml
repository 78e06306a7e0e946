<?xml version="1.0" encoding="UTF-8"?>
<nodes>
    <node id="L0" x="235.00" y="0.00" z="0.00" type="priority"/>
    <node id="L1" x="-117.50" y="203.52" z="0.00" type="priority"/>
    <node id="L2" x="-117.50" y="-203.52" z="0.00" type="priority"/>
    <node id="C_r0" x="15.00" y="0.00" z="0.00" type="priority"/>
    <node id="C_r1" x="-7.50" y="12.99" z="0.00" type="priority"/>
    <node id="C_r2" x="-7.50" y="-12.99" z="0.00" type="priority"/>
</nodes>
