#pragma once
// The IMU-rate output predictor (PX4 keeps its output predictor in the estimator library too):
// strapdown from the newest optimised node with each IMU sample, so that a consumer gets a state
// per IMU sample that never waits for a solve. The solver thread hands it each new smoothed node
// (SetBase) and the mode/flags to report (SetStatus); the IMU thread calls Predict with each
// sample, taking up a newer base when there is one and re-integrating the samples since that
// node's time. Thread-safe: one mutex held only for the integration of a few samples, never
// across a solve.
//
// Integration: zero-order hold, sample k's values over [t_k, t_k+1] (StatePropagator), the biases
// of the base node held; the error covariance grows as StatePropagator propagates it.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>

#include "roamer/core/measurements.h"
#include "roamer/core/vehicle.h"
#include "roamer/estimation/estimator_state.h"
#include "roamer/estimation/state_propagator.h"

namespace roamer::estimation {

class OutputPredictor {
 public:
  /// max_samples: IMU samples kept for re-integration from a base (1600: 4 s at 400 Hz; a base
  /// older than the oldest kept sample is ignored).
  explicit OutputPredictor(const ImuNoiseSpec& imu, size_t max_samples = 1600);

  /// A newer optimised node (solver thread); used from the next Predict on.
  void SetBase(const EstimatorState& node);
  /// Mode and flags the outputs carry (solver thread; kFlagSmoothed is cleared).
  void SetStatus(OutputMode mode, uint32_t flags);
  /// The state at s.stamp_ns (IMU thread). nullopt for a non-finite or not strictly newer sample
  /// (the smoother counts those) and until a base covered by the kept samples has arrived.
  std::optional<EstimatorState> Predict(const ImuSample& s);

 private:
  const size_t max_samples_;
  std::mutex mu_;
  StatePropagator propagator_;
  std::optional<EstimatorState> base_;  ///< newest smoothed node not yet applied
  std::deque<ImuSample> samples_;       ///< recent IMU samples (for re-integration)
  bool ready_ = false;
  OutputMode mode_ = OutputMode::kInitialising;
  uint32_t flags_ = 0;
  int64_t last_stamp_ns_ = 0;           ///< the propagator's time
};

}  // namespace roamer::estimation
