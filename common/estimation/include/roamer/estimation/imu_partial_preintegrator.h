#pragma once
// Partial preintegrations from one node to several later times: the radar beams of one node
// interval (radar_velocity_factors.h), each tied to the node by ImuPartialDelta over [t_i, t].
//
// A fresh preintegration per beam integrates the node's whole interval up to each beam again:
// with ~6 beams per 0.1 s interval of 40 samples, ~120 steps where ~46 do. Here one accumulator
// walks forward over whole sample intervals only, and each beam copies it and adds the one clipped
// interval that ends at the beam. SmootherImuBuffer::Segments(t_i, t) yields exactly the whole
// intervals up to the last sample s ≤ t followed by the clipped [s, t] (same clipping, same
// midpoint weights, same order), so To(t) equals ImuPartialDelta::From of a fresh preintegration
// fed Segments(t_i, t), bit for bit.
#include <cstdint>

#include "roamer/estimation/imu_preintegration.h"
#include "roamer/estimation/smoother_imu_buffer.h"

namespace roamer::estimation {

class ImuPartialPreintegrator {
 public:
  /// From start_ns at the linearisation biases; imu must outlive this object and stay unchanged.
  ImuPartialPreintegrator(const SmootherImuBuffer& imu, int64_t start_ns, const Vec3& ba_lin,
                          const Vec3& bg_lin, const ImuNoiseParams& noise);

  /// The partial delta over [start, t]. Cheap for t not earlier than the previous call's; an
  /// earlier t (or t before start) is still answered correctly, by integrating from the start.
  ImuPartialDelta To(int64_t t_ns);

 private:
  const SmootherImuBuffer& imu_;
  int64_t start_ns_;
  ImuPreintegration whole_;  ///< over [start, reached_ns_]
  int64_t reached_ns_;       ///< start, or the stamp of a sample after it
};

}  // namespace roamer::estimation
