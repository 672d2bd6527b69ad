#pragma once
// Detects LiDAR odometry that is alive but wrong (sliding or frozen in dust or featureless
// terrain): the speed it implies is compared over a short window with the radar's forward speed
// (an independent measurement) and, when radar is unavailable, with the estimator's forward speed
// (which LiDAR itself influences, hence only the fallback).
//
//   implied speed   v_L = |Δp| / Δt of each relative pose (IMU frame)
//   reference       v_R = median of valid radar forward speeds in the window (or estimator |v_body,x|)
//   inconsistent if |median(v_L) − v_R| > abs_tol + rel_tol · v_R, over window_s
//   DEGRADED after hold_s of inconsistency; cleared after clear_s of consistency.
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include "roamer/core/status.h"

namespace roamer::supervision {

struct LidarConsistencyParams {
  double window_s = 1.0;      ///< averaging window of both speeds
  double abs_tol_mps = 0.6;   ///< absolute tolerance on the speed difference
  double rel_tol = 0.15;      ///< relative tolerance (fraction of the reference speed)
  double hold_s = 1.0;        ///< inconsistency must persist this long before DEGRADED
  double clear_s = 2.0;       ///< consistency must persist this long to clear
  int min_samples = 5;        ///< LiDAR steps and radar beams needed in the window
  Status Validate() const;
};

class LidarConsistency {
 public:
  explicit LidarConsistency(const LidarConsistencyParams& p) : p_(p) {}
  /// A relative pose: translation norm over its time step (sample times, ns).
  void AddLidarStep(int64_t stamp_prev_ns, int64_t stamp_ns, double translation_m);
  void AddRadarForwardSpeed(int64_t stamp_ns, double forward_speed_mps);
  void AddEstimatorForwardSpeed(int64_t stamp_ns, double forward_speed_mps);
  /// Evaluates at `now_ns` (sample clock). Returns the verdict (true = degraded).
  bool Evaluate(int64_t now_ns);
  bool degraded() const { return degraded_; }
  const std::string& reason() const { return reason_; }
  std::optional<double> last_lidar_speed() const { return last_lidar_; }
  std::optional<double> last_reference_speed() const { return last_ref_; }

 private:
  struct Sample {
    int64_t t;
    double v;
  };
  static std::optional<double> Median(const std::deque<Sample>& d, int min_samples);
  void Trim(std::deque<Sample>* d, int64_t now_ns) const;

  LidarConsistencyParams p_;
  std::deque<Sample> lidar_, radar_, est_;
  bool degraded_ = false;
  int64_t bad_since_ = -1, good_since_ = -1;
  std::string reason_;
  std::optional<double> last_lidar_, last_ref_;
};

}  // namespace roamer::supervision
