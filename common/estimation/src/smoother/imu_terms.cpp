// IMU preintegration factors between consecutive nodes (imu_factor.h): the edge from node a to
// node b integrates the buffered samples over [t_a, t_b] at a's bias; it is rebuilt when a node
// was inserted or removed between them, and re-propagated to first order (Forster et al. 2017,
// Sec. VI-C) until the bias moved past the thresholds, then re-integrated.
#include <iterator>

#include "roamer/estimation/imu_factor.h"
#include "terms.h"

namespace roamer::estimation {

void ImuTerms::Refresh(const Window& w, const SmootherImuBuffer& imu, const ImuNoiseParams& noise,
                       const SmootherParams& params, double gravity_mps2, SmootherCounters* counters) {
  const auto& nodes = w.nodes();
  for (auto it = edges_.begin(); it != edges_.end();) {
    auto nit = nodes.find(it->first);
    if (nit == nodes.end() || std::next(nit) == nodes.end()) {
      it = edges_.erase(it);
    } else {
      ++it;
    }
  }
  for (auto it = nodes.begin(); it != nodes.end() && std::next(it) != nodes.end(); ++it) {
    const Node& a = *it->second;
    const Node& b = *std::next(it)->second;
    Edge& e = edges_[a.t_ns];
    if (e.t_end_ns != b.t_ns || !e.pre) {
      e.t_end_ns = b.t_ns;
      e.pre = std::make_unique<ImuPreintegration>(a.ba(), a.bg(), noise);
      samples_.clear();
      imu.Segments(a.t_ns, b.t_ns, [this](const Vec3& acc, const Vec3& w_radps, double dt) {
        samples_.push_back({acc, w_radps, dt});
      });
      e.pre->Integrate(samples_);  // one square-root information at the end, not one per sample
      e.factor = std::make_unique<ImuFactor>(e.pre.get(), gravity_mps2);
    } else if (e.pre->ShouldRepropagate(a.ba(), a.bg(), params.repropagate_accel_bias_mps2,
                                        params.repropagate_gyro_bias_radps)) {
      e.pre->Repropagate(a.ba(), a.bg());
      e.factor.Changed();  // the factor reads e.pre: its residuals changed in place
      ++counters->repropagations;
    }
  }
}

void ImuTerms::Collect(const Window& w, std::vector<Term>* out) const {
  for (const auto& [t, e] : edges_) {
    Node& a = w.At(t);
    Node& b = w.At(e.t_end_ns);
    out->push_back({e.factor.get(), nullptr, 0.0, {a.pose, a.vel, a.bias, b.pose, b.vel, b.bias}, t, e.factor.serial()});
  }
}

}  // namespace roamer::estimation
