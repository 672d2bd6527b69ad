#include "roamer/eval/evaluate.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "roamer/core/time.h"

namespace roamer::eval {

Status EvalOptions::Validate() const {
  if (!std::isfinite(association.max_dt_s) || association.max_dt_s < 0.0)
    return Status::Error("max dt must be >= 0");
  if (!std::isfinite(association.max_gap_s) || association.max_gap_s <= 0.0)
    return Status::Error("max gap must be > 0");
  if (!std::isfinite(rpe_delta_m) || rpe_delta_m <= 0.0)
    return Status::Error("RPE delta must be > 0");
  if (t0_s && !std::isfinite(*t0_s)) return Status::Error("t0 is not finite");
  if (t1_s && !std::isfinite(*t1_s)) return Status::Error("t1 is not finite");
  if (t0_s && t1_s && *t1_s <= *t0_s) return Status::Error("t1 must be after t0");
  return Status::Ok();
}

Result<EvalReport> Evaluate(const EvalInputs& in, const EvalOptions& o) {
  using R = Result<EvalReport>;
  if (Status s = o.Validate(); !s) return R::Error(s.reason);
  if (in.truth.empty()) return R::Error("truth trajectory is empty");
  if (in.est.empty()) return R::Error("estimate trajectory is empty");
  EvalReport r;
  r.truth_poses = in.truth.size();
  r.est_poses = in.est.size();

  int64_t first_truth = std::numeric_limits<int64_t>::max();
  for (const auto& p : in.truth) first_truth = std::min(first_truth, p.stamp_ns);
  const int64_t base = o.absolute_time ? 0 : first_truth;
  r.window_start_ns = o.t0_s ? base + SecondsToNs(*o.t0_s) : std::numeric_limits<int64_t>::min();
  r.window_end_ns = o.t1_s ? base + SecondsToNs(*o.t1_s) : std::numeric_limits<int64_t>::max();
  auto inside = [&](int64_t t) { return t >= r.window_start_ns && t <= r.window_end_ns; };

  AssociatedPoses all = AssociatePoses(in.truth, in.est, o.association);
  r.poses_unmatched = all.est_unmatched;
  AssociatedPoses a;
  for (size_t k = 0; k < all.est.size(); ++k) {
    if (!inside(all.est[k].stamp_ns)) continue;
    a.est.push_back(all.est[k]);
    a.truth.push_back(all.truth[k]);
  }
  r.poses_matched = a.est.size();
  if (a.est.empty())
    return R::Error("no estimate pose has a truth pose within " +
                    std::to_string(o.association.max_dt_s) + " s inside the window");
  for (size_t k = 1; k < a.truth.size(); ++k)
    r.path_length_m += (a.truth[k].pose.p - a.truth[k - 1].pose.p).norm();
  r.duration_s = DeltaSeconds(a.est.front().stamp_ns, a.est.back().stamp_ns);

  r.ape = ComputeApe(a, o.alignment);
  r.rpe = ComputeRpe(a, o.rpe_delta_m, o.pairs_from);
  if (r.rpe.pairs.empty())
    r.warnings.push_back("RPE: the path is too short for two " + std::to_string(o.rpe_delta_m) +
                         " m marks: no pairs");

  if (!in.truth_vel.empty() && !in.est_vel.empty()) {
    const AssociatedVelocities av_all =
        AssociateVelocities(in.truth_vel, in.est_vel, o.association);
    r.vel_unmatched = av_all.est_unmatched;
    AssociatedVelocities av;
    for (size_t k = 0; k < av_all.est.size(); ++k) {
      if (!inside(av_all.est[k].stamp_ns)) continue;
      av.est.push_back(av_all.est[k]);
      av.truth.push_back(av_all.truth[k]);
    }
    r.vel_matched = av.est.size();
    r.has_velocity = !av.est.empty();
    if (r.has_velocity) {
      r.vel = ComputeVelocityErrors(av);
    } else {
      r.warnings.push_back("velocity: no estimate sample has a truth sample inside the window");
    }
  } else {
    r.warnings.push_back("velocity: not evaluated (no velocity file)");
  }
  if (r.poses_unmatched > 0)
    r.warnings.push_back(std::to_string(r.poses_unmatched) + " estimate poses had no truth pose");
  return R::Ok(std::move(r));
}

namespace {

const char* Name(Alignment a) {
  switch (a) {
    case Alignment::kNone:
      return "none";
    case Alignment::kSe3:
      return "se3";
    case Alignment::kYaw:
      return "yaw";
  }
  return "?";
}

}  // namespace

std::string ToJson(const EvalReport& r, const EvalOptions& o) {
  // JSON has no NaN: a metric without data (no RPE pair, no velocity file) is null.
  auto num = [](bool have, double v) { return have && std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); };
  const bool rpe = !r.rpe.pairs.empty();
  const bool vel = r.has_velocity;
  nlohmann::ordered_json j;
  j["rpe10_full_rmse"] = num(rpe, r.rpe.full_stats.rmse);
  j["rpe10_full_std"] = num(rpe, r.rpe.full_stats.std);
  j["rpe10_full_mean"] = num(rpe, r.rpe.full_stats.mean);
  j["rpe10_full_max"] = num(rpe, r.rpe.full_stats.max);
  j["rpe10_trans_rmse_m"] = num(rpe, r.rpe.trans_stats.rmse);
  j["rpe10_trans_std_m"] = num(rpe, r.rpe.trans_stats.std);
  j["rpe10_trans_mean_m"] = num(rpe, r.rpe.trans_stats.mean);
  j["rpe10_trans_max_m"] = num(rpe, r.rpe.trans_stats.max);
  j["rpe10_rot_rmse_deg"] = num(rpe, r.rpe.rot_stats.rmse);
  j["rpe10_pairs"] = r.rpe.pairs.size();
  j["ape_trans_rmse_m"] = num(true, r.ape.trans_stats.rmse);
  j["ape_trans_mean_m"] = num(true, r.ape.trans_stats.mean);
  j["ape_trans_std_m"] = num(true, r.ape.trans_stats.std);
  j["ape_trans_max_m"] = num(true, r.ape.trans_stats.max);
  j["vel_fwd_rmse_mps"] = num(vel, r.vel.fwd.rmse);
  j["vel_fwd_std_mps"] = num(vel, r.vel.fwd.std);
  j["vel_fwd_mean_mps"] = num(vel, r.vel.fwd.mean);
  j["vel_lat_rmse_mps"] = num(vel, r.vel.lat.rmse);
  j["vel_lat_std_mps"] = num(vel, r.vel.lat.std);
  j["vel_vert_rmse_mps"] = num(vel, r.vel.vert.rmse);
  j["vel_vert_std_mps"] = num(vel, r.vel.vert.std);
  j["vel_samples"] = r.vel_matched;
  j["poses_matched"] = r.poses_matched;
  j["poses_unmatched"] = r.poses_unmatched;
  j["path_length_m"] = num(true, r.path_length_m);
  j["duration_s"] = num(true, r.duration_s);
  j["rpe_delta_m"] = num(true, o.rpe_delta_m);
  j["rpe_pairs_from"] = o.pairs_from == PairsFrom::kEstimate ? "estimate" : "truth";
  j["association"] = o.association.method == AssociationMethod::kNearest ? "nearest" : "interpolate";
  j["association_max_dt_s"] = num(true, o.association.max_dt_s);
  j["alignment"] = Name(o.alignment);
  return j.dump(2) + "\n";
}

std::string FormatTable(const EvalReport& r, const EvalOptions& o) {
  std::ostringstream s;
  char line[200];
  auto row = [&](const char* name, const ErrorStats& st, const char* unit) {
    std::snprintf(line, sizeof line, "%-26s %10.4f %10.4f %10.4f %10.4f %8zu  %s\n", name, st.rmse,
                  st.mean, st.std, st.max, st.n, unit);
    s << line;
  };
  std::snprintf(line, sizeof line,
                "poses: %zu matched (%zu estimate poses without truth), %.1f s, %.1f m of path\n",
                r.poses_matched, r.poses_unmatched, r.duration_s, r.path_length_m);
  s << line;
  std::snprintf(line, sizeof line, "%-26s %10s %10s %10s %10s %8s\n", "metric", "rmse", "mean",
                "std", "max", "n");
  s << line;
  char name[64];
  std::snprintf(name, sizeof name, "RPE %.0f m full [-]", o.rpe_delta_m);
  row(name, r.rpe.full_stats, "");
  std::snprintf(name, sizeof name, "RPE %.0f m translation", o.rpe_delta_m);
  row(name, r.rpe.trans_stats, "m");
  std::snprintf(name, sizeof name, "RPE %.0f m rotation", o.rpe_delta_m);
  row(name, r.rpe.rot_stats, "deg");
  row(o.alignment == Alignment::kNone ? "APE translation" : "APE translation (aligned)",
      r.ape.trans_stats, "m");
  if (r.has_velocity) {
    row("velocity forward", r.vel.fwd, "m/s");
    row("velocity lateral", r.vel.lat, "m/s");
    row("velocity vertical", r.vel.vert, "m/s");
  }
  for (const auto& w : r.warnings) s << "warning: " << w << "\n";
  return s.str();
}

}  // namespace roamer::eval
