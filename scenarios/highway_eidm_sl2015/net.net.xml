<?xml version="1.0" encoding="UTF-8"?>

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="0.00,0.00" convBoundary="-200.00,0.00,1100.00,0.00" origBoundary="-200.00,0.00,1100.00,0.00" projParameter="!"/>

    <edge id="main" from="A" to="B" priority="1">
        <lane id="main_0" index="0" speed="33.33" length="1300.00" width="3.75" shape="-200.00,-9.38 1100.00,-9.38"/>
        <lane id="main_1" index="1" speed="33.33" length="1300.00" width="3.75" shape="-200.00,-5.62 1100.00,-5.62"/>
        <lane id="main_2" index="2" speed="33.33" length="1300.00" width="3.75" shape="-200.00,-1.88 1100.00,-1.88"/>
    </edge>

    <junction id="A" type="dead_end" x="-200.00" y="0.00" incLanes="" intLanes="" shape="-200.00,0.00 -200.00,-11.25"/>
    <junction id="B" type="dead_end" x="1100.00" y="0.00" incLanes="main_0 main_1 main_2" intLanes="" shape="1100.00,-11.25 1100.00,0.00"/>

</net>
