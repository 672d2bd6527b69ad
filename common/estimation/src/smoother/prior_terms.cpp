// The initial priors and the gauge anchor (pose_prior_factor.h, velocity_bias_prior_factor.h).
//
// Gauge. Position and yaw about gravity are unobservable; every other factor is invariant to
// them. The initial pose prior is therefore tilt-only and the velocity prior loses its yaw
// direction: information on the gauge in a prior would be marginalised into the window's prior
// and fight the anchor, which alone holds position and yaw (smoother.h).
#include "initial_state.h"
#include "roamer/estimation/pose_manifold.h"
#include "roamer/estimation/pose_prior_factor.h"
#include "roamer/estimation/smoother_factor_glue.h"
#include "terms.h"

namespace roamer::estimation {

namespace {

/// A world-velocity prior constrains yaw through e_z × v (turning the world by δψ moves v by
/// δψ e_z × v). Removes it: the variance along the horizontal direction perpendicular to v grows
/// by (10 m/s)².
Mat3 WithoutYawDirection(const Mat3& vel_cov_world, const Vec3& v_world) {
  const Vec3 u = Vec3(0, 0, 1).cross(v_world);
  if (u.norm() < 0.1) return vel_cov_world;  // (nearly) at rest: no yaw information
  const Vec3 n = u.normalized();
  return vel_cov_world + 100.0 * n * n.transpose();
}

}  // namespace

void PriorTerms::Place(const InitialState& s) {
  node_t_ns_ = s.stamp_ns;
  const Mat3& R = s.T_world_imu.R;
  pose_ = MakeTiltPriorFactor(R, TiltPriorFactor::WorldTiltCovariance(R, s.pose_cov.block<3, 3>(kPoseRot, kPoseRot)));
  Eigen::Matrix<double, 9, 9> vb_cov = Eigen::Matrix<double, 9, 9>::Zero();
  vb_cov.topLeftCorner<3, 3>() = WithoutYawDirection(s.vel_cov_world, s.v_world_mps);  // the output keeps vel_cov
  vb_cov.bottomRightCorner<6, 6>() = s.bias_cov;
  velocity_bias_ = MakeVelocityBiasPriorFactor(s.v_world_mps, s.accel_bias_mps2, s.gyro_bias_radps, vb_cov);
}

void PriorTerms::Collect(const Window& w, std::vector<Term>* out) const {
  if (node_t_ns_ == kNoNode || !w.Has(node_t_ns_)) return;
  Node& n = w.At(node_t_ns_);
  if (pose_) out->push_back({pose_.get(), nullptr, 0.0, {n.pose}, n.t_ns, pose_.serial()});
  if (velocity_bias_) out->push_back({velocity_bias_.get(), nullptr, 0.0, {n.vel, n.bias}, n.t_ns, velocity_bias_.serial()});
}

void PriorTerms::OnNodeMarginalised(int64_t t_ns) {
  if (node_t_ns_ != t_ns) return;
  node_t_ns_ = kNoNode;
  pose_.reset();
  velocity_bias_.reset();
}

void PriorTerms::UpdateAnchor(const Window& w) {
  const Node& oldest = w.Oldest();
  if (anchor_.node_t_ns == oldest.t_ns && anchor_.factor) return;
  anchor_.node_t_ns = oldest.t_ns;
  anchor_.T = PoseFromBlock(oldest.pose);
  // A node that was never the newest at a solve (a LiDAR node inserted behind it, the per-IMU
  // policy) has no covariance of its own: take the nearest younger node's, which is larger.
  for (const auto& [t, node] : w.nodes()) {
    if (node->has_abs_cov) {
      anchor_.abs_cov = node->abs_pose_cov;
      break;
    }
  }
  anchor_.factor = MakeGaugeAnchorFactor(anchor_.T);
}

Term PriorTerms::AnchorTerm(const Window& w) const {
  return {anchor_.factor.get(), nullptr, 0.0, {w.Oldest().pose}, w.OldestNs(), anchor_.factor.serial()};
}

// δψ = e_zᵀ R_a δθ_a moves node n by δθ_n = R_nᵀ e_z δψ, δp_n = δp_a + δψ e_z × (p_n − p_a),
// δv_n = δψ e_z × v_n.
void PriorTerms::AddAnchorUncertainty(const Node& n, Mat6* rot_pos, Mat3* vel) const {
  const Vec3 ez(0, 0, 1);
  const Pose3 T = PoseFromBlock(n.pose);
  Eigen::Matrix<double, 1, 3> yaw_row = ez.transpose() * anchor_.T.R;  // δψ from δθ_a (body)
  Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();  // [δθ_a; δp_a] → [δθ_n; δp_n]
  M.topLeftCorner<3, 3>() = (T.R.transpose() * ez) * yaw_row;
  M.bottomLeftCorner<3, 3>() = ez.cross(T.p - anchor_.T.p) * yaw_row;
  M.bottomRightCorner<3, 3>().setIdentity();
  *rot_pos += M * anchor_.abs_cov * M.transpose();
  const double var_yaw = yaw_row * anchor_.abs_cov.topLeftCorner<3, 3>() * yaw_row.transpose();
  const Vec3 dv = ez.cross(n.v());
  *vel += var_yaw * dv * dv.transpose();
}

}  // namespace roamer::estimation
