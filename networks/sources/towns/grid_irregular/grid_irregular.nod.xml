<?xml version="1.0" encoding="UTF-8"?>
<nodes>
    <node id="n0_0" x="0.00" y="0.00" z="0.00" type="priority"/>
    <node id="n0_1" x="0.00" y="411.54" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n0_2" x="0.00" y="748.48" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n0_3" x="0.00" y="1076.22" z="0.00" type="priority"/>
    <node id="n0_4" x="0.00" y="1294.02" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n0_5" x="0.00" y="1477.62" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n0_6" x="0.00" y="1784.43" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n0_7" x="0.00" y="1978.72" z="0.00" type="priority"/>
    <node id="n0_8" x="0.00" y="2204.37" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n0_9" x="0.00" y="2442.44" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n0_10" x="0.00" y="2629.66" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n0_11" x="0.00" y="2921.00" z="0.00" type="priority"/>
    <node id="n0_12" x="0.00" y="3206.73" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n0_13" x="0.00" y="3588.91" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n0_14" x="0.00" y="3893.50" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n0_15" x="0.00" y="4227.17" z="0.00" type="priority"/>
    <node id="n0_16" x="0.00" y="4527.12" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n0_17" x="0.00" y="4866.10" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n0_18" x="0.00" y="5000.00" z="0.00" type="priority"/>
    <node id="n1_0" x="288.57" y="0.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n1_1" x="286.54" y="424.14" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n1_2" x="301.88" y="719.89" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n1_3" x="249.44" y="1066.20" z="0.00" type="priority"/>
    <node id="n1_4" x="270.49" y="1318.84" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n1_5" x="303.82" y="1485.73" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n1_6" x="293.23" y="1797.33" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n1_7" x="260.20" y="1973.93" z="0.00" type="priority"/>
    <node id="n1_8" x="261.55" y="2236.85" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n1_9" x="253.28" y="2467.94" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n1_10" x="254.54" y="2644.61" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n1_11" x="275.53" y="2913.37" z="0.00" type="priority"/>
    <node id="n1_12" x="315.96" y="3168.22" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n1_13" x="253.43" y="3622.11" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n1_14" x="289.29" y="3860.78" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n1_15" x="327.54" y="4262.91" z="0.00" type="priority"/>
    <node id="n1_16" x="257.57" y="4520.97" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n1_17" x="259.38" y="4851.11" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n1_18" x="288.57" y="5000.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n2_0" x="602.92" y="0.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n2_1" x="612.63" y="384.62" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n2_2" x="618.66" y="712.59" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n2_3" x="576.61" y="1101.47" z="0.00" type="priority"/>
    <node id="n2_4" x="594.96" y="1287.52" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n2_5" x="610.59" y="1475.76" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n2_6" x="593.68" y="1746.87" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n2_7" x="621.02" y="2016.12" z="0.00" type="priority"/>
    <node id="n2_8" x="641.02" y="2217.46" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n2_9" x="591.42" y="2431.49" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n2_10" x="618.13" y="2643.56" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n2_11" x="572.02" y="2899.80" z="0.00" type="priority"/>
    <node id="n2_12" x="591.98" y="3207.64" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n2_13" x="627.73" y="3588.91" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n2_14" x="565.17" y="3919.31" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n2_15" x="597.33" y="4228.69" z="0.00" type="priority"/>
    <node id="n2_16" x="580.69" y="4521.30" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n2_17" x="593.98" y="4887.86" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n2_18" x="602.92" y="5000.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n3_0" x="1004.73" y="0.00" z="0.00" type="priority"/>
    <node id="n3_1" x="972.94" y="415.54" z="0.00" type="priority"/>
    <node id="n3_2" x="978.97" y="764.15" z="0.00" type="priority"/>
    <node id="n3_3" x="967.67" y="1058.34" z="0.00" type="right_before_left"/>
    <node id="n3_4" x="992.26" y="1304.97" z="0.00" type="priority"/>
    <node id="n3_5" x="968.89" y="1474.36" z="0.00" type="priority"/>
    <node id="n3_6" x="981.43" y="1766.98" z="0.00" type="priority"/>
    <node id="n3_7" x="1002.83" y="2015.42" z="0.00" type="right_before_left"/>
    <node id="n3_8" x="1003.21" y="2240.84" z="0.00" type="priority"/>
    <node id="n3_9" x="978.13" y="2476.38" z="0.00" type="priority"/>
    <node id="n3_10" x="993.86" y="2604.80" z="0.00" type="priority"/>
    <node id="n3_11" x="1024.61" y="2953.96" z="0.00" type="right_before_left"/>
    <node id="n3_12" x="965.26" y="3188.19" z="0.00" type="priority"/>
    <node id="n3_13" x="1026.38" y="3576.25" z="0.00" type="priority"/>
    <node id="n3_14" x="984.05" y="3854.19" z="0.00" type="priority"/>
    <node id="n3_15" x="967.93" y="4236.70" z="0.00" type="right_before_left"/>
    <node id="n3_16" x="1043.43" y="4567.00" z="0.00" type="priority"/>
    <node id="n3_17" x="1005.01" y="4828.02" z="0.00" type="priority"/>
    <node id="n3_18" x="1004.73" y="5000.00" z="0.00" type="priority"/>
    <node id="n4_0" x="1296.48" y="0.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n4_1" x="1282.28" y="434.53" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n4_2" x="1323.04" y="759.64" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n4_3" x="1274.84" y="1078.40" z="0.00" type="priority"/>
    <node id="n4_4" x="1294.67" y="1304.18" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n4_5" x="1277.50" y="1513.35" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n4_6" x="1328.03" y="1757.40" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n4_7" x="1279.79" y="2008.57" z="0.00" type="priority"/>
    <node id="n4_8" x="1278.75" y="2239.88" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n4_9" x="1297.70" y="2458.11" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n4_10" x="1312.86" y="2606.78" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n4_11" x="1279.28" y="2901.40" z="0.00" type="priority"/>
    <node id="n4_12" x="1311.15" y="3222.26" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n4_13" x="1267.02" y="3619.83" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n4_14" x="1290.11" y="3872.80" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n4_15" x="1291.31" y="4265.53" z="0.00" type="priority"/>
    <node id="n4_16" x="1301.28" y="4537.10" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n4_17" x="1330.08" y="4903.06" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n4_18" x="1296.48" y="5000.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n5_0" x="1598.36" y="0.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n5_1" x="1619.20" y="404.95" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n5_2" x="1605.44" y="780.56" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n5_3" x="1621.50" y="1082.63" z="0.00" type="priority"/>
    <node id="n5_4" x="1586.16" y="1283.49" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n5_5" x="1617.23" y="1482.68" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n5_6" x="1559.73" y="1801.24" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n5_7" x="1630.67" y="2002.54" z="0.00" type="priority"/>
    <node id="n5_8" x="1630.16" y="2237.21" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n5_9" x="1601.16" y="2465.57" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n5_10" x="1588.72" y="2597.52" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n5_11" x="1586.62" y="2905.97" z="0.00" type="priority"/>
    <node id="n5_12" x="1633.09" y="3221.86" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n5_13" x="1601.69" y="3598.68" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n5_14" x="1568.34" y="3896.24" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n5_15" x="1614.41" y="4218.70" z="0.00" type="priority"/>
    <node id="n5_16" x="1578.03" y="4519.67" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n5_17" x="1584.25" y="4880.93" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n5_18" x="1598.36" y="5000.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n6_0" x="1919.34" y="0.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n6_1" x="1890.68" y="378.78" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n6_2" x="1904.34" y="764.14" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n6_3" x="1940.11" y="1088.97" z="0.00" type="priority"/>
    <node id="n6_4" x="1954.11" y="1283.27" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n6_5" x="1881.72" y="1476.64" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n6_6" x="1914.83" y="1758.78" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n6_7" x="1932.73" y="1966.02" z="0.00" type="priority"/>
    <node id="n6_8" x="1898.40" y="2190.57" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n6_9" x="1954.84" y="2403.06" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n6_10" x="1908.16" y="2612.03" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n6_11" x="1895.44" y="2915.60" z="0.00" type="priority"/>
    <node id="n6_12" x="1896.97" y="3240.24" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n6_13" x="1919.42" y="3604.76" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n6_14" x="1892.32" y="3890.67" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n6_15" x="1927.86" y="4254.60" z="0.00" type="priority"/>
    <node id="n6_16" x="1899.33" y="4523.89" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n6_17" x="1947.72" y="4892.64" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n6_18" x="1919.34" y="5000.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n7_0" x="2143.66" y="0.00" z="0.00" type="priority"/>
    <node id="n7_1" x="2121.86" y="414.58" z="0.00" type="priority"/>
    <node id="n7_2" x="2164.56" y="740.11" z="0.00" type="priority"/>
    <node id="n7_3" x="2157.53" y="1089.28" z="0.00" type="right_before_left"/>
    <node id="n7_4" x="2181.45" y="1298.33" z="0.00" type="priority"/>
    <node id="n7_5" x="2158.12" y="1465.64" z="0.00" type="priority"/>
    <node id="n7_6" x="2162.24" y="1770.21" z="0.00" type="priority"/>
    <node id="n7_7" x="2143.65" y="1967.59" z="0.00" type="right_before_left"/>
    <node id="n7_8" x="2128.23" y="2175.24" z="0.00" type="priority"/>
    <node id="n7_9" x="2121.71" y="2445.98" z="0.00" type="priority"/>
    <node id="n7_10" x="2123.80" y="2593.33" z="0.00" type="priority"/>
    <node id="n7_11" x="2167.94" y="2903.85" z="0.00" type="right_before_left"/>
    <node id="n7_12" x="2178.55" y="3214.63" z="0.00" type="priority"/>
    <node id="n7_13" x="2134.78" y="3618.76" z="0.00" type="priority"/>
    <node id="n7_14" x="2175.43" y="3879.18" z="0.00" type="priority"/>
    <node id="n7_15" x="2113.72" y="4238.45" z="0.00" type="right_before_left"/>
    <node id="n7_16" x="2171.07" y="4535.80" z="0.00" type="priority"/>
    <node id="n7_17" x="2166.40" y="4859.10" z="0.00" type="priority"/>
    <node id="n7_18" x="2143.66" y="5000.00" z="0.00" type="priority"/>
    <node id="n8_0" x="2446.51" y="0.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n8_1" x="2455.94" y="392.60" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n8_2" x="2439.07" y="738.86" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n8_3" x="2437.29" y="1068.18" z="0.00" type="priority"/>
    <node id="n8_4" x="2471.09" y="1267.60" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n8_5" x="2422.92" y="1457.99" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n8_6" x="2484.20" y="1786.25" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n8_7" x="2410.75" y="2005.55" z="0.00" type="priority"/>
    <node id="n8_8" x="2476.40" y="2230.06" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n8_9" x="2435.22" y="2461.21" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n8_10" x="2430.95" y="2600.64" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n8_11" x="2475.74" y="2947.64" z="0.00" type="priority"/>
    <node id="n8_12" x="2423.41" y="3237.11" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n8_13" x="2408.48" y="3573.58" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n8_14" x="2407.55" y="3867.18" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n8_15" x="2419.57" y="4244.44" z="0.00" type="priority"/>
    <node id="n8_16" x="2430.24" y="4502.32" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n8_17" x="2421.24" y="4851.06" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n8_18" x="2446.51" y="5000.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n9_0" x="2777.69" y="0.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n9_1" x="2806.66" y="420.09" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n9_2" x="2745.87" y="763.28" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n9_3" x="2780.59" y="1072.09" z="0.00" type="priority"/>
    <node id="n9_4" x="2779.89" y="1306.14" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n9_5" x="2801.74" y="1478.04" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n9_6" x="2788.53" y="1781.81" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n9_7" x="2788.41" y="1969.80" z="0.00" type="priority"/>
    <node id="n9_8" x="2770.88" y="2205.70" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n9_9" x="2794.89" y="2424.72" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n9_10" x="2811.67" y="2628.98" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n9_11" x="2806.13" y="2936.23" z="0.00" type="priority"/>
    <node id="n9_12" x="2814.19" y="3221.32" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n9_13" x="2771.83" y="3581.38" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n9_14" x="2786.30" y="3913.81" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n9_15" x="2804.81" y="4197.52" z="0.00" type="priority"/>
    <node id="n9_16" x="2742.68" y="4495.77" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n9_17" x="2744.43" y="4830.62" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n9_18" x="2777.69" y="5000.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n10_0" x="3148.00" y="0.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n10_1" x="3108.67" y="391.50" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n10_2" x="3117.05" y="763.30" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n10_3" x="3157.27" y="1113.47" z="0.00" type="priority"/>
    <node id="n10_4" x="3184.84" y="1313.75" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n10_5" x="3183.97" y="1439.86" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n10_6" x="3126.24" y="1818.52" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n10_7" x="3146.04" y="1955.25" z="0.00" type="priority"/>
    <node id="n10_8" x="3168.54" y="2198.25" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n10_9" x="3151.45" y="2427.71" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n10_10" x="3127.34" y="2596.63" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n10_11" x="3156.55" y="2957.22" z="0.00" type="priority"/>
    <node id="n10_12" x="3186.94" y="3227.95" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n10_13" x="3182.67" y="3577.89" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n10_14" x="3131.85" y="3927.38" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n10_15" x="3156.01" y="4240.70" z="0.00" type="priority"/>
    <node id="n10_16" x="3109.00" y="4505.40" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n10_17" x="3146.59" y="4884.58" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n10_18" x="3148.00" y="5000.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n11_0" x="3350.59" y="0.00" z="0.00" type="priority"/>
    <node id="n11_1" x="3376.65" y="432.13" z="0.00" type="priority"/>
    <node id="n11_2" x="3337.77" y="739.01" z="0.00" type="priority"/>
    <node id="n11_3" x="3379.58" y="1115.38" z="0.00" type="right_before_left"/>
    <node id="n11_4" x="3349.39" y="1269.60" z="0.00" type="priority"/>
    <node id="n11_5" x="3360.54" y="1480.49" z="0.00" type="priority"/>
    <node id="n11_6" x="3339.52" y="1762.87" z="0.00" type="priority"/>
    <node id="n11_7" x="3341.42" y="1987.71" z="0.00" type="right_before_left"/>
    <node id="n11_8" x="3320.74" y="2207.65" z="0.00" type="priority"/>
    <node id="n11_9" x="3386.77" y="2462.03" z="0.00" type="priority"/>
    <node id="n11_10" x="3330.76" y="2623.14" z="0.00" type="priority"/>
    <node id="n11_11" x="3318.78" y="2939.97" z="0.00" type="right_before_left"/>
    <node id="n11_12" x="3361.14" y="3180.55" z="0.00" type="priority"/>
    <node id="n11_13" x="3354.44" y="3596.58" z="0.00" type="priority"/>
    <node id="n11_14" x="3356.76" y="3883.77" z="0.00" type="priority"/>
    <node id="n11_15" x="3335.38" y="4215.56" z="0.00" type="right_before_left"/>
    <node id="n11_16" x="3390.39" y="4513.55" z="0.00" type="priority"/>
    <node id="n11_17" x="3350.79" y="4862.90" z="0.00" type="priority"/>
    <node id="n11_18" x="3350.59" y="5000.00" z="0.00" type="priority"/>
    <node id="n12_0" x="3603.41" y="0.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n12_1" x="3577.25" y="403.52" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n12_2" x="3579.80" y="734.27" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n12_3" x="3592.78" y="1064.21" z="0.00" type="priority"/>
    <node id="n12_4" x="3638.44" y="1277.77" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n12_5" x="3590.00" y="1490.22" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n12_6" x="3595.19" y="1785.69" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n12_7" x="3615.21" y="1944.61" z="0.00" type="priority"/>
    <node id="n12_8" x="3617.13" y="2172.46" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n12_9" x="3583.42" y="2467.22" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n12_10" x="3642.57" y="2643.56" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n12_11" x="3577.13" y="2916.06" z="0.00" type="priority"/>
    <node id="n12_12" x="3586.02" y="3234.02" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n12_13" x="3582.06" y="3564.61" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n12_14" x="3614.45" y="3904.48" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n12_15" x="3610.59" y="4225.48" z="0.00" type="priority"/>
    <node id="n12_16" x="3640.13" y="4523.79" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n12_17" x="3638.37" y="4857.44" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n12_18" x="3603.41" y="5000.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n13_0" x="3805.17" y="0.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n13_1" x="3802.40" y="400.29" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n13_2" x="3822.38" y="768.60" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n13_3" x="3784.30" y="1078.30" z="0.00" type="priority"/>
    <node id="n13_4" x="3823.29" y="1294.14" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n13_5" x="3818.16" y="1486.91" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n13_6" x="3822.31" y="1772.85" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n13_7" x="3789.69" y="1940.69" z="0.00" type="priority"/>
    <node id="n13_8" x="3836.39" y="2227.56" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n13_9" x="3796.39" y="2479.81" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n13_10" x="3837.36" y="2601.78" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n13_11" x="3832.10" y="2914.67" z="0.00" type="priority"/>
    <node id="n13_12" x="3790.31" y="3187.46" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n13_13" x="3798.27" y="3553.06" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n13_14" x="3769.20" y="3862.85" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n13_15" x="3789.75" y="4199.85" z="0.00" type="priority"/>
    <node id="n13_16" x="3774.91" y="4553.67" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n13_17" x="3795.54" y="4865.33" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n13_18" x="3805.17" y="5000.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n14_0" x="4179.48" y="0.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n14_1" x="4187.58" y="446.18" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n14_2" x="4151.17" y="726.73" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n14_3" x="4208.31" y="1108.99" z="0.00" type="priority"/>
    <node id="n14_4" x="4214.03" y="1296.29" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n14_5" x="4168.85" y="1452.71" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n14_6" x="4212.33" y="1805.66" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n14_7" x="4183.61" y="2002.03" z="0.00" type="priority"/>
    <node id="n14_8" x="4160.34" y="2207.07" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n14_9" x="4212.00" y="2411.12" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n14_10" x="4188.87" y="2604.49" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n14_11" x="4206.50" y="2948.14" z="0.00" type="priority"/>
    <node id="n14_12" x="4191.01" y="3201.61" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n14_13" x="4141.20" y="3588.44" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n14_14" x="4168.22" y="3885.51" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n14_15" x="4145.70" y="4260.79" z="0.00" type="priority"/>
    <node id="n14_16" x="4181.24" y="4532.05" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n14_17" x="4206.87" y="4897.81" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n14_18" x="4179.48" y="5000.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n15_0" x="4525.91" y="0.00" z="0.00" type="priority"/>
    <node id="n15_1" x="4529.88" y="415.06" z="0.00" type="priority"/>
    <node id="n15_2" x="4553.67" y="738.29" z="0.00" type="priority"/>
    <node id="n15_3" x="4557.94" y="1038.17" z="0.00" type="right_before_left"/>
    <node id="n15_4" x="4549.60" y="1296.24" z="0.00" type="priority"/>
    <node id="n15_5" x="4535.70" y="1516.85" z="0.00" type="priority"/>
    <node id="n15_6" x="4503.50" y="1777.02" z="0.00" type="priority"/>
    <node id="n15_7" x="4549.88" y="1998.46" z="0.00" type="right_before_left"/>
    <node id="n15_8" x="4527.84" y="2226.53" z="0.00" type="priority"/>
    <node id="n15_9" x="4540.09" y="2471.97" z="0.00" type="priority"/>
    <node id="n15_10" x="4537.92" y="2618.72" z="0.00" type="priority"/>
    <node id="n15_11" x="4508.85" y="2887.57" z="0.00" type="right_before_left"/>
    <node id="n15_12" x="4495.77" y="3170.13" z="0.00" type="priority"/>
    <node id="n15_13" x="4563.96" y="3560.17" z="0.00" type="priority"/>
    <node id="n15_14" x="4534.13" y="3864.23" z="0.00" type="priority"/>
    <node id="n15_15" x="4563.20" y="4229.79" z="0.00" type="right_before_left"/>
    <node id="n15_16" x="4500.07" y="4553.25" z="0.00" type="priority"/>
    <node id="n15_17" x="4554.72" y="4904.34" z="0.00" type="priority"/>
    <node id="n15_18" x="4525.91" y="5000.00" z="0.00" type="priority"/>
    <node id="n16_0" x="4715.96" y="0.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n16_1" x="4693.83" y="403.75" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n16_2" x="4728.82" y="731.08" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n16_3" x="4721.50" y="1092.31" z="0.00" type="priority"/>
    <node id="n16_4" x="4736.08" y="1319.93" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n16_5" x="4736.03" y="1460.45" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n16_6" x="4736.40" y="1779.12" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n16_7" x="4689.51" y="1940.38" z="0.00" type="priority"/>
    <node id="n16_8" x="4725.74" y="2193.01" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n16_9" x="4683.48" y="2441.64" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n16_10" x="4709.15" y="2615.68" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n16_11" x="4721.26" y="2924.10" z="0.00" type="priority"/>
    <node id="n16_12" x="4718.34" y="3245.71" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n16_13" x="4748.34" y="3572.81" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n16_14" x="4745.72" y="3878.71" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n16_15" x="4750.92" y="4191.78" z="0.00" type="priority"/>
    <node id="n16_16" x="4701.40" y="4561.67" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n16_17" x="4728.87" y="4882.62" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n16_18" x="4715.96" y="5000.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n17_0" x="5131.68" y="0.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n17_1" x="5108.04" y="381.28" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n17_2" x="5168.46" y="713.76" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n17_3" x="5105.72" y="1070.68" z="0.00" type="priority"/>
    <node id="n17_4" x="5157.22" y="1308.36" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n17_5" x="5171.56" y="1499.96" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n17_6" x="5126.67" y="1817.34" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n17_7" x="5117.02" y="1942.84" z="0.00" type="priority"/>
    <node id="n17_8" x="5168.44" y="2234.87" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n17_9" x="5144.51" y="2440.84" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n17_10" x="5107.99" y="2607.20" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n17_11" x="5097.08" y="2888.52" z="0.00" type="priority"/>
    <node id="n17_12" x="5130.01" y="3238.43" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n17_13" x="5166.26" y="3590.06" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n17_14" x="5145.57" y="3890.93" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n17_15" x="5153.78" y="4243.67" z="0.00" type="priority"/>
    <node id="n17_16" x="5170.47" y="4554.77" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n17_17" x="5145.92" y="4873.33" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n17_18" x="5131.68" y="5000.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n18_0" x="5400.00" y="0.00" z="0.00" type="priority"/>
    <node id="n18_1" x="5400.00" y="411.54" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n18_2" x="5400.00" y="748.48" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n18_3" x="5400.00" y="1076.22" z="0.00" type="priority"/>
    <node id="n18_4" x="5400.00" y="1294.02" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n18_5" x="5400.00" y="1477.62" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n18_6" x="5400.00" y="1784.43" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n18_7" x="5400.00" y="1978.72" z="0.00" type="priority"/>
    <node id="n18_8" x="5400.00" y="2204.37" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n18_9" x="5400.00" y="2442.44" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n18_10" x="5400.00" y="2629.66" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n18_11" x="5400.00" y="2921.00" z="0.00" type="priority"/>
    <node id="n18_12" x="5400.00" y="3206.73" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n18_13" x="5400.00" y="3588.91" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n18_14" x="5400.00" y="3893.50" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n18_15" x="5400.00" y="4227.17" z="0.00" type="priority"/>
    <node id="n18_16" x="5400.00" y="4527.12" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n18_17" x="5400.00" y="4866.10" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n18_18" x="5400.00" y="5000.00" z="0.00" type="priority"/>
</nodes>
