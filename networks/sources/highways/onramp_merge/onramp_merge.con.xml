<?xml version="1.0" encoding="UTF-8"?>
<connections>
    <connection from="west_end_merge_e" to="merge_e_taper_e" fromLane="0" toLane="1"/>
    <connection from="west_end_merge_e" to="merge_e_taper_e" fromLane="1" toLane="2"/>
    <connection from="west_end_merge_e" to="merge_e_taper_e" fromLane="2" toLane="3"/>
    <connection from="local_s_merge_e" to="merge_e_taper_e" fromLane="0" toLane="0"/>
    <connection from="merge_e_taper_e" to="taper_e_east_end" fromLane="1" toLane="0"/>
    <connection from="merge_e_taper_e" to="taper_e_east_end" fromLane="2" toLane="1"/>
    <connection from="merge_e_taper_e" to="taper_e_east_end" fromLane="3" toLane="2"/>
    <connection from="east_end_taper_w" to="taper_w_merge_w" fromLane="0" toLane="1"/>
    <connection from="east_end_taper_w" to="taper_w_merge_w" fromLane="1" toLane="2"/>
    <connection from="east_end_taper_w" to="taper_w_merge_w" fromLane="2" toLane="3"/>
    <connection from="taper_w_merge_w" to="merge_w_local_n" fromLane="0" toLane="0"/>
    <connection from="taper_w_merge_w" to="merge_w_west_end" fromLane="1" toLane="0"/>
    <connection from="taper_w_merge_w" to="merge_w_west_end" fromLane="2" toLane="1"/>
    <connection from="taper_w_merge_w" to="merge_w_west_end" fromLane="3" toLane="2"/>
</connections>
