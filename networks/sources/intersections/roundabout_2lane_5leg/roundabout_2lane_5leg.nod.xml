<?xml version="1.0" encoding="UTF-8"?>
<nodes>
    <node id="L0" x="246.20" y="43.41" z="0.00" type="priority"/>
    <node id="L1" x="43.41" y="246.20" z="0.00" type="priority"/>
    <node id="L2" x="-216.51" y="125.00" z="0.00" type="priority"/>
    <node id="L3" x="-191.51" y="-160.70" z="0.00" type="priority"/>
    <node id="L4" x="85.51" y="-234.92" z="0.00" type="priority"/>
    <node id="C_r0" x="29.54" y="5.21" z="0.00" type="priority"/>
    <node id="C_r1" x="5.21" y="29.54" z="0.00" type="priority"/>
    <node id="C_r2" x="-25.98" y="15.00" z="0.00" type="priority"/>
    <node id="C_r3" x="-22.98" y="-19.28" z="0.00" type="priority"/>
    <node id="C_r4" x="10.26" y="-28.19" z="0.00" type="priority"/>
</nodes>
