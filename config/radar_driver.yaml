# roamer_radar_driver configuration. Every key is required unless marked optional; unknown keys are errors.
# Waveform (map size, bin resolutions) and sweep come from vehicle.yaml. Bin mapping and signs:
# Doppler bin k <-> v_d = (k - n_doppler/2) * doppler_res_mps; v_d = -u^T v_R, so static targets
# ahead of a vehicle driving forward read negative (services/radar_driver/README.md).
service:
  domain_id: 0              # DDS domain (ROAMER_DOMAIN_ID or --domain override it)
  health_period_s: 1.0      # ServiceHealth heartbeat period on roamer/health
  log_level: info           # optional: debug | info | warn | error
  realtime:                 # optional: thread scheduling per role (README "Real time"); not permitted → one log line, runs on
    lock_memory: false         # mlockall(MCL_CURRENT|MCL_FUTURE) where permitted (CAP_IPC_LOCK or LimitMEMLOCK=infinity)
    dds:  {policy: other, priority: 0, cpus: []}          # Fast DDS receive/event threads: background (no latency path here)
    main: {policy: other, priority: 0, nice: -5, cpus: []}  # beam source and radar DSP: below the latency path, above normal-priority work

radar:
  cfar:                     # 2-D CA-CFAR (paper "Filtering"; Richards ch. 6)
    guard_range: 2          # guard half-width along range [bins]
    guard_doppler: 2        # guard half-width along Doppler [bins]
    ref_range: 4            # reference cells beyond the guard, each side, range [bins]
    ref_doppler: 8          # reference cells beyond the guard, each side, Doppler [bins]
    pfa: 1.0e-4             # design false-alarm probability per cell
    edge: clip              # clip: clipped window, N and alpha per cell | skip: no detection at edges
    min_reference_cells: 16 # clip: cells with fewer reference cells never detect
  trim:                     # envelope used for voting (CFAR runs on it plus the window margin)
    min_range_m: 1.5        # nearer cells (zero-range leakage, bumper) do not vote [m]
    max_range_m: 100.0      # [m]
    min_radial_speed_mps: -20.0   # approaching: forward driving reads negative [m/s]
    max_radial_speed_mps: 5.0     # [m/s] (reversing)
    zero_doppler_notch_bins: 3    # columns |k - n/2| < this do not vote (0 = none): the sim has a zero-Doppler leakage ridge
    cfar_envelope_only: true      # false: CFAR on the whole map (same detections inside)
  consensus:
    min_detections_per_pixel: 3   # a pixel whose best column has fewer detections abstains
    pixel_tie: largest_speed      # lowest_bin | highest_bin | largest_speed | abstain
    pool_radius_bins: 1           # pixel bins within +-1 of a candidate support it (pooling on)
    min_votes: 6                  # supporters the mode needs (of 12 pixels)
    min_pixels: 6                 # voting pixels the beam needs
    consensus_tie: abstain        # tie between candidates with different supporters
  pointcloud:               # optional: Doppler point-cloud radars (roamer/radar/pointcloud_ego_velocity.h)
    min_range_m: 1.0              # nearer detections are dropped [m]
    max_range_m: 100.0            # [m]
    min_snr_db: -1.0e9            # weaker detections are dropped [dB]
    max_abs_radial_speed_mps: 40.0  # implausible range rates are dropped [m/s]
    ransac_iterations: 100        # 3-point minimal sets per scan
    inlier_threshold_mps: 0.15    # |v_d + u^T v_R| of an inlier [m/s]
    min_inliers: 8                # fewer: no consensus, scan not used
    min_azimuth_spread_deg: 10.0  # inliers spanning less azimuth: degenerate
    min_elevation_spread_deg: 2.0 # detections spanning less elevation: 2-D solve, v_z unobserved
    min_information_ratio: 1.0e-4 # lambda_min / lambda_max of H^T H below this: degenerate
    sigma_floor_mps: 0.02         # lower bound of the residual sigma in the covariance [m/s]
    max_radial_per_scan: 8        # inliers handed to the smoother's radial-speed factor (0 = all)
    seed: 1                       # RANSAC sampler seed (runs are reproducible)

source:
  kind: tcp                 # simulation | beam_file | tcp | pointcloud (the vehicle: tcp, an adapter in front of the radar; replays set simulation or pointcloud + dataset_dir)
  rate_factor: 1.0          # 1 = real time, 0 = as fast as possible (simulation, beam_file)
  dataset_dir: ""           # simulation, pointcloud: dataset folder (relative to this file's folder)
  beam_file: ""             # beam_file: .rbeam path (relative to this file's folder)
  start_beam: 0             # first beam index
  start_offset_s: 0.0       # simulation: skip the drive's first seconds (beams before are not replayed)
  start_at_unix_s: 0.0      # host time drive time start_offset_s is due (beam_file: the first replayed beam; 0 = at start); one anchor keeps replays in step
  max_beams: 0              # 0 = all
  stop_at_end: true         # finite sources: stop the service when done
  restamp_to_now: false     # stamp beams with host time at emission instead of their own
  tcp_bind_address: 127.0.0.1   # tcp: listen address (loopback by default)
  tcp_port: 5601            # tcp: listen port (0 = any free port, logged)
  tcp_idle_timeout_s: 5.0   # optional: tcp: a client silent this long is disconnected [s]
