#pragma once
// The smoother's window: its nodes (times and state blocks) in time order. It knows no sensor;
// the terms files (terms.h) tie measurements to its nodes, and the smoother (smoother.cpp) decides
// when nodes come and go. Internal to roamer_estimation.
//
// Block layout per node (pose_manifold.h): pose double[7] = [p; q(x,y,z,w)] on the PoseManifold,
// velocity v_world double[3], bias [b_a; b_g] double[6]. Nodes are heap objects that never move,
// so a residual block (or the marginalisation prior) may keep pointers to their blocks.
#include <ceres/cost_function.h>
#include <ceres/loss_function.h>

#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <vector>

#include "roamer/core/lie.h"
#include "roamer/core/vehicle.h"
#include "roamer/estimation/estimator_state.h"

namespace roamer::estimation {

class SmootherImuBuffer;

constexpr int64_t kNoNode = std::numeric_limits<int64_t>::min();

/// One node of the window.
struct Node {
  int64_t t_ns = 0;
  double pose[7] = {0, 0, 0, 0, 0, 0, 1};
  double vel[3] = {0, 0, 0};
  double bias[6] = {0, 0, 0, 0, 0, 0};
  bool grid = true;        ///< created by the grid (no measurement tied to its time)
  bool standstill = false;
  int lidar_refs = 0;      ///< LiDAR factors using this node's time
  /// Absolute pose covariance (over [δθ; δp], pose_manifold.h) computed when this node was the
  /// newest; the gauge uncertainty it carries is handed on when the node becomes the anchor.
  bool has_abs_cov = false;
  Mat6 abs_pose_cov = Mat6::Zero();

  Vec3 ba() const { return Vec3(bias[0], bias[1], bias[2]); }
  Vec3 bg() const { return Vec3(bias[3], bias[4], bias[5]); }
  Vec3 v() const { return Vec3(vel[0], vel[1], vel[2]); }
};

/// A node's blocks as an EstimatorState (no covariance, mode or flags).
EstimatorState NodeState(const Node& n, double gravity_mps2);

/// A fresh serial (never 0, never repeated in the process) naming one version of a cost function.
uint64_t NextCostSerial();

/// A terms file's cost function with its serial: a new serial whenever the function is replaced
/// (assignment) or changed in place (Changed(), e.g. a re-propagated preintegration), so that a
/// linearisation cached under the serial (block_solver.h) is never reused for other content, even
/// when a new object lands at a freed one's address.
class OwnedCost {
 public:
  OwnedCost() = default;
  template <class T>
  OwnedCost(std::unique_ptr<T> f) : f_(std::move(f)), serial_(f_ ? NextCostSerial() : 0) {}  // NOLINT
  template <class T>
  OwnedCost& operator=(std::unique_ptr<T> f) {
    f_ = std::move(f);
    serial_ = f_ ? NextCostSerial() : 0;
    return *this;
  }
  void reset() {
    f_.reset();
    serial_ = 0;
  }
  void Changed() { serial_ = f_ ? NextCostSerial() : 0; }
  ceres::CostFunction* get() const { return f_.get(); }
  ceres::CostFunction& operator*() const { return *f_; }
  ceres::CostFunction* operator->() const { return f_.get(); }
  explicit operator bool() const { return f_ != nullptr; }
  uint64_t serial() const { return serial_; }

 private:
  std::unique_ptr<ceres::CostFunction> f_;
  uint64_t serial_ = 0;
};

/// One residual block of the window as the solve, the marginalisation and the covariance see it:
/// a cost function owned by its terms file, its loss (nullptr: none), the blocks it relates.
struct Term {
  ceres::CostFunction* cost = nullptr;
  ceres::LossFunction* loss = nullptr;
  double huber_scale = 0.0;   ///< of `loss` (≤ 0: none), for the marginalisation's fresh copy
  std::vector<double*> blocks;
  int64_t owner_t_ns = kNoNode;  ///< node the term is attached to
  /// The cost function's version (OwnedCost::serial); 0: unknown, its linearisation is never reused.
  uint64_t serial = 0;
};

/// The window's calibration states (smoother.calibration.*): Euclidean blocks that live as
/// long as the smoother, shared by every radar factor of the window (radar_terms.cpp).
struct CalibrationBlocks {
  double radar_td[1] = {0.0};              ///< radar time offset δt [s] (stamp t taken at t − δt)
  double radar_dphi[3] = {0.0, 0.0, 0.0};  ///< R_imu_radar = R_nominal Exp(δφ) [rad]
  double lidar_td[1] = {0.0};              ///< LiDAR odometry time offset [s] (pose stamped t taken at t − δt)
};

class Window {
 public:
  /// Calibration blocks (used only when calibration is enabled; never move).
  CalibrationBlocks calib;

  using NodeMap = std::map<int64_t, std::unique_ptr<Node>>;

  bool empty() const { return nodes_.empty(); }
  size_t size() const { return nodes_.size(); }
  int64_t OldestNs() const { return nodes_.begin()->first; }
  int64_t NewestNs() const { return nodes_.rbegin()->first; }
  Node& Oldest() const { return *nodes_.begin()->second; }
  Node& Newest() const { return *nodes_.rbegin()->second; }
  bool Has(int64_t t_ns) const { return nodes_.count(t_ns) > 0; }
  Node& At(int64_t t_ns) const { return *nodes_.at(t_ns); }
  /// The node at t, or nullptr.
  Node* Find(int64_t t_ns) const;
  /// The node at or before t (nullptr if t precedes the window).
  Node* AtOrBefore(int64_t t_ns) const;
  const NodeMap& nodes() const { return nodes_; }

  /// Adds a node at t (none there yet) with the state strapdown-propagated from the node before
  /// it through `imu` (the initial guess of the solve), or, before the oldest node (callers do
  /// not allow that), a copy of the oldest to stay finite.
  Node* Insert(int64_t t_ns, bool grid, const SmootherImuBuffer& imu, const ImuNoiseSpec& imu_spec,
               double gravity_mps2);
  /// Adds a fully specified node (the first one at initialisation).
  Node* Insert(std::unique_ptr<Node> node);
  void Erase(int64_t t_ns) { nodes_.erase(t_ns); }
  std::vector<int64_t> Stamps() const;

 private:
  NodeMap nodes_;
};

}  // namespace roamer::estimation
