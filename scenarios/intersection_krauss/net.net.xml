<?xml version="1.0" encoding="UTF-8"?>

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="-250.00,-250.00,250.00,250.00" origBoundary="-250.00,-250.00,250.00,250.00" projParameter="!"/>

    <edge id=":C_0" function="internal">
        <lane id=":C_0_0" index="0" speed="6.71" length="9.47" width="3.75" shape="-1.88,11.50 -2.24,8.93 -3.34,7.09 -5.18,5.99 -7.75,5.62"/>
    </edge>
    <edge id=":C_1" function="internal">
        <lane id=":C_1_0" index="0" speed="13.89" length="23.00" width="3.75" shape="-1.88,11.50 -1.88,-11.50"/>
    </edge>
    <edge id=":C_2" function="internal">
        <lane id=":C_2_0" index="0" speed="9.14" length="18.64" width="3.75" shape="-1.88,11.50 -1.27,5.65 0.53,1.47 3.54,-1.04 7.75,-1.88"/>
    </edge>
    <edge id=":C_3" function="internal">
        <lane id=":C_3_0" index="0" speed="6.71" length="9.47" width="3.75" shape="7.75,5.62 5.18,5.99 3.34,7.09 2.24,8.93 1.88,11.50"/>
    </edge>
    <edge id=":C_4" function="internal">
        <lane id=":C_4_0" index="0" speed="16.67" length="15.50" width="3.75" shape="7.75,5.62 -7.75,5.62"/>
        <lane id=":C_4_1" index="1" speed="16.67" length="15.50" width="3.75" shape="7.75,1.88 -7.75,1.88"/>
    </edge>
    <edge id=":C_6" function="internal">
        <lane id=":C_6_0" index="0" speed="9.14" length="4.29" width="3.75" shape="7.75,1.88 3.54,1.04"/>
    </edge>
    <edge id=":C_14" function="internal">
        <lane id=":C_14_0" index="0" speed="9.14" length="14.35" width="3.75" shape="3.54,1.04 0.53,-1.47 -1.27,-5.65 -1.88,-11.50"/>
    </edge>
    <edge id=":C_7" function="internal">
        <lane id=":C_7_0" index="0" speed="6.71" length="9.47" width="3.75" shape="1.88,-11.50 2.24,-8.93 3.34,-7.09 5.18,-5.99 7.75,-5.62"/>
    </edge>
    <edge id=":C_8" function="internal">
        <lane id=":C_8_0" index="0" speed="13.89" length="23.00" width="3.75" shape="1.88,-11.50 1.88,11.50"/>
    </edge>
    <edge id=":C_9" function="internal">
        <lane id=":C_9_0" index="0" speed="9.14" length="18.64" width="3.75" shape="1.88,-11.50 1.27,-5.65 -0.53,-1.47 -3.54,1.04 -7.75,1.88"/>
    </edge>
    <edge id=":C_10" function="internal">
        <lane id=":C_10_0" index="0" speed="6.71" length="9.47" width="3.75" shape="-7.75,-5.62 -5.18,-5.99 -3.34,-7.09 -2.24,-8.93 -1.88,-11.50"/>
    </edge>
    <edge id=":C_11" function="internal">
        <lane id=":C_11_0" index="0" speed="16.67" length="15.50" width="3.75" shape="-7.75,-5.62 7.75,-5.62"/>
        <lane id=":C_11_1" index="1" speed="16.67" length="15.50" width="3.75" shape="-7.75,-1.88 7.75,-1.88"/>
    </edge>
    <edge id=":C_13" function="internal">
        <lane id=":C_13_0" index="0" speed="9.14" length="4.29" width="3.75" shape="-7.75,-1.88 -3.54,-1.04"/>
    </edge>
    <edge id=":C_15" function="internal">
        <lane id=":C_15_0" index="0" speed="9.14" length="14.35" width="3.75" shape="-3.54,-1.04 -0.53,1.47 1.27,5.65 1.88,11.50"/>
    </edge>

    <edge id="CE" from="C" to="E" priority="2">
        <lane id="CE_0" index="0" speed="16.67" length="242.25" width="3.75" shape="7.75,-5.62 250.00,-5.62"/>
        <lane id="CE_1" index="1" speed="16.67" length="242.25" width="3.75" shape="7.75,-1.88 250.00,-1.88"/>
    </edge>
    <edge id="CN" from="C" to="N" priority="1">
        <lane id="CN_0" index="0" speed="13.89" length="238.50" width="3.75" shape="1.88,11.50 1.88,250.00"/>
    </edge>
    <edge id="CS" from="C" to="S" priority="1">
        <lane id="CS_0" index="0" speed="13.89" length="238.50" width="3.75" shape="-1.88,-11.50 -1.88,-250.00"/>
    </edge>
    <edge id="CW" from="C" to="W" priority="2">
        <lane id="CW_0" index="0" speed="16.67" length="242.25" width="3.75" shape="-7.75,5.62 -250.00,5.62"/>
        <lane id="CW_1" index="1" speed="16.67" length="242.25" width="3.75" shape="-7.75,1.88 -250.00,1.88"/>
    </edge>
    <edge id="EC" from="E" to="C" priority="2">
        <lane id="EC_0" index="0" speed="16.67" length="242.25" width="3.75" shape="250.00,5.62 7.75,5.62"/>
        <lane id="EC_1" index="1" speed="16.67" length="242.25" width="3.75" shape="250.00,1.88 7.75,1.88"/>
    </edge>
    <edge id="NC" from="N" to="C" priority="1">
        <lane id="NC_0" index="0" speed="13.89" length="238.50" width="3.75" shape="-1.88,250.00 -1.88,11.50"/>
    </edge>
    <edge id="SC" from="S" to="C" priority="1">
        <lane id="SC_0" index="0" speed="13.89" length="238.50" width="3.75" shape="1.88,-250.00 1.88,-11.50"/>
    </edge>
    <edge id="WC" from="W" to="C" priority="2">
        <lane id="WC_0" index="0" speed="16.67" length="242.25" width="3.75" shape="-250.00,-5.62 -7.75,-5.62"/>
        <lane id="WC_1" index="1" speed="16.67" length="242.25" width="3.75" shape="-250.00,-1.88 -7.75,-1.88"/>
    </edge>

    <junction id="C" type="priority" x="0.00" y="0.00" incLanes="NC_0 EC_0 EC_1 SC_0 WC_0 WC_1" intLanes=":C_0_0 :C_1_0 :C_2_0 :C_3_0 :C_4_0 :C_4_1 :C_14_0 :C_7_0 :C_8_0 :C_9_0 :C_10_0 :C_11_0 :C_11_1 :C_15_0" shape="-3.75,11.50 3.75,11.50 4.19,9.28 4.75,8.50 5.53,7.94 6.53,7.61 7.75,7.50 7.75,-7.50 5.53,-7.94 4.75,-8.50 4.19,-9.28 3.86,-10.28 3.75,-11.50 -3.75,-11.50 -4.19,-9.28 -4.75,-8.50 -5.53,-7.94 -6.53,-7.61 -7.75,-7.50 -7.75,7.50 -5.53,7.94 -4.75,8.50 -4.19,9.28 -3.86,10.28">
        <request index="0"  response="00000000110000" foes="00000000110000" cont="0"/>
        <request index="1"  response="11110001110000" foes="11111001110000" cont="0"/>
        <request index="2"  response="11100101110000" foes="11100101110000" cont="0"/>
        <request index="3"  response="00000000000000" foes="10000100000000" cont="0"/>
        <request index="4"  response="00000000000000" foes="10001100000111" cont="0"/>
        <request index="5"  response="00000000000000" foes="10001100000111" cont="0"/>
        <request index="6"  response="01110000000000" foes="01111100000110" cont="1"/>
        <request index="7"  response="01100000000000" foes="01100000000000" cont="0"/>
        <request index="8"  response="11100001111000" foes="11100001111100" cont="0"/>
        <request index="9"  response="11100001110010" foes="11100001110010" cont="0"/>
        <request index="10" response="00000000000000" foes="00000001000010" cont="0"/>
        <request index="11" response="00000000000000" foes="00001111000110" cont="0"/>
        <request index="12" response="00000000000000" foes="00001111000110" cont="0"/>
        <request index="13" response="00000000111000" foes="00001100111110" cont="1"/>
    </junction>
    <junction id="E" type="dead_end" x="250.00" y="0.00" incLanes="CE_0 CE_1" intLanes="" shape="250.00,0.00 250.00,-7.50 250.00,0.00"/>
    <junction id="N" type="dead_end" x="0.00" y="250.00" incLanes="CN_0" intLanes="" shape="0.00,250.00 3.75,250.00 0.00,250.00"/>
    <junction id="S" type="dead_end" x="0.00" y="-250.00" incLanes="CS_0" intLanes="" shape="0.00,-250.00 -3.75,-250.00 0.00,-250.00"/>
    <junction id="W" type="dead_end" x="-250.00" y="0.00" incLanes="CW_0 CW_1" intLanes="" shape="-250.00,0.00 -250.00,7.50 -250.00,0.00"/>

    <junction id=":C_14_0" type="internal" x="3.54" y="1.04" incLanes=":C_6_0 WC_0 WC_1" intLanes=":C_1_0 :C_2_0 :C_8_0 :C_9_0 :C_10_0 :C_11_0 :C_11_1"/>
    <junction id=":C_15_0" type="internal" x="-3.54" y="-1.04" incLanes=":C_13_0 EC_0 EC_1" intLanes=":C_1_0 :C_2_0 :C_3_0 :C_4_0 :C_4_1 :C_8_0 :C_9_0"/>

    <connection from="EC" to="CN" fromLane="0" toLane="0" via=":C_3_0" dir="r" state="M"/>
    <connection from="EC" to="CW" fromLane="0" toLane="0" via=":C_4_0" dir="s" state="M"/>
    <connection from="EC" to="CW" fromLane="1" toLane="1" via=":C_4_1" dir="s" state="M"/>
    <connection from="EC" to="CS" fromLane="1" toLane="0" via=":C_6_0" dir="l" state="m"/>
    <connection from="NC" to="CW" fromLane="0" toLane="0" via=":C_0_0" dir="r" state="m"/>
    <connection from="NC" to="CS" fromLane="0" toLane="0" via=":C_1_0" dir="s" state="m"/>
    <connection from="NC" to="CE" fromLane="0" toLane="1" via=":C_2_0" dir="l" state="m"/>
    <connection from="SC" to="CE" fromLane="0" toLane="0" via=":C_7_0" dir="r" state="m"/>
    <connection from="SC" to="CN" fromLane="0" toLane="0" via=":C_8_0" dir="s" state="m"/>
    <connection from="SC" to="CW" fromLane="0" toLane="1" via=":C_9_0" dir="l" state="m"/>
    <connection from="WC" to="CS" fromLane="0" toLane="0" via=":C_10_0" dir="r" state="M"/>
    <connection from="WC" to="CE" fromLane="0" toLane="0" via=":C_11_0" dir="s" state="M"/>
    <connection from="WC" to="CE" fromLane="1" toLane="1" via=":C_11_1" dir="s" state="M"/>
    <connection from="WC" to="CN" fromLane="1" toLane="0" via=":C_13_0" dir="l" state="m"/>

    <connection from=":C_0" to="CW" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_1" to="CS" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_2" to="CE" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":C_3" to="CN" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_4" to="CW" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_4" to="CW" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":C_6" to="CS" fromLane="0" toLane="0" via=":C_14_0" dir="l" state="m"/>
    <connection from=":C_14" to="CS" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":C_7" to="CE" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_8" to="CN" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_9" to="CW" fromLane="0" toLane="1" dir="l" state="M"/>
    <connection from=":C_10" to="CS" fromLane="0" toLane="0" dir="r" state="M"/>
    <connection from=":C_11" to="CE" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_11" to="CE" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":C_13" to="CN" fromLane="0" toLane="0" via=":C_15_0" dir="l" state="m"/>
    <connection from=":C_15" to="CN" fromLane="0" toLane="0" dir="l" state="M"/>

</net>
