<?xml version="1.0" encoding="UTF-8"?>

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="-300.00,-60.00,1100.00,0.00" origBoundary="-300.00,-60.00,1100.00,0.00" projParameter="!"/>

    <edge id=":B_0" function="internal">
        <lane id=":B_0_0" index="0" speed="27.77" length="3.22" width="3.75" shape="136.01,-9.57 136.96,-9.46 137.61,-9.40 138.27,-9.38 139.22,-9.38"/>
    </edge>
    <edge id=":B_1" function="internal">
        <lane id=":B_1_0" index="0" speed="33.33" length="3.22" width="3.75" shape="136.00,-5.62 139.22,-5.62"/>
        <lane id=":B_1_1" index="1" speed="33.33" length="3.22" width="3.75" shape="136.00,-1.88 139.22,-1.88"/>
    </edge>
    <edge id=":C_0" function="internal">
        <lane id=":C_0_0" index="0" speed="33.33" length="8.00" width="3.75" shape="346.00,-5.62 354.00,-5.62"/>
        <lane id=":C_0_1" index="1" speed="33.33" length="8.00" width="3.75" shape="346.00,-1.88 354.00,-1.88"/>
    </edge>

    <edge id="acc" from="B" to="C" priority="2">
        <lane id="acc_0" index="0" speed="33.33" length="206.78" width="3.75" acceleration="1" shape="139.22,-9.38 346.00,-9.38"/>
        <lane id="acc_1" index="1" speed="33.33" length="206.78" width="3.75" shape="139.22,-5.62 346.00,-5.62"/>
        <lane id="acc_2" index="2" speed="33.33" length="206.78" width="3.75" shape="139.22,-1.88 346.00,-1.88"/>
    </edge>
    <edge id="down" from="C" to="D" priority="2">
        <lane id="down_0" index="0" speed="33.33" length="746.00" width="3.75" shape="354.00,-5.62 1100.00,-5.62"/>
        <lane id="down_1" index="1" speed="33.33" length="746.00" width="3.75" shape="354.00,-1.88 1100.00,-1.88"/>
    </edge>
    <edge id="ramp" from="R" to="B" priority="1">
        <lane id="ramp_0" index="0" speed="22.22" length="438.91" width="3.75" shape="-299.78,-61.86 136.01,-9.57"/>
    </edge>
    <edge id="up" from="A" to="B" priority="2">
        <lane id="up_0" index="0" speed="33.33" length="436.00" width="3.75" shape="-300.00,-5.62 136.00,-5.62"/>
        <lane id="up_1" index="1" speed="33.33" length="436.00" width="3.75" shape="-300.00,-1.88 136.00,-1.88"/>
    </edge>

    <junction id="A" type="dead_end" x="-300.00" y="0.00" incLanes="" intLanes="" shape="-300.00,0.00 -300.00,-7.50"/>
    <junction id="B" type="priority" x="200.00" y="0.00" incLanes="ramp_0 up_0 up_1" intLanes=":B_0_0 :B_1_0 :B_1_1" shape="139.22,0.00 139.22,-11.25 138.11,-11.26 137.73,-11.27 137.34,-11.30 136.87,-11.35 136.23,-11.43 135.79,-7.71 136.00,-7.50 136.00,0.00">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="C" type="priority" x="350.00" y="0.00" incLanes="acc_0 acc_1 acc_2" intLanes=":C_0_0 :C_0_1" shape="354.00,0.00 354.00,-7.50 350.94,-8.47 349.06,-10.28 347.82,-10.97 346.00,-11.25 346.00,0.00">
        <request index="0" response="00" foes="00" cont="0"/>
        <request index="1" response="00" foes="00" cont="0"/>
    </junction>
    <junction id="D" type="dead_end" x="1100.00" y="0.00" incLanes="down_0 down_1" intLanes="" shape="1100.00,-7.50 1100.00,0.00"/>
    <junction id="R" type="dead_end" x="-300.00" y="-60.00" incLanes="" intLanes="" shape="-300.00,-60.00 -299.55,-63.72"/>

    <connection from="acc" to="down" fromLane="1" toLane="0" via=":C_0_0" dir="s" state="M"/>
    <connection from="acc" to="down" fromLane="2" toLane="1" via=":C_0_1" dir="s" state="M"/>
    <connection from="ramp" to="acc" fromLane="0" toLane="0" via=":B_0_0" dir="s" state="M"/>
    <connection from="up" to="acc" fromLane="0" toLane="1" via=":B_1_0" dir="s" state="M"/>
    <connection from="up" to="acc" fromLane="1" toLane="2" via=":B_1_1" dir="s" state="M"/>

    <connection from=":B_0" to="acc" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":B_1" to="acc" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":B_1" to="acc" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":C_0" to="down" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":C_0" to="down" fromLane="1" toLane="1" dir="s" state="M"/>

</net>
