#include "roamer/estimation/imu_partial_preintegrator.h"

namespace roamer::estimation {

ImuPartialPreintegrator::ImuPartialPreintegrator(const SmootherImuBuffer& imu, int64_t start_ns,
                                                 const Vec3& ba_lin, const Vec3& bg_lin,
                                                 const ImuNoiseParams& noise)
    : imu_(imu),
      start_ns_(start_ns),
      whole_(ba_lin, bg_lin, noise, ImuPreintegration::Keep::kDeltasOnly),
      reached_ns_(start_ns) {}

ImuPartialDelta ImuPartialPreintegrator::To(int64_t t_ns) {
  auto into = [](ImuPreintegration* pre) {
    return [pre](const Vec3& acc, const Vec3& w_radps, double dt) {
      pre->Integrate(acc, w_radps, dt);
    };
  };
  if (t_ns < reached_ns_) {
    ImuPreintegration fresh(whole_.ba_lin(), whole_.bg_lin(), whole_.noise(),
                            ImuPreintegration::Keep::kDeltasOnly);
    imu_.Segments(start_ns_, t_ns, into(&fresh));
    return ImuPartialDelta::From(fresh);
  }
  int64_t last_sample_ns = 0;
  if (imu_.LastStampAtOrBefore(t_ns, &last_sample_ns) && last_sample_ns > reached_ns_) {
    imu_.Segments(reached_ns_, last_sample_ns, into(&whole_));
    reached_ns_ = last_sample_ns;
  }
  ImuPreintegration tail = whole_;
  imu_.Segments(reached_ns_, t_ns, into(&tail));
  return ImuPartialDelta::From(tail);
}

}  // namespace roamer::estimation
