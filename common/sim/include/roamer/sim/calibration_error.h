#pragma once
// CalibrationError: how the simulated truth differs from the nominal calibration in vehicle.yaml.
// Every service and tool keeps reading the nominal vehicle.yaml; only the simulator (dataset
// writer, radar beam / point-cloud sources rebuilding the drive from the dataset's scenario.yaml)
// applies these errors, and the dataset manifest records them as `calibration_truth`.
//
// Conventions (the IMU clock is the reference; the IMU's own stamps are exact):
//  - Time offset δt(t) = offset_s + drift_s_per_s · t, t seconds since drive start. A radar beam or
//    LiDAR pose stamped t (host clock, t seconds after drive start) was TAKEN at t − δt(t): a
//    positive offset is a stamp that is late by δt (unmodelled latency). An estimator that wants
//    the state at the measurement instant evaluates it at stamp − δt.
//  - Radar mounting rotation: the true R_imu_radar = R_imu_radar,nominal · Rz(yaw) Ry(pitch)
//    Rx(roll) (the error is a rotation of the radar frame about its own axes; a positive yaw turns
//    the radar's boresight to its left). The lever arm p_imu_radar is not changed.
#include "roamer/core/lie.h"
#include "roamer/core/status.h"

namespace roamer::sim {

struct CalibrationError {
  Vec3 radar_rpy_deg = Vec3::Zero();        ///< radar mounting rotation error roll, pitch, yaw [deg]
  double radar_time_offset_s = 0.0;         ///< radar stamp lateness at drive start [s]
  double radar_time_drift_s_per_s = 0.0;    ///< its linear drift [s/s]
  double lidar_time_offset_s = 0.0;         ///< LiDAR odometry stamp lateness at drive start [s]
  double lidar_time_drift_s_per_s = 0.0;    ///< its linear drift [s/s]

  /// Ranges: |rpy| ≤ 10°, |offset| ≤ 0.5 s, |drift| ≤ 1e-3 s/s (1000 ppm).
  Status Validate() const;
  /// True when any error is non-zero.
  bool Any() const;
  /// The true radar extrinsic from the nominal one.
  Pose3 TrueImuRadar(const Pose3& T_imu_radar_nominal) const;
  /// δt_radar(t) and δt_lidar(t) [s], t seconds since drive start.
  double RadarOffsetAt(double t_s) const { return radar_time_offset_s + radar_time_drift_s_per_s * t_s; }
  double LidarOffsetAt(double t_s) const { return lidar_time_offset_s + lidar_time_drift_s_per_s * t_s; }
  /// The instant a radar beam / LiDAR pose stamped t_s was taken, t_s − δt(t_s), held inside the
  /// drive [0, duration_s] (the vehicle rests at both ends, so the held state is the true one).
  double RadarTakenAt(double t_s, double duration_s) const;
  double LidarTakenAt(double t_s, double duration_s) const;
};

}  // namespace roamer::sim
