# roamer_imu_can_reader configuration. Every key is required unless marked optional; unknown keys are errors.
service:
  domain_id: 0              # DDS domain (ROAMER_DOMAIN_ID or --domain override it)
  health_period_s: 1.0      # ServiceHealth heartbeat period on roamer/health
  log_level: info           # optional: debug | info | warn | error
  realtime:                 # optional: thread scheduling per role (README "Real time"); not permitted → one log line, runs on
    lock_memory: true          # mlockall(MCL_CURRENT|MCL_FUTURE) where permitted (CAP_IPC_LOCK or LimitMEMLOCK=infinity)
    dds:  {policy: fifo, priority: 50, cpus: []}          # Fast DDS receive and event threads (discovery, heartbeats): below the CAN loop
    main: {policy: fifo, priority: 60, cpus: []}          # the CAN loop: read a frame, decode, publish the IMU sample

source: socketcan           # socketcan | candump (replay a log, e.g. --set source=candump --set candump.path=...) | ros2_imu

# Xsens MTi 600-series CAN output, as configured on the sensor (MT Manager → CAN output settings).
xsens:
  extended_id: false        # ids are 29-bit (CAN 2.0B) instead of 11-bit
  ids:                      # hex (0x..) or decimal
    sample_time: 0x005      # SampleTimeFine, u32
    group_counter: 0x006    # GroupCounter, u16
    status_word: 0x011      # StatusWord, u32
    rate_of_turn: 0x032     # RateOfTurn, 3 × i16
    acceleration: 0x034     # Acceleration, 3 × i16
    # optional, only if enabled on the sensor (then every sample must carry them):
    # delta_v: 0x031
    # delta_q: 0x033
    # free_acceleration: 0x035
    # temperature: 0x051
  accel_lsb_mps2: 0.00390625    # 2^-8 m/s² per LSB
  gyro_lsb_radps: 0.001953125   # 2^-9 rad/s per LSB
  # delta_v_lsb_mps, delta_q_lsb, free_accel_lsb_mps2, temperature_lsb_degc: optional scales
  sample_time_tick_s: 1.0e-4    # SampleTimeFine counts at 10 kHz
  output_rate_hz: 400.0         # configured output rate; checked against the data at start-up

# SampleTime → host clock: lower-envelope (minimum-delay) line fit over a sliding window.
clock:
  window_s: 30.0            # optional: fit window [s]
  bin_s: 0.25               # optional: min-filter bin [s]
  max_drift_ppm: 500.0      # optional: fitted rate clamped to 1 ± this
  reset_threshold_s: 0.5    # optional: |Δsensor − Δhost| above this = sensor restart [s]
  check_samples: 40         # optional: samples for the tick-unit/rate check
  period_tolerance: 0.1     # optional: relative period mismatch allowed by the check
  latency_s: 0.0            # optional: known constant transport latency subtracted [s]

socketcan:
  interface: can0
  receive_error_frames: true    # optional: count bus-off / controller / protocol error frames
  receive_buffer_bytes: 0       # optional: SO_RCVBUF, 0 = kernel default
  reconnect_min_s: 0.1          # optional: first re-open delay after the interface went down
  reconnect_max_s: 5.0          # optional: backoff cap

candump:
  path: ""                  # candump -l log to replay (source: candump)
  rate_factor: 1.0          # optional: 1 real time, 2 twice as fast, 0 as fast as possible
  start_offset_s: 0.0       # optional: skip the log's first seconds
  start_at_unix_s: 0.0      # optional: host time at which log time first + start_offset_s is due (0 = at start)
  duration_s: 0.0           # optional: replay only this many seconds of log (0 = all)
  restamp_to_now: false     # optional: shift stamps so the replay starts "now"
  stop_at_end: true         # optional: stop the service at the end of the log
  wait_for_subscribers_s: 0.0  # optional: hold the replay until a reader matched (at most this long)

# source ros2_imu: sensor_msgs/Imu from a ROS 2 driver (README "With a ROS 2 stack"); the rate
# (xsens.output_rate_hz, checked against vehicle imu.rate_hz) and, for stamp mapped, clock: apply.
ros2:                       # optional unless source is ros2_imu
  topic: /imu/data          # ROS 2 name; DDS topic rt/imu/data, QoS reliable, volatile, keep last 10
  stamp: header             # header: header.stamp is host time (ROS time) | mapped: a sensor clock, mapped as SampleTime is
  frame_id: ""              # expected header.frame_id; "" = the first message's (a change is dropped)
  max_future_s: 0.1         # stamp: header: a stamp later than the arrival + this is dropped [s]
