<?xml version="1.0" encoding="UTF-8"?>
<nodes>
    <node id="L0" x="240.00" y="0.00" z="0.00" type="priority"/>
    <node id="L1" x="74.16" y="228.25" z="0.00" type="priority"/>
    <node id="L2" x="-194.16" y="141.07" z="0.00" type="priority"/>
    <node id="L3" x="-194.16" y="-141.07" z="0.00" type="priority"/>
    <node id="L4" x="74.16" y="-228.25" z="0.00" type="priority"/>
    <node id="C_r0" x="20.00" y="0.00" z="0.00" type="priority"/>
    <node id="C_r1" x="6.18" y="19.02" z="0.00" type="priority"/>
    <node id="C_r2" x="-16.18" y="11.76" z="0.00" type="priority"/>
    <node id="C_r3" x="-16.18" y="-11.76" z="0.00" type="priority"/>
    <node id="C_r4" x="6.18" y="-19.02" z="0.00" type="priority"/>
</nodes>
