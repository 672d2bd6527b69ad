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

#include "roamer/core/radar_points.h"
#include "roamer/dataset/dataset.h"
#include "roamer/formats/input_log.h"
#include "roamer/lidar/chain.h"
#include "roamer/radar/pointcloud_ego_velocity.h"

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
  /// Radar front-end: "beams" (EchoDrive range-Doppler maps, simulated datasets), "pointcloud"
  /// (Doppler point clouds: radar_points.csv of an imported dataset, or rendered from a simulated
  /// dataset's scene by the point-cloud radar model), "auto" (pointcloud for an imported dataset,
  /// beams otherwise).
  std::string radar_source = "auto";
};

struct InputReport {
  size_t imu_samples = 0, imu_parse_errors = 0;
  size_t lidar_poses = 0, lidar_factors = 0, lidar_withheld = 0, lidar_rejected = 0;
  size_t radar_beams = 0, radar_valid = 0;   ///< point clouds: scans, and radial speeds fed
  size_t radar_scans_degenerate = 0, radar_scans_no_consensus = 0, radar_points_dropped = 0;
  std::string radar_source;                   ///< what was used: beams | pointcloud
  double lidar_latency_s = 0.0;
};

/// Builds the merged event stream. Throws std::runtime_error with a clear message on bad input.
std::vector<formats::InputEvent> BuildInputs(const InputOptions& o, InputReport* report);

/// The dataset's IMU samples: imu_samples.log of an imported dataset, or the candump log through
/// the IMU/CAN reader's Xsens pipeline. Throws on bad input.
std::vector<ImuSample> DatasetImu(const dataset::Dataset& ds, const std::string& imu_config, size_t* parse_errors);
/// The dataset's point-cloud radar scans (radar_driver::LoadDatasetPointClouds). Throws.
std::vector<RadarPointCloud> DatasetPointClouds(const dataset::Dataset& ds);
/// The point-cloud front-end over scans: the radial-speed measurements for the smoother.
std::vector<RadarVelocityMeasurement> PointCloudRadar(const std::vector<RadarPointCloud>& scans,
                                                      const radar::PointCloudEgoVelocityParams& p, InputReport* report);

/// Synthesises and processes every beam of the dataset (threads > 1 split the beams).
std::vector<RadarVelocityMeasurement> ComputeRadar(const std::string& dataset_dir, const std::string& radar_config,
                                                   int threads);
/// Reads the R events of an input log (other events are ignored).
std::vector<RadarVelocityMeasurement> ReadRadarLog(const std::string& path);
/// Reads a whole input log in order.
std::vector<formats::InputEvent> ReadInputLog(const std::string& path);

}  // namespace roamer::offline
