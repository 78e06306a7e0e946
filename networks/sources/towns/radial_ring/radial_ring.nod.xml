<?xml version="1.0" encoding="UTF-8"?>
<nodes>
    <node id="r0_0" x="300.00" y="0.00" z="34.39" type="priority"/>
    <node id="r0_1" x="212.13" y="212.13" z="34.39" type="priority"/>
    <node id="r0_2" x="0.00" y="300.00" z="34.39" type="priority"/>
    <node id="r0_3" x="-212.13" y="212.13" z="34.39" type="priority"/>
    <node id="r0_4" x="-300.00" y="0.00" z="34.39" type="priority"/>
    <node id="r0_5" x="-212.13" y="-212.13" z="34.39" type="priority"/>
    <node id="r0_6" x="-0.00" y="-300.00" z="34.39" type="priority"/>
    <node id="r0_7" x="212.13" y="-212.13" z="34.39" type="priority"/>
    <node id="r1_0" x="600.00" y="0.00" z="32.62" type="traffic_light" tlType="static"/>
    <node id="r1_1" x="554.33" y="229.61" z="32.62" type="priority"/>
    <node id="r1_2" x="424.26" y="424.26" z="32.62" type="traffic_light" tlType="static"/>
    <node id="r1_3" x="229.61" y="554.33" z="32.62" type="priority"/>
    <node id="r1_4" x="0.00" y="600.00" z="32.62" type="traffic_light" tlType="static"/>
    <node id="r1_5" x="-229.61" y="554.33" z="32.62" type="priority"/>
    <node id="r1_6" x="-424.26" y="424.26" z="32.62" type="traffic_light" tlType="static"/>
    <node id="r1_7" x="-554.33" y="229.61" z="32.62" type="priority"/>
    <node id="r1_8" x="-600.00" y="0.00" z="32.62" type="traffic_light" tlType="static"/>
    <node id="r1_9" x="-554.33" y="-229.61" z="32.62" type="priority"/>
    <node id="r1_10" x="-424.26" y="-424.26" z="32.62" type="traffic_light" tlType="static"/>
    <node id="r1_11" x="-229.61" y="-554.33" z="32.62" type="priority"/>
    <node id="r1_12" x="-0.00" y="-600.00" z="32.62" type="traffic_light" tlType="static"/>
    <node id="r1_13" x="229.61" y="-554.33" z="32.62" type="priority"/>
    <node id="r1_14" x="424.26" y="-424.26" z="32.62" type="traffic_light" tlType="static"/>
    <node id="r1_15" x="554.33" y="-229.61" z="32.62" type="priority"/>
    <node id="r2_0" x="950.00" y="0.00" z="29.34" type="traffic_light" tlType="static"/>
    <node id="r2_1" x="877.69" y="363.55" z="29.34" type="traffic_light" tlType="static"/>
    <node id="r2_2" x="671.75" y="671.75" z="29.34" type="traffic_light" tlType="static"/>
    <node id="r2_3" x="363.55" y="877.69" z="29.34" type="traffic_light" tlType="static"/>
    <node id="r2_4" x="0.00" y="950.00" z="29.34" type="traffic_light" tlType="static"/>
    <node id="r2_5" x="-363.55" y="877.69" z="29.34" type="traffic_light" tlType="static"/>
    <node id="r2_6" x="-671.75" y="671.75" z="29.34" type="traffic_light" tlType="static"/>
    <node id="r2_7" x="-877.69" y="363.55" z="29.34" type="traffic_light" tlType="static"/>
    <node id="r2_8" x="-950.00" y="0.00" z="29.34" type="traffic_light" tlType="static"/>
    <node id="r2_9" x="-877.69" y="-363.55" z="29.34" type="traffic_light" tlType="static"/>
    <node id="r2_10" x="-671.75" y="-671.75" z="29.34" type="traffic_light" tlType="static"/>
    <node id="r2_11" x="-363.55" y="-877.69" z="29.34" type="traffic_light" tlType="static"/>
    <node id="r2_12" x="-0.00" y="-950.00" z="29.34" type="traffic_light" tlType="static"/>
    <node id="r2_13" x="363.55" y="-877.69" z="29.34" type="traffic_light" tlType="static"/>
    <node id="r2_14" x="671.75" y="-671.75" z="29.34" type="traffic_light" tlType="static"/>
    <node id="r2_15" x="877.69" y="-363.55" z="29.34" type="traffic_light" tlType="static"/>
    <node id="r3_0" x="1350.00" y="0.00" z="24.52" type="traffic_light" tlType="static"/>
    <node id="r3_1" x="1324.06" y="263.37" z="24.52" type="priority"/>
    <node id="r3_2" x="1247.24" y="516.62" z="24.52" type="traffic_light" tlType="static"/>
    <node id="r3_3" x="1122.48" y="750.02" z="24.52" type="priority"/>
    <node id="r3_4" x="954.59" y="954.59" z="24.52" type="traffic_light" tlType="static"/>
    <node id="r3_5" x="750.02" y="1122.48" z="24.52" type="priority"/>
    <node id="r3_6" x="516.62" y="1247.24" z="24.52" type="traffic_light" tlType="static"/>
    <node id="r3_7" x="263.37" y="1324.06" z="24.52" type="priority"/>
    <node id="r3_8" x="0.00" y="1350.00" z="24.52" type="traffic_light" tlType="static"/>
    <node id="r3_9" x="-263.37" y="1324.06" z="24.52" type="priority"/>
    <node id="r3_10" x="-516.62" y="1247.24" z="24.52" type="traffic_light" tlType="static"/>
    <node id="r3_11" x="-750.02" y="1122.48" z="24.52" type="priority"/>
    <node id="r3_12" x="-954.59" y="954.59" z="24.52" type="traffic_light" tlType="static"/>
    <node id="r3_13" x="-1122.48" y="750.02" z="24.52" type="priority"/>
    <node id="r3_14" x="-1247.24" y="516.62" z="24.52" type="traffic_light" tlType="static"/>
    <node id="r3_15" x="-1324.06" y="263.37" z="24.52" type="priority"/>
    <node id="r3_16" x="-1350.00" y="0.00" z="24.52" type="traffic_light" tlType="static"/>
    <node id="r3_17" x="-1324.06" y="-263.37" z="24.52" type="priority"/>
    <node id="r3_18" x="-1247.24" y="-516.62" z="24.52" type="traffic_light" tlType="static"/>
    <node id="r3_19" x="-1122.48" y="-750.02" z="24.52" type="priority"/>
    <node id="r3_20" x="-954.59" y="-954.59" z="24.52" type="traffic_light" tlType="static"/>
    <node id="r3_21" x="-750.02" y="-1122.48" z="24.52" type="priority"/>
    <node id="r3_22" x="-516.62" y="-1247.24" z="24.52" type="traffic_light" tlType="static"/>
    <node id="r3_23" x="-263.37" y="-1324.06" z="24.52" type="priority"/>
    <node id="r3_24" x="-0.00" y="-1350.00" z="24.52" type="traffic_light" tlType="static"/>
    <node id="r3_25" x="263.37" y="-1324.06" z="24.52" type="priority"/>
    <node id="r3_26" x="516.62" y="-1247.24" z="24.52" type="traffic_light" tlType="static"/>
    <node id="r3_27" x="750.02" y="-1122.48" z="24.52" type="priority"/>
    <node id="r3_28" x="954.59" y="-954.59" z="24.52" type="traffic_light" tlType="static"/>
    <node id="r3_29" x="1122.48" y="-750.02" z="24.52" type="priority"/>
    <node id="r3_30" x="1247.24" y="-516.62" z="24.52" type="traffic_light" tlType="static"/>
    <node id="r3_31" x="1324.06" y="-263.37" z="24.52" type="priority"/>
    <node id="r4_0" x="1800.00" y="0.00" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_1" x="1765.41" y="351.16" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_2" x="1662.98" y="688.83" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_3" x="1496.65" y="1000.03" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_4" x="1272.79" y="1272.79" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_5" x="1000.03" y="1496.65" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_6" x="688.83" y="1662.98" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_7" x="351.16" y="1765.41" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_8" x="0.00" y="1800.00" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_9" x="-351.16" y="1765.41" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_10" x="-688.83" y="1662.98" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_11" x="-1000.03" y="1496.65" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_12" x="-1272.79" y="1272.79" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_13" x="-1496.65" y="1000.03" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_14" x="-1662.98" y="688.83" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_15" x="-1765.41" y="351.16" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_16" x="-1800.00" y="0.00" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_17" x="-1765.41" y="-351.16" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_18" x="-1662.98" y="-688.83" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_19" x="-1496.65" y="-1000.03" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_20" x="-1272.79" y="-1272.79" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_21" x="-1000.03" y="-1496.65" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_22" x="-688.83" y="-1662.98" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_23" x="-351.16" y="-1765.41" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_24" x="-0.00" y="-1800.00" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_25" x="351.16" y="-1765.41" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_26" x="688.83" y="-1662.98" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_27" x="1000.03" y="-1496.65" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_28" x="1272.79" y="-1272.79" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_29" x="1496.65" y="-1000.03" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_30" x="1662.98" y="-688.83" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r4_31" x="1765.41" y="-351.16" z="18.59" type="traffic_light" tlType="static"/>
    <node id="r5_0" x="2400.00" y="0.00" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_1" x="2353.88" y="468.22" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_2" x="2217.31" y="918.44" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_3" x="1995.53" y="1333.37" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_4" x="1697.06" y="1697.06" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_5" x="1333.37" y="1995.53" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_6" x="918.44" y="2217.31" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_7" x="468.22" y="2353.88" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_8" x="0.00" y="2400.00" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_9" x="-468.22" y="2353.88" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_10" x="-918.44" y="2217.31" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_11" x="-1333.37" y="1995.53" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_12" x="-1697.06" y="1697.06" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_13" x="-1995.53" y="1333.37" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_14" x="-2217.31" y="918.44" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_15" x="-2353.88" y="468.22" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_16" x="-2400.00" y="0.00" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_17" x="-2353.88" y="-468.22" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_18" x="-2217.31" y="-918.44" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_19" x="-1995.53" y="-1333.37" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_20" x="-1697.06" y="-1697.06" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_21" x="-1333.37" y="-1995.53" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_22" x="-918.44" y="-2217.31" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_23" x="-468.22" y="-2353.88" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_24" x="-0.00" y="-2400.00" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_25" x="468.22" y="-2353.88" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_26" x="918.44" y="-2217.31" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_27" x="1333.37" y="-1995.53" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_28" x="1697.06" y="-1697.06" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_29" x="1995.53" y="-1333.37" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_30" x="2217.31" y="-918.44" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r5_31" x="2353.88" y="-468.22" z="11.36" type="traffic_light" tlType="static"/>
    <node id="r6_0" x="3200.00" y="0.00" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_1" x="3184.59" y="313.65" z="4.74" type="priority"/>
    <node id="r6_2" x="3138.51" y="624.29" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_3" x="3062.21" y="928.91" z="4.74" type="priority"/>
    <node id="r6_4" x="2956.41" y="1224.59" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_5" x="2822.15" y="1508.47" z="4.74" type="priority"/>
    <node id="r6_6" x="2660.70" y="1777.82" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_7" x="2473.63" y="2030.06" z="4.74" type="priority"/>
    <node id="r6_8" x="2262.74" y="2262.74" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_9" x="2030.06" y="2473.63" z="4.74" type="priority"/>
    <node id="r6_10" x="1777.82" y="2660.70" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_11" x="1508.47" y="2822.15" z="4.74" type="priority"/>
    <node id="r6_12" x="1224.59" y="2956.41" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_13" x="928.91" y="3062.21" z="4.74" type="priority"/>
    <node id="r6_14" x="624.29" y="3138.51" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_15" x="313.65" y="3184.59" z="4.74" type="priority"/>
    <node id="r6_16" x="0.00" y="3200.00" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_17" x="-313.65" y="3184.59" z="4.74" type="priority"/>
    <node id="r6_18" x="-624.29" y="3138.51" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_19" x="-928.91" y="3062.21" z="4.74" type="priority"/>
    <node id="r6_20" x="-1224.59" y="2956.41" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_21" x="-1508.47" y="2822.15" z="4.74" type="priority"/>
    <node id="r6_22" x="-1777.82" y="2660.70" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_23" x="-2030.06" y="2473.63" z="4.74" type="priority"/>
    <node id="r6_24" x="-2262.74" y="2262.74" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_25" x="-2473.63" y="2030.06" z="4.74" type="priority"/>
    <node id="r6_26" x="-2660.70" y="1777.82" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_27" x="-2822.15" y="1508.47" z="4.74" type="priority"/>
    <node id="r6_28" x="-2956.41" y="1224.59" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_29" x="-3062.21" y="928.91" z="4.74" type="priority"/>
    <node id="r6_30" x="-3138.51" y="624.29" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_31" x="-3184.59" y="313.65" z="4.74" type="priority"/>
    <node id="r6_32" x="-3200.00" y="0.00" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_33" x="-3184.59" y="-313.65" z="4.74" type="priority"/>
    <node id="r6_34" x="-3138.51" y="-624.29" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_35" x="-3062.21" y="-928.91" z="4.74" type="priority"/>
    <node id="r6_36" x="-2956.41" y="-1224.59" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_37" x="-2822.15" y="-1508.47" z="4.74" type="priority"/>
    <node id="r6_38" x="-2660.70" y="-1777.82" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_39" x="-2473.63" y="-2030.06" z="4.74" type="priority"/>
    <node id="r6_40" x="-2262.74" y="-2262.74" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_41" x="-2030.06" y="-2473.63" z="4.74" type="priority"/>
    <node id="r6_42" x="-1777.82" y="-2660.70" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_43" x="-1508.47" y="-2822.15" z="4.74" type="priority"/>
    <node id="r6_44" x="-1224.59" y="-2956.41" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_45" x="-928.91" y="-3062.21" z="4.74" type="priority"/>
    <node id="r6_46" x="-624.29" y="-3138.51" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_47" x="-313.65" y="-3184.59" z="4.74" type="priority"/>
    <node id="r6_48" x="-0.00" y="-3200.00" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_49" x="313.65" y="-3184.59" z="4.74" type="priority"/>
    <node id="r6_50" x="624.29" y="-3138.51" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_51" x="928.91" y="-3062.21" z="4.74" type="priority"/>
    <node id="r6_52" x="1224.59" y="-2956.41" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_53" x="1508.47" y="-2822.15" z="4.74" type="priority"/>
    <node id="r6_54" x="1777.82" y="-2660.70" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_55" x="2030.06" y="-2473.63" z="4.74" type="priority"/>
    <node id="r6_56" x="2262.74" y="-2262.74" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_57" x="2473.63" y="-2030.06" z="4.74" type="priority"/>
    <node id="r6_58" x="2660.70" y="-1777.82" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_59" x="2822.15" y="-1508.47" z="4.74" type="priority"/>
    <node id="r6_60" x="2956.41" y="-1224.59" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_61" x="3062.21" y="-928.91" z="4.74" type="priority"/>
    <node id="r6_62" x="3138.51" y="-624.29" z="4.74" type="traffic_light" tlType="static"/>
    <node id="r6_63" x="3184.59" y="-313.65" z="4.74" type="priority"/>
    <node id="r7_0" x="4200.00" y="0.00" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_1" x="4179.78" y="411.67" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_2" x="4119.30" y="819.38" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_3" x="4019.15" y="1219.20" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_4" x="3880.29" y="1607.27" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_5" x="3704.07" y="1979.87" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_6" x="3492.17" y="2333.39" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_7" x="3246.64" y="2664.45" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_8" x="2969.85" y="2969.85" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_9" x="2664.45" y="3246.64" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_10" x="2333.39" y="3492.17" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_11" x="1979.87" y="3704.07" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_12" x="1607.27" y="3880.29" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_13" x="1219.20" y="4019.15" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_14" x="819.38" y="4119.30" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_15" x="411.67" y="4179.78" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_16" x="0.00" y="4200.00" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_17" x="-411.67" y="4179.78" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_18" x="-819.38" y="4119.30" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_19" x="-1219.20" y="4019.15" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_20" x="-1607.27" y="3880.29" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_21" x="-1979.87" y="3704.07" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_22" x="-2333.39" y="3492.17" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_23" x="-2664.45" y="3246.64" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_24" x="-2969.85" y="2969.85" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_25" x="-3246.64" y="2664.45" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_26" x="-3492.17" y="2333.39" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_27" x="-3704.07" y="1979.87" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_28" x="-3880.29" y="1607.27" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_29" x="-4019.15" y="1219.20" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_30" x="-4119.30" y="819.38" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_31" x="-4179.78" y="411.67" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_32" x="-4200.00" y="0.00" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_33" x="-4179.78" y="-411.67" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_34" x="-4119.30" y="-819.38" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_35" x="-4019.15" y="-1219.20" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_36" x="-3880.29" y="-1607.27" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_37" x="-3704.07" y="-1979.87" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_38" x="-3492.17" y="-2333.39" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_39" x="-3246.64" y="-2664.45" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_40" x="-2969.85" y="-2969.85" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_41" x="-2664.45" y="-3246.64" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_42" x="-2333.39" y="-3492.17" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_43" x="-1979.87" y="-3704.07" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_44" x="-1607.27" y="-3880.29" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_45" x="-1219.20" y="-4019.15" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_46" x="-819.38" y="-4119.30" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_47" x="-411.67" y="-4179.78" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_48" x="-0.00" y="-4200.00" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_49" x="411.67" y="-4179.78" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_50" x="819.38" y="-4119.30" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_51" x="1219.20" y="-4019.15" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_52" x="1607.27" y="-3880.29" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_53" x="1979.87" y="-3704.07" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_54" x="2333.39" y="-3492.17" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_55" x="2664.45" y="-3246.64" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_56" x="2969.85" y="-2969.85" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_57" x="3246.64" y="-2664.45" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_58" x="3492.17" y="-2333.39" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_59" x="3704.07" y="-1979.87" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_60" x="3880.29" y="-1607.27" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_61" x="4019.15" y="-1219.20" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_62" x="4119.30" y="-819.38" z="1.12" type="traffic_light" tlType="static"/>
    <node id="r7_63" x="4179.78" y="-411.67" z="1.12" type="traffic_light" tlType="static"/>
</nodes>
