# roamer_radar_driver configuration. Every key is required unless marked optional; unknown keys are errors.
# Waveform (map size, bin resolutions) and sweep come from vehicle.yaml. Bin mapping and signs:
# Doppler bin k <-> v_d = (k - n_doppler/2) * doppler_res_mps; v_d = -u^T v_R, so static targets
# ahead of a vehicle driving forward read negative (services/radar_driver/README.md).
service:
  domain_id: 0              # DDS domain (ROAMER_DOMAIN_ID or --domain override it)
  health_period_s: 1.0      # ServiceHealth heartbeat period on roamer/health
  log_level: info           # optional: debug | info | warn | error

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

source:
  kind: simulation          # simulation | beam_file | tcp
  rate_factor: 1.0          # 1 = real time, 0 = as fast as possible (simulation, beam_file)
  dataset_dir: ""           # simulation: dataset folder (relative to this file's folder)
  beam_file: ""             # beam_file: .rbeam path (relative to this file's folder)
  start_beam: 0             # first beam index
  start_offset_s: 0.0       # simulation: skip the drive's first seconds (beams before are not replayed)
  start_at_unix_s: 0.0      # host time drive time start_offset_s is due (beam_file: the first replayed beam; 0 = at start); one anchor keeps replays in step
  max_beams: 0              # 0 = all
  stop_at_end: true         # finite sources: stop the service when done
  restamp_to_now: false     # stamp beams with host time at emission instead of their own
  tcp_bind_address: 127.0.0.1   # tcp: listen address (loopback by default)
  tcp_port: 5601            # tcp: listen port (0 = any free port, logged)
