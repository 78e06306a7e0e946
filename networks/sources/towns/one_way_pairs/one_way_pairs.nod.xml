<?xml version="1.0" encoding="UTF-8"?>
<nodes>
    <node id="n0_0" x="0.00" y="0.00" z="0.00" type="priority"/>
    <node id="n0_1" x="0.00" y="200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_2" x="0.00" y="400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_3" x="0.00" y="600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_4" x="0.00" y="800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_5" x="0.00" y="1000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_6" x="0.00" y="1200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_7" x="0.00" y="1400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_8" x="0.00" y="1600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_9" x="0.00" y="1800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_10" x="0.00" y="2000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_11" x="0.00" y="2200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_12" x="0.00" y="2400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_13" x="0.00" y="2600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_14" x="0.00" y="2800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_15" x="0.00" y="3000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_16" x="0.00" y="3200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_17" x="0.00" y="3400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_18" x="0.00" y="3600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_19" x="0.00" y="3800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_20" x="0.00" y="4000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_21" x="0.00" y="4200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_22" x="0.00" y="4400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_23" x="0.00" y="4600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_24" x="0.00" y="4800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_25" x="0.00" y="5000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_26" x="0.00" y="5200.00" z="0.00" type="priority"/>
    <node id="n1_0" x="200.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n1_1" x="200.00" y="200.00" z="0.00" type="priority"/>
    <node id="n1_2" x="200.00" y="400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n1_3" x="200.00" y="600.00" z="0.00" type="priority"/>
    <node id="n1_4" x="200.00" y="800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n1_5" x="200.00" y="1000.00" z="0.00" type="priority"/>
    <node id="n1_6" x="200.00" y="1200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n1_7" x="200.00" y="1400.00" z="0.00" type="priority"/>
    <node id="n1_8" x="200.00" y="1600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n1_9" x="200.00" y="1800.00" z="0.00" type="priority"/>
    <node id="n1_10" x="200.00" y="2000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n1_11" x="200.00" y="2200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n1_12" x="200.00" y="2400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n1_13" x="200.00" y="2600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n1_14" x="200.00" y="2800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n1_15" x="200.00" y="3000.00" z="0.00" type="priority"/>
    <node id="n1_16" x="200.00" y="3200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n1_17" x="200.00" y="3400.00" z="0.00" type="priority"/>
    <node id="n1_18" x="200.00" y="3600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n1_19" x="200.00" y="3800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n1_20" x="200.00" y="4000.00" z="0.00" type="priority"/>
    <node id="n1_21" x="200.00" y="4200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n1_22" x="200.00" y="4400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n1_23" x="200.00" y="4600.00" z="0.00" type="priority"/>
    <node id="n1_24" x="200.00" y="4800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n1_25" x="200.00" y="5000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n1_26" x="200.00" y="5200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n2_0" x="400.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n2_1" x="400.00" y="200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n2_2" x="400.00" y="400.00" z="0.00" type="priority"/>
    <node id="n2_3" x="400.00" y="600.00" z="0.00" type="priority"/>
    <node id="n2_4" x="400.00" y="800.00" z="0.00" type="priority"/>
    <node id="n2_5" x="400.00" y="1000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n2_6" x="400.00" y="1200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n2_7" x="400.00" y="1400.00" z="0.00" type="priority"/>
    <node id="n2_8" x="400.00" y="1600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n2_9" x="400.00" y="1800.00" z="0.00" type="priority"/>
    <node id="n2_10" x="400.00" y="2000.00" z="0.00" type="priority"/>
    <node id="n2_11" x="400.00" y="2200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n2_12" x="400.00" y="2400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n2_13" x="400.00" y="2600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n2_14" x="400.00" y="2800.00" z="0.00" type="priority"/>
    <node id="n2_15" x="400.00" y="3000.00" z="0.00" type="priority"/>
    <node id="n2_16" x="400.00" y="3200.00" z="0.00" type="priority"/>
    <node id="n2_17" x="400.00" y="3400.00" z="0.00" type="priority"/>
    <node id="n2_18" x="400.00" y="3600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n2_19" x="400.00" y="3800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n2_20" x="400.00" y="4000.00" z="0.00" type="priority"/>
    <node id="n2_21" x="400.00" y="4200.00" z="0.00" type="priority"/>
    <node id="n2_22" x="400.00" y="4400.00" z="0.00" type="priority"/>
    <node id="n2_23" x="400.00" y="4600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n2_24" x="400.00" y="4800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n2_25" x="400.00" y="5000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n2_26" x="400.00" y="5200.00" z="0.00" type="priority"/>
    <node id="n3_0" x="600.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n3_1" x="600.00" y="200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n3_2" x="600.00" y="400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n3_3" x="600.00" y="600.00" z="0.00" type="priority"/>
    <node id="n3_4" x="600.00" y="800.00" z="0.00" type="priority"/>
    <node id="n3_5" x="600.00" y="1000.00" z="0.00" type="priority"/>
    <node id="n3_6" x="600.00" y="1200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n3_7" x="600.00" y="1400.00" z="0.00" type="priority"/>
    <node id="n3_8" x="600.00" y="1600.00" z="0.00" type="priority"/>
    <node id="n3_9" x="600.00" y="1800.00" z="0.00" type="priority"/>
    <node id="n3_10" x="600.00" y="2000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n3_11" x="600.00" y="2200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n3_12" x="600.00" y="2400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n3_13" x="600.00" y="2600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n3_14" x="600.00" y="2800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n3_15" x="600.00" y="3000.00" z="0.00" type="priority"/>
    <node id="n3_16" x="600.00" y="3200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n3_17" x="600.00" y="3400.00" z="0.00" type="priority"/>
    <node id="n3_18" x="600.00" y="3600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n3_19" x="600.00" y="3800.00" z="0.00" type="priority"/>
    <node id="n3_20" x="600.00" y="4000.00" z="0.00" type="priority"/>
    <node id="n3_21" x="600.00" y="4200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n3_22" x="600.00" y="4400.00" z="0.00" type="priority"/>
    <node id="n3_23" x="600.00" y="4600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n3_24" x="600.00" y="4800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n3_25" x="600.00" y="5000.00" z="0.00" type="priority"/>
    <node id="n3_26" x="600.00" y="5200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n4_0" x="800.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n4_1" x="800.00" y="200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n4_2" x="800.00" y="400.00" z="0.00" type="priority"/>
    <node id="n4_3" x="800.00" y="600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n4_4" x="800.00" y="800.00" z="0.00" type="priority"/>
    <node id="n4_5" x="800.00" y="1000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n4_6" x="800.00" y="1200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n4_7" x="800.00" y="1400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n4_8" x="800.00" y="1600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n4_9" x="800.00" y="1800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n4_10" x="800.00" y="2000.00" z="0.00" type="priority"/>
    <node id="n4_11" x="800.00" y="2200.00" z="0.00" type="priority"/>
    <node id="n4_12" x="800.00" y="2400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n4_13" x="800.00" y="2600.00" z="0.00" type="priority"/>
    <node id="n4_14" x="800.00" y="2800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n4_15" x="800.00" y="3000.00" z="0.00" type="priority"/>
    <node id="n4_16" x="800.00" y="3200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n4_17" x="800.00" y="3400.00" z="0.00" type="priority"/>
    <node id="n4_18" x="800.00" y="3600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n4_19" x="800.00" y="3800.00" z="0.00" type="priority"/>
    <node id="n4_20" x="800.00" y="4000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n4_21" x="800.00" y="4200.00" z="0.00" type="priority"/>
    <node id="n4_22" x="800.00" y="4400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n4_23" x="800.00" y="4600.00" z="0.00" type="priority"/>
    <node id="n4_24" x="800.00" y="4800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n4_25" x="800.00" y="5000.00" z="0.00" type="priority"/>
    <node id="n4_26" x="800.00" y="5200.00" z="0.00" type="priority"/>
    <node id="n5_0" x="1000.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n5_1" x="1000.00" y="200.00" z="0.00" type="priority"/>
    <node id="n5_2" x="1000.00" y="400.00" z="0.00" type="priority"/>
    <node id="n5_3" x="1000.00" y="600.00" z="0.00" type="priority"/>
    <node id="n5_4" x="1000.00" y="800.00" z="0.00" type="priority"/>
    <node id="n5_5" x="1000.00" y="1000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n5_6" x="1000.00" y="1200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n5_7" x="1000.00" y="1400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n5_8" x="1000.00" y="1600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n5_9" x="1000.00" y="1800.00" z="0.00" type="priority"/>
    <node id="n5_10" x="1000.00" y="2000.00" z="0.00" type="priority"/>
    <node id="n5_11" x="1000.00" y="2200.00" z="0.00" type="priority"/>
    <node id="n5_12" x="1000.00" y="2400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n5_13" x="1000.00" y="2600.00" z="0.00" type="priority"/>
    <node id="n5_14" x="1000.00" y="2800.00" z="0.00" type="priority"/>
    <node id="n5_15" x="1000.00" y="3000.00" z="0.00" type="priority"/>
    <node id="n5_16" x="1000.00" y="3200.00" z="0.00" type="priority"/>
    <node id="n5_17" x="1000.00" y="3400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n5_18" x="1000.00" y="3600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n5_19" x="1000.00" y="3800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n5_20" x="1000.00" y="4000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n5_21" x="1000.00" y="4200.00" z="0.00" type="priority"/>
    <node id="n5_22" x="1000.00" y="4400.00" z="0.00" type="priority"/>
    <node id="n5_23" x="1000.00" y="4600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n5_24" x="1000.00" y="4800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n5_25" x="1000.00" y="5000.00" z="0.00" type="priority"/>
    <node id="n5_26" x="1000.00" y="5200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_0" x="1200.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_1" x="1200.00" y="200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_2" x="1200.00" y="400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_3" x="1200.00" y="600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_4" x="1200.00" y="800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_5" x="1200.00" y="1000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_6" x="1200.00" y="1200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_7" x="1200.00" y="1400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_8" x="1200.00" y="1600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_9" x="1200.00" y="1800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_10" x="1200.00" y="2000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_11" x="1200.00" y="2200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_12" x="1200.00" y="2400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_13" x="1200.00" y="2600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_14" x="1200.00" y="2800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_15" x="1200.00" y="3000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_16" x="1200.00" y="3200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_17" x="1200.00" y="3400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_18" x="1200.00" y="3600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_19" x="1200.00" y="3800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_20" x="1200.00" y="4000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_21" x="1200.00" y="4200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_22" x="1200.00" y="4400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_23" x="1200.00" y="4600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_24" x="1200.00" y="4800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_25" x="1200.00" y="5000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_26" x="1200.00" y="5200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n7_0" x="1400.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n7_1" x="1400.00" y="200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n7_2" x="1400.00" y="400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n7_3" x="1400.00" y="600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n7_4" x="1400.00" y="800.00" z="0.00" type="priority"/>
    <node id="n7_5" x="1400.00" y="1000.00" z="0.00" type="priority"/>
    <node id="n7_6" x="1400.00" y="1200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n7_7" x="1400.00" y="1400.00" z="0.00" type="priority"/>
    <node id="n7_8" x="1400.00" y="1600.00" z="0.00" type="priority"/>
    <node id="n7_9" x="1400.00" y="1800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n7_10" x="1400.00" y="2000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n7_11" x="1400.00" y="2200.00" z="0.00" type="priority"/>
    <node id="n7_12" x="1400.00" y="2400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n7_13" x="1400.00" y="2600.00" z="0.00" type="priority"/>
    <node id="n7_14" x="1400.00" y="2800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n7_15" x="1400.00" y="3000.00" z="0.00" type="priority"/>
    <node id="n7_16" x="1400.00" y="3200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n7_17" x="1400.00" y="3400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n7_18" x="1400.00" y="3600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n7_19" x="1400.00" y="3800.00" z="0.00" type="priority"/>
    <node id="n7_20" x="1400.00" y="4000.00" z="0.00" type="priority"/>
    <node id="n7_21" x="1400.00" y="4200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n7_22" x="1400.00" y="4400.00" z="0.00" type="priority"/>
    <node id="n7_23" x="1400.00" y="4600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n7_24" x="1400.00" y="4800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n7_25" x="1400.00" y="5000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n7_26" x="1400.00" y="5200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n8_0" x="1600.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n8_1" x="1600.00" y="200.00" z="0.00" type="priority"/>
    <node id="n8_2" x="1600.00" y="400.00" z="0.00" type="priority"/>
    <node id="n8_3" x="1600.00" y="600.00" z="0.00" type="priority"/>
    <node id="n8_4" x="1600.00" y="800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n8_5" x="1600.00" y="1000.00" z="0.00" type="priority"/>
    <node id="n8_6" x="1600.00" y="1200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n8_7" x="1600.00" y="1400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n8_8" x="1600.00" y="1600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n8_9" x="1600.00" y="1800.00" z="0.00" type="priority"/>
    <node id="n8_10" x="1600.00" y="2000.00" z="0.00" type="priority"/>
    <node id="n8_11" x="1600.00" y="2200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n8_12" x="1600.00" y="2400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n8_13" x="1600.00" y="2600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n8_14" x="1600.00" y="2800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n8_15" x="1600.00" y="3000.00" z="0.00" type="priority"/>
    <node id="n8_16" x="1600.00" y="3200.00" z="0.00" type="priority"/>
    <node id="n8_17" x="1600.00" y="3400.00" z="0.00" type="priority"/>
    <node id="n8_18" x="1600.00" y="3600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n8_19" x="1600.00" y="3800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n8_20" x="1600.00" y="4000.00" z="0.00" type="priority"/>
    <node id="n8_21" x="1600.00" y="4200.00" z="0.00" type="priority"/>
    <node id="n8_22" x="1600.00" y="4400.00" z="0.00" type="priority"/>
    <node id="n8_23" x="1600.00" y="4600.00" z="0.00" type="priority"/>
    <node id="n8_24" x="1600.00" y="4800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n8_25" x="1600.00" y="5000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n8_26" x="1600.00" y="5200.00" z="0.00" type="priority"/>
    <node id="n9_0" x="1800.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n9_1" x="1800.00" y="200.00" z="0.00" type="priority"/>
    <node id="n9_2" x="1800.00" y="400.00" z="0.00" type="priority"/>
    <node id="n9_3" x="1800.00" y="600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n9_4" x="1800.00" y="800.00" z="0.00" type="priority"/>
    <node id="n9_5" x="1800.00" y="1000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n9_6" x="1800.00" y="1200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n9_7" x="1800.00" y="1400.00" z="0.00" type="priority"/>
    <node id="n9_8" x="1800.00" y="1600.00" z="0.00" type="priority"/>
    <node id="n9_9" x="1800.00" y="1800.00" z="0.00" type="priority"/>
    <node id="n9_10" x="1800.00" y="2000.00" z="0.00" type="priority"/>
    <node id="n9_11" x="1800.00" y="2200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n9_12" x="1800.00" y="2400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n9_13" x="1800.00" y="2600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n9_14" x="1800.00" y="2800.00" z="0.00" type="priority"/>
    <node id="n9_15" x="1800.00" y="3000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n9_16" x="1800.00" y="3200.00" z="0.00" type="priority"/>
    <node id="n9_17" x="1800.00" y="3400.00" z="0.00" type="priority"/>
    <node id="n9_18" x="1800.00" y="3600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n9_19" x="1800.00" y="3800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n9_20" x="1800.00" y="4000.00" z="0.00" type="priority"/>
    <node id="n9_21" x="1800.00" y="4200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n9_22" x="1800.00" y="4400.00" z="0.00" type="priority"/>
    <node id="n9_23" x="1800.00" y="4600.00" z="0.00" type="priority"/>
    <node id="n9_24" x="1800.00" y="4800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n9_25" x="1800.00" y="5000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n9_26" x="1800.00" y="5200.00" z="0.00" type="priority"/>
    <node id="n10_0" x="2000.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n10_1" x="2000.00" y="200.00" z="0.00" type="priority"/>
    <node id="n10_2" x="2000.00" y="400.00" z="0.00" type="priority"/>
    <node id="n10_3" x="2000.00" y="600.00" z="0.00" type="priority"/>
    <node id="n10_4" x="2000.00" y="800.00" z="0.00" type="priority"/>
    <node id="n10_5" x="2000.00" y="1000.00" z="0.00" type="priority"/>
    <node id="n10_6" x="2000.00" y="1200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n10_7" x="2000.00" y="1400.00" z="0.00" type="priority"/>
    <node id="n10_8" x="2000.00" y="1600.00" z="0.00" type="priority"/>
    <node id="n10_9" x="2000.00" y="1800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n10_10" x="2000.00" y="2000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n10_11" x="2000.00" y="2200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n10_12" x="2000.00" y="2400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n10_13" x="2000.00" y="2600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n10_14" x="2000.00" y="2800.00" z="0.00" type="priority"/>
    <node id="n10_15" x="2000.00" y="3000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n10_16" x="2000.00" y="3200.00" z="0.00" type="priority"/>
    <node id="n10_17" x="2000.00" y="3400.00" z="0.00" type="priority"/>
    <node id="n10_18" x="2000.00" y="3600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n10_19" x="2000.00" y="3800.00" z="0.00" type="priority"/>
    <node id="n10_20" x="2000.00" y="4000.00" z="0.00" type="priority"/>
    <node id="n10_21" x="2000.00" y="4200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n10_22" x="2000.00" y="4400.00" z="0.00" type="priority"/>
    <node id="n10_23" x="2000.00" y="4600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n10_24" x="2000.00" y="4800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n10_25" x="2000.00" y="5000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n10_26" x="2000.00" y="5200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n11_0" x="2200.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n11_1" x="2200.00" y="200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n11_2" x="2200.00" y="400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n11_3" x="2200.00" y="600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n11_4" x="2200.00" y="800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n11_5" x="2200.00" y="1000.00" z="0.00" type="priority"/>
    <node id="n11_6" x="2200.00" y="1200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n11_7" x="2200.00" y="1400.00" z="0.00" type="priority"/>
    <node id="n11_8" x="2200.00" y="1600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n11_9" x="2200.00" y="1800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n11_10" x="2200.00" y="2000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n11_11" x="2200.00" y="2200.00" z="0.00" type="priority"/>
    <node id="n11_12" x="2200.00" y="2400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n11_13" x="2200.00" y="2600.00" z="0.00" type="priority"/>
    <node id="n11_14" x="2200.00" y="2800.00" z="0.00" type="priority"/>
    <node id="n11_15" x="2200.00" y="3000.00" z="0.00" type="priority"/>
    <node id="n11_16" x="2200.00" y="3200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n11_17" x="2200.00" y="3400.00" z="0.00" type="priority"/>
    <node id="n11_18" x="2200.00" y="3600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n11_19" x="2200.00" y="3800.00" z="0.00" type="priority"/>
    <node id="n11_20" x="2200.00" y="4000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n11_21" x="2200.00" y="4200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n11_22" x="2200.00" y="4400.00" z="0.00" type="priority"/>
    <node id="n11_23" x="2200.00" y="4600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n11_24" x="2200.00" y="4800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n11_25" x="2200.00" y="5000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n11_26" x="2200.00" y="5200.00" z="0.00" type="priority"/>
    <node id="n12_0" x="2400.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_1" x="2400.00" y="200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_2" x="2400.00" y="400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_3" x="2400.00" y="600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_4" x="2400.00" y="800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_5" x="2400.00" y="1000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_6" x="2400.00" y="1200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_7" x="2400.00" y="1400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_8" x="2400.00" y="1600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_9" x="2400.00" y="1800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_10" x="2400.00" y="2000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_11" x="2400.00" y="2200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_12" x="2400.00" y="2400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_13" x="2400.00" y="2600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_14" x="2400.00" y="2800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_15" x="2400.00" y="3000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_16" x="2400.00" y="3200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_17" x="2400.00" y="3400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_18" x="2400.00" y="3600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_19" x="2400.00" y="3800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_20" x="2400.00" y="4000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_21" x="2400.00" y="4200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_22" x="2400.00" y="4400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_23" x="2400.00" y="4600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_24" x="2400.00" y="4800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_25" x="2400.00" y="5000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_26" x="2400.00" y="5200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n13_0" x="2600.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n13_1" x="2600.00" y="200.00" z="0.00" type="priority"/>
    <node id="n13_2" x="2600.00" y="400.00" z="0.00" type="priority"/>
    <node id="n13_3" x="2600.00" y="600.00" z="0.00" type="priority"/>
    <node id="n13_4" x="2600.00" y="800.00" z="0.00" type="priority"/>
    <node id="n13_5" x="2600.00" y="1000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n13_6" x="2600.00" y="1200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n13_7" x="2600.00" y="1400.00" z="0.00" type="priority"/>
    <node id="n13_8" x="2600.00" y="1600.00" z="0.00" type="priority"/>
    <node id="n13_9" x="2600.00" y="1800.00" z="0.00" type="priority"/>
    <node id="n13_10" x="2600.00" y="2000.00" z="0.00" type="priority"/>
    <node id="n13_11" x="2600.00" y="2200.00" z="0.00" type="priority"/>
    <node id="n13_12" x="2600.00" y="2400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n13_13" x="2600.00" y="2600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n13_14" x="2600.00" y="2800.00" z="0.00" type="priority"/>
    <node id="n13_15" x="2600.00" y="3000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n13_16" x="2600.00" y="3200.00" z="0.00" type="priority"/>
    <node id="n13_17" x="2600.00" y="3400.00" z="0.00" type="priority"/>
    <node id="n13_18" x="2600.00" y="3600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n13_19" x="2600.00" y="3800.00" z="0.00" type="priority"/>
    <node id="n13_20" x="2600.00" y="4000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n13_21" x="2600.00" y="4200.00" z="0.00" type="priority"/>
    <node id="n13_22" x="2600.00" y="4400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n13_23" x="2600.00" y="4600.00" z="0.00" type="priority"/>
    <node id="n13_24" x="2600.00" y="4800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n13_25" x="2600.00" y="5000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n13_26" x="2600.00" y="5200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n14_0" x="2800.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n14_1" x="2800.00" y="200.00" z="0.00" type="priority"/>
    <node id="n14_2" x="2800.00" y="400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n14_3" x="2800.00" y="600.00" z="0.00" type="priority"/>
    <node id="n14_4" x="2800.00" y="800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n14_5" x="2800.00" y="1000.00" z="0.00" type="priority"/>
    <node id="n14_6" x="2800.00" y="1200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n14_7" x="2800.00" y="1400.00" z="0.00" type="priority"/>
    <node id="n14_8" x="2800.00" y="1600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n14_9" x="2800.00" y="1800.00" z="0.00" type="priority"/>
    <node id="n14_10" x="2800.00" y="2000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n14_11" x="2800.00" y="2200.00" z="0.00" type="priority"/>
    <node id="n14_12" x="2800.00" y="2400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n14_13" x="2800.00" y="2600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n14_14" x="2800.00" y="2800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n14_15" x="2800.00" y="3000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n14_16" x="2800.00" y="3200.00" z="0.00" type="priority"/>
    <node id="n14_17" x="2800.00" y="3400.00" z="0.00" type="priority"/>
    <node id="n14_18" x="2800.00" y="3600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n14_19" x="2800.00" y="3800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n14_20" x="2800.00" y="4000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n14_21" x="2800.00" y="4200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n14_22" x="2800.00" y="4400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n14_23" x="2800.00" y="4600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n14_24" x="2800.00" y="4800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n14_25" x="2800.00" y="5000.00" z="0.00" type="priority"/>
    <node id="n14_26" x="2800.00" y="5200.00" z="0.00" type="priority"/>
    <node id="n15_0" x="3000.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n15_1" x="3000.00" y="200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n15_2" x="3000.00" y="400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n15_3" x="3000.00" y="600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n15_4" x="3000.00" y="800.00" z="0.00" type="priority"/>
    <node id="n15_5" x="3000.00" y="1000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n15_6" x="3000.00" y="1200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n15_7" x="3000.00" y="1400.00" z="0.00" type="priority"/>
    <node id="n15_8" x="3000.00" y="1600.00" z="0.00" type="priority"/>
    <node id="n15_9" x="3000.00" y="1800.00" z="0.00" type="priority"/>
    <node id="n15_10" x="3000.00" y="2000.00" z="0.00" type="priority"/>
    <node id="n15_11" x="3000.00" y="2200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n15_12" x="3000.00" y="2400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n15_13" x="3000.00" y="2600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n15_14" x="3000.00" y="2800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n15_15" x="3000.00" y="3000.00" z="0.00" type="priority"/>
    <node id="n15_16" x="3000.00" y="3200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n15_17" x="3000.00" y="3400.00" z="0.00" type="priority"/>
    <node id="n15_18" x="3000.00" y="3600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n15_19" x="3000.00" y="3800.00" z="0.00" type="priority"/>
    <node id="n15_20" x="3000.00" y="4000.00" z="0.00" type="priority"/>
    <node id="n15_21" x="3000.00" y="4200.00" z="0.00" type="priority"/>
    <node id="n15_22" x="3000.00" y="4400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n15_23" x="3000.00" y="4600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n15_24" x="3000.00" y="4800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n15_25" x="3000.00" y="5000.00" z="0.00" type="priority"/>
    <node id="n15_26" x="3000.00" y="5200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n16_0" x="3200.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n16_1" x="3200.00" y="200.00" z="0.00" type="priority"/>
    <node id="n16_2" x="3200.00" y="400.00" z="0.00" type="priority"/>
    <node id="n16_3" x="3200.00" y="600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n16_4" x="3200.00" y="800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n16_5" x="3200.00" y="1000.00" z="0.00" type="priority"/>
    <node id="n16_6" x="3200.00" y="1200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n16_7" x="3200.00" y="1400.00" z="0.00" type="priority"/>
    <node id="n16_8" x="3200.00" y="1600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n16_9" x="3200.00" y="1800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n16_10" x="3200.00" y="2000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n16_11" x="3200.00" y="2200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n16_12" x="3200.00" y="2400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n16_13" x="3200.00" y="2600.00" z="0.00" type="priority"/>
    <node id="n16_14" x="3200.00" y="2800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n16_15" x="3200.00" y="3000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n16_16" x="3200.00" y="3200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n16_17" x="3200.00" y="3400.00" z="0.00" type="priority"/>
    <node id="n16_18" x="3200.00" y="3600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n16_19" x="3200.00" y="3800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n16_20" x="3200.00" y="4000.00" z="0.00" type="priority"/>
    <node id="n16_21" x="3200.00" y="4200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n16_22" x="3200.00" y="4400.00" z="0.00" type="priority"/>
    <node id="n16_23" x="3200.00" y="4600.00" z="0.00" type="priority"/>
    <node id="n16_24" x="3200.00" y="4800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n16_25" x="3200.00" y="5000.00" z="0.00" type="priority"/>
    <node id="n16_26" x="3200.00" y="5200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n17_0" x="3400.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n17_1" x="3400.00" y="200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n17_2" x="3400.00" y="400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n17_3" x="3400.00" y="600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n17_4" x="3400.00" y="800.00" z="0.00" type="priority"/>
    <node id="n17_5" x="3400.00" y="1000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n17_6" x="3400.00" y="1200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n17_7" x="3400.00" y="1400.00" z="0.00" type="priority"/>
    <node id="n17_8" x="3400.00" y="1600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n17_9" x="3400.00" y="1800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n17_10" x="3400.00" y="2000.00" z="0.00" type="priority"/>
    <node id="n17_11" x="3400.00" y="2200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n17_12" x="3400.00" y="2400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n17_13" x="3400.00" y="2600.00" z="0.00" type="priority"/>
    <node id="n17_14" x="3400.00" y="2800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n17_15" x="3400.00" y="3000.00" z="0.00" type="priority"/>
    <node id="n17_16" x="3400.00" y="3200.00" z="0.00" type="priority"/>
    <node id="n17_17" x="3400.00" y="3400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n17_18" x="3400.00" y="3600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n17_19" x="3400.00" y="3800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n17_20" x="3400.00" y="4000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n17_21" x="3400.00" y="4200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n17_22" x="3400.00" y="4400.00" z="0.00" type="priority"/>
    <node id="n17_23" x="3400.00" y="4600.00" z="0.00" type="priority"/>
    <node id="n17_24" x="3400.00" y="4800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n17_25" x="3400.00" y="5000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n17_26" x="3400.00" y="5200.00" z="0.00" type="priority"/>
    <node id="n18_0" x="3600.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_1" x="3600.00" y="200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_2" x="3600.00" y="400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_3" x="3600.00" y="600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_4" x="3600.00" y="800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_5" x="3600.00" y="1000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_6" x="3600.00" y="1200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_7" x="3600.00" y="1400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_8" x="3600.00" y="1600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_9" x="3600.00" y="1800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_10" x="3600.00" y="2000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_11" x="3600.00" y="2200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_12" x="3600.00" y="2400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_13" x="3600.00" y="2600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_14" x="3600.00" y="2800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_15" x="3600.00" y="3000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_16" x="3600.00" y="3200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_17" x="3600.00" y="3400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_18" x="3600.00" y="3600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_19" x="3600.00" y="3800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_20" x="3600.00" y="4000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_21" x="3600.00" y="4200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_22" x="3600.00" y="4400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_23" x="3600.00" y="4600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_24" x="3600.00" y="4800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_25" x="3600.00" y="5000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_26" x="3600.00" y="5200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n19_0" x="3800.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n19_1" x="3800.00" y="200.00" z="0.00" type="priority"/>
    <node id="n19_2" x="3800.00" y="400.00" z="0.00" type="priority"/>
    <node id="n19_3" x="3800.00" y="600.00" z="0.00" type="priority"/>
    <node id="n19_4" x="3800.00" y="800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n19_5" x="3800.00" y="1000.00" z="0.00" type="priority"/>
    <node id="n19_6" x="3800.00" y="1200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n19_7" x="3800.00" y="1400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n19_8" x="3800.00" y="1600.00" z="0.00" type="priority"/>
    <node id="n19_9" x="3800.00" y="1800.00" z="0.00" type="priority"/>
    <node id="n19_10" x="3800.00" y="2000.00" z="0.00" type="priority"/>
    <node id="n19_11" x="3800.00" y="2200.00" z="0.00" type="priority"/>
    <node id="n19_12" x="3800.00" y="2400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n19_13" x="3800.00" y="2600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n19_14" x="3800.00" y="2800.00" z="0.00" type="priority"/>
    <node id="n19_15" x="3800.00" y="3000.00" z="0.00" type="priority"/>
    <node id="n19_16" x="3800.00" y="3200.00" z="0.00" type="priority"/>
    <node id="n19_17" x="3800.00" y="3400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n19_18" x="3800.00" y="3600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n19_19" x="3800.00" y="3800.00" z="0.00" type="priority"/>
    <node id="n19_20" x="3800.00" y="4000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n19_21" x="3800.00" y="4200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n19_22" x="3800.00" y="4400.00" z="0.00" type="priority"/>
    <node id="n19_23" x="3800.00" y="4600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n19_24" x="3800.00" y="4800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n19_25" x="3800.00" y="5000.00" z="0.00" type="priority"/>
    <node id="n19_26" x="3800.00" y="5200.00" z="0.00" type="priority"/>
    <node id="n20_0" x="4000.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n20_1" x="4000.00" y="200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n20_2" x="4000.00" y="400.00" z="0.00" type="priority"/>
    <node id="n20_3" x="4000.00" y="600.00" z="0.00" type="priority"/>
    <node id="n20_4" x="4000.00" y="800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n20_5" x="4000.00" y="1000.00" z="0.00" type="priority"/>
    <node id="n20_6" x="4000.00" y="1200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n20_7" x="4000.00" y="1400.00" z="0.00" type="priority"/>
    <node id="n20_8" x="4000.00" y="1600.00" z="0.00" type="priority"/>
    <node id="n20_9" x="4000.00" y="1800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n20_10" x="4000.00" y="2000.00" z="0.00" type="priority"/>
    <node id="n20_11" x="4000.00" y="2200.00" z="0.00" type="priority"/>
    <node id="n20_12" x="4000.00" y="2400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n20_13" x="4000.00" y="2600.00" z="0.00" type="priority"/>
    <node id="n20_14" x="4000.00" y="2800.00" z="0.00" type="priority"/>
    <node id="n20_15" x="4000.00" y="3000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n20_16" x="4000.00" y="3200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n20_17" x="4000.00" y="3400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n20_18" x="4000.00" y="3600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n20_19" x="4000.00" y="3800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n20_20" x="4000.00" y="4000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n20_21" x="4000.00" y="4200.00" z="0.00" type="priority"/>
    <node id="n20_22" x="4000.00" y="4400.00" z="0.00" type="priority"/>
    <node id="n20_23" x="4000.00" y="4600.00" z="0.00" type="priority"/>
    <node id="n20_24" x="4000.00" y="4800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n20_25" x="4000.00" y="5000.00" z="0.00" type="priority"/>
    <node id="n20_26" x="4000.00" y="5200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n21_0" x="4200.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n21_1" x="4200.00" y="200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n21_2" x="4200.00" y="400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n21_3" x="4200.00" y="600.00" z="0.00" type="priority"/>
    <node id="n21_4" x="4200.00" y="800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n21_5" x="4200.00" y="1000.00" z="0.00" type="priority"/>
    <node id="n21_6" x="4200.00" y="1200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n21_7" x="4200.00" y="1400.00" z="0.00" type="priority"/>
    <node id="n21_8" x="4200.00" y="1600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n21_9" x="4200.00" y="1800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n21_10" x="4200.00" y="2000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n21_11" x="4200.00" y="2200.00" z="0.00" type="priority"/>
    <node id="n21_12" x="4200.00" y="2400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n21_13" x="4200.00" y="2600.00" z="0.00" type="priority"/>
    <node id="n21_14" x="4200.00" y="2800.00" z="0.00" type="priority"/>
    <node id="n21_15" x="4200.00" y="3000.00" z="0.00" type="priority"/>
    <node id="n21_16" x="4200.00" y="3200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n21_17" x="4200.00" y="3400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n21_18" x="4200.00" y="3600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n21_19" x="4200.00" y="3800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n21_20" x="4200.00" y="4000.00" z="0.00" type="priority"/>
    <node id="n21_21" x="4200.00" y="4200.00" z="0.00" type="priority"/>
    <node id="n21_22" x="4200.00" y="4400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n21_23" x="4200.00" y="4600.00" z="0.00" type="priority"/>
    <node id="n21_24" x="4200.00" y="4800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n21_25" x="4200.00" y="5000.00" z="0.00" type="priority"/>
    <node id="n21_26" x="4200.00" y="5200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n22_0" x="4400.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n22_1" x="4400.00" y="200.00" z="0.00" type="priority"/>
    <node id="n22_2" x="4400.00" y="400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n22_3" x="4400.00" y="600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n22_4" x="4400.00" y="800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n22_5" x="4400.00" y="1000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n22_6" x="4400.00" y="1200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n22_7" x="4400.00" y="1400.00" z="0.00" type="priority"/>
    <node id="n22_8" x="4400.00" y="1600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n22_9" x="4400.00" y="1800.00" z="0.00" type="priority"/>
    <node id="n22_10" x="4400.00" y="2000.00" z="0.00" type="priority"/>
    <node id="n22_11" x="4400.00" y="2200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n22_12" x="4400.00" y="2400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n22_13" x="4400.00" y="2600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n22_14" x="4400.00" y="2800.00" z="0.00" type="priority"/>
    <node id="n22_15" x="4400.00" y="3000.00" z="0.00" type="priority"/>
    <node id="n22_16" x="4400.00" y="3200.00" z="0.00" type="priority"/>
    <node id="n22_17" x="4400.00" y="3400.00" z="0.00" type="priority"/>
    <node id="n22_18" x="4400.00" y="3600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n22_19" x="4400.00" y="3800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n22_20" x="4400.00" y="4000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n22_21" x="4400.00" y="4200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n22_22" x="4400.00" y="4400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n22_23" x="4400.00" y="4600.00" z="0.00" type="priority"/>
    <node id="n22_24" x="4400.00" y="4800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n22_25" x="4400.00" y="5000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n22_26" x="4400.00" y="5200.00" z="0.00" type="priority"/>
    <node id="n23_0" x="4600.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n23_1" x="4600.00" y="200.00" z="0.00" type="priority"/>
    <node id="n23_2" x="4600.00" y="400.00" z="0.00" type="priority"/>
    <node id="n23_3" x="4600.00" y="600.00" z="0.00" type="priority"/>
    <node id="n23_4" x="4600.00" y="800.00" z="0.00" type="priority"/>
    <node id="n23_5" x="4600.00" y="1000.00" z="0.00" type="priority"/>
    <node id="n23_6" x="4600.00" y="1200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n23_7" x="4600.00" y="1400.00" z="0.00" type="priority"/>
    <node id="n23_8" x="4600.00" y="1600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n23_9" x="4600.00" y="1800.00" z="0.00" type="priority"/>
    <node id="n23_10" x="4600.00" y="2000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n23_11" x="4600.00" y="2200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n23_12" x="4600.00" y="2400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n23_13" x="4600.00" y="2600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n23_14" x="4600.00" y="2800.00" z="0.00" type="priority"/>
    <node id="n23_15" x="4600.00" y="3000.00" z="0.00" type="priority"/>
    <node id="n23_16" x="4600.00" y="3200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n23_17" x="4600.00" y="3400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n23_18" x="4600.00" y="3600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n23_19" x="4600.00" y="3800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n23_20" x="4600.00" y="4000.00" z="0.00" type="priority"/>
    <node id="n23_21" x="4600.00" y="4200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n23_22" x="4600.00" y="4400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n23_23" x="4600.00" y="4600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n23_24" x="4600.00" y="4800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n23_25" x="4600.00" y="5000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n23_26" x="4600.00" y="5200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n24_0" x="4800.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n24_1" x="4800.00" y="200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n24_2" x="4800.00" y="400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n24_3" x="4800.00" y="600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n24_4" x="4800.00" y="800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n24_5" x="4800.00" y="1000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n24_6" x="4800.00" y="1200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n24_7" x="4800.00" y="1400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n24_8" x="4800.00" y="1600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n24_9" x="4800.00" y="1800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n24_10" x="4800.00" y="2000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n24_11" x="4800.00" y="2200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n24_12" x="4800.00" y="2400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n24_13" x="4800.00" y="2600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n24_14" x="4800.00" y="2800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n24_15" x="4800.00" y="3000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n24_16" x="4800.00" y="3200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n24_17" x="4800.00" y="3400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n24_18" x="4800.00" y="3600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n24_19" x="4800.00" y="3800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n24_20" x="4800.00" y="4000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n24_21" x="4800.00" y="4200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n24_22" x="4800.00" y="4400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n24_23" x="4800.00" y="4600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n24_24" x="4800.00" y="4800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n24_25" x="4800.00" y="5000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n24_26" x="4800.00" y="5200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n25_0" x="5000.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n25_1" x="5000.00" y="200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n25_2" x="5000.00" y="400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n25_3" x="5000.00" y="600.00" z="0.00" type="priority"/>
    <node id="n25_4" x="5000.00" y="800.00" z="0.00" type="priority"/>
    <node id="n25_5" x="5000.00" y="1000.00" z="0.00" type="priority"/>
    <node id="n25_6" x="5000.00" y="1200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n25_7" x="5000.00" y="1400.00" z="0.00" type="priority"/>
    <node id="n25_8" x="5000.00" y="1600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n25_9" x="5000.00" y="1800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n25_10" x="5000.00" y="2000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n25_11" x="5000.00" y="2200.00" z="0.00" type="priority"/>
    <node id="n25_12" x="5000.00" y="2400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n25_13" x="5000.00" y="2600.00" z="0.00" type="priority"/>
    <node id="n25_14" x="5000.00" y="2800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n25_15" x="5000.00" y="3000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n25_16" x="5000.00" y="3200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n25_17" x="5000.00" y="3400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n25_18" x="5000.00" y="3600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n25_19" x="5000.00" y="3800.00" z="0.00" type="priority"/>
    <node id="n25_20" x="5000.00" y="4000.00" z="0.00" type="priority"/>
    <node id="n25_21" x="5000.00" y="4200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n25_22" x="5000.00" y="4400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n25_23" x="5000.00" y="4600.00" z="0.00" type="priority"/>
    <node id="n25_24" x="5000.00" y="4800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n25_25" x="5000.00" y="5000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n25_26" x="5000.00" y="5200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n26_0" x="5200.00" y="0.00" z="0.00" type="priority"/>
    <node id="n26_1" x="5200.00" y="200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n26_2" x="5200.00" y="400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n26_3" x="5200.00" y="600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n26_4" x="5200.00" y="800.00" z="0.00" type="priority"/>
    <node id="n26_5" x="5200.00" y="1000.00" z="0.00" type="priority"/>
    <node id="n26_6" x="5200.00" y="1200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n26_7" x="5200.00" y="1400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n26_8" x="5200.00" y="1600.00" z="0.00" type="priority"/>
    <node id="n26_9" x="5200.00" y="1800.00" z="0.00" type="priority"/>
    <node id="n26_10" x="5200.00" y="2000.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n26_11" x="5200.00" y="2200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n26_12" x="5200.00" y="2400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n26_13" x="5200.00" y="2600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n26_14" x="5200.00" y="2800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n26_15" x="5200.00" y="3000.00" z="0.00" type="priority"/>
    <node id="n26_16" x="5200.00" y="3200.00" z="0.00" type="priority"/>
    <node id="n26_17" x="5200.00" y="3400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n26_18" x="5200.00" y="3600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n26_19" x="5200.00" y="3800.00" z="0.00" type="priority"/>
    <node id="n26_20" x="5200.00" y="4000.00" z="0.00" type="priority"/>
    <node id="n26_21" x="5200.00" y="4200.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n26_22" x="5200.00" y="4400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n26_23" x="5200.00" y="4600.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n26_24" x="5200.00" y="4800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n26_25" x="5200.00" y="5000.00" z="0.00" type="priority"/>
    <node id="n26_26" x="5200.00" y="5200.00" z="0.00" type="priority"/>
</nodes>
