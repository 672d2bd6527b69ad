// Online radar calibration (CalibrationParams, smoother_params.h): priors on the window's
// calibration blocks, the observability gate, and the reported estimate.
//
// Observability over the window's nodes (consecutive a → b, Δt = t_b − t_a):
//   acceleration  max |v_b − v_a| / Δt         frees δt_radar (the radar factor moves by δt·v̇)
//                                              and δt_lidar (a relative pose shifted in time
//                                              changes only where velocity or rate changes)
//   yaw rate      max |Log(R_aᵀ R_b)_z| / Δt   frees δφ_z in RI (turns: the centripetal
//                                              acceleration ties the velocity's body direction)
//   speed (LRI)   min |v|                      frees δφ_z in LRI: the LiDAR's relative poses give
//                                              the velocity's body direction on a straight road
//                                              too, so the radar's heading against it is observed
//                                              whenever the vehicle moves (measured on the
//                                              miscalibrated drive: with the yaw-rate gate the yaw
//                                              waited 5.4 s for the first turn, and the 2° error
//                                              read 0.19 m/s lateral RMSE over 3–6 s)
//   speed         min |v|                      frees δφ_x, δφ_y (only with radar_rotation_roll_pitch)
// A held state stays in the problem as a constant (or a SubsetManifold holds some axes), so the
// factors and the marginalisation keep their layout; only the solver does not move it.
#include <algorithm>
#include <cmath>

#include "roamer/core/time.h"
#include "roamer/estimation/calibration_prior_factor.h"
#include "roamer/estimation/pose_manifold.h"
#include "roamer/estimation/smoother_factor_glue.h"
#include "terms.h"

namespace roamer::estimation {

CalibrationTerms::CalibrationTerms(const SmootherParams& params) : params_(params) {
  const CalibrationParams& c = params.calibration;
  prior_td_ = std::make_unique<CalibrationPriorFactor>(std::vector<double>{0.0},
                                                       std::vector<double>{c.prior_sigma_radar_time_offset_s});
  const double s = c.prior_sigma_radar_rotation_rad;
  prior_dphi_ = std::make_unique<CalibrationPriorFactor>(std::vector<double>{0.0, 0.0, 0.0},
                                                         std::vector<double>{s, s, s});
  prior_lidar_td_ = std::make_unique<CalibrationPriorFactor>(std::vector<double>{0.0},
                                                             std::vector<double>{c.prior_sigma_lidar_time_offset_s});
}

void CalibrationTerms::Collect(const Window& w, std::vector<Term>* out) const {
  if (priors_in_marginal_) return;
  for (Term& t : PendingPriors(w)) out->push_back(std::move(t));
}

std::vector<Term> CalibrationTerms::PendingPriors(const Window& w) const {
  if (!params_.calibration.Any() || priors_in_marginal_) return {};
  CalibrationBlocks& c = const_cast<Window&>(w).calib;
  std::vector<Term> out;
  out.push_back({prior_td_.get(), nullptr, 0.0, {c.radar_td}, kNoNode});
  out.push_back({prior_dphi_.get(), nullptr, 0.0, {c.radar_dphi}, kNoNode});
  if (params_.calibration.lidar_time_offset)
    out.push_back({prior_lidar_td_.get(), nullptr, 0.0, {c.lidar_td}, kNoNode});
  return out;
}

void CalibrationTerms::AddRandomWalks(const Window& w, double dt_s, MarginalizationPrior* prior) const {
  const CalibrationParams& p = params_.calibration;
  if (!p.Any() || !(dt_s > 0.0)) return;
  // A walk of q [unit/√s] over dt adds q²·dt to the variance (only of what is estimated: a block
  // that is never freed keeps its prior).
  auto variance = [dt_s](double q) { return q * q * dt_s; };
  if (p.radar_time_offset && p.radar_time_offset_random_walk_s_per_sqrt_s > 0.0) {
    prior->AddRandomWalk(w.calib.radar_td,
                         Eigen::VectorXd::Constant(1, variance(p.radar_time_offset_random_walk_s_per_sqrt_s)));
  }
  if (p.radar_rotation && p.radar_rotation_random_walk_rad_per_sqrt_s > 0.0) {
    const double v = variance(p.radar_rotation_random_walk_rad_per_sqrt_s);
    const double v_rp = p.radar_rotation_roll_pitch ? v : 0.0;
    prior->AddRandomWalk(w.calib.radar_dphi, Eigen::Vector3d(v_rp, v_rp, v));
  }
  if (p.lidar_time_offset && p.lidar_time_offset_random_walk_s_per_sqrt_s > 0.0) {
    prior->AddRandomWalk(w.calib.lidar_td,
                         Eigen::VectorXd::Constant(1, variance(p.lidar_time_offset_random_walk_s_per_sqrt_s)));
  }
}

std::vector<std::pair<double*, int>> CalibrationTerms::Blocks(const Window& w) const {
  if (!params_.calibration.Any()) return {};
  CalibrationBlocks& c = const_cast<Window&>(w).calib;
  if (params_.calibration.lidar_time_offset) return {{c.radar_td, 1}, {c.radar_dphi, 3}, {c.lidar_td, 1}};
  return {{c.radar_td, 1}, {c.radar_dphi, 3}};
}

void CalibrationTerms::AddToProblem(ceres::Problem* problem, const Window& w) {
  const CalibrationParams& p = params_.calibration;
  if (!p.Any()) return;
  double max_accel = 0.0, max_yaw_rate = 0.0, min_speed = 1e300;
  const Node* prev = nullptr;
  for (const auto& [t, n] : w.nodes()) {
    min_speed = std::min(min_speed, n->v().norm());
    if (prev != nullptr) {
      const double dt = NsToSeconds(n->t_ns - prev->t_ns);
      if (dt > 0.0) {
        max_accel = std::max(max_accel, (n->v() - prev->v()).norm() / dt);
        const Mat3 Ra = PoseFromBlock(prev->pose).R, Rb = PoseFromBlock(n->pose).R;
        max_yaw_rate = std::max(max_yaw_rate, std::abs(LogSO3(Ra.transpose() * Rb).z()) / dt);
      }
    }
    prev = n.get();
  }
  const bool moving = w.size() >= 2;
  td_held_ = !(p.radar_time_offset && moving && max_accel >= p.min_accel_mps2);
  const bool yaw_excited = params_.mode == FusionMode::kLRI ? min_speed >= p.min_speed_mps
                                                            : max_yaw_rate >= p.min_yaw_rate_radps;
  yaw_held_ = !(p.radar_rotation && moving && yaw_excited);
  roll_pitch_held_ = !(p.radar_rotation && p.radar_rotation_roll_pitch && moving && min_speed >= p.min_speed_mps);
  lidar_td_held_ = !(p.lidar_time_offset && moving && max_accel >= p.min_accel_mps2);
  CalibrationBlocks& c = const_cast<Window&>(w).calib;
  if (p.lidar_time_offset) {
    problem->AddParameterBlock(c.lidar_td, 1);
    if (lidar_td_held_) problem->SetParameterBlockConstant(c.lidar_td);
  }
  problem->AddParameterBlock(c.radar_td, 1);
  if (td_held_) problem->SetParameterBlockConstant(c.radar_td);
  if (yaw_held_ && roll_pitch_held_) {
    problem->AddParameterBlock(c.radar_dphi, 3);
    problem->SetParameterBlockConstant(c.radar_dphi);
  } else if (yaw_held_) {
    problem->AddParameterBlock(c.radar_dphi, 3, &hold_yaw_);
  } else if (roll_pitch_held_) {
    problem->AddParameterBlock(c.radar_dphi, 3, &hold_roll_pitch_);
  } else {
    problem->AddParameterBlock(c.radar_dphi, 3);
  }
}

CalibrationEstimate CalibrationTerms::Estimate(const Window& w) const {
  CalibrationEstimate e;
  e.radar_time_offset_enabled = params_.calibration.radar_time_offset;
  e.radar_rotation_enabled = params_.calibration.radar_rotation;
  if (!params_.calibration.Any()) return e;
  e.lidar_time_offset_enabled = params_.calibration.lidar_time_offset;
  e.lidar_time_offset_s = w.calib.lidar_td[0];
  e.lidar_time_offset_held = lidar_td_held_;
  if (has_cov_ && cov_.rows() == 5) e.lidar_time_offset_sigma_s = std::sqrt(std::max(0.0, cov_(4, 4)));
  e.radar_time_offset_s = w.calib.radar_td[0];
  e.radar_rotation_rad = Vec3(w.calib.radar_dphi[0], w.calib.radar_dphi[1], w.calib.radar_dphi[2]);
  if (has_cov_ && cov_.rows() >= 4) {
    e.radar_time_offset_sigma_s = std::sqrt(std::max(0.0, cov_(0, 0)));
    for (int i = 0; i < 3; ++i) e.radar_rotation_sigma_rad[i] = std::sqrt(std::max(0.0, cov_(1 + i, 1 + i)));
  }
  e.radar_time_offset_held = td_held_;
  e.radar_yaw_held = yaw_held_;
  e.radar_roll_pitch_held = roll_pitch_held_;
  return e;
}

}  // namespace roamer::estimation
