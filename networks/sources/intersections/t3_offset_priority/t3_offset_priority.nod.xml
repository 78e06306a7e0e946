<?xml version="1.0" encoding="UTF-8"?>
<nodes>
    <node id="W" x="-20.00" y="0.00" z="0.00" type="priority"/>
    <node id="E" x="20.00" y="0.00" z="0.00" type="priority"/>
    <node id="W_L0" x="-240.00" y="0.00" z="0.00" type="priority"/>
    <node id="W_L1" x="-20.00" y="220.00" z="0.00" type="priority"/>
    <node id="E_L0" x="240.00" y="0.00" z="0.00" type="priority"/>
    <node id="E_L1" x="20.00" y="-220.00" z="0.00" type="priority"/>
</nodes>
