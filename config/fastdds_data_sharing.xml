<?xml version="1.0" encoding="UTF-8"?>
<!-- Fast DDS data sharing (shared-memory delivery between processes of one machine) for the graph's bounded
     types: the four per-leg quadruped_msgs topics, /clock and the wrench; unbounded types (/odom, /joint_states,
     /tf, ...) go as before. rmw_fastrtps turns data sharing off unless RMW_FASTRTPS_USE_QOS_FROM_XML=1, and
     then takes from this file what it otherwise sets itself: synchronous publication and a preallocated,
     growable history. Used by `quadruped bench` row (g); docs/benchmark.md says what it measured. The participant and its
     transports are those of fastdds_loopback.xml: DDS stays on 127.0.0.1 with this file too. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
    <profiles>
        <transport_descriptors>
            <transport_descriptor>
                <transport_id>quadruped_loopback_udp</transport_id>
                <type>UDPv4</type>
                <maxInitialPeersRange>32</maxInitialPeersRange>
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
        <data_writer profile_name="quadruped data sharing writer" is_default_profile="true">
            <qos>
                <publishMode>
                    <kind>SYNCHRONOUS</kind>
                </publishMode>
                <data_sharing>
                    <kind>AUTOMATIC</kind>
                </data_sharing>
            </qos>
            <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
        </data_writer>
        <data_reader profile_name="quadruped data sharing reader" is_default_profile="true">
            <qos>
                <data_sharing>
                    <kind>AUTOMATIC</kind>
                </data_sharing>
            </qos>
            <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
        </data_reader>
    </profiles>
</dds>
