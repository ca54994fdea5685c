<?xml version="1.0" encoding="UTF-8"?>
<!-- The project's Fast DDS profile, in force by default (env.sh and every executable, unless you set
     FASTRTPS_DEFAULT_PROFILES_FILE or ROS_AUTOMATIC_DISCOVERY_RANGE yourself): every socket is bound to
     127.0.0.1, participants discover each other only through unicast peers on 127.0.0.1 (no multicast),
     shared memory between processes as Fast DDS's builtin transports do. Nothing reaches or leaves the
     machine. maxInitialPeersRange: how many participants of one domain find each other this way (each
     process is one participant; a trial has about ten, and a test session's own contexts add to those of its
     one domain: 32 was seen to leave a late node undiscovered). docs/interfaces.md, "DDS on this machine". -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
    <profiles>
        <transport_descriptors>
            <transport_descriptor>
                <transport_id>quadruped_loopback_udp</transport_id>
                <type>UDPv4</type>
                <maxInitialPeersRange>100</maxInitialPeersRange>
                <interfaceWhiteList>
                    <address>127.0.0.1</address>
                </interfaceWhiteList>
            </transport_descriptor>
            <transport_descriptor>
                <transport_id>quadruped_shm</transport_id>
                <type>SHM</type>
            </transport_descriptor>
        </transport_descriptors>
        <participant profile_name="quadruped loopback participant" is_default_profile="true">
            <rtps>
                <useBuiltinTransports>false</useBuiltinTransports>
                <userTransports>
                    <transport_id>quadruped_shm</transport_id>
                    <transport_id>quadruped_loopback_udp</transport_id>
                </userTransports>
                <builtin>
                    <metatrafficUnicastLocatorList>
                        <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
                    </metatrafficUnicastLocatorList>
                    <initialPeersList>
                        <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
                    </initialPeersList>
                </builtin>
            </rtps>
        </participant>
    </profiles>
</dds>
