#pragma once
// Exports a dataset folder (common/dataset/README.md) as a bag, through roamer_bag's generic
// encoder and the standard definitions:
//   /imu                 sensor_msgs/Imu          the decoded IMU samples (frame "imu"); log time =
//                                                 stamp + 1 ms (the offline runner's IMU arrival)
//   /lidar/odometry      nav_msgs/Odometry        lidar_odometry.tum, T_odom_lidar (frame "odom",
//                                                 child "lidar"); log time = stamp + the manifest's
//                                                 mean LiDAR latency
//   /radar/points        sensor_msgs/PointCloud2  point-cloud radar scans (frame "radar"), FLOAT32
//                                                 fields x y z velocity intensity (= SNR dB)
//   /ground_truth/pose   geometry_msgs/PoseStamped  truth.tum, T_world_imu (frame "world")
//   /ground_truth/twist  geometry_msgs/TwistStamped truth_velocity.csv, body velocity and rate
//                                                 (frame "imu")
// config/import/roamer_sim.yaml maps these topics back.
#include <cstdint>
#include <string>

#include "roamer/bag/bag_file.h"
#include "roamer/core/status.h"

namespace roamer::bag_export {

struct ExportOptions {
  std::string dataset_dir;
  std::string out_file;
  bag::BagFormat format = bag::BagFormat::kMcapRos2;
  std::string compression = "none";  ///< ROS 1: none|bz2|lz4; MCAP: none|zstd|lz4
  std::string imu_config;            ///< config/imu_can_reader.yaml (decodes the candump log)
};

struct ExportReport {
  uint64_t imu = 0, lidar = 0, radar_scans = 0, radar_points = 0, truth_poses = 0, truth_twists = 0;
  uint64_t bytes = 0;
};

/// Writes the bag; an error names what failed.
Result<ExportReport> ExportDataset(const ExportOptions& o);

}  // namespace roamer::bag_export
