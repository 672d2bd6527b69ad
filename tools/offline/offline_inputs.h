#pragma once
// The inputs of the estimator for a simulated dataset, made with the same code paths as the
// services: IMU decoded from the CAN log by the Xsens pipeline of the IMU/CAN reader, LiDAR turned
// into IMU-frame relative poses by the bridge's chain, radar beams synthesised by the simulator's
// beam source and reduced by the radar driver's beam processor. Events are merged in the order
// they would arrive at the smoother on the vehicle: IMU at its stamp + 1 ms, radar at its stamp
// + 9 ms (the rest of the 15.8 ms dwell plus processing), LiDAR at its stamp + the dataset's mean
// odometry latency. Ties keep the order IMU, radar, LiDAR.
#include <string>
#include <vector>

#include "roamer/formats/input_log.h"
#include "roamer/lidar/chain.h"

namespace roamer::offline {

struct InputOptions {
  std::string dataset_dir;
  std::string imu_config;     ///< config/imu_can_reader.yaml (Xsens ids, scales, clock)
  std::string lidar_config;   ///< config/lidar_bridge.yaml (chain params)
  std::string radar_config;   ///< config/radar_driver.yaml (CFAR/consensus params)
  std::string radar_log;      ///< precomputed radar measurements (input log with R lines); "" = compute
  bool lidar_dropout = false; ///< withhold LiDAR factors in [dropout_start_s, dropout_end_s]
  double dropout_start_s = 50.0;
  double dropout_end_s = 80.0;
  int radar_threads = 1;      ///< threads for synthesis + processing when radar_log is empty
};

struct InputReport {
  size_t imu_samples = 0, imu_parse_errors = 0;
  size_t lidar_poses = 0, lidar_factors = 0, lidar_withheld = 0, lidar_rejected = 0;
  size_t radar_beams = 0, radar_valid = 0;
  double lidar_latency_s = 0.0;
};

/// Builds the merged event stream. Throws std::runtime_error with a clear message on bad input.
std::vector<formats::InputEvent> BuildInputs(const InputOptions& o, InputReport* report);

/// Synthesises and processes every beam of the dataset (threads > 1 split the beams).
std::vector<RadarVelocityMeasurement> ComputeRadar(const std::string& dataset_dir, const std::string& radar_config,
                                                   int threads);
/// Reads the R events of an input log (other events are ignored).
std::vector<RadarVelocityMeasurement> ReadRadarLog(const std::string& path);
/// Reads a whole input log in order.
std::vector<formats::InputEvent> ReadInputLog(const std::string& path);

}  // namespace roamer::offline
