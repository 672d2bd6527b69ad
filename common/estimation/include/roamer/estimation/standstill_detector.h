#pragma once
// Standstill detection: the vehicle is at rest when, over a short window, the IMU's per-axis
// standard deviations are small AND (when radar is fused) every valid radar beam in the window
// reads ~zero radial speed. IMU variance alone is not enough: a smooth constant acceleration has a
// small variance too; the radar's Doppler is a direct velocity measurement and removes that case.
// When radar is fused but no valid beam arrived in the window, the detector says "not at rest"
// (a radar dropout must not let a slowly moving vehicle be clamped to zero).
#include <deque>

#include "roamer/core/measurements.h"
#include "roamer/estimation/smoother_params.h"

namespace roamer::estimation {

class StandstillDetector {
 public:
  StandstillDetector(const StandstillParams& params, bool use_radar)
      : params_(params), use_radar_(use_radar) {}

  void AddImu(const ImuSample& s);
  void AddRadar(const RadarVelocityMeasurement& m);
  /// Whether the vehicle is at rest at time t (uses samples in [t − window, t]).
  bool IsStill(int64_t t_ns) const;
  void set_use_radar(bool use) { use_radar_ = use; }

 private:
  StandstillParams params_;
  bool use_radar_;
  std::deque<ImuSample> imu_;
  std::deque<RadarVelocityMeasurement> radar_;
};

}  // namespace roamer::estimation
