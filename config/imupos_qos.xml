<?xml version="1.0" encoding="UTF-8" ?>
<!--
  imupos QoS: the one place where the service's (and its clients') DDS QoS is set.
  Loaded by imupos-service (service.qos_profile_file; empty = this file), by the integration tests
  and by any client: DomainParticipantFactory::load_XML_profiles_file(), then
  get_participant_qos_from_profile("imupos_participant_<dds profile>") (a profile marked
  is_default_profile becomes the default only when loaded by load_profiles() from
  FASTRTPS_DEFAULT_PROFILES_FILE) and get_data{writer,reader}_qos_from_profile("imupos_...").
  docs/topics.md lists which topic uses which profile.

  Sizing. Fast DDS allows 10 instances (devices, on a keyed topic) unless resource limits are
  raised: every per-device profile here holds max_instances = 1024 devices, so the service can
  hold service.max_devices (at most 1024) and still see, count and refuse devices beyond it.
  max_samples is always max_instances * max_samples_per_instance (Fast DDS refuses to create the
  entity otherwise), and max_samples_per_instance equals the history depth.

  Memory. PREALLOCATED_WITH_REALLOC keeps payloads in a pool that grows to the largest sample seen
  and is then reused: no allocation per sample once warm. allocated_samples is what is reserved
  up front; the pools grow (once) up to max_samples under load.

  Transports: four participant profiles (the DDS profiles network, network_udp, loopback and
  loopback_udp) share every writer and reader profile and differ in their transports only:
  shared memory or not, UDPv4 on every interface or on 127.0.0.1 alone (see each below).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <!--
      Transports. Shared memory: Fast DDS's, but with a 2 MiB segment instead of 512 KiB and a
      deeper port queue, so that a burst of poses (or a large status) does not invalidate buffers
      still being read ("Buffer is being invalidated, segment_size may be insufficient"). UDPv4 on
      every interface (the network profiles), or on 127.0.0.1 only (the loopback ones): there an
      interface allow-list keeps every socket on the loopback interface, and discovery probes
      the first 32 participants of the domain on 127.0.0.1 (unicast initial peers; Fast DDS's
      default of 4 would leave a fifth process of one domain undiscovered).
      Every UDP socket asks for a 4 MiB receive buffer (Linux caps it at net.core.rmem_max): a
      fleet member reads every reading of every device, and the fleet test's 300 devices in
      batches of 10 arrive as 300 datagrams every 0.2 s at once, 0.34 MB (more as the kernel
      counts it); the OS default (212 992 bytes) holds less than one such burst, so a receive
      thread kept off the CPU for a few milliseconds lost the burst's last datagrams
      (docs/scaling.md, the test).
    -->
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>imupos_shm</transport_id>
        <type>SHM</type>
        <segment_size>2097152</segment_size>
        <port_queue_capacity>1024</port_queue_capacity>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>imupos_udp</transport_id>
        <type>UDPv4</type>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>imupos_udp_loopback</transport_id>
        <type>UDPv4</type>
        <receiveBufferSize>4194304</receiveBufferSize>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <!--
      Participant profiles, one per DDS profile (service.dds_profile, the clients' option dds-profile):
      imupos_participant_<name>. The network ones are for real deployments, the loopback ones
      for tests, benchmarks and a demo on one machine (docs/topics.md, "DDS profiles").
    -->
    <!--
      Every participant profile: a participant that sends no announcement for 3 s (one each
      second) is gone, with its readers and writers (Fast DDS's default is 20 s). A service killed
      with SIGKILL, or a crashed headset, then stops holding up its peers: a writer waiting for
      every reader's acknowledgement (the headset at its end) is released within 3 s, and a
      service restarted on the domain is not shadowed by its dead self for 20 s.
    -->
    <!--
      network (the default): shared memory between processes on one host, UDPv4 on every
      interface for discovery (multicast 239.255.0.1) and for other hosts.
    -->
    <participant profile_name="imupos_participant_network" is_default_profile="true">
      <rtps>
        <name>imupos</name>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>imupos_shm</transport_id>
          <transport_id>imupos_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
    <!--
      network_udp: UDPv4 only, no shared memory. For containers that share the network but not
      /dev/shm (network_mode: host without ipc: host): there discovery works over UDP but Fast DDS
      would pick shared memory for user data and nothing would arrive. Costs some latency.
    -->
    <participant profile_name="imupos_participant_network_udp">
      <rtps>
        <name>imupos</name>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>imupos_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
    <!--
      loopback: this host only. Shared memory for user data, as in network; UDPv4 bound to
      127.0.0.1 alone; discovery by unicast to 127.0.0.1 (a metatraffic unicast locator and no
      multicast one, so Fast DDS adds no multicast locator and joins no group). Nothing it sends
      can leave the machine.
    -->
    <participant profile_name="imupos_participant_loopback">
      <rtps>
        <name>imupos</name>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <userTransports>
          <transport_id>imupos_shm</transport_id>
          <transport_id>imupos_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
    <!-- loopback_udp: as loopback, without shared memory (the network_udp of one host). -->
    <participant profile_name="imupos_participant_loopback_udp">
      <rtps>
        <name>imupos</name>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <userTransports>
          <transport_id>imupos_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!--
      imupos/imu (one reading per message). RELIABLE: a reading lost on the way is resent, so a
      healthy link loses nothing (losses otherwise show as seq gaps on the status topic). VOLATILE:
      old readings are useless to a late joiner. KEEP_LAST 256 per device (about 0.25 s at 1 kHz):
      the writer never blocks on a slow reader; it overwrites its oldest reading instead, which the
      reader then reports as lost. SYNCHRONOUS publishing: write() sends at once (lowest latency).
      Heartbeat every 0.1 s: a reader asks for a lost reading again only when the writer's
      heartbeat comes, and at Fast DDS's default period (3 s) one lost datagram left its device
      without readings for 2 to 3 s (the fleet test's window is 1.5 s).
    -->
    <data_writer profile_name="imupos_imu_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>262144</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>256</max_samples_per_instance>
          <allocated_samples>1024</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
    <!--
      The service's reader: it takes every reading in its listener at once, so the depth only
      absorbs a burst while the listener thread is busy.
    -->
    <data_reader profile_name="imupos_imu_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>262144</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>256</max_samples_per_instance>
          <allocated_samples>1024</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!--
      imupos/imu_batch (up to 64 readings per message): as imupos/imu, with a smaller depth since
      each message already carries many readings (32 messages = 2048 readings per device).
    -->
    <data_writer profile_name="imupos_imu_batch_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>32768</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>32</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
    <data_reader profile_name="imupos_imu_batch_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>32768</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>32</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!--
      Hot standby (pose, bias and stillness; not status): EXCLUSIVE ownership on writers and
      readers alike, so that of several services on one domain a subscriber takes each device's
      outputs from one writer only, the strongest alive (service.ownership_strength, set by the
      service over this profile; equal strengths: the lower GUID). One service alone is received
      as before. Ownership kinds must be equal on both sides: a reader asking for SHARED (Fast
      DDS's default) matches none of these writers, without a word.
      Liveliness: when the owner's lease runs out at a reader (a killed service) its instances
      pass to the next strongest writer at once. Fast DDS judges a writer by the READER's
      lease_duration; the writer's is its promise and must not be longer (or they do not match):
      the service sets it from service.liveliness_lease_s and refuses one longer than these
      readers'. MANUAL_BY_TOPIC, not AUTOMATIC: in Fast DDS 2.9 an AUTOMATIC liveliness message of
      any live participant renews every AUTOMATIC writer a reader watches, the dead one's too
      (eProsima/Fast-DDS#4373, fixed upstream by #4501 in 2024, after 2.9's end of life), so the
      standby would keep the killed service alive; MANUAL_BY_TOPIC is renewed per writer, by its
      data and by the service's worker asserting it every quarter of the lease (so a hung worker
      fails over too).
      Readers must ask for MANUAL_BY_TOPIC as well: one asking for AUTOMATIC matches, but the bug
      applies to it.
    -->
    <!--
      imupos/pose (a stream, up to one per reading). RELIABLE so that a subscriber on a healthy
      link sees every pose; KEEP_LAST 256 per device (0.25 s at 1 kHz: what a subscriber that
      stalls can catch up on) so that a slow subscriber never blocks the service (beyond that its
      oldest poses are overwritten and reported lost on its side). VOLATILE: a late
      joiner gets the next pose within one pose period, and an old pose is a stale position.
    -->
    <data_writer profile_name="imupos_pose_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>262144</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>256</max_samples_per_instance>
          <allocated_samples>1024</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration>
        </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="imupos_pose_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>262144</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>256</max_samples_per_instance>
          <allocated_samples>1024</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration>
        </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!--
      imupos/pose_batch (service.pose_output pose_batch or both): the pose stream, up to 64 poses
      of one device per message. The pose topic's QoS (RELIABLE, VOLATILE, EXCLUSIVE, the same
      liveliness) with a history of 8 batches per device (up to 512 poses: more than the pose
      topic's 256) and fewer samples allocated up front, as each may be 64 times larger.
    -->
    <data_writer profile_name="imupos_pose_batch_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>8192</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>8</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration>
        </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="imupos_pose_batch_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>8192</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>8</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration>
        </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!--
      imupos/bias and imupos/stillness (state: low rate, the latest value is what matters).
      RELIABLE + TRANSIENT_LOCAL + KEEP_LAST 1 per device: a subscriber that joins late receives
      the current bias and stillness of every device at once, from the writer's history; the
      reader must ask for TRANSIENT_LOCAL too. Released devices are disposed.
    -->
    <data_writer profile_name="imupos_state_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>1024</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration>
        </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <!--
      A state reader keeps more than the last value per device so that a subscriber which
      follows every change (a test, a logger) misses none between two takes.
    -->
    <data_reader profile_name="imupos_state_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>16384</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration>
        </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!--
      imupos/command and imupos/command_reply (a client's commands to a device's estimator, and
      each service's answer, keyed by device_id). RELIABLE + VOLATILE: a command is given now or
      not at all (a late joiner must not replay an old recenter); KEEP_LAST 16 per device: a
      burst of commands is not lost. Not owned: with hot standby every service applies every
      command and answers it (service_id in the reply).
    -->
    <data_writer profile_name="imupos_command_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>16384</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance>
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="imupos_command_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>16384</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance>
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!--
      imupos/fleet (fleet.enabled, docs/scaling.md: each member's heartbeat, keyed by service_id,
      every fleet.heartbeat_period_s). RELIABLE + VOLATILE + KEEP_LAST 1: only the latest
      heartbeat of a member matters, and the lease is kept by the service itself (a member whose
      heartbeat is older than fleet.lease_s is gone), not by DDS liveliness. Up to 64 members.
    -->
    <data_writer profile_name="imupos_fleet_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>1</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="imupos_fleet_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <!--
      imupos/status (one message per service every service.status_period_s, keyed by service_id,
      carrying every device). RELIABLE + TRANSIENT_LOCAL + KEEP_LAST 1: a late joiner gets the
      latest status at once. DYNAMIC_REUSABLE: the message grows with the device count (up to
      about 180 kB for 1024 devices), so payloads are sized to what is sent, not to the bound.
      ASYNCHRONOUS: a status larger than one UDP datagram is fragmented, which needs Fast DDS's
      sending thread; the status period is long, so its latency does not matter.
    -->
    <data_writer profile_name="imupos_status_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>16</max_samples>
          <max_instances>16</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>1</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>ASYNCHRONOUS</kind></publishMode>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="imupos_status_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <max_instances>16</max_instances>
          <max_samples_per_instance>4</max_samples_per_instance>
          <allocated_samples>4</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>
    <!--
      ROS 2 interoperability (ros2.enabled, docs/ros2.md). ROS 2 messages are keyless: one topic
      per device, one instance each. The QoS ROS 2 nodes use: sensor data = BEST_EFFORT,
      VOLATILE, KEEP_LAST 5; the default = RELIABLE, VOLATILE, KEEP_LAST 10.

      sensor_msgs/Imu in. A BEST_EFFORT reader matches both BEST_EFFORT (sensor data) and RELIABLE
      writers. Its depth only absorbs a burst while the listener thread is busy, as for imupos/imu.
    -->
    <data_reader profile_name="imupos_ros2_imu_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- A sensor_msgs/Imu writer as a ROS 2 driver makes it (sensor data QoS): tests and tools. -->
    <data_writer profile_name="imupos_ros2_imu_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <!--
      nav_msgs/Odometry and geometry_msgs/PoseStamped out: ROS 2's default QoS (RELIABLE,
      VOLATILE, KEEP_LAST 10), which serves RELIABLE and BEST_EFFORT subscribers alike. KEEP_LAST:
      a subscriber that does not keep up loses the oldest poses, the service never waits for it.
      SHARED ownership (ROS 2 readers are SHARED and would not match an EXCLUSIVE writer): the
      hot standby of the native topics does not extend to these.
    -->
    <data_writer profile_name="imupos_ros2_output_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <!-- A reader of those outputs (tests, plain Fast DDS clients); ROS 2 nodes bring their own. -->
    <data_reader profile_name="imupos_ros2_output_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
  </profiles>
</dds>
