#include "roamer/estimation/degradation.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "roamer/core/time.h"
#include "roamer/estimation/smoother_params.h"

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

Status DegradationParams::Validate() const { return CheckRanges(DegradationParamTable(), *this); }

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
