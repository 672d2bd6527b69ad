#include "window.h"

#include <algorithm>
#include <atomic>
#include <iterator>

#include "roamer/estimation/pose_manifold.h"
#include "roamer/estimation/smoother_imu_buffer.h"
#include "roamer/estimation/state_propagator.h"

namespace roamer::estimation {

EstimatorState NodeState(const Node& n, double gravity_mps2) {
  EstimatorState s;
  s.stamp_ns = n.t_ns;
  s.T_world_imu = PoseFromBlock(n.pose);
  s.v_world_mps = n.v();
  s.accel_bias_mps2 = n.ba();
  s.gyro_bias_radps = n.bg();
  s.gravity_mps2 = gravity_mps2;
  return s;
}

Node* Window::Find(int64_t t_ns) const {
  auto it = nodes_.find(t_ns);
  return it == nodes_.end() ? nullptr : it->second.get();
}

Node* Window::AtOrBefore(int64_t t_ns) const {
  auto it = nodes_.upper_bound(t_ns);
  if (it == nodes_.begin()) return nullptr;
  return std::prev(it)->second.get();
}

Node* Window::Insert(int64_t t_ns, bool grid, const SmootherImuBuffer& imu,
                     const ImuNoiseSpec& imu_spec, double gravity_mps2) {
  auto node = std::make_unique<Node>();
  node->t_ns = t_ns;
  node->grid = grid;
  if (const Node* prev = AtOrBefore(t_ns)) {
    StatePropagator p(imu_spec);
    p.Reset(NodeState(*prev, gravity_mps2));
    imu.Segments(prev->t_ns, t_ns, [&p](const Vec3& a, const Vec3& w, double dt) { p.Integrate(a, w, dt); });
    const EstimatorState r = p.state();
    PoseToBlock(r.T_world_imu, node->pose);
    for (int i = 0; i < 3; ++i) node->vel[i] = r.v_world_mps[i];
    std::copy(prev->bias, prev->bias + 6, node->bias);
  } else if (!nodes_.empty()) {
    *node = Oldest();
    node->t_ns = t_ns;
  }
  return Insert(std::move(node));
}

Node* Window::Insert(std::unique_ptr<Node> node) {
  Node* raw = node.get();
  nodes_[raw->t_ns] = std::move(node);
  return raw;
}

std::vector<int64_t> Window::Stamps() const {
  std::vector<int64_t> out;
  out.reserve(nodes_.size());
  for (const auto& [t, n] : nodes_) out.push_back(t);
  return out;
}

uint64_t NextCostSerial() {
  static std::atomic<uint64_t> next{1};
  return next.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace roamer::estimation
