// roamer_eval: truth vs estimate → APE, RPE (10 m, evo's definitions), body-frame velocity
// errors; prints a table and optionally writes JSON.
//
//   roamer_eval --truth truth.tum --truth-vel truth_velocity.csv
//               --est trajectory.tum --est-vel velocity.csv [--t0 s --t1 s] [--json out.json]
//
// Exit codes: 0 ok, 1 usage, 2 input error (file missing/empty, nothing associated).
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include "roamer/eval/evaluate.h"
#include "roamer/eval/velocity_csv.h"
#include "roamer/formats/tum.h"

namespace {

void Usage() {
  std::fprintf(
      stderr,
      "usage: roamer_eval --truth truth.tum --est trajectory.tum\n"
      "                   [--truth-vel truth_velocity.csv --est-vel velocity.csv]\n"
      "                   [--t0 S] [--t1 S] [--abs-time] [--json out.json]\n"
      "                   [--delta M] [--max-dt S] [--interpolate] [--align none|se3|yaw]\n"
      "                   [--pairs-from-truth]\n"
      "  --t0/--t1       evaluation window, seconds after the first truth pose\n"
      "                  (absolute TUM stamps with --abs-time)\n"
      "  --delta         RPE delta along the path [m] (default 10)\n"
      "  --max-dt        association: nearest truth within this [s] (default 0.005)\n"
      "  --interpolate   interpolate the truth (linear/slerp) instead of nearest sample\n"
      "  --align         APE alignment (default none: frames coincide at the start)\n"
      "  --pairs-from-truth  RPE pairs from the truth path (evo --pairs_from_reference)\n");
}

bool ParseNumber(const char* s, double* v) {
  char* end = nullptr;
  *v = std::strtod(s, &end);
  return end != s && *end == '\0';
}

}  // namespace

int main(int argc, char** argv) {
  using namespace roamer;
  std::string truth_path, truth_vel_path, est_path, est_vel_path, json_path;
  eval::EvalOptions opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "roamer_eval: %s needs a value\n", name);
        std::exit(1);
      }
      return argv[++i];
    };
    auto number = [&](const char* name) {
      double v;
      const char* s = value(name);
      if (!ParseNumber(s, &v)) {
        std::fprintf(stderr, "roamer_eval: %s: not a number: '%s'\n", name, s);
        std::exit(1);
      }
      return v;
    };
    if (a == "--truth")
      truth_path = value("--truth");
    else if (a == "--truth-vel")
      truth_vel_path = value("--truth-vel");
    else if (a == "--est")
      est_path = value("--est");
    else if (a == "--est-vel")
      est_vel_path = value("--est-vel");
    else if (a == "--json")
      json_path = value("--json");
    else if (a == "--t0")
      opt.t0_s = number("--t0");
    else if (a == "--t1")
      opt.t1_s = number("--t1");
    else if (a == "--abs-time")
      opt.absolute_time = true;
    else if (a == "--delta")
      opt.rpe_delta_m = number("--delta");
    else if (a == "--max-dt")
      opt.association.max_dt_s = number("--max-dt");
    else if (a == "--interpolate")
      opt.association.method = eval::AssociationMethod::kInterpolate;
    else if (a == "--pairs-from-truth")
      opt.pairs_from = eval::PairsFrom::kTruth;
    else if (a == "--align") {
      const std::string m = value("--align");
      if (m == "none")
        opt.alignment = eval::Alignment::kNone;
      else if (m == "se3")
        opt.alignment = eval::Alignment::kSe3;
      else if (m == "yaw")
        opt.alignment = eval::Alignment::kYaw;
      else {
        std::fprintf(stderr, "roamer_eval: --align: expected none, se3 or yaw, got '%s'\n",
                     m.c_str());
        return 1;
      }
    } else if (a == "-h" || a == "--help") {
      Usage();
      return 0;
    } else {
      std::fprintf(stderr, "roamer_eval: unknown argument '%s'\n", a.c_str());
      Usage();
      return 1;
    }
  }
  if (truth_path.empty() || est_path.empty()) {
    Usage();
    return 1;
  }
  if (truth_vel_path.empty() != est_vel_path.empty()) {
    std::fprintf(stderr, "roamer_eval: give both --truth-vel and --est-vel, or neither\n");
    return 1;
  }
  if (Status s = opt.Validate(); !s) {
    std::fprintf(stderr, "roamer_eval: %s\n", s.reason.c_str());
    return 1;
  }

  eval::EvalInputs in;
  auto read_tum = [](const std::string& path, std::vector<formats::TumPose>* out) {
    formats::TumReadReport rep;
    auto r = formats::ReadTumFile(path, &rep);
    if (!r) {
      std::fprintf(stderr, "roamer_eval: %s\n", r.reason.c_str());
      return false;
    }
    for (const auto& [line, why] : rep.errors)
      std::fprintf(stderr, "roamer_eval: %s:%zu: skipped: %s\n", path.c_str(), line, why.c_str());
    *out = std::move(*r);
    return true;
  };
  auto read_vel = [](const std::string& path, bool truth, std::vector<eval::VelocitySample>* out) {
    eval::CsvReadReport rep;
    auto r =
        truth ? eval::ReadTruthVelocityCsv(path, &rep) : eval::ReadEstimateVelocityCsv(path, &rep);
    if (!r) {
      std::fprintf(stderr, "roamer_eval: %s\n", r.reason.c_str());
      return false;
    }
    for (const auto& [line, why] : rep.errors)
      std::fprintf(stderr, "roamer_eval: %s:%zu: skipped: %s\n", path.c_str(), line, why.c_str());
    *out = std::move(*r);
    return true;
  };
  if (!read_tum(truth_path, &in.truth) || !read_tum(est_path, &in.est)) return 2;
  if (!truth_vel_path.empty() && (!read_vel(truth_vel_path, true, &in.truth_vel) ||
                                  !read_vel(est_vel_path, false, &in.est_vel)))
    return 2;

  const auto report = eval::Evaluate(in, opt);
  if (!report) {
    std::fprintf(stderr, "roamer_eval: %s\n", report.reason.c_str());
    return 2;
  }
  std::cout << eval::FormatTable(*report, opt);
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    out << eval::ToJson(*report, opt);
    if (!out) {
      std::fprintf(stderr, "roamer_eval: %s: cannot write\n", json_path.c_str());
      return 2;
    }
  }
  return 0;
}
