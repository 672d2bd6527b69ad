#pragma once
// Offline-style driver for the smoother tests: feeds a time-ordered arrival stream into a
// FixedLagSmoother (optionally withholding LiDAR in a dropout window, as the paper does, and
// telling the smoother), collects the IMU-rate and smoothed outputs, and scores them against the
// synthetic truth.
#include <cmath>
#include <functional>
#include <vector>

#include "roamer/estimation/smoother.h"
#include "synthetic_drive.h"

namespace roamer::smoother_test {

struct RunOptions {
  double lidar_dropout_from_s = -1.0;  ///< LiDAR not delivered in [from, to] (sample time)
  double lidar_dropout_to_s = -1.0;
  double start_s = -1.0;               ///< skip stream items with sample time before this
  double stop_s = 1e9;                 ///< stop after this sample time
  /// Called before each item is fed (e.g. to start a restart); return false to skip the item.
  std::function<bool(const StreamItem&)> hook;
};

struct RunResult {
  std::vector<estimation::EstimatorState> states;    ///< IMU-rate outputs
  std::vector<estimation::SmoothedOutput> smoothed;  ///< per solve
};

/// Smoother parameters for the synthetic drive: its IMU is the datasheet's white noise and bias
/// walk without the vehicle vibration the default scales account for (smoother_params.h), so the
/// estimator is told so; radar σ 0.05 m/s as the drive's radar noise.
estimation::SmootherParams SyntheticDriveParams(estimation::FusionMode mode);

RunResult RunStream(estimation::FixedLagSmoother& s, const std::vector<StreamItem>& stream,
              const RunOptions& opt = {});

/// Yaw + translation aligning the estimator's world to the truth's (the estimator starts with
/// yaw 0 at the origin), computed at the first output state.
struct Alignment {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();
  Vec3 ApplyVec(const Vec3& v) const { return R * v; }
  Vec3 ApplyPoint(const Vec3& x) const { return R * x + p; }
};
Alignment AlignAt(const estimation::EstimatorState& first, const TruthSample& truth);

struct ErrorStats {
  double v_world_rmse = 0.0;    ///< |v_est − v_true| RMS, world (includes yaw drift) [m/s]
  double v_body_rmse = 0.0;     ///< |R_estᵀv_est − R_trueᵀv_true| RMS, body frame [m/s]
  double v_body_max = 0.0;      ///< max of the same [m/s]
  double v_fwd_rmse = 0.0;      ///< body x (of the body-frame error) [m/s]
  double v_lat_rmse = 0.0;      ///< body y [m/s]
  double v_vert_rmse = 0.0;     ///< body z [m/s]
  double v_lat_max = 0.0;       ///< max |body y error| [m/s]
  double v_world_max = 0.0;     ///< max |v error| [m/s]
  double pos_final = 0.0;       ///< |p error| at the last state [m]
  double pos_max = 0.0;         ///< max |p error| [m]
  double rot_max_deg = 0.0;     ///< max rotation error (after alignment) [deg]
  int samples = 0;
};

/// Scores the IMU-rate states with sample time in [from_s, to_s].
ErrorStats Score(const std::vector<estimation::EstimatorState>& states,
                 const SyntheticData& d, const Alignment& align, double from_s, double to_s);

/// The truth sample at a stamp (nearest IMU sample).
const TruthSample& TruthAt(const SyntheticData& d, int64_t stamp_ns);

}  // namespace roamer::smoother_test
