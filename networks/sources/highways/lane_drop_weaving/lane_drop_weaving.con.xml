<?xml version="1.0" encoding="UTF-8"?>
<connections>
    <connection from="drop_w_e_weave_in_e" to="weave_in_e_weave_out_e" fromLane="0" toLane="1"/>
    <connection from="drop_w_e_weave_in_e" to="weave_in_e_weave_out_e" fromLane="1" toLane="2"/>
    <connection from="drop_w_e_weave_in_e" to="weave_in_e_weave_out_e" fromLane="2" toLane="3"/>
    <connection from="local_w_s_weave_in_e" to="weave_in_e_weave_out_e" fromLane="0" toLane="0"/>
    <connection from="weave_in_e_weave_out_e" to="weave_out_e_local_e_s" fromLane="0" toLane="0"/>
    <connection from="weave_in_e_weave_out_e" to="weave_out_e_drop_e_e" fromLane="1" toLane="0"/>
    <connection from="weave_in_e_weave_out_e" to="weave_out_e_drop_e_e" fromLane="2" toLane="1"/>
    <connection from="weave_in_e_weave_out_e" to="weave_out_e_drop_e_e" fromLane="3" toLane="2"/>
    <connection from="weave_out_e_drop_e_e" to="drop_e_e_east_end" fromLane="1" toLane="0"/>
    <connection from="weave_out_e_drop_e_e" to="drop_e_e_east_end" fromLane="2" toLane="1"/>
    <connection from="drop_e_w_weave_out_w" to="weave_out_w_weave_in_w" fromLane="0" toLane="1"/>
    <connection from="drop_e_w_weave_out_w" to="weave_out_w_weave_in_w" fromLane="1" toLane="2"/>
    <connection from="drop_e_w_weave_out_w" to="weave_out_w_weave_in_w" fromLane="2" toLane="3"/>
    <connection from="local_e_n_weave_out_w" to="weave_out_w_weave_in_w" fromLane="0" toLane="0"/>
    <connection from="weave_out_w_weave_in_w" to="weave_in_w_local_w_n" fromLane="0" toLane="0"/>
    <connection from="weave_out_w_weave_in_w" to="weave_in_w_drop_w_w" fromLane="1" toLane="0"/>
    <connection from="weave_out_w_weave_in_w" to="weave_in_w_drop_w_w" fromLane="2" toLane="1"/>
    <connection from="weave_out_w_weave_in_w" to="weave_in_w_drop_w_w" fromLane="3" toLane="2"/>
    <connection from="weave_in_w_drop_w_w" to="drop_w_w_west_end" fromLane="1" toLane="0"/>
    <connection from="weave_in_w_drop_w_w" to="drop_w_w_west_end" fromLane="2" toLane="1"/>
</connections>
