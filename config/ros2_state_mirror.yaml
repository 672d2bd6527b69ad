# roamer_ros2_state_mirror configuration: roamer/state for ROS 2 tools (README "With a ROS 2
# stack"). The unit is not part of roamer.target: enable it where a ROS 2 stack listens
# (systemctl enable --now roamer-ros2-state-mirror). The ROS 2 side must use the same domain
# (ROS_DOMAIN_ID = our domain_id / ROAMER_DOMAIN_ID). Unknown keys are errors.
service:
  domain_id: 0              # DDS domain (ROAMER_DOMAIN_ID or --domain override it)
  health_period_s: 1.0      # ServiceHealth heartbeat period on roamer/health
  log_level: info           # optional: debug | info | warn | error
  realtime:                 # optional: thread scheduling per role (README "Real time"); not permitted → one log line, runs on
    lock_memory: false         # mlockall(MCL_CURRENT|MCL_FUTURE) where permitted (CAP_IPC_LOCK or LimitMEMLOCK=infinity)
    dds:  {policy: other, priority: 0, cpus: []}          # Fast DDS receive/event threads: background (no latency path here)
    main: {policy: other, priority: 0, cpus: []}          # mirror loop

mirror:
  odometry_topic: /roamer/odometry   # ROS 2 name; DDS topic rt/roamer/odometry (nav_msgs/Odometry)
  odometry_rate_hz: 100.0            # decimated from the 400 Hz state on its sample times
  tf_topic: /tf                      # ROS 2 name; DDS topic rt/tf (tf2_msgs/TFMessage)
  tf_rate_hz: 10.0                   # world -> body transform rate; 0 = none
  world_frame_id: roamer_world       # our world frame (x east, y north, z up; restarts at 0 on an in-motion init)
  body_frame_id: roamer_imu          # our IMU frame (x forward, y left, z up)
