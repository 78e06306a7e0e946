<?xml version="1.0" encoding="UTF-8"?>
<nodes>
    <node id="west_end" x="0.00" y="0.00" z="0.00" type="dead_end"/>
    <node id="merge_e" x="1300.00" y="-2.00" z="2.44" type="priority"/>
    <node id="merge_w" x="1300.00" y="2.00" z="2.44" type="priority"/>
    <node id="taper_e" x="1550.00" y="-2.00" z="-0.63" type="priority"/>
    <node id="taper_w" x="1550.00" y="2.00" z="-0.63" type="priority"/>
    <node id="east_end" x="3000.00" y="0.00" z="-0.00" type="dead_end"/>
    <node id="local_s_end" x="867.14" y="-450.00" z="5.82" type="dead_end"/>
    <node id="local_s" x="867.14" y="-112.82" z="12.82" type="priority"/>
    <node id="local_n" x="867.14" y="112.82" z="12.82" type="priority"/>
    <node id="local_n_end" x="867.14" y="450.00" z="5.82" type="dead_end"/>
</nodes>
