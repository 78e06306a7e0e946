<?xml version="1.0" encoding="UTF-8"?>
<nodes>
    <node id="C" x="0.00" y="0.00" z="0.00" type="priority"/>
    <node id="C_L0" x="220.00" y="0.00" z="0.00" type="priority"/>
    <node id="C_L1" x="67.98" y="209.23" z="0.00" type="priority"/>
    <node id="C_L2" x="-177.98" y="129.31" z="0.00" type="priority"/>
    <node id="C_L3" x="-177.98" y="-129.31" z="0.00" type="priority"/>
    <node id="C_L4" x="67.98" y="-209.23" z="0.00" type="priority"/>
</nodes>
