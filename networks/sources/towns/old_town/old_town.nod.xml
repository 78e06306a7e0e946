<?xml version="1.0" encoding="UTF-8"?>
<nodes>
    <node id="n0_0" x="0.00" y="0.00" z="0.00" type="priority"/>
    <node id="n0_1" x="0.00" y="400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_2" x="0.00" y="800.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_3" x="0.00" y="1200.00" z="-0.00" type="traffic_light" tlType="static"/>
    <node id="n0_4" x="0.00" y="1550.00" z="-0.00" type="traffic_light" tlType="static"/>
    <node id="n0_5" x="0.00" y="1800.00" z="-0.00" type="priority"/>
    <node id="n0_6" x="0.00" y="1910.00" z="-0.00" type="priority"/>
    <node id="n0_7" x="0.00" y="2020.00" z="-0.00" type="priority"/>
    <node id="n0_8" x="0.00" y="2130.00" z="-0.00" type="priority"/>
    <node id="n0_9" x="0.00" y="2240.00" z="-0.00" type="priority"/>
    <node id="n0_10" x="0.00" y="2350.00" z="-0.00" type="priority"/>
    <node id="n0_11" x="0.00" y="2460.00" z="-0.00" type="priority"/>
    <node id="n0_12" x="0.00" y="2570.00" z="0.00" type="priority"/>
    <node id="n0_13" x="0.00" y="2680.00" z="0.00" type="priority"/>
    <node id="n0_14" x="0.00" y="2790.00" z="0.00" type="priority"/>
    <node id="n0_15" x="0.00" y="2900.00" z="0.00" type="priority"/>
    <node id="n0_16" x="0.00" y="3010.00" z="0.00" type="priority"/>
    <node id="n0_17" x="0.00" y="3120.00" z="0.00" type="priority"/>
    <node id="n0_18" x="0.00" y="3230.00" z="0.00" type="priority"/>
    <node id="n0_19" x="0.00" y="3340.00" z="0.00" type="priority"/>
    <node id="n0_20" x="0.00" y="3450.00" z="0.00" type="priority"/>
    <node id="n0_21" x="0.00" y="3560.00" z="0.00" type="priority"/>
    <node id="n0_22" x="0.00" y="3670.00" z="0.00" type="priority"/>
    <node id="n0_23" x="0.00" y="3780.00" z="0.00" type="priority"/>
    <node id="n0_24" x="0.00" y="4100.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_25" x="0.00" y="4450.00" z="-0.00" type="traffic_light" tlType="static"/>
    <node id="n0_26" x="0.00" y="4850.00" z="-0.00" type="traffic_light" tlType="static"/>
    <node id="n0_27" x="0.00" y="5250.00" z="-0.00" type="traffic_light" tlType="static"/>
    <node id="n0_28" x="0.00" y="5600.00" z="-0.00" type="priority"/>
    <node id="n1_0" x="400.00" y="0.00" z="14.81" type="traffic_light" tlType="static"/>
    <node id="n1_1" x="385.26" y="408.35" z="10.48" type="traffic_light" tlType="static"/>
    <node id="n1_2" x="405.94" y="799.08" z="1.28" type="traffic_light" tlType="static"/>
    <node id="n1_3" x="387.50" y="1212.88" z="-9.16" type="traffic_light" tlType="static"/>
    <node id="n1_4" x="413.55" y="1550.55" z="-14.63" type="traffic_light" tlType="static"/>
    <node id="n1_5" x="400.22" y="1788.39" z="-14.57" type="priority"/>
    <node id="n1_6" x="378.14" y="1904.33" z="-13.14" type="priority"/>
    <node id="n1_7" x="403.76" y="2001.05" z="-12.48" type="priority"/>
    <node id="n1_8" x="412.93" y="2118.22" z="-10.58" type="priority"/>
    <node id="n1_9" x="388.24" y="2219.86" z="-8.03" type="priority"/>
    <node id="n1_10" x="421.89" y="2360.50" z="-4.89" type="priority"/>
    <node id="n1_11" x="416.50" y="2465.10" z="-1.97" type="priority"/>
    <node id="n1_12" x="379.50" y="2562.47" z="0.73" type="priority"/>
    <node id="n1_13" x="399.89" y="2663.10" z="3.49" type="priority"/>
    <node id="n1_14" x="419.89" y="2784.21" z="6.83" type="priority"/>
    <node id="n1_15" x="384.81" y="2913.97" z="9.34" type="priority"/>
    <node id="n1_16" x="383.49" y="3028.83" z="11.43" type="priority"/>
    <node id="n1_17" x="397.94" y="3122.29" z="13.10" type="priority"/>
    <node id="n1_18" x="393.09" y="3229.33" z="14.07" type="priority"/>
    <node id="n1_19" x="386.22" y="3319.63" z="14.37" type="priority"/>
    <node id="n1_20" x="416.10" y="3438.33" z="15.11" type="priority"/>
    <node id="n1_21" x="412.33" y="3547.18" z="14.39" type="priority"/>
    <node id="n1_22" x="420.63" y="3687.33" z="12.87" type="priority"/>
    <node id="n1_23" x="411.21" y="3791.56" z="10.88" type="priority"/>
    <node id="n1_24" x="403.55" y="4110.11" z="3.16" type="traffic_light" tlType="static"/>
    <node id="n1_25" x="383.39" y="4448.96" z="-5.82" type="traffic_light" tlType="static"/>
    <node id="n1_26" x="414.39" y="4836.85" z="-13.76" type="traffic_light" tlType="static"/>
    <node id="n1_27" x="418.62" y="5267.05" z="-14.25" type="traffic_light" tlType="static"/>
    <node id="n1_28" x="400.00" y="5600.00" z="-8.19" type="traffic_light" tlType="static"/>
    <node id="n2_0" x="800.00" y="0.00" z="16.83" type="traffic_light" tlType="static"/>
    <node id="n2_1" x="796.02" y="394.07" z="12.56" type="traffic_light" tlType="static"/>
    <node id="n2_2" x="797.86" y="794.97" z="1.57" type="traffic_light" tlType="static"/>
    <node id="n2_3" x="821.77" y="1195.01" z="-9.98" type="traffic_light" tlType="static"/>
    <node id="n2_4" x="779.18" y="1532.10" z="-16.40" type="traffic_light" tlType="static"/>
    <node id="n2_5" x="809.60" y="1821.68" z="-16.18" type="priority"/>
    <node id="n2_6" x="799.82" y="1909.63" z="-15.45" type="priority"/>
    <node id="n2_7" x="802.22" y="2030.92" z="-13.53" type="priority"/>
    <node id="n2_8" x="787.77" y="2134.79" z="-11.52" type="priority"/>
    <node id="n2_9" x="802.49" y="2245.40" z="-8.61" type="priority"/>
    <node id="n2_10" x="785.95" y="2335.48" z="-6.18" type="priority"/>
    <node id="n2_11" x="793.32" y="2478.79" z="-1.77" type="priority"/>
    <node id="n2_12" x="793.25" y="2574.28" z="1.24" type="priority"/>
    <node id="n2_13" x="791.49" y="2662.54" z="3.98" type="priority"/>
    <node id="n2_14" x="780.89" y="2803.80" z="8.20" type="priority"/>
    <node id="n2_15" x="812.19" y="2894.49" z="10.31" type="priority"/>
    <node id="n2_16" x="808.07" y="3017.74" z="13.06" type="priority"/>
    <node id="n2_17" x="817.54" y="3140.16" z="14.93" type="priority"/>
    <node id="n2_18" x="795.91" y="3251.52" z="16.41" type="priority"/>
    <node id="n2_19" x="820.30" y="3343.98" z="16.46" type="priority"/>
    <node id="n2_20" x="816.86" y="3449.60" z="16.42" type="priority"/>
    <node id="n2_21" x="794.52" y="3548.88" z="16.09" type="priority"/>
    <node id="n2_22" x="816.55" y="3655.14" z="14.44" type="priority"/>
    <node id="n2_23" x="781.05" y="3793.43" z="12.30" type="priority"/>
    <node id="n2_24" x="812.05" y="4099.26" z="3.85" type="traffic_light" tlType="static"/>
    <node id="n2_25" x="814.83" y="4430.30" z="-6.18" type="traffic_light" tlType="static"/>
    <node id="n2_26" x="789.35" y="4840.75" z="-15.47" type="traffic_light" tlType="static"/>
    <node id="n2_27" x="796.46" y="5235.51" z="-16.09" type="traffic_light" tlType="static"/>
    <node id="n2_28" x="800.00" y="5600.00" z="-9.30" type="traffic_light" tlType="static"/>
    <node id="n3_0" x="1200.00" y="0.00" z="4.31" type="traffic_light" tlType="static"/>
    <node id="n3_1" x="1181.06" y="392.88" z="3.80" type="traffic_light" tlType="static"/>
    <node id="n3_2" x="1217.56" y="821.27" z="0.16" type="traffic_light" tlType="static"/>
    <node id="n3_3" x="1210.82" y="1199.07" z="-2.35" type="traffic_light" tlType="static"/>
    <node id="n3_4" x="1189.10" y="1570.19" z="-4.65" type="traffic_light" tlType="static"/>
    <node id="n3_5" x="1201.13" y="1810.06" z="-4.15" type="priority"/>
    <node id="n3_6" x="1179.25" y="1897.33" z="-4.80" type="priority"/>
    <node id="n3_7" x="1214.88" y="2032.99" z="-2.95" type="priority"/>
    <node id="n3_8" x="1216.78" y="2134.46" z="-2.44" type="priority"/>
    <node id="n3_9" x="1196.75" y="2243.57" z="-2.29" type="priority"/>
    <node id="n3_10" x="1215.37" y="2341.55" z="-1.29" type="priority"/>
    <node id="n3_11" x="1201.51" y="2450.14" z="-0.67" type="priority"/>
    <node id="n3_12" x="1211.80" y="2548.45" z="0.10" type="priority"/>
    <node id="n3_13" x="1208.15" y="2699.97" z="1.20" type="priority"/>
    <node id="n3_14" x="1179.03" y="2794.12" z="2.40" type="priority"/>
    <node id="n3_15" x="1206.33" y="2915.47" z="2.62" type="priority"/>
    <node id="n3_16" x="1203.71" y="2999.32" z="3.15" type="priority"/>
    <node id="n3_17" x="1195.85" y="3140.18" z="4.04" type="priority"/>
    <node id="n3_18" x="1217.85" y="3213.88" z="3.38" type="priority"/>
    <node id="n3_19" x="1182.17" y="3322.13" z="5.03" type="priority"/>
    <node id="n3_20" x="1179.11" y="3447.66" z="5.14" type="priority"/>
    <node id="n3_21" x="1184.20" y="3576.16" z="4.64" type="priority"/>
    <node id="n3_22" x="1206.83" y="3653.57" z="3.51" type="priority"/>
    <node id="n3_23" x="1201.70" y="3772.27" z="3.16" type="priority"/>
    <node id="n3_24" x="1199.73" y="4087.66" z="1.09" type="traffic_light" tlType="static"/>
    <node id="n3_25" x="1185.31" y="4436.09" z="-1.88" type="traffic_light" tlType="static"/>
    <node id="n3_26" x="1194.62" y="4859.24" z="-4.19" type="traffic_light" tlType="static"/>
    <node id="n3_27" x="1202.20" y="5230.03" z="-4.03" type="traffic_light" tlType="static"/>
    <node id="n3_28" x="1200.00" y="5600.00" z="-2.38" type="traffic_light" tlType="static"/>
    <node id="n4_0" x="1550.00" y="0.00" z="-10.23" type="traffic_light" tlType="static"/>
    <node id="n4_1" x="1559.28" y="416.45" z="-7.55" type="traffic_light" tlType="static"/>
    <node id="n4_2" x="1562.07" y="812.79" z="-0.64" type="traffic_light" tlType="static"/>
    <node id="n4_3" x="1528.34" y="1198.41" z="5.76" type="traffic_light" tlType="static"/>
    <node id="n4_4" x="1530.79" y="1561.61" z="9.26" type="traffic_light" tlType="static"/>
    <node id="n4_5" x="1535.71" y="1809.31" z="9.47" type="priority"/>
    <node id="n4_6" x="1539.13" y="1918.66" z="8.96" type="priority"/>
    <node id="n4_7" x="1541.80" y="1999.84" z="8.33" type="priority"/>
    <node id="n4_8" x="1545.11" y="2121.61" z="6.98" type="priority"/>
    <node id="n4_9" x="1567.63" y="2230.98" z="5.81" type="priority"/>
    <node id="n4_10" x="1550.14" y="2352.17" z="3.41" type="priority"/>
    <node id="n4_11" x="1569.72" y="2442.34" z="1.87" type="priority"/>
    <node id="n4_12" x="1554.45" y="2570.36" z="-0.68" type="priority"/>
    <node id="n4_13" x="1560.32" y="2700.55" z="-3.21" type="priority"/>
    <node id="n4_14" x="1541.65" y="2798.78" z="-4.67" type="priority"/>
    <node id="n4_15" x="1551.13" y="2902.67" z="-6.48" type="priority"/>
    <node id="n4_16" x="1530.80" y="3023.85" z="-7.51" type="priority"/>
    <node id="n4_17" x="1570.98" y="3113.63" z="-9.65" type="priority"/>
    <node id="n4_18" x="1542.00" y="3251.70" z="-9.66" type="priority"/>
    <node id="n4_19" x="1532.73" y="3321.35" z="-9.54" type="priority"/>
    <node id="n4_20" x="1531.23" y="3463.83" z="-9.43" type="priority"/>
    <node id="n4_21" x="1561.44" y="3557.71" z="-10.06" type="priority"/>
    <node id="n4_22" x="1555.34" y="3648.87" z="-9.14" type="priority"/>
    <node id="n4_23" x="1556.36" y="3777.48" z="-7.73" type="priority"/>
    <node id="n4_24" x="1550.77" y="4095.13" z="-2.45" type="traffic_light" tlType="static"/>
    <node id="n4_25" x="1545.67" y="4437.92" z="3.88" type="traffic_light" tlType="static"/>
    <node id="n4_26" x="1530.15" y="4847.09" z="8.70" type="traffic_light" tlType="static"/>
    <node id="n4_27" x="1538.87" y="5258.98" z="9.22" type="traffic_light" tlType="static"/>
    <node id="n4_28" x="1550.00" y="5600.00" z="5.65" type="traffic_light" tlType="static"/>
    <node id="n5_0" x="1800.00" y="0.00" z="-16.83" type="priority"/>
    <node id="n5_1" x="1813.96" y="409.85" z="-12.33" type="priority"/>
    <node id="n5_2" x="1798.06" y="788.40" z="-1.76" type="priority"/>
    <node id="n5_3" x="1794.96" y="1199.42" z="10.26" type="priority"/>
    <node id="n5_4" x="1805.80" y="1570.38" z="16.50" type="priority"/>
    <node id="n5_5" x="1781.76" y="1799.11" z="16.19" type="right_before_left"/>
    <node id="n5_6" x="1799.64" y="1919.56" z="15.32" type="right_before_left"/>
    <node id="n5_7" x="1817.18" y="2032.30" z="13.74" type="right_before_left"/>
    <node id="n5_8" x="1805.58" y="2141.38" z="11.30" type="right_before_left"/>
    <node id="n5_9" x="1807.39" y="2255.79" z="8.40" type="right_before_left"/>
    <node id="n5_10" x="1808.76" y="2358.05" z="5.48" type="right_before_left"/>
    <node id="n5_11" x="1788.79" y="2478.33" z="1.75" type="right_before_left"/>
    <node id="n5_12" x="1794.98" y="2575.05" z="-1.25" type="right_before_left"/>
    <node id="n5_13" x="1814.29" y="2700.40" z="-5.16" type="right_before_left"/>
    <node id="n5_14" x="1821.53" y="2768.28" z="-7.20" type="right_before_left"/>
    <node id="n5_15" x="1791.76" y="2891.72" z="-10.28" type="right_before_left"/>
    <node id="n5_16" x="1795.21" y="2994.40" z="-12.63" type="right_before_left"/>
    <node id="n5_17" x="1802.34" y="3101.50" z="-14.66" type="right_before_left"/>
    <node id="n5_18" x="1791.31" y="3249.52" z="-16.20" type="right_before_left"/>
    <node id="n5_19" x="1810.66" y="3338.34" z="-16.94" type="right_before_left"/>
    <node id="n5_20" x="1782.76" y="3470.06" z="-16.32" type="right_before_left"/>
    <node id="n5_21" x="1808.97" y="3547.06" z="-16.15" type="right_before_left"/>
    <node id="n5_22" x="1792.75" y="3676.23" z="-14.24" type="right_before_left"/>
    <node id="n5_23" x="1807.99" y="3769.48" z="-12.70" type="right_before_left"/>
    <node id="n5_24" x="1819.85" y="4092.17" z="-4.18" type="priority"/>
    <node id="n5_25" x="1789.19" y="4465.20" z="7.19" type="priority"/>
    <node id="n5_26" x="1784.75" y="4857.97" z="15.31" type="priority"/>
    <node id="n5_27" x="1786.79" y="5254.31" z="15.65" type="priority"/>
    <node id="n5_28" x="1800.00" y="5600.00" z="9.30" type="priority"/>
    <node id="n6_0" x="1910.00" y="0.00" z="-17.92" type="priority"/>
    <node id="n6_1" x="1900.21" y="394.68" z="-13.27" type="priority"/>
    <node id="n6_2" x="1929.39" y="798.55" z="-1.55" type="priority"/>
    <node id="n6_3" x="1907.22" y="1205.15" z="11.11" type="priority"/>
    <node id="n6_4" x="1900.35" y="1535.67" z="17.14" type="priority"/>
    <node id="n6_5" x="1904.92" y="1789.99" z="17.59" type="right_before_left"/>
    <node id="n6_6" x="1896.29" y="1930.27" z="16.10" type="right_before_left"/>
    <node id="n6_7" x="1889.51" y="2033.66" z="14.30" type="right_before_left"/>
    <node id="n6_8" x="1929.13" y="2139.00" z="12.07" type="right_before_left"/>
    <node id="n6_9" x="1888.84" y="2240.05" z="9.28" type="right_before_left"/>
    <node id="n6_10" x="1889.73" y="2354.75" z="5.86" type="right_before_left"/>
    <node id="n6_11" x="1918.82" y="2448.57" z="2.87" type="right_before_left"/>
    <node id="n6_12" x="1888.33" y="2571.95" z="-1.22" type="right_before_left"/>
    <node id="n6_13" x="1892.16" y="2671.59" z="-4.48" type="right_before_left"/>
    <node id="n6_14" x="1907.98" y="2807.36" z="-8.68" type="right_before_left"/>
    <node id="n6_15" x="1904.28" y="2883.94" z="-10.81" type="right_before_left"/>
    <node id="n6_16" x="1922.84" y="3024.18" z="-14.17" type="right_before_left"/>
    <node id="n6_17" x="1911.29" y="3100.16" z="-15.55" type="right_before_left"/>
    <node id="n6_18" x="1896.25" y="3225.73" z="-17.12" type="right_before_left"/>
    <node id="n6_19" x="1912.28" y="3327.91" z="-17.84" type="right_before_left"/>
    <node id="n6_20" x="1923.30" y="3465.11" z="-17.74" type="right_before_left"/>
    <node id="n6_21" x="1928.71" y="3576.88" z="-16.79" type="right_before_left"/>
    <node id="n6_22" x="1888.77" y="3673.61" z="-15.22" type="right_before_left"/>
    <node id="n6_23" x="1891.54" y="3797.59" z="-12.72" type="right_before_left"/>
    <node id="n6_24" x="1920.86" y="4111.41" z="-3.76" type="priority"/>
    <node id="n6_25" x="1896.28" y="4430.62" z="6.66" type="priority"/>
    <node id="n6_26" x="1923.87" y="4854.69" z="16.54" type="priority"/>
    <node id="n6_27" x="1915.29" y="5248.73" z="16.96" type="priority"/>
    <node id="n6_28" x="1910.00" y="5600.00" z="9.90" type="priority"/>
    <node id="n7_0" x="2020.00" y="0.00" z="-17.74" type="priority"/>
    <node id="n7_1" x="2033.20" y="392.87" z="-13.14" type="priority"/>
    <node id="n7_2" x="2009.87" y="793.54" z="-1.70" type="priority"/>
    <node id="n7_3" x="2011.11" y="1205.59" z="11.06" type="priority"/>
    <node id="n7_4" x="2037.17" y="1531.12" z="16.84" type="priority"/>
    <node id="n7_5" x="2000.98" y="1800.52" z="17.49" type="right_before_left"/>
    <node id="n7_6" x="2027.83" y="1896.35" z="16.40" type="right_before_left"/>
    <node id="n7_7" x="2009.87" y="2000.59" z="14.92" type="right_before_left"/>
    <node id="n7_8" x="1999.63" y="2129.78" z="12.22" type="right_before_left"/>
    <node id="n7_9" x="2027.95" y="2246.74" z="9.03" type="right_before_left"/>
    <node id="n7_10" x="2004.96" y="2332.58" z="6.56" type="right_before_left"/>
    <node id="n7_11" x="2038.96" y="2461.70" z="2.39" type="right_before_left"/>
    <node id="n7_12" x="2015.97" y="2578.40" z="-1.43" type="right_before_left"/>
    <node id="n7_13" x="2030.02" y="2681.08" z="-4.74" type="right_before_left"/>
    <node id="n7_14" x="2001.45" y="2804.40" z="-8.58" type="right_before_left"/>
    <node id="n7_15" x="2007.40" y="2879.78" z="-10.66" type="right_before_left"/>
    <node id="n7_16" x="2013.50" y="3011.43" z="-13.77" type="right_before_left"/>
    <node id="n7_17" x="2025.64" y="3105.66" z="-15.45" type="right_before_left"/>
    <node id="n7_18" x="2029.22" y="3229.73" z="-16.99" type="right_before_left"/>
    <node id="n7_19" x="2005.13" y="3355.44" z="-17.82" type="right_before_left"/>
    <node id="n7_20" x="2033.50" y="3467.88" z="-17.40" type="right_before_left"/>
    <node id="n7_21" x="2027.90" y="3547.56" z="-16.83" type="right_before_left"/>
    <node id="n7_22" x="2032.22" y="3687.72" z="-14.84" type="right_before_left"/>
    <node id="n7_23" x="2021.46" y="3797.97" z="-12.64" type="right_before_left"/>
    <node id="n7_24" x="2040.69" y="4095.17" z="-4.20" type="priority"/>
    <node id="n7_25" x="2039.44" y="4469.22" z="7.71" type="priority"/>
    <node id="n7_26" x="2032.93" y="4828.49" z="15.89" type="priority"/>
    <node id="n7_27" x="2013.48" y="5255.00" z="16.75" type="priority"/>
    <node id="n7_28" x="2020.00" y="5600.00" z="9.81" type="priority"/>
    <node id="n8_0" x="2130.00" y="0.00" z="-16.32" type="priority"/>
    <node id="n8_1" x="2134.72" y="411.25" z="-11.72" type="priority"/>
    <node id="n8_2" x="2136.46" y="785.10" z="-1.80" type="priority"/>
    <node id="n8_3" x="2148.96" y="1201.59" z="9.82" type="priority"/>
    <node id="n8_4" x="2146.79" y="1537.10" z="15.36" type="priority"/>
    <node id="n8_5" x="2151.91" y="1802.41" z="15.55" type="right_before_left"/>
    <node id="n8_6" x="2142.13" y="1920.56" z="14.64" type="right_before_left"/>
    <node id="n8_7" x="2146.84" y="2013.94" z="13.19" type="right_before_left"/>
    <node id="n8_8" x="2111.64" y="2125.85" z="11.47" type="right_before_left"/>
    <node id="n8_9" x="2115.84" y="2241.75" z="8.59" type="right_before_left"/>
    <node id="n8_10" x="2143.86" y="2343.94" z="5.59" type="right_before_left"/>
    <node id="n8_11" x="2113.77" y="2439.19" z="2.94" type="right_before_left"/>
    <node id="n8_12" x="2126.61" y="2573.54" z="-1.17" type="right_before_left"/>
    <node id="n8_13" x="2109.16" y="2687.28" z="-4.66" type="right_before_left"/>
    <node id="n8_14" x="2117.28" y="2772.71" z="-7.08" type="right_before_left"/>
    <node id="n8_15" x="2148.82" y="2901.01" z="-10.04" type="right_before_left"/>
    <node id="n8_16" x="2147.38" y="3010.61" z="-12.37" type="right_before_left"/>
    <node id="n8_17" x="2113.41" y="3108.56" z="-14.54" type="right_before_left"/>
    <node id="n8_18" x="2126.67" y="3236.20" z="-15.80" type="right_before_left"/>
    <node id="n8_19" x="2141.92" y="3351.06" z="-16.08" type="right_before_left"/>
    <node id="n8_20" x="2136.63" y="3439.13" z="-16.10" type="right_before_left"/>
    <node id="n8_21" x="2126.93" y="3554.63" z="-15.52" type="right_before_left"/>
    <node id="n8_22" x="2129.54" y="3659.68" z="-14.17" type="right_before_left"/>
    <node id="n8_23" x="2131.66" y="3778.19" z="-12.03" type="right_before_left"/>
    <node id="n8_24" x="2109.56" y="4114.21" z="-3.41" type="priority"/>
    <node id="n8_25" x="2133.80" y="4463.32" z="6.97" type="priority"/>
    <node id="n8_26" x="2140.41" y="4860.16" z="14.92" type="priority"/>
    <node id="n8_27" x="2151.71" y="5244.58" z="15.07" type="priority"/>
    <node id="n8_28" x="2130.00" y="5600.00" z="9.02" type="priority"/>
    <node id="n9_0" x="2240.00" y="0.00" z="-13.76" type="priority"/>
    <node id="n9_1" x="2235.32" y="378.16" z="-10.60" type="priority"/>
    <node id="n9_2" x="2247.23" y="803.59" z="-1.04" type="priority"/>
    <node id="n9_3" x="2243.36" y="1221.90" z="8.81" type="priority"/>
    <node id="n9_4" x="2226.66" y="1538.00" z="13.56" type="priority"/>
    <node id="n9_5" x="2250.30" y="1813.74" z="13.11" type="right_before_left"/>
    <node id="n9_6" x="2239.24" y="1890.42" z="12.83" type="right_before_left"/>
    <node id="n9_7" x="2234.30" y="2034.36" z="11.16" type="right_before_left"/>
    <node id="n9_8" x="2239.99" y="2128.31" z="9.44" type="right_before_left"/>
    <node id="n9_9" x="2235.14" y="2245.65" z="7.12" type="right_before_left"/>
    <node id="n9_10" x="2244.33" y="2358.49" z="4.39" type="right_before_left"/>
    <node id="n9_11" x="2256.07" y="2471.06" z="1.58" type="right_before_left"/>
    <node id="n9_12" x="2234.50" y="2559.02" z="-0.62" type="right_before_left"/>
    <node id="n9_13" x="2252.40" y="2692.89" z="-3.88" type="right_before_left"/>
    <node id="n9_14" x="2258.84" y="2776.75" z="-5.74" type="right_before_left"/>
    <node id="n9_15" x="2255.30" y="2917.19" z="-8.69" type="right_before_left"/>
    <node id="n9_16" x="2221.40" y="3001.55" z="-10.88" type="right_before_left"/>
    <node id="n9_17" x="2245.88" y="3104.43" z="-11.85" type="right_before_left"/>
    <node id="n9_18" x="2254.57" y="3219.65" z="-12.75" type="right_before_left"/>
    <node id="n9_19" x="2248.02" y="3331.02" z="-13.47" type="right_before_left"/>
    <node id="n9_20" x="2227.60" y="3437.11" z="-14.02" type="right_before_left"/>
    <node id="n9_21" x="2239.89" y="3569.37" z="-12.92" type="right_before_left"/>
    <node id="n9_22" x="2227.59" y="3678.20" z="-11.99" type="right_before_left"/>
    <node id="n9_23" x="2232.74" y="3786.57" z="-10.16" type="right_before_left"/>
    <node id="n9_24" x="2234.20" y="4086.50" z="-3.54" type="priority"/>
    <node id="n9_25" x="2224.21" y="4430.54" z="5.29" type="priority"/>
    <node id="n9_26" x="2248.64" y="4846.20" z="12.36" type="priority"/>
    <node id="n9_27" x="2223.42" y="5266.74" z="13.27" type="priority"/>
    <node id="n9_28" x="2240.00" y="5600.00" z="7.60" type="priority"/>
    <node id="n10_0" x="2350.00" y="0.00" z="-10.23" type="priority"/>
    <node id="n10_1" x="2356.81" y="378.93" z="-7.60" type="priority"/>
    <node id="n10_2" x="2359.89" y="804.16" z="-0.75" type="priority"/>
    <node id="n10_3" x="2347.53" y="1200.03" z="6.32" type="priority"/>
    <node id="n10_4" x="2370.34" y="1544.45" z="9.14" type="priority"/>
    <node id="n10_5" x="2355.99" y="1805.97" z="9.78" type="right_before_left"/>
    <node id="n10_6" x="2344.09" y="1903.24" z="9.63" type="right_before_left"/>
    <node id="n10_7" x="2361.22" y="2025.97" z="7.97" type="right_before_left"/>
    <node id="n10_8" x="2348.10" y="2130.61" z="7.03" type="right_before_left"/>
    <node id="n10_9" x="2337.83" y="2252.73" z="5.34" type="right_before_left"/>
    <node id="n10_10" x="2328.87" y="2356.30" z="3.58" type="right_before_left"/>
    <node id="n10_11" x="2348.02" y="2447.74" z="1.66" type="right_before_left"/>
    <node id="n10_12" x="2353.82" y="2573.65" z="-0.72" type="right_before_left"/>
    <node id="n10_13" x="2331.82" y="2679.56" z="-2.89" type="right_before_left"/>
    <node id="n10_14" x="2335.26" y="2803.16" z="-5.14" type="right_before_left"/>
    <node id="n10_15" x="2342.39" y="2892.45" z="-6.47" type="right_before_left"/>
    <node id="n10_16" x="2337.48" y="2990.12" z="-7.99" type="right_before_left"/>
    <node id="n10_17" x="2336.21" y="3104.67" z="-9.34" type="right_before_left"/>
    <node id="n10_18" x="2355.46" y="3245.28" z="-9.72" type="right_before_left"/>
    <node id="n10_19" x="2337.72" y="3322.92" z="-10.60" type="right_before_left"/>
    <node id="n10_20" x="2351.52" y="3433.09" z="-10.12" type="right_before_left"/>
    <node id="n10_21" x="2345.83" y="3571.48" z="-9.72" type="right_before_left"/>
    <node id="n10_22" x="2336.94" y="3678.78" z="-9.08" type="right_before_left"/>
    <node id="n10_23" x="2351.70" y="3761.74" z="-7.71" type="right_before_left"/>
    <node id="n10_24" x="2338.67" y="4104.37" z="-2.36" type="priority"/>
    <node id="n10_25" x="2332.24" y="4436.96" z="4.17" type="priority"/>
    <node id="n10_26" x="2353.38" y="4864.00" z="9.37" type="priority"/>
    <node id="n10_27" x="2350.90" y="5257.19" z="9.58" type="priority"/>
    <node id="n10_28" x="2350.00" y="5600.00" z="5.65" type="priority"/>
    <node id="n11_0" x="2460.00" y="0.00" z="-5.97" type="priority"/>
    <node id="n11_1" x="2438.40" y="391.31" z="-5.12" type="priority"/>
    <node id="n11_2" x="2452.00" y="818.19" z="-0.31" type="priority"/>
    <node id="n11_3" x="2453.73" y="1212.53" z="3.93" type="priority"/>
    <node id="n11_4" x="2439.51" y="1549.93" z="6.58" type="priority"/>
    <node id="n11_5" x="2477.22" y="1811.94" z="5.13" type="right_before_left"/>
    <node id="n11_6" x="2463.51" y="1896.01" z="5.41" type="right_before_left"/>
    <node id="n11_7" x="2478.75" y="2001.51" z="4.35" type="right_before_left"/>
    <node id="n11_8" x="2480.45" y="2142.15" z="3.42" type="right_before_left"/>
    <node id="n11_9" x="2469.67" y="2241.35" z="2.89" type="right_before_left"/>
    <node id="n11_10" x="2445.22" y="2343.00" z="2.30" type="right_before_left"/>
    <node id="n11_11" x="2467.21" y="2466.86" z="0.72" type="right_before_left"/>
    <node id="n11_12" x="2455.13" y="2583.25" z="-0.55" type="right_before_left"/>
    <node id="n11_13" x="2440.35" y="2670.64" z="-1.69" type="right_before_left"/>
    <node id="n11_14" x="2441.98" y="2782.29" z="-2.98" type="right_before_left"/>
    <node id="n11_15" x="2472.89" y="2911.15" z="-3.50" type="right_before_left"/>
    <node id="n11_16" x="2444.57" y="3001.57" z="-5.04" type="right_before_left"/>
    <node id="n11_17" x="2442.93" y="3127.12" z="-5.95" type="right_before_left"/>
    <node id="n11_18" x="2457.47" y="3218.19" z="-5.81" type="right_before_left"/>
    <node id="n11_19" x="2454.46" y="3356.07" z="-6.19" type="right_before_left"/>
    <node id="n11_20" x="2456.71" y="3458.40" z="-6.04" type="right_before_left"/>
    <node id="n11_21" x="2465.62" y="3558.84" z="-5.43" type="right_before_left"/>
    <node id="n11_22" x="2462.48" y="3664.01" z="-5.07" type="right_before_left"/>
    <node id="n11_23" x="2446.73" y="3779.75" z="-4.80" type="right_before_left"/>
    <node id="n11_24" x="2451.40" y="4092.52" z="-1.54" type="priority"/>
    <node id="n11_25" x="2446.21" y="4468.19" z="2.86" type="priority"/>
    <node id="n11_26" x="2456.72" y="4836.81" z="5.54" type="priority"/>
    <node id="n11_27" x="2439.40" y="5237.43" z="6.48" type="priority"/>
    <node id="n11_28" x="2460.00" y="5600.00" z="3.30" type="priority"/>
    <node id="n12_0" x="2570.00" y="0.00" z="-1.30" type="priority"/>
    <node id="n12_1" x="2586.21" y="392.82" z="-0.45" type="priority"/>
    <node id="n12_2" x="2577.35" y="788.14" z="-0.10" type="priority"/>
    <node id="n12_3" x="2576.63" y="1197.81" z="0.62" type="priority"/>
    <node id="n12_4" x="2580.40" y="1551.25" z="0.82" type="priority"/>
    <node id="n12_5" x="2564.52" y="1790.32" z="1.51" type="right_before_left"/>
    <node id="n12_6" x="2574.15" y="1924.60" z="1.02" type="right_before_left"/>
    <node id="n12_7" x="2578.43" y="2019.13" z="0.77" type="right_before_left"/>
    <node id="n12_8" x="2562.45" y="2147.22" z="1.08" type="right_before_left"/>
    <node id="n12_9" x="2585.23" y="2224.42" z="0.35" type="right_before_left"/>
    <node id="n12_10" x="2577.89" y="2361.97" z="0.30" type="right_before_left"/>
    <node id="n12_11" x="2577.73" y="2480.43" z="0.10" type="right_before_left"/>
    <node id="n12_12" x="2586.68" y="2558.83" z="-0.03" type="right_before_left"/>
    <node id="n12_13" x="2591.86" y="2672.42" z="-0.09" type="right_before_left"/>
    <node id="n12_14" x="2564.71" y="2810.96" z="-0.75" type="right_before_left"/>
    <node id="n12_15" x="2555.36" y="2895.40" z="-1.20" type="right_before_left"/>
    <node id="n12_16" x="2575.54" y="3000.01" z="-0.81" type="right_before_left"/>
    <node id="n12_17" x="2559.75" y="3132.95" z="-1.57" type="right_before_left"/>
    <node id="n12_18" x="2574.95" y="3240.73" z="-1.05" type="right_before_left"/>
    <node id="n12_19" x="2582.76" y="3356.37" z="-0.75" type="right_before_left"/>
    <node id="n12_20" x="2587.32" y="3464.23" z="-0.54" type="right_before_left"/>
    <node id="n12_21" x="2591.05" y="3559.97" z="-0.37" type="right_before_left"/>
    <node id="n12_22" x="2578.87" y="3670.61" z="-0.79" type="right_before_left"/>
    <node id="n12_23" x="2590.65" y="3786.82" z="-0.30" type="right_before_left"/>
    <node id="n12_24" x="2566.95" y="4107.22" z="-0.31" type="priority"/>
    <node id="n12_25" x="2560.97" y="4433.70" z="0.64" type="priority"/>
    <node id="n12_26" x="2565.00" y="4834.02" z="1.38" type="priority"/>
    <node id="n12_27" x="2548.18" y="5232.07" z="2.15" type="priority"/>
    <node id="n12_28" x="2570.00" y="5600.00" z="0.72" type="priority"/>
    <node id="n13_0" x="2680.00" y="0.00" z="3.46" type="priority"/>
    <node id="n13_1" x="2677.99" y="411.59" z="2.43" type="priority"/>
    <node id="n13_2" x="2660.13" y="806.01" z="0.19" type="priority"/>
    <node id="n13_3" x="2662.90" y="1200.46" z="-1.67" type="priority"/>
    <node id="n13_4" x="2671.01" y="1547.62" z="-2.97" type="priority"/>
    <node id="n13_5" x="2689.32" y="1796.19" z="-3.78" type="right_before_left"/>
    <node id="n13_6" x="2675.24" y="1920.06" z="-2.96" type="right_before_left"/>
    <node id="n13_7" x="2663.10" y="2013.35" z="-2.25" type="right_before_left"/>
    <node id="n13_8" x="2688.88" y="2144.74" z="-2.55" type="right_before_left"/>
    <node id="n13_9" x="2701.09" y="2229.31" z="-2.34" type="right_before_left"/>
    <node id="n13_10" x="2685.51" y="2341.76" z="-1.30" type="right_before_left"/>
    <node id="n13_11" x="2688.88" y="2475.23" z="-0.43" type="right_before_left"/>
    <node id="n13_12" x="2663.94" y="2563.18" z="0.15" type="right_before_left"/>
    <node id="n13_13" x="2699.19" y="2673.51" z="1.09" type="right_before_left"/>
    <node id="n13_14" x="2685.82" y="2804.01" z="1.78" type="right_before_left"/>
    <node id="n13_15" x="2670.26" y="2912.47" z="1.96" type="right_before_left"/>
    <node id="n13_16" x="2658.16" y="3002.98" z="1.93" type="right_before_left"/>
    <node id="n13_17" x="2665.34" y="3113.22" z="2.49" type="right_before_left"/>
    <node id="n13_18" x="2667.38" y="3209.11" z="2.77" type="right_before_left"/>
    <node id="n13_19" x="2693.34" y="3325.63" z="4.01" type="right_before_left"/>
    <node id="n13_20" x="2683.22" y="3452.38" z="3.56" type="right_before_left"/>
    <node id="n13_21" x="2695.38" y="3575.27" z="3.84" type="right_before_left"/>
    <node id="n13_22" x="2685.35" y="3655.43" z="3.21" type="right_before_left"/>
    <node id="n13_23" x="2691.48" y="3762.29" z="2.99" type="right_before_left"/>
    <node id="n13_24" x="2698.86" y="4091.57" z="1.05" type="priority"/>
    <node id="n13_25" x="2669.12" y="4437.53" z="-1.15" type="priority"/>
    <node id="n13_26" x="2675.43" y="4862.83" z="-3.02" type="priority"/>
    <node id="n13_27" x="2695.62" y="5260.83" z="-3.87" type="priority"/>
    <node id="n13_28" x="2680.00" y="5600.00" z="-1.91" type="priority"/>
    <node id="n14_0" x="2790.00" y="0.00" z="7.98" type="priority"/>
    <node id="n14_1" x="2800.09" y="388.74" z="6.28" type="priority"/>
    <node id="n14_2" x="2782.13" y="791.39" z="0.76" type="priority"/>
    <node id="n14_3" x="2787.07" y="1216.48" z="-5.01" type="priority"/>
    <node id="n14_4" x="2811.82" y="1531.69" z="-8.44" type="priority"/>
    <node id="n14_5" x="2810.44" y="1818.41" z="-8.52" type="right_before_left"/>
    <node id="n14_6" x="2788.28" y="1918.48" z="-7.21" type="right_before_left"/>
    <node id="n14_7" x="2802.52" y="2006.22" z="-7.04" type="right_before_left"/>
    <node id="n14_8" x="2795.10" y="2151.19" z="-5.35" type="right_before_left"/>
    <node id="n14_9" x="2806.74" y="2258.11" z="-4.25" type="right_before_left"/>
    <node id="n14_10" x="2771.73" y="2359.44" z="-2.33" type="right_before_left"/>
    <node id="n14_11" x="2789.41" y="2478.01" z="-0.84" type="right_before_left"/>
    <node id="n14_12" x="2775.34" y="2572.15" z="0.51" type="right_before_left"/>
    <node id="n14_13" x="2773.31" y="2693.39" z="2.12" type="right_before_left"/>
    <node id="n14_14" x="2799.79" y="2769.37" z="3.53" type="right_before_left"/>
    <node id="n14_15" x="2781.62" y="2884.23" z="4.62" type="right_before_left"/>
    <node id="n14_16" x="2795.96" y="3015.72" z="6.40" type="right_before_left"/>
    <node id="n14_17" x="2770.76" y="3139.84" z="6.51" type="right_before_left"/>
    <node id="n14_18" x="2810.47" y="3227.39" z="8.42" type="right_before_left"/>
    <node id="n14_19" x="2793.26" y="3333.99" z="8.07" type="right_before_left"/>
    <node id="n14_20" x="2794.67" y="3445.53" z="8.10" type="right_before_left"/>
    <node id="n14_21" x="2787.39" y="3570.99" z="7.38" type="right_before_left"/>
    <node id="n14_22" x="2776.20" y="3661.12" z="6.44" type="right_before_left"/>
    <node id="n14_23" x="2801.60" y="3767.90" z="6.33" type="right_before_left"/>
    <node id="n14_24" x="2771.03" y="4118.11" z="1.43" type="priority"/>
    <node id="n14_25" x="2775.02" y="4446.09" z="-2.95" type="priority"/>
    <node id="n14_26" x="2781.79" y="4839.51" z="-6.96" type="priority"/>
    <node id="n14_27" x="2783.51" y="5251.64" z="-7.29" type="priority"/>
    <node id="n14_28" x="2790.00" y="5600.00" z="-4.41" type="priority"/>
    <node id="n15_0" x="2900.00" y="0.00" z="11.94" type="priority"/>
    <node id="n15_1" x="2883.11" y="401.46" z="8.35" type="priority"/>
    <node id="n15_2" x="2880.25" y="781.47" z="1.33" type="priority"/>
    <node id="n15_3" x="2886.90" y="1188.57" z="-6.86" type="priority"/>
    <node id="n15_4" x="2893.03" y="1540.82" z="-11.26" type="priority"/>
    <node id="n15_5" x="2914.82" y="1806.95" z="-12.12" type="right_before_left"/>
    <node id="n15_6" x="2898.82" y="1921.94" z="-10.81" type="right_before_left"/>
    <node id="n15_7" x="2908.18" y="2011.88" z="-10.08" type="right_before_left"/>
    <node id="n15_8" x="2905.10" y="2140.80" z="-8.10" type="right_before_left"/>
    <node id="n15_9" x="2901.51" y="2251.11" z="-6.04" type="right_before_left"/>
    <node id="n15_10" x="2905.84" y="2368.83" z="-3.69" type="right_before_left"/>
    <node id="n15_11" x="2889.62" y="2467.55" z="-1.45" type="right_before_left"/>
    <node id="n15_12" x="2920.98" y="2571.24" z="0.85" type="right_before_left"/>
    <node id="n15_13" x="2917.83" y="2662.17" z="2.93" type="right_before_left"/>
    <node id="n15_14" x="2909.84" y="2779.68" z="5.38" type="right_before_left"/>
    <node id="n15_15" x="2911.01" y="2896.63" z="7.65" type="right_before_left"/>
    <node id="n15_16" x="2901.54" y="2998.94" z="9.10" type="right_before_left"/>
    <node id="n15_17" x="2889.31" y="3136.08" z="10.41" type="right_before_left"/>
    <node id="n15_18" x="2906.31" y="3235.66" z="11.71" type="right_before_left"/>
    <node id="n15_19" x="2883.09" y="3330.90" z="11.33" type="right_before_left"/>
    <node id="n15_20" x="2920.60" y="3436.94" z="12.52" type="right_before_left"/>
    <node id="n15_21" x="2901.66" y="3568.65" z="11.26" type="right_before_left"/>
    <node id="n15_22" x="2900.46" y="3672.39" z="10.23" type="right_before_left"/>
    <node id="n15_23" x="2920.69" y="3792.38" z="9.07" type="right_before_left"/>
    <node id="n15_24" x="2888.43" y="4096.93" z="2.73" type="priority"/>
    <node id="n15_25" x="2896.47" y="4458.09" z="-4.96" type="priority"/>
    <node id="n15_26" x="2907.70" y="4839.48" z="-11.08" type="priority"/>
    <node id="n15_27" x="2908.47" y="5246.97" z="-11.55" type="priority"/>
    <node id="n15_28" x="2900.00" y="5600.00" z="-6.60" type="priority"/>
    <node id="n16_0" x="3010.00" y="0.00" z="15.06" type="priority"/>
    <node id="n16_1" x="2988.67" y="390.84" z="10.86" type="priority"/>
    <node id="n16_2" x="3004.58" y="786.66" z="1.62" type="priority"/>
    <node id="n16_3" x="3017.51" y="1221.66" z="-9.82" type="priority"/>
    <node id="n16_4" x="3028.99" y="1555.70" z="-15.01" type="priority"/>
    <node id="n16_5" x="3025.72" y="1799.63" z="-15.10" type="right_before_left"/>
    <node id="n16_6" x="3013.81" y="1927.32" z="-13.70" type="right_before_left"/>
    <node id="n16_7" x="2990.63" y="2013.94" z="-12.01" type="right_before_left"/>
    <node id="n16_8" x="3004.46" y="2123.01" z="-10.34" type="right_before_left"/>
    <node id="n16_9" x="3006.82" y="2220.52" z="-8.27" type="right_before_left"/>
    <node id="n16_10" x="3017.88" y="2370.10" z="-4.60" type="right_before_left"/>
    <node id="n16_11" x="2998.30" y="2446.17" z="-2.43" type="right_before_left"/>
    <node id="n16_12" x="3002.73" y="2583.04" z="1.33" type="right_before_left"/>
    <node id="n16_13" x="2997.97" y="2691.92" z="4.25" type="right_before_left"/>
    <node id="n16_14" x="2995.60" y="2794.18" z="6.81" type="right_before_left"/>
    <node id="n16_15" x="3019.73" y="2907.65" z="9.76" type="right_before_left"/>
    <node id="n16_16" x="2991.72" y="3030.09" z="11.62" type="right_before_left"/>
    <node id="n16_17" x="3025.31" y="3119.16" z="13.63" type="right_before_left"/>
    <node id="n16_18" x="3025.81" y="3234.44" z="14.86" type="right_before_left"/>
    <node id="n16_19" x="2995.42" y="3335.46" z="14.65" type="right_before_left"/>
    <node id="n16_20" x="3024.11" y="3448.40" z="15.26" type="right_before_left"/>
    <node id="n16_21" x="2989.84" y="3545.29" z="13.88" type="right_before_left"/>
    <node id="n16_22" x="2996.19" y="3673.78" z="12.58" type="right_before_left"/>
    <node id="n16_23" x="3016.33" y="3777.71" z="11.24" type="right_before_left"/>
    <node id="n16_24" x="3005.77" y="4120.36" z="2.89" type="priority"/>
    <node id="n16_25" x="3003.09" y="4457.57" z="-6.24" type="priority"/>
    <node id="n16_26" x="2997.00" y="4850.62" z="-13.53" type="priority"/>
    <node id="n16_27" x="2995.90" y="5232.99" z="-14.04" type="priority"/>
    <node id="n16_28" x="3010.00" y="5600.00" z="-8.32" type="priority"/>
    <node id="n17_0" x="3120.00" y="0.00" z="17.12" type="priority"/>
    <node id="n17_1" x="3112.82" y="383.06" z="12.88" type="priority"/>
    <node id="n17_2" x="3114.77" y="806.73" z="1.21" type="priority"/>
    <node id="n17_3" x="3122.16" y="1213.01" z="-10.84" type="priority"/>
    <node id="n17_4" x="3119.00" y="1531.70" z="-16.37" type="priority"/>
    <node id="n17_5" x="3130.00" y="1795.69" z="-16.92" type="right_before_left"/>
    <node id="n17_6" x="3131.07" y="1930.92" z="-15.56" type="right_before_left"/>
    <node id="n17_7" x="3121.07" y="2009.02" z="-14.21" type="right_before_left"/>
    <node id="n17_8" x="3113.74" y="2129.94" z="-11.65" type="right_before_left"/>
    <node id="n17_9" x="3112.04" y="2222.46" z="-9.34" type="right_before_left"/>
    <node id="n17_10" x="3115.53" y="2356.87" z="-5.55" type="right_before_left"/>
    <node id="n17_11" x="3133.90" y="2471.51" z="-2.04" type="right_before_left"/>
    <node id="n17_12" x="3136.90" y="2583.26" z="1.55" type="right_before_left"/>
    <node id="n17_13" x="3116.10" y="2686.35" z="4.74" type="right_before_left"/>
    <node id="n17_14" x="3100.38" y="2802.94" z="8.04" type="right_before_left"/>
    <node id="n17_15" x="3129.15" y="2889.67" z="10.56" type="right_before_left"/>
    <node id="n17_16" x="3118.78" y="2999.96" z="13.01" type="right_before_left"/>
    <node id="n17_17" x="3132.99" y="3116.77" z="15.26" type="right_before_left"/>
    <node id="n17_18" x="3132.36" y="3248.65" z="16.77" type="right_before_left"/>
    <node id="n17_19" x="3132.22" y="3334.73" z="17.21" type="right_before_left"/>
    <node id="n17_20" x="3113.07" y="3469.62" z="16.79" type="right_before_left"/>
    <node id="n17_21" x="3137.80" y="3546.35" z="16.52" type="right_before_left"/>
    <node id="n17_22" x="3113.94" y="3682.68" z="14.41" type="right_before_left"/>
    <node id="n17_23" x="3131.28" y="3770.46" z="12.91" type="right_before_left"/>
    <node id="n17_24" x="3117.64" y="4120.31" z="3.30" type="priority"/>
    <node id="n17_25" x="3101.97" y="4440.06" z="-6.56" type="priority"/>
    <node id="n17_26" x="3127.23" y="4867.93" z="-16.01" type="priority"/>
    <node id="n17_27" x="3139.66" y="5248.65" z="-16.42" type="priority"/>
    <node id="n17_28" x="3120.00" y="5600.00" z="-9.46" type="priority"/>
    <node id="n18_0" x="3230.00" y="0.00" z="17.98" type="priority"/>
    <node id="n18_1" x="3242.77" y="420.78" z="12.77" type="priority"/>
    <node id="n18_2" x="3222.50" y="788.01" z="1.90" type="priority"/>
    <node id="n18_3" x="3219.42" y="1212.43" z="-11.33" type="priority"/>
    <node id="n18_4" x="3214.14" y="1552.05" z="-17.35" type="priority"/>
    <node id="n18_5" x="3248.91" y="1786.85" z="-17.71" type="right_before_left"/>
    <node id="n18_6" x="3235.67" y="1911.31" z="-16.49" type="right_before_left"/>
    <node id="n18_7" x="3250.52" y="2020.59" z="-14.71" type="right_before_left"/>
    <node id="n18_8" x="3229.60" y="2147.76" z="-11.85" type="right_before_left"/>
    <node id="n18_9" x="3241.10" y="2224.39" z="-9.82" type="right_before_left"/>
    <node id="n18_10" x="3243.37" y="2345.56" z="-6.21" type="right_before_left"/>
    <node id="n18_11" x="3250.62" y="2480.38" z="-1.82" type="right_before_left"/>
    <node id="n18_12" x="3229.70" y="2566.31" z="1.05" type="right_before_left"/>
    <node id="n18_13" x="3217.99" y="2670.15" z="4.46" type="right_before_left"/>
    <node id="n18_14" x="3217.07" y="2775.40" z="7.75" type="right_before_left"/>
    <node id="n18_15" x="3240.13" y="2880.26" z="10.77" type="right_before_left"/>
    <node id="n18_16" x="3234.35" y="3014.31" z="13.99" type="right_before_left"/>
    <node id="n18_17" x="3240.37" y="3122.97" z="15.98" type="right_before_left"/>
    <node id="n18_18" x="3248.80" y="3220.38" z="17.21" type="right_before_left"/>
    <node id="n18_19" x="3212.10" y="3343.63" z="17.88" type="right_before_left"/>
    <node id="n18_20" x="3219.85" y="3471.48" z="17.69" type="right_before_left"/>
    <node id="n18_21" x="3248.56" y="3568.25" z="16.91" type="right_before_left"/>
    <node id="n18_22" x="3244.68" y="3658.75" z="15.64" type="right_before_left"/>
    <node id="n18_23" x="3229.34" y="3774.84" z="13.35" type="right_before_left"/>
    <node id="n18_24" x="3223.19" y="4094.45" z="4.32" type="priority"/>
    <node id="n18_25" x="3229.02" y="4456.78" z="-7.51" type="priority"/>
    <node id="n18_26" x="3209.11" y="4851.73" z="-16.46" type="priority"/>
    <node id="n18_27" x="3213.63" y="5270.62" z="-16.70" type="priority"/>
    <node id="n18_28" x="3230.00" y="5600.00" z="-9.94" type="priority"/>
    <node id="n19_0" x="3340.00" y="0.00" z="17.58" type="priority"/>
    <node id="n19_1" x="3342.28" y="403.92" z="12.83" type="priority"/>
    <node id="n19_2" x="3331.86" y="809.05" z="1.18" type="priority"/>
    <node id="n19_3" x="3349.24" y="1218.04" z="-11.18" type="priority"/>
    <node id="n19_4" x="3343.55" y="1539.87" z="-16.86" type="priority"/>
    <node id="n19_5" x="3345.66" y="1780.21" z="-17.28" type="right_before_left"/>
    <node id="n19_6" x="3350.74" y="1901.49" z="-16.14" type="right_before_left"/>
    <node id="n19_7" x="3349.65" y="2003.81" z="-14.59" type="right_before_left"/>
    <node id="n19_8" x="3344.29" y="2115.44" z="-12.33" type="right_before_left"/>
    <node id="n19_9" x="3319.61" y="2229.61" z="-9.54" type="right_before_left"/>
    <node id="n19_10" x="3355.33" y="2345.10" z="-6.02" type="right_before_left"/>
    <node id="n19_11" x="3341.00" y="2472.77" z="-2.03" type="right_before_left"/>
    <node id="n19_12" x="3361.05" y="2559.40" z="0.79" type="right_before_left"/>
    <node id="n19_13" x="3348.54" y="2692.40" z="5.05" type="right_before_left"/>
    <node id="n19_14" x="3352.93" y="2783.26" z="7.77" type="right_before_left"/>
    <node id="n19_15" x="3338.87" y="2912.49" z="11.35" type="right_before_left"/>
    <node id="n19_16" x="3329.04" y="3009.37" z="13.64" type="right_before_left"/>
    <node id="n19_17" x="3345.87" y="3135.45" z="15.74" type="right_before_left"/>
    <node id="n19_18" x="3328.73" y="3237.28" z="17.06" type="right_before_left"/>
    <node id="n19_19" x="3327.55" y="3324.90" z="17.59" type="right_before_left"/>
    <node id="n19_20" x="3338.99" y="3456.50" z="17.41" type="right_before_left"/>
    <node id="n19_21" x="3346.17" y="3579.72" z="16.32" type="right_before_left"/>
    <node id="n19_22" x="3325.23" y="3671.33" z="15.17" type="right_before_left"/>
    <node id="n19_23" x="3339.12" y="3769.39" z="13.18" type="right_before_left"/>
    <node id="n19_24" x="3358.38" y="4084.33" z="4.49" type="priority"/>
    <node id="n19_25" x="3329.47" y="4429.78" z="-6.56" type="priority"/>
    <node id="n19_26" x="3346.32" y="4856.94" z="-16.16" type="priority"/>
    <node id="n19_27" x="3327.84" y="5268.56" z="-16.49" type="priority"/>
    <node id="n19_28" x="3340.00" y="5600.00" z="-9.71" type="priority"/>
    <node id="n20_0" x="3450.00" y="0.00" z="15.94" type="priority"/>
    <node id="n20_1" x="3455.93" y="386.87" z="11.90" type="priority"/>
    <node id="n20_2" x="3469.43" y="815.55" z="0.85" type="priority"/>
    <node id="n20_3" x="3441.81" y="1216.06" z="-10.25" type="priority"/>
    <node id="n20_4" x="3433.73" y="1543.31" z="-15.65" type="priority"/>
    <node id="n20_5" x="3446.43" y="1820.02" z="-15.54" type="right_before_left"/>
    <node id="n20_6" x="3441.14" y="1904.97" z="-14.84" type="right_before_left"/>
    <node id="n20_7" x="3437.12" y="2034.05" z="-12.99" type="right_before_left"/>
    <node id="n20_8" x="3436.07" y="2145.30" z="-10.74" type="right_before_left"/>
    <node id="n20_9" x="3443.00" y="2242.20" z="-8.33" type="right_before_left"/>
    <node id="n20_10" x="3466.57" y="2339.73" z="-5.54" type="right_before_left"/>
    <node id="n20_11" x="3451.26" y="2465.98" z="-2.04" type="right_before_left"/>
    <node id="n20_12" x="3453.42" y="2565.92" z="0.91" type="right_before_left"/>
    <node id="n20_13" x="3456.42" y="2671.84" z="3.98" type="right_before_left"/>
    <node id="n20_14" x="3434.82" y="2768.39" z="6.82" type="right_before_left"/>
    <node id="n20_15" x="3454.65" y="2903.26" z="10.02" type="right_before_left"/>
    <node id="n20_16" x="3463.18" y="2994.90" z="11.82" type="right_before_left"/>
    <node id="n20_17" x="3457.61" y="3117.95" z="13.95" type="right_before_left"/>
    <node id="n20_18" x="3451.10" y="3244.58" z="15.41" type="right_before_left"/>
    <node id="n20_19" x="3450.84" y="3337.17" z="15.87" type="right_before_left"/>
    <node id="n20_20" x="3456.41" y="3434.50" z="15.73" type="right_before_left"/>
    <node id="n20_21" x="3466.40" y="3560.77" z="14.72" type="right_before_left"/>
    <node id="n20_22" x="3429.87" y="3669.18" z="14.02" type="right_before_left"/>
    <node id="n20_23" x="3469.60" y="3801.07" z="11.01" type="right_before_left"/>
    <node id="n20_24" x="3446.76" y="4089.68" z="3.98" type="priority"/>
    <node id="n20_25" x="3469.20" y="4440.51" z="-6.06" type="priority"/>
    <node id="n20_26" x="3428.79" y="4838.87" z="-14.86" type="priority"/>
    <node id="n20_27" x="3448.71" y="5257.64" z="-15.00" type="priority"/>
    <node id="n20_28" x="3450.00" y="5600.00" z="-8.81" type="priority"/>
    <node id="n21_0" x="3560.00" y="0.00" z="13.18" type="priority"/>
    <node id="n21_1" x="3540.94" y="392.71" z="10.23" type="priority"/>
    <node id="n21_2" x="3570.02" y="793.15" z="1.24" type="priority"/>
    <node id="n21_3" x="3545.73" y="1209.29" z="-8.52" type="priority"/>
    <node id="n21_4" x="3557.21" y="1558.58" z="-12.87" type="priority"/>
    <node id="n21_5" x="3559.31" y="1813.75" z="-12.85" type="right_before_left"/>
    <node id="n21_6" x="3560.53" y="1930.90" z="-11.87" type="right_before_left"/>
    <node id="n21_7" x="3573.78" y="2029.75" z="-10.30" type="right_before_left"/>
    <node id="n21_8" x="3559.57" y="2134.82" z="-8.93" type="right_before_left"/>
    <node id="n21_9" x="3554.57" y="2221.36" z="-7.34" type="right_before_left"/>
    <node id="n21_10" x="3576.92" y="2363.53" z="-3.97" type="right_before_left"/>
    <node id="n21_11" x="3571.75" y="2475.80" z="-1.41" type="right_before_left"/>
    <node id="n21_12" x="3562.24" y="2591.76" z="1.38" type="right_before_left"/>
    <node id="n21_13" x="3558.82" y="2701.15" z="4.02" type="right_before_left"/>
    <node id="n21_14" x="3541.55" y="2784.65" z="6.14" type="right_before_left"/>
    <node id="n21_15" x="3563.13" y="2914.01" z="8.48" type="right_before_left"/>
    <node id="n21_16" x="3560.91" y="3022.77" z="10.36" type="right_before_left"/>
    <node id="n21_17" x="3554.45" y="3127.79" z="11.90" type="right_before_left"/>
    <node id="n21_18" x="3573.05" y="3234.41" z="12.32" type="right_before_left"/>
    <node id="n21_19" x="3538.92" y="3346.91" z="13.76" type="right_before_left"/>
    <node id="n21_20" x="3538.01" y="3441.33" z="13.72" type="right_before_left"/>
    <node id="n21_21" x="3543.05" y="3571.59" z="12.81" type="right_before_left"/>
    <node id="n21_22" x="3545.41" y="3679.64" z="11.55" type="right_before_left"/>
    <node id="n21_23" x="3541.18" y="3767.11" z="10.32" type="right_before_left"/>
    <node id="n21_24" x="3568.58" y="4118.68" z="2.54" type="priority"/>
    <node id="n21_25" x="3541.15" y="4455.03" z="-5.69" type="priority"/>
    <node id="n21_26" x="3555.49" y="4855.36" z="-12.27" type="priority"/>
    <node id="n21_27" x="3541.40" y="5228.74" z="-13.13" type="priority"/>
    <node id="n21_28" x="3560.00" y="5600.00" z="-7.28" type="priority"/>
    <node id="n22_0" x="3670.00" y="0.00" z="9.50" type="priority"/>
    <node id="n22_1" x="3651.46" y="417.21" z="7.26" type="priority"/>
    <node id="n22_2" x="3669.58" y="804.95" z="0.71" type="priority"/>
    <node id="n22_3" x="3653.87" y="1208.18" z="-6.30" type="priority"/>
    <node id="n22_4" x="3687.65" y="1536.71" z="-8.48" type="priority"/>
    <node id="n22_5" x="3682.35" y="1815.33" z="-8.79" type="right_before_left"/>
    <node id="n22_6" x="3691.66" y="1912.89" z="-7.95" type="right_before_left"/>
    <node id="n22_7" x="3676.38" y="2013.17" z="-7.64" type="right_before_left"/>
    <node id="n22_8" x="3682.36" y="2121.66" z="-6.28" type="right_before_left"/>
    <node id="n22_9" x="3675.44" y="2245.57" z="-4.76" type="right_before_left"/>
    <node id="n22_10" x="3691.53" y="2362.64" z="-2.74" type="right_before_left"/>
    <node id="n22_11" x="3652.22" y="2445.79" z="-1.67" type="right_before_left"/>
    <node id="n22_12" x="3663.72" y="2565.44" z="0.55" type="right_before_left"/>
    <node id="n22_13" x="3679.54" y="2669.43" z="2.26" type="right_before_left"/>
    <node id="n22_14" x="3672.59" y="2787.89" z="4.26" type="right_before_left"/>
    <node id="n22_15" x="3661.43" y="2906.27" z="6.25" type="right_before_left"/>
    <node id="n22_16" x="3667.10" y="3031.10" z="7.65" type="right_before_left"/>
    <node id="n22_17" x="3653.69" y="3137.55" z="9.08" type="right_before_left"/>
    <node id="n22_18" x="3676.03" y="3228.20" z="8.91" type="right_before_left"/>
    <node id="n22_19" x="3651.43" y="3346.46" z="10.15" type="right_before_left"/>
    <node id="n22_20" x="3683.35" y="3443.39" z="8.94" type="right_before_left"/>
    <node id="n22_21" x="3679.35" y="3561.39" z="8.63" type="right_before_left"/>
    <node id="n22_22" x="3651.97" y="3685.81" z="8.56" type="right_before_left"/>
    <node id="n22_23" x="3661.72" y="3779.13" z="7.23" type="right_before_left"/>
    <node id="n22_24" x="3681.51" y="4116.54" z="1.82" type="priority"/>
    <node id="n22_25" x="3685.57" y="4444.17" z="-3.53" type="priority"/>
    <node id="n22_26" x="3685.28" y="4834.72" z="-8.09" type="priority"/>
    <node id="n22_27" x="3672.27" y="5247.03" z="-8.91" type="priority"/>
    <node id="n22_28" x="3670.00" y="5600.00" z="-5.25" type="priority"/>
    <node id="n23_0" x="3780.00" y="0.00" z="5.15" type="priority"/>
    <node id="n23_1" x="3796.11" y="409.78" z="3.24" type="priority"/>
    <node id="n23_2" x="3787.00" y="813.68" z="0.28" type="priority"/>
    <node id="n23_3" x="3773.30" y="1197.54" z="-3.31" type="priority"/>
    <node id="n23_4" x="3762.53" y="1543.43" z="-5.65" type="priority"/>
    <node id="n23_5" x="3766.78" y="1810.18" z="-5.55" type="right_before_left"/>
    <node id="n23_6" x="3763.69" y="1928.26" z="-5.26" type="right_before_left"/>
    <node id="n23_7" x="3784.41" y="2017.63" z="-4.07" type="right_before_left"/>
    <node id="n23_8" x="3763.25" y="2127.65" z="-4.01" type="right_before_left"/>
    <node id="n23_9" x="3782.81" y="2224.34" z="-2.75" type="right_before_left"/>
    <node id="n23_10" x="3800.97" y="2343.88" z="-1.48" type="right_before_left"/>
    <node id="n23_11" x="3777.12" y="2450.55" z="-0.82" type="right_before_left"/>
    <node id="n23_12" x="3774.42" y="2560.16" z="0.25" type="right_before_left"/>
    <node id="n23_13" x="3795.58" y="2661.15" z="1.04" type="right_before_left"/>
    <node id="n23_14" x="3774.05" y="2794.29" z="2.50" type="right_before_left"/>
    <node id="n23_15" x="3779.10" y="2892.27" z="3.20" type="right_before_left"/>
    <node id="n23_16" x="3779.30" y="2990.75" z="3.88" type="right_before_left"/>
    <node id="n23_17" x="3771.52" y="3117.15" z="4.86" type="right_before_left"/>
    <node id="n23_18" x="3791.73" y="3226.93" z="4.47" type="right_before_left"/>
    <node id="n23_19" x="3776.27" y="3346.78" z="5.29" type="right_before_left"/>
    <node id="n23_20" x="3770.17" y="3452.21" z="5.51" type="right_before_left"/>
    <node id="n23_21" x="3766.57" y="3565.15" z="5.37" type="right_before_left"/>
    <node id="n23_22" x="3781.72" y="3676.78" z="4.32" type="right_before_left"/>
    <node id="n23_23" x="3796.49" y="3792.99" z="3.21" type="right_before_left"/>
    <node id="n23_24" x="3801.49" y="4088.26" z="1.07" type="priority"/>
    <node id="n23_25" x="3799.97" y="4447.57" z="-1.73" type="priority"/>
    <node id="n23_26" x="3774.13" y="4848.02" z="-4.94" type="priority"/>
    <node id="n23_27" x="3798.54" y="5269.99" z="-4.07" type="priority"/>
    <node id="n23_28" x="3780.00" y="5600.00" z="-2.84" type="priority"/>
    <node id="n24_0" x="4100.00" y="0.00" z="-8.37" type="traffic_light" tlType="static"/>
    <node id="n24_1" x="4113.42" y="391.26" z="-6.63" type="traffic_light" tlType="static"/>
    <node id="n24_2" x="4083.23" y="786.96" z="-0.83" type="traffic_light" tlType="static"/>
    <node id="n24_3" x="4107.58" y="1208.90" z="5.42" type="traffic_light" tlType="static"/>
    <node id="n24_4" x="4080.89" y="1528.16" z="7.28" type="traffic_light" tlType="static"/>
    <node id="n24_5" x="4121.78" y="1792.87" z="9.02" type="priority"/>
    <node id="n24_6" x="4079.84" y="1908.48" z="6.96" type="priority"/>
    <node id="n24_7" x="4082.30" y="2033.86" z="6.16" type="priority"/>
    <node id="n24_8" x="4101.29" y="2134.94" z="5.70" type="priority"/>
    <node id="n24_9" x="4118.79" y="2223.49" z="4.97" type="priority"/>
    <node id="n24_10" x="4087.47" y="2362.62" z="2.48" type="priority"/>
    <node id="n24_11" x="4104.72" y="2457.29" z="1.23" type="priority"/>
    <node id="n24_12" x="4093.67" y="2575.26" z="-0.61" type="priority"/>
    <node id="n24_13" x="4119.57" y="2699.74" z="-2.75" type="priority"/>
    <node id="n24_14" x="4118.37" y="2811.05" z="-4.45" type="priority"/>
    <node id="n24_15" x="4083.79" y="2879.24" z="-4.62" type="priority"/>
    <node id="n24_16" x="4114.48" y="2998.87" z="-6.77" type="priority"/>
    <node id="n24_17" x="4100.96" y="3118.61" z="-7.43" type="priority"/>
    <node id="n24_18" x="4120.84" y="3227.48" z="-8.79" type="priority"/>
    <node id="n24_19" x="4083.93" y="3326.98" z="-7.70" type="priority"/>
    <node id="n24_20" x="4117.76" y="3463.90" z="-8.93" type="priority"/>
    <node id="n24_21" x="4084.15" y="3580.39" z="-7.22" type="priority"/>
    <node id="n24_22" x="4094.36" y="3680.00" z="-6.91" type="priority"/>
    <node id="n24_23" x="4102.84" y="3795.75" z="-6.07" type="priority"/>
    <node id="n24_24" x="4099.54" y="4079.30" z="-2.23" type="traffic_light" tlType="static"/>
    <node id="n24_25" x="4102.54" y="4465.46" z="3.66" type="traffic_light" tlType="static"/>
    <node id="n24_26" x="4096.07" y="4864.36" z="7.62" type="traffic_light" tlType="static"/>
    <node id="n24_27" x="4097.65" y="5243.80" z="7.85" type="traffic_light" tlType="static"/>
    <node id="n24_28" x="4100.00" y="5600.00" z="4.62" type="traffic_light" tlType="static"/>
    <node id="n25_0" x="4450.00" y="0.00" z="-17.48" type="traffic_light" tlType="static"/>
    <node id="n25_1" x="4443.80" y="388.06" z="-13.07" type="traffic_light" tlType="static"/>
    <node id="n25_2" x="4450.03" y="820.21" z="-0.81" type="traffic_light" tlType="static"/>
    <node id="n25_3" x="4453.99" y="1211.78" z="11.04" type="traffic_light" tlType="static"/>
    <node id="n25_4" x="4435.89" y="1544.26" z="16.69" type="traffic_light" tlType="static"/>
    <node id="n25_5" x="4453.53" y="1794.89" z="17.18" type="priority"/>
    <node id="n25_6" x="4428.38" y="1926.20" z="15.59" type="priority"/>
    <node id="n25_7" x="4433.68" y="2026.99" z="14.01" type="priority"/>
    <node id="n25_8" x="4471.15" y="2120.74" z="12.30" type="priority"/>
    <node id="n25_9" x="4439.87" y="2232.58" z="9.26" type="priority"/>
    <node id="n25_10" x="4451.85" y="2371.12" z="5.25" type="priority"/>
    <node id="n25_11" x="4434.37" y="2448.78" z="2.76" type="priority"/>
    <node id="n25_12" x="4467.43" y="2560.18" z="-0.83" type="priority"/>
    <node id="n25_13" x="4457.35" y="2689.75" z="-4.98" type="priority"/>
    <node id="n25_14" x="4428.02" y="2769.21" z="-7.26" type="priority"/>
    <node id="n25_15" x="4461.40" y="2918.41" z="-11.50" type="priority"/>
    <node id="n25_16" x="4458.57" y="3008.55" z="-13.54" type="priority"/>
    <node id="n25_17" x="4432.44" y="3121.19" z="-15.32" type="priority"/>
    <node id="n25_18" x="4432.83" y="3222.27" z="-16.55" type="priority"/>
    <node id="n25_19" x="4429.55" y="3340.66" z="-17.20" type="priority"/>
    <node id="n25_20" x="4448.56" y="3440.52" z="-17.35" type="priority"/>
    <node id="n25_21" x="4437.74" y="3540.91" z="-16.57" type="priority"/>
    <node id="n25_22" x="4429.22" y="3653.58" z="-15.06" type="priority"/>
    <node id="n25_23" x="4471.23" y="3759.46" z="-13.46" type="priority"/>
    <node id="n25_24" x="4459.52" y="4098.06" z="-4.11" type="traffic_light" tlType="static"/>
    <node id="n25_25" x="4453.85" y="4441.41" z="6.86" type="traffic_light" tlType="static"/>
    <node id="n25_26" x="4471.16" y="4863.54" z="16.39" type="traffic_light" tlType="static"/>
    <node id="n25_27" x="4445.80" y="5246.98" z="16.50" type="traffic_light" tlType="static"/>
    <node id="n25_28" x="4450.00" y="5600.00" z="9.66" type="traffic_light" tlType="static"/>
    <node id="n26_0" x="4850.00" y="0.00" z="-13.47" type="traffic_light" tlType="static"/>
    <node id="n26_1" x="4868.39" y="384.88" z="-9.76" type="traffic_light" tlType="static"/>
    <node id="n26_2" x="4866.46" y="805.24" z="-0.96" type="traffic_light" tlType="static"/>
    <node id="n26_3" x="4852.95" y="1201.45" z="8.24" type="traffic_light" tlType="static"/>
    <node id="n26_4" x="4854.00" y="1531.99" z="12.79" type="traffic_light" tlType="static"/>
    <node id="n26_5" x="4838.96" y="1793.56" z="13.53" type="priority"/>
    <node id="n26_6" x="4837.74" y="1891.77" z="12.86" type="priority"/>
    <node id="n26_7" x="4859.36" y="2016.54" z="10.84" type="priority"/>
    <node id="n26_8" x="4860.61" y="2125.25" z="9.08" type="priority"/>
    <node id="n26_9" x="4869.43" y="2228.75" z="6.95" type="priority"/>
    <node id="n26_10" x="4850.54" y="2346.61" z="4.62" type="priority"/>
    <node id="n26_11" x="4862.81" y="2443.76" z="2.21" type="priority"/>
    <node id="n26_12" x="4852.02" y="2567.96" z="-0.82" type="priority"/>
    <node id="n26_13" x="4855.47" y="2668.24" z="-3.26" type="priority"/>
    <node id="n26_14" x="4851.88" y="2811.34" z="-6.59" type="priority"/>
    <node id="n26_15" x="4832.53" y="2920.75" z="-9.18" type="priority"/>
    <node id="n26_16" x="4870.54" y="3007.72" z="-9.90" type="priority"/>
    <node id="n26_17" x="4831.57" y="3119.85" z="-12.39" type="priority"/>
    <node id="n26_18" x="4870.37" y="3208.05" z="-12.22" type="priority"/>
    <node id="n26_19" x="4861.12" y="3352.31" z="-13.13" type="priority"/>
    <node id="n26_20" x="4833.09" y="3454.53" z="-13.82" type="priority"/>
    <node id="n26_21" x="4834.53" y="3542.39" z="-13.28" type="priority"/>
    <node id="n26_22" x="4850.94" y="3661.11" z="-11.65" type="priority"/>
    <node id="n26_23" x="4857.00" y="3781.18" z="-9.75" type="priority"/>
    <node id="n26_24" x="4838.09" y="4118.48" z="-2.72" type="traffic_light" tlType="static"/>
    <node id="n26_25" x="4828.27" y="4463.29" z="6.04" type="traffic_light" tlType="static"/>
    <node id="n26_26" x="4840.41" y="4867.56" z="12.78" type="traffic_light" tlType="static"/>
    <node id="n26_27" x="4854.72" y="5248.18" z="12.61" type="traffic_light" tlType="static"/>
    <node id="n26_28" x="4850.00" y="5600.00" z="7.45" type="traffic_light" tlType="static"/>
    <node id="n27_0" x="5250.00" y="0.00" z="2.17" type="traffic_light" tlType="static"/>
    <node id="n27_1" x="5237.51" y="415.69" z="1.17" type="traffic_light" tlType="static"/>
    <node id="n27_2" x="5265.74" y="820.28" z="0.13" type="traffic_light" tlType="static"/>
    <node id="n27_3" x="5253.94" y="1218.69" z="-1.50" type="traffic_light" tlType="static"/>
    <node id="n27_4" x="5267.37" y="1557.33" z="-2.83" type="traffic_light" tlType="static"/>
    <node id="n27_5" x="5242.90" y="1804.56" z="-1.82" type="priority"/>
    <node id="n27_6" x="5243.10" y="1923.80" z="-1.70" type="priority"/>
    <node id="n27_7" x="5252.33" y="2036.14" z="-1.82" type="priority"/>
    <node id="n27_8" x="5267.24" y="2141.20" z="-1.95" type="priority"/>
    <node id="n27_9" x="5236.94" y="2232.75" z="-0.85" type="priority"/>
    <node id="n27_10" x="5231.76" y="2342.75" z="-0.48" type="priority"/>
    <node id="n27_11" x="5234.93" y="2451.19" z="-0.24" type="priority"/>
    <node id="n27_12" x="5262.93" y="2553.26" z="0.09" type="priority"/>
    <node id="n27_13" x="5268.38" y="2698.56" z="0.89" type="priority"/>
    <node id="n27_14" x="5261.94" y="2778.48" z="1.17" type="priority"/>
    <node id="n27_15" x="5240.78" y="2898.13" z="1.11" type="priority"/>
    <node id="n27_16" x="5255.23" y="3028.74" z="1.90" type="priority"/>
    <node id="n27_17" x="5228.90" y="3101.79" z="1.09" type="priority"/>
    <node id="n27_18" x="5264.18" y="3208.99" z="2.64" type="priority"/>
    <node id="n27_19" x="5267.32" y="3326.20" z="2.90" type="priority"/>
    <node id="n27_20" x="5270.96" y="3448.72" z="3.05" type="priority"/>
    <node id="n27_21" x="5254.66" y="3574.30" z="2.22" type="priority"/>
    <node id="n27_22" x="5264.22" y="3666.25" z="2.40" type="priority"/>
    <node id="n27_23" x="5248.25" y="3792.70" z="1.51" type="priority"/>
    <node id="n27_24" x="5239.28" y="4091.40" z="0.42" type="traffic_light" tlType="static"/>
    <node id="n27_25" x="5266.32" y="4466.81" z="-1.25" type="traffic_light" tlType="static"/>
    <node id="n27_26" x="5264.41" y="4843.13" z="-2.55" type="traffic_light" tlType="static"/>
    <node id="n27_27" x="5243.08" y="5232.59" z="-1.79" type="traffic_light" tlType="static"/>
    <node id="n27_28" x="5250.00" y="5600.00" z="-1.20" type="traffic_light" tlType="static"/>
    <node id="n28_0" x="5600.00" y="0.00" z="14.81" type="priority"/>
    <node id="n28_1" x="5600.00" y="400.00" z="10.90" type="traffic_light" tlType="static"/>
    <node id="n28_2" x="5600.00" y="800.00" z="1.24" type="traffic_light" tlType="static"/>
    <node id="n28_3" x="5600.00" y="1200.00" z="-9.08" type="traffic_light" tlType="static"/>
    <node id="n28_4" x="5600.00" y="1550.00" z="-14.31" type="traffic_light" tlType="static"/>
    <node id="n28_5" x="5600.00" y="1800.00" z="-14.51" type="priority"/>
    <node id="n28_6" x="5600.00" y="1910.00" z="-13.59" type="priority"/>
    <node id="n28_7" x="5600.00" y="2020.00" z="-12.11" type="priority"/>
    <node id="n28_8" x="5600.00" y="2130.00" z="-10.13" type="priority"/>
    <node id="n28_9" x="5600.00" y="2240.00" z="-7.72" type="priority"/>
    <node id="n28_10" x="5600.00" y="2350.00" z="-4.99" type="priority"/>
    <node id="n28_11" x="5600.00" y="2460.00" z="-2.06" type="priority"/>
    <node id="n28_12" x="5600.00" y="2570.00" z="0.96" type="priority"/>
    <node id="n28_13" x="5600.00" y="2680.00" z="3.94" type="priority"/>
    <node id="n28_14" x="5600.00" y="2790.00" z="6.76" type="priority"/>
    <node id="n28_15" x="5600.00" y="2900.00" z="9.30" type="priority"/>
    <node id="n28_16" x="5600.00" y="3010.00" z="11.45" type="priority"/>
    <node id="n28_17" x="5600.00" y="3120.00" z="13.12" type="priority"/>
    <node id="n28_18" x="5600.00" y="3230.00" z="14.24" type="priority"/>
    <node id="n28_19" x="5600.00" y="3340.00" z="14.77" type="priority"/>
    <node id="n28_20" x="5600.00" y="3450.00" z="14.69" type="priority"/>
    <node id="n28_21" x="5600.00" y="3560.00" z="13.99" type="priority"/>
    <node id="n28_22" x="5600.00" y="3670.00" z="12.71" type="priority"/>
    <node id="n28_23" x="5600.00" y="3780.00" z="10.90" type="priority"/>
    <node id="n28_24" x="5600.00" y="4100.00" z="3.41" type="traffic_light" tlType="static"/>
    <node id="n28_25" x="5600.00" y="4450.00" z="-6.02" type="traffic_light" tlType="static"/>
    <node id="n28_26" x="5600.00" y="4850.00" z="-13.59" type="traffic_light" tlType="static"/>
    <node id="n28_27" x="5600.00" y="5250.00" z="-13.99" type="traffic_light" tlType="static"/>
    <node id="n28_28" x="5600.00" y="5600.00" z="-8.19" type="priority"/>
</nodes>
