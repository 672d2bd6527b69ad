#pragma once
// The mapping file of roamer_import (MAP.yaml; examples per source under config/import/): which
// topic is which sensor, the field names, the frames and extrinsics, time offsets and the IMU's
// units and axes. Every key is documented in config/import/README.md; unknown keys are errors.
#include <string>

#include "roamer/bag/ros_types.h"
#include "roamer/core/lie.h"

namespace roamer::import {

enum class ImuAxes : uint8_t {
  kFlu = 0,  ///< x forward, y left, z up (the project's IMU frame, REP 103)
  kFrd = 1,  ///< x forward, y right, z down (NED-style): y and z flip
};

struct ImportMap {
  struct Imu {
    std::string topic;
    bool gyro_deg = false;      ///< gyro_unit: rad/s (false) | deg/s (true)
    bool accel_g = false;       ///< accel_unit: m/s^2 (false) | g (true, × 9.80665)
    ImuAxes axes = ImuAxes::kFlu;
    double time_offset_s = 0.0; ///< added to the stamps [s]
    bool use_log_time = false;  ///< stamp: header (false) | log (the recorder's receive time)
  } imu;
  struct Lidar {
    std::string topic;          ///< "" = none
    Pose3 T_imu_lidar;          ///< the odometry pose's child frame in the IMU frame
    double time_offset_s = 0.0;
  } lidar;
  struct Radar {
    std::string topic;          ///< "" = none
    std::string kind = "pointcloud";
    bag::PointFieldNames fields;
    double doppler_sign = 1.0;  ///< multiplies the stored speed into the range rate
    Pose3 T_imu_radar;
    double time_offset_s = 0.0;
  } radar;
  struct Truth {
    std::string topic;          ///< "" = none; PoseStamped or Odometry: T_world_imu
    std::string twist_topic;    ///< "" = none; TwistStamped in the IMU frame
    double time_offset_s = 0.0;
  } ground_truth;
  std::string vehicle;          ///< base vehicle file (the non-extrinsic keys); "" = config/vehicle.yaml
  /// Raw YAML of the extrinsics as written ({translation_m, rotation_*}), for vehicle.yaml.
  std::string T_imu_radar_yaml, T_imu_lidar_yaml;
};

/// Loads and checks a map file; throws config::ConfigError naming file and key.
ImportMap LoadImportMap(const std::string& path);

}  // namespace roamer::import
