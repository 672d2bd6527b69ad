# roamer_supervisor configuration. Every key is required unless marked optional; unknown keys are errors.
service:
  domain_id: 0              # DDS domain (ROAMER_DOMAIN_ID or --domain override it)
  health_period_s: 1.0      # ServiceHealth heartbeat period on roamer/health
  log_level: info           # optional: debug | info | warn | error
  realtime:                 # optional: thread scheduling per role (README "Real time"); not permitted → one log line, runs on
    lock_memory: false         # mlockall(MCL_CURRENT|MCL_FUTURE) where permitted (CAP_IPC_LOCK or LimitMEMLOCK=infinity)
    dds:  {policy: other, priority: 0, cpus: []}          # Fast DDS receive/event threads: background (no latency path here)
    main: {policy: other, priority: 0, cpus: []}          # sensor state machines, state backup

supervisor:
  publish_period_s: 0.05       # SensorStatus at 20 Hz, and at every change
  replay_rate_factor: 1.0      # 1 on the vehicle; N when a recorded drive is replayed N times faster
  state_backup_period_s: 0.1   # newest State republished on roamer/state_backup
  starved_after_s: 0.1         # optional: own 5 ms loop this late = host starved: silence is LATE, not dropout, for 1 s
  lidar:                       # LiDAR odometry at 10 Hz
    timeout_s: 0.25            # 2.5 periods without a message: dropout
    recover_count: 5           # consecutive timely messages before ok again
    late_lag_s: 0.4            # optional: arrival - sample time above this = LATE (arriving, not silent) [s]
    silent_timeout_s: 1.0      # optional: a late sensor (or on a starved host) is a dropout only after this silence [s]
  radar:                       # one RadarVelocity per beam (~63 Hz)
    timeout_s: 0.2
    recover_count: 10
    late_lag_s: 0.4
    silent_timeout_s: 1.0
  imu:                         # 400 Hz
    timeout_s: 0.05
    recover_count: 40
  state:                       # the smoother's output, 400 Hz
    timeout_s: 0.1
    recover_count: 40
    late_lag_s: 0.4            # State stamp (IMU time) behind the supervisor's IMU clock
    silent_timeout_s: 1.0
  lidar_consistency:           # odometry alive but wrong (slides or freezes)
    enabled: true
    window_s: 1.0              # both speeds averaged (median) over this window
    abs_tol_mps: 0.6
    rel_tol: 0.15
    hold_s: 1.0                # inconsistent this long → degraded
    clear_s: 2.0               # consistent this long → recovering
    min_samples: 5
  radar_quality:               # radar alive but useless
    min_valid_fraction: 0.3
    window_s: 2.0
    min_speed_mps: 2.0
  stamp_skew:                  # radar and LiDAR stamps against the IMU clock (hosts' clocks in step?)
    window_s: 2.0              # median lag (arrival on the IMU clock - stamp) over this window
    min_samples: 10
    max_ahead_s: 0.02          # median lag below -20 ms: the sensor host's clock is ahead
    max_lag_s: 0.5             # median lag above 0.5 s: its clock is behind (or latency too large)
