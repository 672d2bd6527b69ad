#include "roamer/estimation/degradation.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "roamer/core/time.h"

namespace roamer::estimation {

const char* ToString(DegradationLevel l) {
  switch (l) {
    case DegradationLevel::kNominal: return "nominal";
    case DegradationLevel::kFewerIterations: return "fewer_iterations";
    case DegradationLevel::kSkipSolves: return "skip_solves";
    case DegradationLevel::kDecimateRadar: return "decimate_radar";
  }
  return "?";
}

Status DegradationParams::Validate() const {
  auto bad = [](const char* key, const char* why) { return Status::Error(std::string(key) + ": " + why); };
  if (!(solve_budget_s >= 0.0 && solve_budget_s <= 10.0)) return bad("solve_budget_s", "must be in [0, 10]");
  if (max_backlog < 1 || max_backlog > 1000000) return bad("max_backlog", "must be in [1, 1000000]");
  if (!(max_behind_s > 0.0 && max_behind_s <= 10.0)) return bad("max_behind_s", "must be in (0, 10]");
  if (!(raise_after_s >= 0.0 && raise_after_s <= 60.0)) return bad("raise_after_s", "must be in [0, 60]");
  if (!(lower_after_s > 0.0 && lower_after_s <= 600.0)) return bad("lower_after_s", "must be in (0, 600]");
  if (reduced_iterations < 1 || reduced_iterations > 100) return bad("reduced_iterations", "must be in [1, 100]");
  if (solve_every_nodes < 2 || solve_every_nodes > 10) return bad("solve_every_nodes", "must be in [2, 10]");
  if (radar_keep_one_in < 2 || radar_keep_one_in > 100) return bad("radar_keep_one_in", "must be in [2, 100]");
  return Status::Ok();
}

void DegradationController::SetLoad(uint32_t backlog, double behind_s) {
  backlog_ = backlog;
  behind_s_ = std::isfinite(behind_s) ? std::max(0.0, behind_s) : 0.0;
}

void DegradationController::OnSolveTime(double solve_s) {
  over_budget_ = p_.enabled && p_.solve_budget_s > 0.0 && solve_s > p_.solve_budget_s;
}

bool DegradationController::behind() const {
  return backlog_ > p_.max_backlog || behind_s_ > p_.max_behind_s || over_budget_;
}

void DegradationController::Update(int64_t now_ns) {
  if (!p_.enabled) return;
  const bool overloaded = behind();
  auto since = [&](int64_t t) { return std::max(t, last_change_ns_); };
  if (overloaded) {
    calm_since_ns_ = -1;
    if (overloaded_since_ns_ < 0) overloaded_since_ns_ = now_ns;
    if (level_ != DegradationLevel::kDecimateRadar &&
        now_ns - since(overloaded_since_ns_) >= SecondsToNs(p_.raise_after_s)) {
      level_ = static_cast<DegradationLevel>(static_cast<int>(level_) + 1);
      last_change_ns_ = now_ns;
      ++level_changes_;
    }
  } else {
    overloaded_since_ns_ = -1;
    if (calm_since_ns_ < 0) calm_since_ns_ = now_ns;
    if (level_ != DegradationLevel::kNominal &&
        now_ns - since(calm_since_ns_) >= SecondsToNs(p_.lower_after_s)) {
      level_ = static_cast<DegradationLevel>(static_cast<int>(level_) - 1);
      last_change_ns_ = now_ns;
      ++level_changes_;
    }
  }
}

bool DegradationController::AllowSolve() {
  if (level_ < DegradationLevel::kSkipSolves || nodes_since_solve_ >= p_.solve_every_nodes) return true;
  if (counted_skip_at_ != nodes_since_solve_) {
    counted_skip_at_ = nodes_since_solve_;
    ++skipped_solves_;
  }
  return false;
}

int DegradationController::Iterations(int nominal) const {
  if (level_ < DegradationLevel::kFewerIterations) return nominal;
  return std::min(nominal, p_.reduced_iterations);
}

bool DegradationController::KeepRadarBeam() {
  if (level_ < DegradationLevel::kDecimateRadar) return true;
  return (radar_seen_++ % static_cast<uint64_t>(p_.radar_keep_one_in)) == 0;
}

}  // namespace roamer::estimation
