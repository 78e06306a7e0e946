<?xml version="1.0" encoding="UTF-8"?>
<nodes>
    <node id="n0_0" x="0.00" y="0.00" z="0.00" type="priority"/>
    <node id="n0_1" x="0.00" y="270.00" z="0.00" type="priority_stop"/>
    <node id="n0_2" x="0.00" y="540.00" z="0.00" type="priority_stop"/>
    <node id="n0_3" x="0.00" y="810.00" z="0.00" type="priority_stop"/>
    <node id="n0_4" x="0.00" y="1080.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_5" x="0.00" y="1350.00" z="0.00" type="priority"/>
    <node id="n0_6" x="0.00" y="1620.00" z="0.00" type="priority_stop"/>
    <node id="n0_7" x="0.00" y="1890.00" z="0.00" type="priority"/>
    <node id="n0_8" x="0.00" y="2160.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_9" x="0.00" y="2430.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n0_10" x="0.00" y="2700.00" z="0.00" type="priority_stop"/>
    <node id="n0_11" x="0.00" y="2970.00" z="0.00" type="priority_stop"/>
    <node id="n0_12" x="0.00" y="3240.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_13" x="0.00" y="3510.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_14" x="0.00" y="3780.00" z="0.00" type="priority_stop"/>
    <node id="n0_15" x="0.00" y="4050.00" z="0.00" type="priority_stop"/>
    <node id="n0_16" x="0.00" y="4320.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n0_17" x="0.00" y="4590.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n0_18" x="0.00" y="4860.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n0_19" x="0.00" y="5130.00" z="0.00" type="priority_stop"/>
    <node id="n0_20" x="0.00" y="5400.00" z="0.00" type="priority"/>
    <node id="n1_0" x="270.00" y="0.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n1_1" x="266.43" y="261.92" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n1_2" x="259.98" y="552.42" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n1_3" x="272.34" y="815.70" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n1_4" x="271.59" y="1076.51" z="0.00" type="priority_stop"/>
    <node id="n1_5" x="276.95" y="1352.29" z="0.00" type="priority_stop"/>
    <node id="n1_6" x="278.44" y="1624.85" z="0.00" type="priority"/>
    <node id="n1_7" x="280.18" y="1888.18" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n1_8" x="259.65" y="2149.50" z="0.00" type="priority"/>
    <node id="n1_9" x="276.70" y="2420.03" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n1_10" x="274.64" y="2703.62" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n1_11" x="256.78" y="2978.53" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n1_12" x="255.99" y="3251.01" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n1_13" x="280.23" y="3501.48" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n1_14" x="276.79" y="3786.97" z="0.00" type="priority"/>
    <node id="n1_15" x="258.75" y="4055.10" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n1_16" x="258.71" y="4332.40" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n1_17" x="275.67" y="4604.40" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n1_18" x="256.61" y="4854.53" z="0.00" type="priority"/>
    <node id="n1_19" x="273.60" y="5133.25" z="0.00" type="priority"/>
    <node id="n1_20" x="270.00" y="5400.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n2_0" x="540.00" y="0.00" z="0.00" type="priority_stop"/>
    <node id="n2_1" x="530.46" y="281.63" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n2_2" x="550.40" y="534.04" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n2_3" x="529.38" y="815.03" z="0.00" type="priority_stop"/>
    <node id="n2_4" x="537.22" y="1084.90" z="0.00" type="priority_stop"/>
    <node id="n2_5" x="539.80" y="1346.84" z="0.00" type="priority"/>
    <node id="n2_6" x="525.65" y="1609.05" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n2_7" x="538.75" y="1896.85" z="0.00" type="priority"/>
    <node id="n2_8" x="537.77" y="2167.33" z="0.00" type="priority"/>
    <node id="n2_9" x="541.19" y="2441.41" z="0.00" type="priority"/>
    <node id="n2_10" x="544.65" y="2694.66" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n2_11" x="529.16" y="2956.97" z="0.00" type="priority_stop"/>
    <node id="n2_12" x="526.19" y="3250.87" z="0.00" type="priority"/>
    <node id="n2_13" x="551.24" y="3517.54" z="0.00" type="priority_stop"/>
    <node id="n2_14" x="528.28" y="3784.82" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n2_15" x="528.83" y="4061.67" z="0.00" type="priority"/>
    <node id="n2_16" x="544.66" y="4327.49" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n2_17" x="543.27" y="4587.55" z="0.00" type="priority_stop"/>
    <node id="n2_18" x="550.45" y="4873.85" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n2_19" x="532.25" y="5128.12" z="0.00" type="priority_stop"/>
    <node id="n2_20" x="540.00" y="5400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n3_0" x="810.00" y="0.00" z="0.00" type="priority"/>
    <node id="n3_1" x="817.00" y="275.40" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n3_2" x="807.32" y="538.50" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n3_3" x="824.03" y="803.28" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n3_4" x="801.35" y="1085.58" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n3_5" x="803.31" y="1361.92" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n3_6" x="804.77" y="1632.74" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n3_7" x="806.39" y="1901.55" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n3_8" x="817.53" y="2166.96" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n3_9" x="801.43" y="2419.93" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n3_10" x="795.93" y="2690.42" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n3_11" x="815.00" y="2956.93" z="0.00" type="priority"/>
    <node id="n3_12" x="802.12" y="3242.01" z="0.00" type="priority_stop"/>
    <node id="n3_13" x="799.65" y="3504.87" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n3_14" x="801.85" y="3785.28" z="0.00" type="priority_stop"/>
    <node id="n3_15" x="798.56" y="4064.93" z="0.00" type="priority_stop"/>
    <node id="n3_16" x="812.96" y="4326.39" z="0.00" type="priority"/>
    <node id="n3_17" x="811.58" y="4589.93" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n3_18" x="824.12" y="4871.81" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n3_19" x="819.66" y="5115.90" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n3_20" x="810.00" y="5400.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n4_0" x="1080.00" y="0.00" z="0.00" type="priority"/>
    <node id="n4_1" x="1082.69" y="283.25" z="0.00" type="priority"/>
    <node id="n4_2" x="1084.15" y="540.39" z="0.00" type="priority"/>
    <node id="n4_3" x="1084.49" y="800.31" z="0.00" type="priority_stop"/>
    <node id="n4_4" x="1086.83" y="1088.51" z="0.00" type="priority"/>
    <node id="n4_5" x="1067.15" y="1350.29" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n4_6" x="1082.86" y="1615.56" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n4_7" x="1085.45" y="1902.66" z="0.00" type="priority"/>
    <node id="n4_8" x="1092.19" y="2154.23" z="0.00" type="priority_stop"/>
    <node id="n4_9" x="1069.55" y="2440.62" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n4_10" x="1083.36" y="2709.89" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n4_11" x="1091.07" y="2963.38" z="0.00" type="priority_stop"/>
    <node id="n4_12" x="1082.62" y="3234.10" z="0.00" type="priority"/>
    <node id="n4_13" x="1088.92" y="3515.75" z="0.00" type="priority"/>
    <node id="n4_14" x="1072.17" y="3780.00" z="0.00" type="priority"/>
    <node id="n4_15" x="1082.82" y="4041.99" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n4_16" x="1070.47" y="4319.23" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n4_17" x="1067.16" y="4589.85" z="0.00" type="priority_stop"/>
    <node id="n4_18" x="1093.20" y="4869.78" z="0.00" type="priority"/>
    <node id="n4_19" x="1066.63" y="5139.77" z="0.00" type="priority_stop"/>
    <node id="n4_20" x="1080.00" y="5400.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n5_0" x="1350.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n5_1" x="1356.49" y="276.25" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n5_2" x="1335.80" y="547.80" z="0.00" type="priority_stop"/>
    <node id="n5_3" x="1340.86" y="819.09" z="0.00" type="priority"/>
    <node id="n5_4" x="1344.67" y="1076.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n5_5" x="1340.17" y="1361.03" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n5_6" x="1341.65" y="1631.18" z="0.00" type="priority"/>
    <node id="n5_7" x="1350.41" y="1879.45" z="0.00" type="priority"/>
    <node id="n5_8" x="1354.65" y="2160.93" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n5_9" x="1335.81" y="2439.71" z="0.00" type="priority"/>
    <node id="n5_10" x="1343.13" y="2685.72" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n5_11" x="1357.99" y="2976.81" z="0.00" type="priority_stop"/>
    <node id="n5_12" x="1346.57" y="3230.59" z="0.00" type="priority_stop"/>
    <node id="n5_13" x="1350.81" y="3512.59" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n5_14" x="1355.68" y="3779.69" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n5_15" x="1352.04" y="4056.62" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n5_16" x="1340.69" y="4310.42" z="0.00" type="priority"/>
    <node id="n5_17" x="1349.53" y="4597.62" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n5_18" x="1359.08" y="4870.60" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n5_19" x="1348.17" y="5136.41" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n5_20" x="1350.00" y="5400.00" z="0.00" type="priority"/>
    <node id="n6_0" x="1620.00" y="0.00" z="0.00" type="priority"/>
    <node id="n6_1" x="1608.18" y="266.66" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n6_2" x="1607.00" y="550.06" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_3" x="1634.99" y="815.09" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_4" x="1627.57" y="1076.17" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n6_5" x="1628.85" y="1337.55" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_6" x="1616.12" y="1615.52" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_7" x="1630.92" y="1880.19" z="0.00" type="priority"/>
    <node id="n6_8" x="1609.77" y="2147.68" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_9" x="1630.29" y="2424.46" z="0.00" type="priority"/>
    <node id="n6_10" x="1632.09" y="2694.39" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_11" x="1630.10" y="2960.85" z="0.00" type="priority"/>
    <node id="n6_12" x="1632.07" y="3254.21" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n6_13" x="1631.35" y="3515.76" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_14" x="1631.89" y="3792.43" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n6_15" x="1633.91" y="4043.26" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n6_16" x="1630.50" y="4328.39" z="0.00" type="priority"/>
    <node id="n6_17" x="1615.38" y="4580.05" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n6_18" x="1631.99" y="4859.17" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n6_19" x="1620.90" y="5141.60" z="0.00" type="priority_stop"/>
    <node id="n6_20" x="1620.00" y="5400.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n7_0" x="1890.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n7_1" x="1889.52" y="262.57" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n7_2" x="1895.58" y="540.97" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n7_3" x="1883.17" y="815.76" z="0.00" type="priority_stop"/>
    <node id="n7_4" x="1902.12" y="1072.38" z="0.00" type="priority_stop"/>
    <node id="n7_5" x="1899.38" y="1357.61" z="0.00" type="priority_stop"/>
    <node id="n7_6" x="1890.67" y="1610.80" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n7_7" x="1894.95" y="1883.44" z="0.00" type="priority_stop"/>
    <node id="n7_8" x="1882.52" y="2170.60" z="0.00" type="priority_stop"/>
    <node id="n7_9" x="1883.12" y="2417.77" z="0.00" type="priority_stop"/>
    <node id="n7_10" x="1900.36" y="2714.85" z="0.00" type="priority_stop"/>
    <node id="n7_11" x="1884.16" y="2967.15" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n7_12" x="1891.34" y="3247.59" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n7_13" x="1875.37" y="3514.44" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n7_14" x="1882.01" y="3792.87" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n7_15" x="1887.44" y="4063.33" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n7_16" x="1888.50" y="4324.65" z="0.00" type="priority_stop"/>
    <node id="n7_17" x="1876.14" y="4581.08" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n7_18" x="1883.89" y="4856.08" z="0.00" type="priority_stop"/>
    <node id="n7_19" x="1880.19" y="5127.63" z="0.00" type="priority_stop"/>
    <node id="n7_20" x="1890.00" y="5400.00" z="0.00" type="priority_stop"/>
    <node id="n8_0" x="2160.00" y="0.00" z="0.00" type="priority"/>
    <node id="n8_1" x="2147.64" y="271.99" z="0.00" type="priority"/>
    <node id="n8_2" x="2173.89" y="550.72" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n8_3" x="2163.66" y="824.45" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n8_4" x="2166.86" y="1084.03" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n8_5" x="2158.72" y="1337.47" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n8_6" x="2171.80" y="1631.89" z="0.00" type="priority_stop"/>
    <node id="n8_7" x="2169.15" y="1895.67" z="0.00" type="priority"/>
    <node id="n8_8" x="2169.38" y="2173.76" z="0.00" type="priority_stop"/>
    <node id="n8_9" x="2174.16" y="2438.09" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n8_10" x="2145.49" y="2713.42" z="0.00" type="priority_stop"/>
    <node id="n8_11" x="2162.03" y="2968.56" z="0.00" type="priority_stop"/>
    <node id="n8_12" x="2157.93" y="3233.11" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n8_13" x="2146.02" y="3513.55" z="0.00" type="priority_stop"/>
    <node id="n8_14" x="2163.53" y="3767.59" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n8_15" x="2172.69" y="4062.10" z="0.00" type="priority"/>
    <node id="n8_16" x="2170.94" y="4321.12" z="0.00" type="priority"/>
    <node id="n8_17" x="2156.55" y="4589.11" z="0.00" type="priority"/>
    <node id="n8_18" x="2156.12" y="4873.67" z="0.00" type="priority"/>
    <node id="n8_19" x="2172.58" y="5141.96" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n8_20" x="2160.00" y="5400.00" z="0.00" type="priority_stop"/>
    <node id="n9_0" x="2430.00" y="0.00" z="0.00" type="priority"/>
    <node id="n9_1" x="2430.59" y="270.33" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n9_2" x="2435.61" y="533.68" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n9_3" x="2420.52" y="824.55" z="0.00" type="priority_stop"/>
    <node id="n9_4" x="2423.09" y="1073.10" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n9_5" x="2429.77" y="1337.65" z="0.00" type="priority"/>
    <node id="n9_6" x="2430.71" y="1609.81" z="0.00" type="priority_stop"/>
    <node id="n9_7" x="2439.87" y="1877.46" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n9_8" x="2439.06" y="2153.06" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n9_9" x="2438.64" y="2439.02" z="0.00" type="priority"/>
    <node id="n9_10" x="2443.66" y="2690.24" z="0.00" type="priority"/>
    <node id="n9_11" x="2444.54" y="2959.44" z="0.00" type="priority"/>
    <node id="n9_12" x="2425.54" y="3225.22" z="0.00" type="priority"/>
    <node id="n9_13" x="2429.82" y="3497.46" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n9_14" x="2431.67" y="3792.99" z="0.00" type="priority"/>
    <node id="n9_15" x="2438.45" y="4054.43" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n9_16" x="2417.72" y="4334.59" z="0.00" type="priority"/>
    <node id="n9_17" x="2425.94" y="4603.48" z="0.00" type="priority_stop"/>
    <node id="n9_18" x="2419.37" y="4853.97" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n9_19" x="2443.43" y="5137.41" z="0.00" type="priority"/>
    <node id="n9_20" x="2430.00" y="5400.00" z="0.00" type="priority"/>
    <node id="n10_0" x="2700.00" y="0.00" z="0.00" type="priority_stop"/>
    <node id="n10_1" x="2690.59" y="268.73" z="0.00" type="priority"/>
    <node id="n10_2" x="2701.27" y="532.56" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n10_3" x="2691.56" y="797.52" z="0.00" type="priority_stop"/>
    <node id="n10_4" x="2700.28" y="1077.48" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n10_5" x="2695.50" y="1349.39" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n10_6" x="2695.40" y="1616.59" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n10_7" x="2707.91" y="1879.45" z="0.00" type="priority_stop"/>
    <node id="n10_8" x="2687.86" y="2158.41" z="0.00" type="priority_stop"/>
    <node id="n10_9" x="2693.69" y="2429.25" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n10_10" x="2710.79" y="2713.39" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n10_11" x="2709.50" y="2982.62" z="0.00" type="priority"/>
    <node id="n10_12" x="2691.92" y="3235.39" z="0.00" type="priority"/>
    <node id="n10_13" x="2688.35" y="3503.69" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n10_14" x="2692.82" y="3772.19" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n10_15" x="2695.00" y="4063.21" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n10_16" x="2700.46" y="4331.99" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n10_17" x="2700.82" y="4597.47" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n10_18" x="2705.10" y="4862.78" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n10_19" x="2712.73" y="5132.82" z="0.00" type="priority_stop"/>
    <node id="n10_20" x="2700.00" y="5400.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n11_0" x="2970.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n11_1" x="2970.11" y="261.88" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n11_2" x="2957.97" y="537.87" z="0.00" type="priority"/>
    <node id="n11_3" x="2967.19" y="798.92" z="0.00" type="priority_stop"/>
    <node id="n11_4" x="2983.57" y="1065.53" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n11_5" x="2968.24" y="1342.40" z="0.00" type="priority_stop"/>
    <node id="n11_6" x="2967.25" y="1630.10" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n11_7" x="2983.91" y="1886.96" z="0.00" type="priority_stop"/>
    <node id="n11_8" x="2976.36" y="2171.77" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n11_9" x="2963.71" y="2426.90" z="0.00" type="priority"/>
    <node id="n11_10" x="2968.00" y="2710.11" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n11_11" x="2964.10" y="2981.90" z="0.00" type="priority"/>
    <node id="n11_12" x="2960.56" y="3245.43" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n11_13" x="2973.93" y="3496.02" z="0.00" type="priority"/>
    <node id="n11_14" x="2964.82" y="3790.07" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n11_15" x="2967.06" y="4036.72" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n11_16" x="2969.10" y="4321.23" z="0.00" type="priority"/>
    <node id="n11_17" x="2969.08" y="4587.63" z="0.00" type="priority_stop"/>
    <node id="n11_18" x="2983.14" y="4865.12" z="0.00" type="priority_stop"/>
    <node id="n11_19" x="2968.32" y="5128.41" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n11_20" x="2970.00" y="5400.00" z="0.00" type="priority_stop"/>
    <node id="n12_0" x="3240.00" y="0.00" z="0.00" type="priority"/>
    <node id="n12_1" x="3248.09" y="262.15" z="0.00" type="priority"/>
    <node id="n12_2" x="3239.46" y="547.81" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_3" x="3227.71" y="799.44" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_4" x="3226.52" y="1085.09" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_5" x="3249.00" y="1354.85" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n12_6" x="3243.60" y="1605.95" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n12_7" x="3235.92" y="1888.87" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_8" x="3235.10" y="2152.51" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_9" x="3236.14" y="2421.82" z="0.00" type="priority_stop"/>
    <node id="n12_10" x="3227.10" y="2702.13" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_11" x="3225.73" y="2968.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_12" x="3237.05" y="3249.31" z="0.00" type="priority_stop"/>
    <node id="n12_13" x="3246.19" y="3508.75" z="0.00" type="priority_stop"/>
    <node id="n12_14" x="3225.18" y="3786.35" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n12_15" x="3246.71" y="4054.14" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_16" x="3254.72" y="4319.76" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n12_17" x="3236.88" y="4591.03" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n12_18" x="3228.14" y="4863.80" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_19" x="3228.96" y="5135.09" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n12_20" x="3240.00" y="5400.00" z="0.00" type="priority"/>
    <node id="n13_0" x="3510.00" y="0.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n13_1" x="3513.36" y="275.54" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n13_2" x="3500.54" y="546.37" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n13_3" x="3523.29" y="824.57" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n13_4" x="3517.96" y="1069.72" z="0.00" type="priority"/>
    <node id="n13_5" x="3518.23" y="1340.32" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n13_6" x="3524.39" y="1605.97" z="0.00" type="priority"/>
    <node id="n13_7" x="3495.50" y="1887.06" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n13_8" x="3497.34" y="2173.57" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n13_9" x="3522.91" y="2422.79" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n13_10" x="3521.09" y="2695.50" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n13_11" x="3519.54" y="2958.74" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n13_12" x="3523.22" y="3238.36" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n13_13" x="3502.08" y="3508.35" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n13_14" x="3495.04" y="3766.12" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n13_15" x="3509.24" y="4052.89" z="0.00" type="priority_stop"/>
    <node id="n13_16" x="3524.90" y="4320.64" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n13_17" x="3505.08" y="4582.84" z="0.00" type="priority_stop"/>
    <node id="n13_18" x="3495.63" y="4872.49" z="0.00" type="priority"/>
    <node id="n13_19" x="3515.98" y="5122.93" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n13_20" x="3510.00" y="5400.00" z="0.00" type="priority"/>
    <node id="n14_0" x="3780.00" y="0.00" z="0.00" type="priority_stop"/>
    <node id="n14_1" x="3787.69" y="275.71" z="0.00" type="priority_stop"/>
    <node id="n14_2" x="3784.18" y="538.56" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n14_3" x="3791.11" y="822.78" z="0.00" type="priority"/>
    <node id="n14_4" x="3787.75" y="1070.57" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n14_5" x="3778.42" y="1354.32" z="0.00" type="priority"/>
    <node id="n14_6" x="3793.55" y="1620.15" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n14_7" x="3779.46" y="1877.04" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n14_8" x="3766.93" y="2153.06" z="0.00" type="priority_stop"/>
    <node id="n14_9" x="3785.29" y="2421.44" z="0.00" type="priority_stop"/>
    <node id="n14_10" x="3787.65" y="2704.29" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n14_11" x="3773.61" y="2970.66" z="0.00" type="priority"/>
    <node id="n14_12" x="3790.03" y="3225.94" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n14_13" x="3783.80" y="3517.56" z="0.00" type="priority_stop"/>
    <node id="n14_14" x="3794.00" y="3774.97" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n14_15" x="3784.12" y="4059.18" z="0.00" type="priority_stop"/>
    <node id="n14_16" x="3774.09" y="4328.26" z="0.00" type="priority"/>
    <node id="n14_17" x="3787.49" y="4603.55" z="0.00" type="priority"/>
    <node id="n14_18" x="3777.43" y="4848.28" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n14_19" x="3780.50" y="5135.34" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n14_20" x="3780.00" y="5400.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n15_0" x="4050.00" y="0.00" z="0.00" type="priority"/>
    <node id="n15_1" x="4062.42" y="277.69" z="0.00" type="priority_stop"/>
    <node id="n15_2" x="4051.41" y="550.67" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n15_3" x="4060.52" y="813.36" z="0.00" type="priority"/>
    <node id="n15_4" x="4043.15" y="1065.29" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n15_5" x="4052.59" y="1335.40" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n15_6" x="4045.53" y="1634.69" z="0.00" type="priority"/>
    <node id="n15_7" x="4042.75" y="1895.67" z="0.00" type="priority_stop"/>
    <node id="n15_8" x="4057.04" y="2154.71" z="0.00" type="priority_stop"/>
    <node id="n15_9" x="4053.05" y="2441.57" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n15_10" x="4056.74" y="2695.05" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n15_11" x="4064.84" y="2975.12" z="0.00" type="priority"/>
    <node id="n15_12" x="4042.21" y="3249.24" z="0.00" type="priority_stop"/>
    <node id="n15_13" x="4058.51" y="3521.32" z="0.00" type="priority_stop"/>
    <node id="n15_14" x="4060.09" y="3788.90" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n15_15" x="4046.73" y="4057.68" z="0.00" type="priority"/>
    <node id="n15_16" x="4057.94" y="4329.67" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n15_17" x="4041.45" y="4604.59" z="0.00" type="priority"/>
    <node id="n15_18" x="4052.27" y="4872.26" z="0.00" type="priority"/>
    <node id="n15_19" x="4050.51" y="5138.42" z="0.00" type="priority"/>
    <node id="n15_20" x="4050.00" y="5400.00" z="0.00" type="priority_stop"/>
    <node id="n16_0" x="4320.00" y="0.00" z="0.00" type="priority_stop"/>
    <node id="n16_1" x="4323.12" y="263.73" z="0.00" type="priority"/>
    <node id="n16_2" x="4319.72" y="549.65" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n16_3" x="4313.38" y="822.74" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n16_4" x="4326.95" y="1088.64" z="0.00" type="priority"/>
    <node id="n16_5" x="4320.82" y="1356.26" z="0.00" type="priority_stop"/>
    <node id="n16_6" x="4324.06" y="1617.46" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n16_7" x="4305.06" y="1891.82" z="0.00" type="priority"/>
    <node id="n16_8" x="4325.71" y="2161.64" z="0.00" type="priority"/>
    <node id="n16_9" x="4317.02" y="2431.42" z="0.00" type="priority_stop"/>
    <node id="n16_10" x="4308.14" y="2704.32" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n16_11" x="4306.98" y="2958.96" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n16_12" x="4307.39" y="3253.58" z="0.00" type="priority"/>
    <node id="n16_13" x="4332.26" y="3513.79" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n16_14" x="4333.13" y="3771.28" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n16_15" x="4324.86" y="4049.21" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n16_16" x="4308.23" y="4322.32" z="0.00" type="priority_stop"/>
    <node id="n16_17" x="4308.31" y="4583.41" z="0.00" type="priority_stop"/>
    <node id="n16_18" x="4309.28" y="4852.37" z="0.00" type="priority_stop"/>
    <node id="n16_19" x="4331.90" y="5129.81" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n16_20" x="4320.00" y="5400.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n17_0" x="4590.00" y="0.00" z="0.00" type="priority_stop"/>
    <node id="n17_1" x="4591.48" y="259.33" z="0.00" type="priority"/>
    <node id="n17_2" x="4579.56" y="528.16" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n17_3" x="4596.04" y="812.36" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n17_4" x="4597.25" y="1082.59" z="0.00" type="priority"/>
    <node id="n17_5" x="4582.53" y="1346.96" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n17_6" x="4586.00" y="1632.80" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n17_7" x="4596.09" y="1899.97" z="0.00" type="priority_stop"/>
    <node id="n17_8" x="4594.73" y="2173.87" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n17_9" x="4597.94" y="2415.01" z="0.00" type="priority"/>
    <node id="n17_10" x="4577.41" y="2686.16" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n17_11" x="4601.81" y="2961.30" z="0.00" type="priority"/>
    <node id="n17_12" x="4588.88" y="3242.54" z="0.00" type="priority_stop"/>
    <node id="n17_13" x="4581.72" y="3503.28" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n17_14" x="4601.50" y="3770.49" z="0.00" type="priority_stop"/>
    <node id="n17_15" x="4599.95" y="4049.06" z="0.00" type="priority_stop"/>
    <node id="n17_16" x="4595.68" y="4316.77" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n17_17" x="4595.35" y="4596.13" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n17_18" x="4587.68" y="4853.98" z="0.00" type="priority_stop"/>
    <node id="n17_19" x="4587.89" y="5137.37" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n17_20" x="4590.00" y="5400.00" z="0.00" type="priority_stop"/>
    <node id="n18_0" x="4860.00" y="0.00" z="0.00" type="priority"/>
    <node id="n18_1" x="4845.33" y="261.22" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n18_2" x="4855.52" y="545.91" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n18_3" x="4860.26" y="801.75" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_4" x="4871.36" y="1082.24" z="0.00" type="priority"/>
    <node id="n18_5" x="4871.70" y="1346.40" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_6" x="4873.51" y="1622.43" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n18_7" x="4855.38" y="1879.61" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_8" x="4869.01" y="2150.23" z="0.00" type="priority_stop"/>
    <node id="n18_9" x="4869.65" y="2439.35" z="0.00" type="priority"/>
    <node id="n18_10" x="4848.97" y="2706.84" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n18_11" x="4866.03" y="2957.80" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n18_12" x="4867.78" y="3253.49" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n18_13" x="4855.07" y="3510.90" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n18_14" x="4857.32" y="3772.16" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n18_15" x="4849.84" y="4054.93" z="0.00" type="priority"/>
    <node id="n18_16" x="4874.03" y="4308.81" z="0.00" type="priority"/>
    <node id="n18_17" x="4845.65" y="4591.22" z="0.00" type="priority_stop"/>
    <node id="n18_18" x="4852.96" y="4871.05" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n18_19" x="4853.81" y="5115.69" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n18_20" x="4860.00" y="5400.00" z="0.00" type="priority_stop"/>
    <node id="n19_0" x="5130.00" y="0.00" z="0.00" type="priority_stop"/>
    <node id="n19_1" x="5124.31" y="267.31" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n19_2" x="5127.98" y="537.30" z="0.00" type="priority"/>
    <node id="n19_3" x="5123.55" y="823.90" z="0.00" type="priority_stop"/>
    <node id="n19_4" x="5115.41" y="1071.71" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n19_5" x="5139.60" y="1341.04" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n19_6" x="5121.29" y="1616.72" z="0.00" type="priority"/>
    <node id="n19_7" x="5133.97" y="1899.73" z="0.00" type="priority"/>
    <node id="n19_8" x="5138.61" y="2150.31" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n19_9" x="5142.96" y="2420.25" z="0.00" type="priority_stop"/>
    <node id="n19_10" x="5139.21" y="2710.78" z="0.00" type="priority_stop"/>
    <node id="n19_11" x="5118.46" y="2966.36" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n19_12" x="5121.38" y="3238.83" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n19_13" x="5138.47" y="3519.09" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n19_14" x="5137.73" y="3765.90" z="0.00" type="priority_stop"/>
    <node id="n19_15" x="5123.69" y="4062.69" z="0.00" type="priority_stop"/>
    <node id="n19_16" x="5137.12" y="4327.89" z="0.00" type="priority_stop"/>
    <node id="n19_17" x="5120.22" y="4579.68" z="0.00" type="priority_stop"/>
    <node id="n19_18" x="5129.68" y="4863.29" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n19_19" x="5118.74" y="5141.24" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n19_20" x="5130.00" y="5400.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n20_0" x="5400.00" y="0.00" z="0.00" type="priority"/>
    <node id="n20_1" x="5400.00" y="270.00" z="0.00" type="priority"/>
    <node id="n20_2" x="5400.00" y="540.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n20_3" x="5400.00" y="810.00" z="0.00" type="priority_stop"/>
    <node id="n20_4" x="5400.00" y="1080.00" z="0.00" type="priority_stop"/>
    <node id="n20_5" x="5400.00" y="1350.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n20_6" x="5400.00" y="1620.00" z="0.00" type="priority_stop"/>
    <node id="n20_7" x="5400.00" y="1890.00" z="0.00" type="priority"/>
    <node id="n20_8" x="5400.00" y="2160.00" z="0.00" type="priority"/>
    <node id="n20_9" x="5400.00" y="2430.00" z="0.00" type="priority"/>
    <node id="n20_10" x="5400.00" y="2700.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n20_11" x="5400.00" y="2970.00" z="0.00" type="priority"/>
    <node id="n20_12" x="5400.00" y="3240.00" z="0.00" type="priority"/>
    <node id="n20_13" x="5400.00" y="3510.00" z="0.00" type="priority"/>
    <node id="n20_14" x="5400.00" y="3780.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n20_15" x="5400.00" y="4050.00" z="0.00" type="priority"/>
    <node id="n20_16" x="5400.00" y="4320.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n20_17" x="5400.00" y="4590.00" z="0.00" type="priority"/>
    <node id="n20_18" x="5400.00" y="4860.00" z="0.00" type="traffic_light" tlType="actuated"/>
    <node id="n20_19" x="5400.00" y="5130.00" z="0.00" type="traffic_light" tlType="static"/>
    <node id="n20_20" x="5400.00" y="5400.00" z="0.00" type="priority"/>
</nodes>
