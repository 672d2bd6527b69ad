// Standstill terms (zero_velocity_factor.h; the zero relative motion is a LiDAR-form relative
// pose factor at the identity): a node created while the StandstillDetector reports rest gets
// v_world = 0, and two consecutive still nodes get T_a⁻¹T_b = I.
#include <cmath>
#include <iterator>

#include "roamer/estimation/smoother_factor_glue.h"
#include "terms.h"

namespace roamer::estimation {

void StandstillTerms::Refresh(const Window& w, const StandstillParams& params) {
  for (auto it = zero_velocity_.begin(); it != zero_velocity_.end();) {
    it = w.Has(it->first) ? std::next(it) : zero_velocity_.erase(it);
  }
  for (auto it = zero_motion_.begin(); it != zero_motion_.end();) {
    it = w.Has(it->first) ? std::next(it) : zero_motion_.erase(it);
  }
  const auto& nodes = w.nodes();
  for (auto it = nodes.begin(); it != nodes.end(); ++it) {
    const Node& a = *it->second;
    if (!a.standstill) continue;
    if (!zero_velocity_.count(a.t_ns)) {
      zero_velocity_[a.t_ns] = MakeZeroVelocityFactor(params.zero_velocity_sigma_mps);
    }
    auto nx = std::next(it);
    if (nx == nodes.end() || !nx->second->standstill) {
      zero_motion_.erase(a.t_ns);
      continue;
    }
    ZeroMotionEdge& z = zero_motion_[a.t_ns];
    if (z.t_end_ns != nx->first) {
      z.t_end_ns = nx->first;
      Mat6 cov = Mat6::Zero();  // [rot; trans], the relative pose factor's residual order
      cov.topLeftCorner<3, 3>().diagonal().setConstant(std::pow(params.zero_motion_sigma_rad, 2));
      cov.bottomRightCorner<3, 3>().diagonal().setConstant(std::pow(params.zero_motion_sigma_m, 2));
      z.factor = MakeLidarFactor(Pose3::Identity(), cov);
    }
  }
}

void StandstillTerms::Collect(const Window& w, std::vector<Term>* out) const {
  for (const auto& [t, f] : zero_velocity_) {
    out->push_back({f.get(), nullptr, 0.0, {w.At(t).vel}, t, f.serial()});
  }
  for (const auto& [t, z] : zero_motion_) {
    if (!z.factor) continue;
    out->push_back({z.factor.get(), nullptr, 0.0, {w.At(t).pose, w.At(z.t_end_ns).pose}, t, z.factor.serial()});
  }
}

}  // namespace roamer::estimation
