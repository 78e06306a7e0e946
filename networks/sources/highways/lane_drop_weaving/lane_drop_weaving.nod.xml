<?xml version="1.0" encoding="UTF-8"?>
<nodes>
    <node id="west_end" x="0.00" y="0.00" z="0.00" type="dead_end"/>
    <node id="drop_w_e" x="500.00" y="-2.00" z="4.73" type="priority"/>
    <node id="drop_w_w" x="500.00" y="2.00" z="4.73" type="priority"/>
    <node id="weave_in_e" x="1425.00" y="-2.00" z="-3.78" type="priority"/>
    <node id="weave_in_w" x="1425.00" y="2.00" z="-3.78" type="priority"/>
    <node id="weave_out_e" x="1875.00" y="-2.00" z="3.78" type="priority"/>
    <node id="weave_out_w" x="1875.00" y="2.00" z="3.78" type="priority"/>
    <node id="drop_e_e" x="2800.00" y="-2.00" z="-4.73" type="priority"/>
    <node id="drop_e_w" x="2800.00" y="2.00" z="-4.73" type="priority"/>
    <node id="east_end" x="3300.00" y="0.00" z="0.00" type="dead_end"/>
    <node id="local_w_s_end" x="992.14" y="-450.00" z="-2.97" type="dead_end"/>
    <node id="local_w_s" x="992.14" y="-112.82" z="4.03" type="priority"/>
    <node id="local_w_n" x="992.14" y="112.82" z="4.03" type="priority"/>
    <node id="local_w_n_end" x="992.14" y="450.00" z="-2.97" type="dead_end"/>
    <node id="local_e_s_end" x="2307.86" y="-450.00" z="2.97" type="dead_end"/>
    <node id="local_e_s" x="2307.86" y="-112.82" z="9.97" type="priority"/>
    <node id="local_e_n" x="2307.86" y="112.82" z="9.97" type="priority"/>
    <node id="local_e_n_end" x="2307.86" y="450.00" z="2.97" type="dead_end"/>
</nodes>
