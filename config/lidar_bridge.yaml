# roamer_lidar_bridge configuration: poses of an external LiDAR-inertial odometry → relative
# motion in the IMU frame on "roamer/lidar_odometry" (common/lidar/README.md). The extrinsics
# T_imu_lidar and the LiDAR rate come from the vehicle file (--vehicle, default beside this one).
# Every key is required unless marked optional; unknown keys are errors.
service:
  domain_id: 0              # DDS domain (ROAMER_DOMAIN_ID or --domain override it)
  health_period_s: 1.0      # ServiceHealth heartbeat period on roamer/health
  log_level: info           # optional: debug | info | warn | error
  realtime:                 # optional: thread scheduling per role (README "Real time"); not permitted → one log line, runs on
    lock_memory: false         # mlockall(MCL_CURRENT|MCL_FUTURE) where permitted (CAP_IPC_LOCK or LimitMEMLOCK=infinity)
    dds:  {policy: other, priority: 0, cpus: []}          # Fast DDS receive/event threads: background (no latency path here)
    main: {policy: other, priority: 0, cpus: []}          # odometry source

bridge:                            # optional
  wait_for_subscribers_s: 0.0      # replay: wait up to this for a matched reader first [s]
  stop_at_end: true                # file source: stop the service (exit 0) after the last pose

source:
  type: tum_file                   # tum_file | udp | ros2_odometry
  file:                            # a TUM pose stream "t x y z qx qy qz qw" (absolute T_odom_lidar)
    path: ../out/demo/dataset/lidar_odometry.tum   # relative to this file; --set source.file.path=...
    mode: realtime                 # realtime | rate | as_fast_as_possible
    rate_factor: 1.0               # mode rate: 2 = twice as fast as recorded
    start_offset_s: 0.0            # skip poses earlier than the first stamp + this [s]
    output_latency_s: 0.0          # release each pose this long after its sample time [s]
    start_at_unix_s: 0.0           # host time the first replayed pose is due; 0 = at start [s]
    quat_unit_tol: 1.0e-3          # lines with | |q| - 1 | above are rejected
  udp:                             # datagrams as in common/lidar/README.md ("Datagram format")
    bind_address: 127.0.0.1        # loopback by default; the vehicle network address on the car
    port: 47011
    receive_buffer_bytes: 1048576
  ros2:                            # nav_msgs/Odometry of a ROS 2 odometry (README "With a ROS 2 stack")
    topic: /Odometry               # ROS 2 name; DDS topic rt/Odometry, QoS reliable, volatile, keep last 10
    child_frame_to_imu: T_imu_lidar  # the message's child frame in the IMU frame: T_imu_lidar (vehicle.yaml) | identity | custom
    # custom_T_imu_child: {translation_m: [0, 0, 0], rotation_rpy_deg: [0, 0, 0]}   # with custom
    frame_id: ""                   # expected header.frame_id; "" = any (a change is an odometry reset)
    child_frame_id: ""             # expected child_frame_id; "" = the first message's
    queue_depth: 100               # messages held between the DDS callback and the chain

chain:
  quat_unit_tol: 1.0e-3            # poses with | |q| - 1 | above are rejected
  out_of_order_tol_s: 1.0          # stamp back by <= this: late pose (dropped); more: reset [s]
  max_gap_s: 1.0                   # a longer silence starts a new chain [s]
  max_speed_mps: 50.0              # origin-jump test: |dp| > max_speed * dt + jump_margin_m
  max_rate_radps: 5.0              # origin-jump test: |dtheta| > max_rate * dt + jump_margin_rad
  jump_margin_m: 0.5
  jump_margin_rad: 0.2
  min_quality: 0.0                 # poses reporting a lower quality are dropped

covariance:                        # of the [rot; trans] increment, LiDAR frame, rotated to IMU
  mode: constant                   # constant | scaled_by_dt | from_source
  rot_sigma_rad: 0.002             # per axis, for one nominal period
  trans_sigma_m: 0.02              # per axis, for one nominal period
  # nominal_period_s: 0.1          # default 1 / vehicle lidar.rate_hz

withhold:                          # dropout emulation (ROAMER Sec. IV-C): no factors in the window
  enabled: false
  start_s: 50.0                    # after the first pose [s]
  end_s: 80.0
