// roamer_eval: truth vs estimate → APE, RPE (10 m, evo's definitions), body-frame velocity
// errors; prints a table and optionally writes JSON.
//
//   roamer_eval --truth truth.tum --truth-vel truth_velocity.csv
//               --est trajectory.tum --est-vel velocity.csv [--t0 s --t1 s] [--json out.json]
//
// Exit codes: 0 ok, 1 usage (a bad option or value), 2 input error (file missing/empty, nothing associated).
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include "roamer/cli/cli.h"
#include "roamer/eval/evaluate.h"
#include "roamer/eval/velocity_csv.h"
#include "roamer/formats/tum.h"

namespace {

using namespace roamer;

struct Options {
  std::string truth_path, truth_vel_path, est_path, est_vel_path, json_path;
  eval::EvalOptions eval;
};

void AddOptions(CLI::App& app, Options* o) {
  eval::EvalOptions& opt = o->eval;
  app.add_option("--truth", o->truth_path, "truth trajectory (TUM)")->required();
  app.add_option("--est", o->est_path, "estimated trajectory (TUM)")->required();
  auto* tv = app.add_option("--truth-vel", o->truth_vel_path, "truth velocity CSV (roamer_sim)");
  auto* ev = app.add_option("--est-vel", o->est_vel_path, "estimated velocity CSV (roamer_offline)");
  tv->needs(ev);
  ev->needs(tv);
  app.add_option("--json", o->json_path, "also write the metrics to this JSON file");
  app.add_option_function<double>("--t0", [&opt](double v) { opt.t0_s = v; },
                                  "window start, s after the first truth pose (absolute with --abs-time)")
      ->check(cli::kFinite);
  app.add_option_function<double>("--t1", [&opt](double v) { opt.t1_s = v; }, "window end [s]")->check(cli::kFinite);
  app.add_flag("--abs-time", opt.absolute_time, "--t0/--t1 are absolute TUM stamps");
  app.add_option("--delta", opt.rpe_delta_m, "RPE delta along the path [m]")
      ->capture_default_str()
      ->check(cli::kPositive);
  app.add_option("--max-dt", opt.association.max_dt_s, "association: nearest truth within this [s]")
      ->capture_default_str()
      ->check(cli::kPositive);
  app.add_flag_callback("--interpolate", [&opt] { opt.association.method = eval::AssociationMethod::kInterpolate; },
                        "interpolate the truth (linear/slerp) instead of the nearest sample");
  app.add_option_function<std::string>(
         "--align",
         [&opt](const std::string& m) {
           opt.alignment = m == "se3" ? eval::Alignment::kSe3 : m == "yaw" ? eval::Alignment::kYaw : eval::Alignment::kNone;
         },
         "APE alignment (default none: frames coincide at the start)")
      ->check(CLI::IsMember({"none", "se3", "yaw"}));
  app.add_flag_callback("--pairs-from-truth", [&opt] { opt.pairs_from = eval::PairsFrom::kTruth; },
                        "RPE pairs from the truth path (evo --pairs_from_reference)");
}

int Run(const Options& o) {
  const eval::EvalOptions& opt = o.eval;
  const std::string &truth_path = o.truth_path, &truth_vel_path = o.truth_vel_path, &est_path = o.est_path,
                    &est_vel_path = o.est_vel_path, &json_path = o.json_path;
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

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Truth vs estimate: APE, RPE (evo's definitions) and body-frame velocity errors.", "roamer_eval"};
  AddOptions(app, &o);
  if (auto code = cli::Parse(app, argc, argv, 1)) return *code;
  return Run(o);
}
