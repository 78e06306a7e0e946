<?xml version="1.0" encoding="UTF-8"?>
<nodes>
    <node id="west_end" x="0.00" y="0.00" z="0.00" type="dead_end"/>
    <node id="km1_2_e" x="1200.00" y="-2.00" z="12.99" type="priority"/>
    <node id="km1_2_w" x="1200.00" y="2.00" z="12.99" type="priority"/>
    <node id="km2_4_e" x="2400.00" y="-2.00" z="-12.99" type="priority"/>
    <node id="km2_4_w" x="2400.00" y="2.00" z="-12.99" type="priority"/>
    <node id="east_end" x="3600.00" y="0.00" z="-0.00" type="dead_end"/>
</nodes>
