<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS QoS profiles of ROAMER-DDS. QoS lives here, not in code: services name a profile.
  Rules kept here so that every writer/reader pair is compatible:
    - a writer offers deadline <= what any reader of its topic requests;
    - a writer's liveliness lease_duration <= what any reader requests;
    - reliability: a RELIABLE writer serves both RELIABLE and BEST_EFFORT readers.
  Transport: UDPv4 only (loopback on one computer). Fast DDS 2.9's shared-memory transport is
  disabled on purpose: when a process is SIGKILLed while it holds a segment's interprocess mutex,
  the other processes' readers throw boost::interprocess_exception ("owner died without
  unlocking") and terminate — seen in the fault-injection suite when the smoother was killed.
  Killing a service must never take its peers down, so every participant uses UDP, and every
  writer and reader has data sharing OFF: Fast DDS 2.9's default (AUTO) puts same-host samples of
  bounded types into /dev/shm segments guarded by the same interprocess mutexes, and under load a
  service died of "Interprocess mutex timeout when locking" with the UDP-only transport.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>roamer_udpv4</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>1048576</sendBufferSize>
        <receiveBufferSize>1048576</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="roamer_participant">
      <rtps>
        <userTransports>
          <transport_id>roamer_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <!-- A killed process disappears from discovery after 3 s; liveliness QoS below
                 detects a dead writer much sooner. -->
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- IMU, 400 Hz: reliable, keep the last 0.5 s so a briefly busy reader loses nothing. -->
    <data_writer profile_name="imu_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>200</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>20000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>500000000</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>100000000</nanosec></announcement_period></liveliness>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
    </data_writer>
    <data_reader profile_name="imu_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>200</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
    </data_reader>

    <!-- Radar velocity, one per beam (~63 Hz). -->
    <data_writer profile_name="radar_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <deadline><period><sec>0</sec><nanosec>100000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>500000000</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>100000000</nanosec></announcement_period></liveliness>
      </qos>
    </data_writer>
    <data_reader profile_name="radar_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>RELIABLE</kind></reliability></qos>
    </data_reader>

    <!-- LiDAR odometry, 10 Hz. -->
    <data_writer profile_name="lidar_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>50</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <deadline><period><sec>0</sec><nanosec>250000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>500000000</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>100000000</nanosec></announcement_period></liveliness>
      </qos>
    </data_writer>
    <data_reader profile_name="lidar_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>50</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>RELIABLE</kind></reliability></qos>
    </data_reader>

    <!-- State, 400 Hz (and the smoothed state at optimisation rate). -->
    <data_writer profile_name="state_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>40</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <deadline><period><sec>0</sec><nanosec>50000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>500000000</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>100000000</nanosec></announcement_period></liveliness>
      </qos>
    </data_writer>
    <data_reader profile_name="state_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>40</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>RELIABLE</kind></reliability></qos>
    </data_reader>
    <!-- For the planner and the controller: the newest state only, never a backlog. -->
    <data_reader profile_name="state_reader_control">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <deadline><period><sec>0</sec><nanosec>50000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>1</sec></lease_duration></liveliness>
      </qos>
    </data_reader>

    <!-- Sensor status: late joiners get the latest status at once. -->
    <data_writer profile_name="status_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability></qos>
    </data_writer>
    <data_reader profile_name="status_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability></qos>
    </data_reader>

    <!-- Estimator status (fusion smoother, ~10 Hz): the newest one only; volatile (a late joiner
         waits at most 0.1 s for the next). -->
    <data_writer profile_name="estimator_status_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>RELIABLE</kind></reliability></qos>
    </data_writer>
    <data_reader profile_name="estimator_status_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>RELIABLE</kind></reliability></qos>
    </data_reader>

    <!-- Service health heartbeat, 1 Hz per process. -->
    <data_writer profile_name="health_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability></qos>
    </data_writer>
    <data_reader profile_name="health_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>20</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability></qos>
    </data_reader>

    <!-- The supervisor's copy of the newest state: a (re)started smoother receives it at once. -->
    <data_writer profile_name="state_backup_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability></qos>
    </data_writer>
    <data_reader profile_name="state_backup_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability></qos>
    </data_reader>

    <!-- Supervisor readers: request deadline and liveliness so that the middleware reports a
         silent or killed writer (on_requested_deadline_missed, on_liveliness_changed). -->
    <data_reader profile_name="supervisor_imu_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>50</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <deadline><period><sec>0</sec><nanosec>20000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>500000000</nanosec></lease_duration></liveliness>
      </qos>
    </data_reader>
    <data_reader profile_name="supervisor_radar_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>50</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <deadline><period><sec>0</sec><nanosec>100000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>500000000</nanosec></lease_duration></liveliness>
      </qos>
    </data_reader>
    <data_reader profile_name="supervisor_lidar_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>50</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <deadline><period><sec>0</sec><nanosec>250000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>500000000</nanosec></lease_duration></liveliness>
      </qos>
    </data_reader>
    <data_reader profile_name="supervisor_state_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>40</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <deadline><period><sec>0</sec><nanosec>50000000</nanosec></period></deadline>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>0</sec><nanosec>500000000</nanosec></lease_duration></liveliness>
      </qos>
    </data_reader>
    <!-- ROS 2 topics (rt/...): ROS 2's default QoS (rmw_qos_profile_default): reliable, volatile,
         keep last 10, no deadline or liveliness asked, so any ROS 2 node's default endpoints
         match (a best-effort "sensor data" subscriber matches the reliable writer too). -->
    <data_writer profile_name="ros2_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
    </data_writer>
    <data_reader profile_name="ros2_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
    </data_reader>
  </profiles>
</dds>
