<?xml version="1.0" encoding="UTF-8"?>
<!--
  pilesafe's DDS transports and QoS (Fast DDS 2.9 XML profiles), read by every service, driver
  and tool through the `dds.qos_file` key of its config (docs/design.md, "DDS").

  Participants:
    pilesafe_cell      shared memory + UDPv4 on every interface (the deployed cell: the arm
                       controller may be on another machine)
    pilesafe_loopback  shared memory + UDPv4 bound to 127.0.0.1 only (tests, demos, replay):
                       nothing leaves this machine; announcements every 0.5 s and a 2 s lease,
                       so a killed process is noticed within 2 s
    pilesafe_loopback_udp  UDPv4 on 127.0.0.1 only, no shared memory, otherwise as above
    pilesafe_cell_udp  UDPv4 on every interface, no shared memory: hosts that share no memory,
                       or processes that may crash and restart (the problem below)
  The shared-memory profiles use 32 MiB segments: Fast DDS's default 512 KiB segment silently
  drops any sample larger than it, and a 640×480 Kinect cloud with x, y, z and intensity is
  4.9 MB.
  Known Fast DDS 2.9 problem: when a process that exchanges data over shared memory is killed
  and started again, its peers may match it but never deliver to it (eProsima/Fast-DDS#5053,
  fixed upstream by #4728, not in Debian 12's 2.9.1). Where processes may crash and restart,
  run the services in one pilesafed process, or use pilesafe_loopback_udp between processes.

  Endpoints (data_writer / data_reader profiles of the same name):
    sensor_data  best-effort, volatile, keep-last 2           rt/pilesafe/<sensor>/points
    objects      reliable, volatile, keep-last 10             objects/detected, objects/refined,
                                                              support/graph, cell/events
    candidates   reliable, transient-local, keep-last 1,      decision/candidates
                 automatic liveliness with a 3 s lease (a dead
                 decision service is noticed within 3 s)
    latched      reliable, transient-local, keep-last 1       <sensor>/mounting (a late reader gets it)
    health       best-effort, volatile, keep-last 1           health
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>pilesafe_shm</transport_id>
        <type>SHM</type>
        <segment_size>33554432</segment_size>
        <maxMessageSize>33554432</maxMessageSize>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>pilesafe_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>pilesafe_udp_loopback</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>16777216</sendBufferSize>
        <receiveBufferSize>16777216</receiveBufferSize>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="pilesafe_cell">
      <rtps>
        <userTransports>
          <transport_id>pilesafe_shm</transport_id>
          <transport_id>pilesafe_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <participant profile_name="pilesafe_cell_udp">
      <rtps>
        <userTransports>
          <transport_id>pilesafe_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <participant profile_name="pilesafe_loopback">
      <rtps>
        <userTransports>
          <transport_id>pilesafe_shm</transport_id>
          <transport_id>pilesafe_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration>
              <sec>2</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>500000000</nanosec>
            </leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="pilesafe_loopback_udp">
      <rtps>
        <userTransports>
          <transport_id>pilesafe_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration>
              <sec>2</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>500000000</nanosec>
            </leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <data_writer profile_name="sensor_data">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>ASYNCHRONOUS</kind></publishMode>
      </qos>
    </data_writer>
    <data_reader profile_name="sensor_data">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <data_writer profile_name="objects">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>ASYNCHRONOUS</kind></publishMode>
      </qos>
    </data_writer>
    <data_reader profile_name="objects">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <data_writer profile_name="candidates">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>ASYNCHRONOUS</kind></publishMode>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>3</sec></lease_duration>
          <announcement_period><sec>1</sec></announcement_period>
        </liveliness>
      </qos>
    </data_writer>
    <data_reader profile_name="candidates">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>3</sec></lease_duration>
        </liveliness>
      </qos>
    </data_reader>

    <data_writer profile_name="latched">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="latched">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <data_writer profile_name="health">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="health">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
  </profiles>
</dds>
