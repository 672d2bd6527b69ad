#pragma once
// A self-contained synthetic drive for the smoother's tests and benchmark (no simulator):
// an analytic trajectory (rest, smooth ramp-up, winding hilly road with crab angle and 2.5 Hz
// body bumps), IMU samples from its exact derivatives plus white noise and constant biases,
// LiDAR relative poses from truth plus noise (reported covariance = the noise used), and radar
// beams on the EchoDrive sweep with Doppler from truth plus noise.
//
// Derivatives are central differences of the closed-form trajectory (h = 5e-4 s; truncation and
// rounding errors below 1e-4 m/s², two orders below the IMU noise).
#include <cstdint>
#include <random>
#include <vector>

#include "roamer/core/measurements.h"
#include "roamer/core/vehicle.h"

namespace roamer::smoother_test {

struct TruthSample {
  double t_s = 0.0;
  Pose3 T_world_imu;
  Vec3 v_world = Vec3::Zero();
  Vec3 a_world = Vec3::Zero();
  Vec3 omega_imu = Vec3::Zero();
};

struct DriveSpec {
  double rest_s = 2.0;          ///< initial rest [s]
  double ramp_s = 4.0;          ///< speed-up time [s]
  double cruise_mps = 8.0;      ///< path speed after the ramp [m/s]
  double crab_rad = 0.03;       ///< lateral slip amplitude (gives lateral body velocity) [rad]
  double bump_m = 0.004;        ///< vertical bump amplitude at 2.5 Hz (vibration) [m]
  Vec3 tilt_rpy_rad = Vec3(0.0, 0.0, 0.0);  ///< extra constant roll/pitch/yaw of the IMU mount
  double stop_at_s = -1.0;      ///< if > 0: the vehicle stops smoothly at this time and stays
};

/// The analytic trajectory.
class AnalyticDrive {
 public:
  explicit AnalyticDrive(const DriveSpec& spec) : spec_(spec) {}
  TruthSample At(double t_s) const;
  const DriveSpec& spec() const { return spec_; }

 private:
  /// Path parameter τ(t) [m] (distance-like), position and rotation at t.
  double Tau(double t) const;
  Vec3 Position(double t) const;
  Mat3 Rotation(double t) const;
  DriveSpec spec_;
};

struct NoiseSpec {
  double accel_sigma_mps2 = 0.0118;   ///< per sample (5.9e-4 /√Hz at 400 Hz)
  double gyro_sigma_radps = 0.00244;  ///< per sample (1.22e-4 /√Hz at 400 Hz)
  Vec3 accel_bias_mps2 = Vec3(0.01, -0.012, 0.008);
  Vec3 gyro_bias_radps = Vec3(0.0015, -0.001, 0.002);
  double lidar_rot_sigma_rad = 0.002;   ///< per relative pose, each axis
  double lidar_trans_sigma_m = 0.01;
  double radar_sigma_mps = 0.05;
  double gravity_mps2 = 9.80665;
};

struct StreamItem {
  enum Kind { kImu, kLidar, kRadar } kind;
  int64_t arrival_ns = 0;  ///< when the smoother receives it (sample time + latency)
  ImuSample imu;
  LidarOdometryMeasurement lidar;
  RadarVelocityMeasurement radar;
};

struct SyntheticData {
  std::vector<TruthSample> truth;  ///< at every IMU sample
  std::vector<ImuSample> imu;
  std::vector<LidarOdometryMeasurement> lidar;
  std::vector<RadarVelocityMeasurement> radar;
};

/// Generates duration_s of data (t = 0 … duration) with a fixed seed. Stamps are t·1e9 ns plus
/// a 1e12 ns epoch, LiDAR scans at 10 Hz offset by 33 ms from the IMU grid.
SyntheticData Generate(const AnalyticDrive& drive, const VehicleParams& vehicle,
                       const NoiseSpec& noise, double duration_s, uint32_t seed);

/// Time-ordered arrival stream: IMU with no latency, LiDAR with lidar_latency_s, radar with
/// radar_latency_s. Ties keep IMU first.
std::vector<StreamItem> MakeStream(const SyntheticData& d, double lidar_latency_s,
                                   double radar_latency_s);

constexpr int64_t kEpochNs = 1'000'000'000'000;
inline int64_t StampOf(double t_s) { return kEpochNs + static_cast<int64_t>(std::llround(t_s * 1e9)); }
inline double TimeOf(int64_t stamp_ns) { return static_cast<double>(stamp_ns - kEpochNs) * 1e-9; }

/// The default test vehicle: config/vehicle.yaml's extrinsics and IMU spec, hard-coded so unit
/// tests do not read files.
VehicleParams TestVehicle();

}  // namespace roamer::smoother_test
