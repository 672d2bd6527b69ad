#pragma once
// The smoother's input checks, all in one place: what makes a sample or a prior unusable on its
// own (non-finite values, impossible intervals, flags), each counted in SmootherCounters. Whether
// a valid measurement fits the window (too old, before initialisation, degraded) is the terms
// files' decision. Internal to roamer_estimation.
#include <cstdint>

#include "roamer/core/measurements.h"
#include "roamer/estimation/estimator_state.h"
#include "roamer/estimation/smoother.h"

namespace roamer::estimation {

/// A finite, strictly newer, unclipped sample (last_imu_ns: the previous accepted one, or
/// kNoNode). Counts the drop, or a gap of more than 5 periods before an accepted sample.
bool AcceptImu(const ImuSample& s, int64_t last_imu_ns, int64_t imu_period_ns, SmootherCounters* c);
/// Finite pose and covariance, a positive interval and a positive covariance diagonal.
bool AcceptLidar(const LidarOdometryMeasurement& m, SmootherCounters* c);
/// A beam the DSP marked valid, with finite angles and speeds below max_abs_speed_mps.
bool AcceptRadar(const RadarVelocityMeasurement& m, double max_abs_speed_mps, SmootherCounters* c);
/// A finite prior state with a plausible gravity (> 5 m/s²).
bool AcceptPrior(const EstimatorState& prior);

}  // namespace roamer::estimation
