// The roamer_eval executable end to end on files with known errors (no DDS).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace {

const std::string kTool = std::string(ROAMER_BINARY_DIR) + "/tools/eval/roamer_eval";

std::string Dir() { return ::testing::TempDir(); }

int RunTool(const std::string& args, std::string* out = nullptr) {
  const std::string log = Dir() + "/roamer_eval_out.txt";
  const int rc = std::system((kTool + " " + args + " > " + log + " 2>&1").c_str());
  if (out) {
    std::ifstream in(log);
    std::stringstream ss;
    ss << in.rdbuf();
    *out = ss.str();
  }
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// The value of `key` in a metrics.json; NaN if the file does not parse or lacks a number there.
double JsonNumber(const std::string& json, const std::string& key) {
  const nlohmann::json j = nlohmann::json::parse(json, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return std::nan("");
  return j[key].get<double>();
}

// Truth: 100 s straight at 12.5 m/s, 100 Hz (0.125 m steps: exact in binary, so the 10 m marks
// fall exactly every 80 samples). Estimate: 0.5 m to the left, forward speed 0.2 m/s too high on
// even samples and exact on odd ones.
void WriteFiles() {
  std::ofstream t(Dir() + "/truth.tum"), e(Dir() + "/est.tum");
  std::ofstream tv(Dir() + "/truth_velocity.csv"), ev(Dir() + "/velocity.csv");
  tv << "t_s,vx_world,vy_world,vz_world,vx_body,vy_body,vz_body,wx_body,wy_body,wz_body\n";
  ev << "t_s,v_fwd_mps,v_lat_mps,v_vert_mps\n";
  char b[200];
  for (int k = 0; k <= 10000; ++k) {
    const double ts = 1000.0 + 0.01 * k, x = 0.125 * k;
    std::snprintf(b, sizeof b, "%.3f %.4f 0 0 0 0 0 1\n", ts, x);
    t << b;
    std::snprintf(b, sizeof b, "%.3f %.4f 0.5 0 0 0 0 1\n", ts, x);
    e << b;
    std::snprintf(b, sizeof b, "%.3f,12.5,0,0,12.5,0,0,0,0,0\n", ts);
    tv << b;
    std::snprintf(b, sizeof b, "%.3f,%.1f,0,0\n", ts, k % 2 ? 12.5 : 12.7);
    ev << b;
  }
}

TEST(RoamerEvalTool, KnownErrorsInJsonAndTable) {
  WriteFiles();
  const std::string json = Dir() + "/metrics.json";
  std::string out;
  ASSERT_EQ(RunTool("--truth " + Dir() + "/truth.tum --truth-vel " + Dir() +
                        "/truth_velocity.csv --est " + Dir() + "/est.tum --est-vel " + Dir() +
                        "/velocity.csv --json " + json,
                    &out),
            0)
      << out;
  EXPECT_NE(out.find("APE translation"), std::string::npos) << out;
  std::ifstream in(json);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string j = ss.str();
  EXPECT_NEAR(JsonNumber(j, "ape_trans_rmse_m"), 0.5, 1e-9) << j;
  EXPECT_NEAR(JsonNumber(j, "rpe10_full_rmse"), 0.0, 1e-9) << j;
  EXPECT_NEAR(JsonNumber(j, "rpe10_trans_rmse_m"), 0.0, 1e-9) << j;
  // 5001 of 10001 samples have error 0.2: rmse = 0.2 √p, std = 0.2 √(p (1 − p)).
  const double p = 5001.0 / 10001.0;
  EXPECT_NEAR(JsonNumber(j, "vel_fwd_rmse_mps"), 0.2 * std::sqrt(p), 1e-6) << j;
  EXPECT_NEAR(JsonNumber(j, "vel_fwd_std_mps"), 0.2 * std::sqrt(p * (1 - p)), 1e-6) << j;
  EXPECT_NEAR(JsonNumber(j, "vel_lat_rmse_mps"), 0.0, 1e-12) << j;
  // 1250 m of path: marks at 10, 20, …, 1250 m → 124 pairs.
  EXPECT_EQ(JsonNumber(j, "rpe10_pairs"), 124.0) << j;

  // A window: 20 s .. 30 s after the first truth pose.
  ASSERT_EQ(RunTool("--truth " + Dir() + "/truth.tum --est " + Dir() +
                    "/est.tum --t0 20 --t1 30 --json " + json),
            0);
  std::ifstream in2(json);
  std::stringstream s2;
  s2 << in2.rdbuf();
  EXPECT_EQ(JsonNumber(s2.str(), "poses_matched"), 1001.0) << s2.str();
}

TEST(RoamerEvalTool, UsageAndInputErrors) {
  std::string out;
  EXPECT_EQ(RunTool("", &out), 1);
  EXPECT_NE(out.find("roamer_eval: --truth is required"), std::string::npos) << out;
  EXPECT_EQ(RunTool("--truth /nonexistent.tum --est /nonexistent.tum", &out), 2);
  EXPECT_NE(out.find("cannot open"), std::string::npos) << out;
  EXPECT_EQ(RunTool("--truth a --est b --align sideways", &out), 1);
  EXPECT_EQ(RunTool("--truth a --est b --t0 x", &out), 1);
}

}  // namespace
