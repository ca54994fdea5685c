<?xml version="1.0" encoding="UTF-8"?>
<!-- Fast DDS data sharing (shared-memory delivery between processes of one machine) for the graph's bounded
     types: the four per-leg quadruped_msgs topics, /clock and the wrench; unbounded types (/odom, /joint_states,
     /tf, ...) go as before. rmw_fastrtps turns data sharing off unless RMW_FASTRTPS_USE_QOS_FROM_XML=1, and
     then takes from this file what it otherwise sets itself: synchronous publication and a preallocated,
     growable history. Used by `quadruped bench` (rows c_ds); docs/benchmark.md says what it measured. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
    <profiles>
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
