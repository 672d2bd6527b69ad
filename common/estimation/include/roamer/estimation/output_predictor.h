#pragma once
// The IMU-rate output predictor (PX4 keeps its output predictor in the estimator library too):
// strapdown from the newest optimised node with each IMU sample, so that a consumer gets a state
// per IMU sample that never waits for a solve. The solver thread hands it each new smoothed node
// (SetBase) and the mode/flags to report (SetStatus); the IMU thread calls Predict with each
// sample, taking up a newer base when there is one and re-integrating the samples since that
// node's time. Thread-safe, and the solver never waits for the IMU thread: the base is handed over
// under its own mutex held for a copy only, mode and flags are atomics; the IMU thread's own mutex
// (held for the integration) is never taken by the solver thread.
//
// Integration: zero-order hold, sample k's values over [t_k, t_k+1] (StatePropagator), the biases
// of the base node held; the error covariance grows as StatePropagator propagates it.
#include <atomic>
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
  std::mutex mu_;                       ///< the IMU thread's state below (Predict)
  StatePropagator propagator_;
  std::deque<ImuSample> samples_;       ///< recent IMU samples (for re-integration)
  bool ready_ = false;
  int64_t last_stamp_ns_ = 0;           ///< the propagator's time
  std::mutex base_mu_;                  ///< the handoff only (held for a copy)
  std::optional<EstimatorState> base_;  ///< newest smoothed node not yet applied
  std::atomic<uint8_t> mode_{static_cast<uint8_t>(OutputMode::kInitialising)};
  std::atomic<uint32_t> flags_{0};
};

}  // namespace roamer::estimation
