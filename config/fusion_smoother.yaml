# roamer_fusion_smoother configuration. Every key is required unless marked optional; unknown keys are errors.
service:
  domain_id: 0              # DDS domain (ROAMER_DOMAIN_ID or --domain override it)
  health_period_s: 1.0      # ServiceHealth heartbeat period on roamer/health
  log_level: info           # optional: debug | info | warn | error
  realtime:                 # optional: thread scheduling per role (README "Real time"); not permitted → one log line, runs on
    lock_memory: true          # mlockall(MCL_CURRENT|MCL_FUTURE) where permitted (CAP_IPC_LOCK or LimitMEMLOCK=infinity)
    dds:  {policy: fifo, priority: 55, cpus: []}          # Fast DDS receive threads: the IMU listener propagates and publishes State (the output path)
    main: {policy: other, priority: 0, nice: -5, cpus: []}  # the solver (Ceres), logging, heartbeat: below the output path, above normal-priority work

# The fixed-lag smoother (roamer/estimation/smoother_params.h documents each value).
smoother:
  mode: LRI                   # LI | RI | LRI: which factors are active
  radar_factor: radial        # forward (paper, v_fwd = -v_d/cos az) | radial (3-D, along the beam)
  node_policy: grid           # grid (node_period_s + a node per LiDAR scan) | per_imu (paper)
  node_period_s: 0.1          # grid node spacing [s]
  min_node_gap_s: 0.05        # a LiDAR-scan node this close to a free grid node replaces it [s]
  solve_period_s: 0.1         # per_imu policy: optimise this often [s]
  lag_s: 1.5                  # fixed lag; older nodes are marginalised into a prior [s]
  max_iterations: 4           # Ceres LM iterations per solve (fixed cap: deterministic)
  initial_trust_region_radius: 1.0e10  # LM start (Ceres default 1e4 throttled the solves: ~20 iterations to converge)
  accel_noise_scale: 40.0     # x datasheet accel noise density: vehicle vibration and shocks (see smoother_params.h)
  gyro_noise_scale: 10.0      # x datasheet gyro noise density
  imu_bias_walk_scale: 10.0   # x datasheet bias random walks
  linear_solver: sparse_normal_cholesky  # Ceres (| dense_schur | dense_qr), or block_elimination: the window's own block solve, ~3x faster on the grid (README "Smoother speed")
  compute_covariance: true    # pose/velocity covariance of the newest node after each solve
  relinearize_threshold: 0.01 # block_elimination: a term whose nodes moved < this per tangent component (rad, m, m/s, bias units) since its last evaluation adds its linear model instead (0: every moved term evaluated; README "Smoother speed")
  lidar_huber_scale: 3.55     # Huber threshold on the whitened 6-d LiDAR residual norm [sigma]: sqrt(chi2_6(0.95)); 1.0 made LI diverge
  radar_huber_scale: 1.0      # Huber scale on the whitened radar residual [sigma]
  radar_sigma_mps: 0.1        # radar speed noise [m/s]
  lidar_cov_scale: 1.0        # multiplies the covariance the LiDAR odometry reports
  radar_max_abs_speed_mps: 40.0   # beams reading more are rejected [m/s]
  restart_covariance_inflation: 4.0  # restart-in-motion prior covariance multiplier
  prior:                      # priors at static initialisation
    roll_pitch_sigma_rad: 0.02
    yaw_sigma_rad: 0.001      # yaw gauge
    position_sigma_m: 0.001   # position gauge
    velocity_sigma_mps: 0.02
    accel_bias_sigma_mps2: 0.05
    gyro_bias_sigma_radps: 0.002
  repropagate:                # re-integrate a preintegration when the bias moved further
    accel_bias_mps2: 0.02
    gyro_bias_radps: 0.002
  init:                       # static initialisation from a rest segment
    duration_s: 1.0
    max_accel_std_mps2: 0.08
    max_gyro_std_radps: 0.01
    max_gyro_mean_radps: 0.05
    min_gravity_mps2: 9.0
    max_gravity_mps2: 10.6
    in_motion:                # no prior and moving (RI/LRI): velocity and tilt from radar speeds + IMU
      enabled: true
      window_s: 0.6           # beams and IMU used [s] (one sweep is ~0.3 s)
      delay_s: 1.0            # not before this much IMU time since the first sample: a state backup wins
      min_beams: 20           # valid beams in the window
      min_azimuth_span_rad: 0.35  # azimuth spread of those beams [rad]
      min_speed_mps: 1.5      # slower: wait for a standstill instead [m/s]
      max_residual_rms_mps: 0.25  # radial-speed fit residual RMS allowed (movers, bad beams) [m/s]
      gravity_mps2: 9.80665   # not measurable in motion [m/s^2]
      tilt_sigma_rad: 0.03    # roll/pitch prior sigma [rad]
      velocity_sigma_mps: 0.15    # velocity prior sigma floor per axis [m/s]
      gyro_bias_sigma_radps: 0.005  # gyro bias prior sigma around 0 [rad/s]
  standstill:                 # zero-velocity updates at rest (IMU quiet AND radar ~0)
    enabled: true
    window_s: 0.3
    max_accel_std_mps2: 0.05
    max_gyro_std_radps: 0.008
    max_radar_speed_mps: 0.12
    radar_window_s: 0.3
    zero_velocity_sigma_mps: 0.005
    zero_motion_sigma_rad: 0.0001
    zero_motion_sigma_m: 0.001
  degradation:                # optional block: degrade on purpose when the service falls behind (degradation.h)
    enabled: true             # the service tells its load (queue); offline follows only a replayed log's load events
    solve_budget_s: 0.0       # > 0: a solve longer than this [s] is overload too (wall clock: an input-log replay then differs)
    max_backlog: 200          # input events waiting beyond this is overload (~0.4 s of input)
    max_behind_s: 0.25        # an IMU sample waiting longer than this before it is fed is overload [s]
    raise_after_s: 0.3        # overloaded this long (IMU time) -> one level up [s]
    lower_after_s: 2.0        # caught up this long -> one level down [s]
    reduced_iterations: 2     # level >= 1: Ceres iteration cap
    solve_every_nodes: 3      # level >= 2: a solve every this many nodes
    radar_keep_one_in: 3      # level 3: one valid radar beam in this many is used
  calibration:                # online calibration states (README "Calibration"): off until the figures say otherwise
    radar_time_offset: false  # estimate the radar time offset (a beam stamped t was taken at t - offset)
    lidar_time_offset: false  # estimate the LiDAR odometry time offset (a pose stamped t was taken at t - offset)
    radar_rotation: false     # estimate the yaw of R_imu_radar = R_nominal Exp(dphi)
    radar_rotation_roll_pitch: false  # ... and its roll and pitch
    prior_sigma_radar_time_offset_s: 0.05   # prior sigma around 0 [s]
    prior_sigma_radar_rotation_rad: 0.05    # prior sigma per axis around 0 [rad]
    prior_sigma_lidar_time_offset_s: 0.05   # prior sigma around 0 [s]
    radar_time_offset_random_walk_s_per_sqrt_s: 0.0   # random walk [s/sqrt(s)]; 0: a constant
    radar_rotation_random_walk_rad_per_sqrt_s: 0.0    # per estimated axis [rad/sqrt(s)]
    lidar_time_offset_random_walk_s_per_sqrt_s: 0.0   # [s/sqrt(s)]
    min_accel_mps2: 0.5       # time offsets held while the window's max dv/dt between nodes is below [m/s^2]
    min_yaw_rate_radps: 0.1   # RI: mounting yaw held while the window's max yaw rate is below [rad/s]
    min_speed_mps: 1.0        # roll/pitch (and in LRI the yaw) held while the window's min speed is below [m/s]

# The service around the smoother (services/fusion_smoother).
node:
  record_inputs: ""           # optional: write every input, in the order fed, to this file (exact offline replay)
  use_prior_state: true       # a restarted smoother starts from the supervisor's roamer/state_backup
  max_prior_age_s: 3.0        # ... if that state is at most this old (vs the newest IMU sample)
  follow_sensor_status: true  # LiDAR dropout/degraded and radar dropout from roamer/sensor_status
  output_thread: true         # 400 Hz State propagated in the IMU callback: solves never delay it
  max_input_queue: 1000       # optional: input events waiting for the solver beyond this are dropped and counted
  status_period_s: 0.1        # optional: roamer/estimator_status period [s]
