#include <gtest/gtest.h>

#include <cmath>

#include "roamer/config/param_reader.h"
#include "roamer/config/vehicle_yaml.h"

using namespace roamer;
using namespace roamer::config;

namespace {
std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(ParamReader, VehicleFixtureRoundTrips) {
  const VehicleParams v = LoadVehicleFile(std::string(ROAMER_CONFIG_DIR) + "/vehicle.yaml");
  EXPECT_DOUBLE_EQ(v.imu.rate_hz, 400.0);
  EXPECT_DOUBLE_EQ(v.imu.accel_lsb_mps2, 1.0 / 256.0);
  EXPECT_DOUBLE_EQ(v.imu.gyro_lsb_radps, 1.0 / 512.0);
  EXPECT_EQ(v.radar_waveform.n_range, 256);
  EXPECT_EQ(v.radar_waveform.n_doppler, 512);
  EXPECT_NEAR(v.radar_sweep.beam_period_s, 0.0158, 1e-12);
  EXPECT_NEAR(v.radar_sweep.elevation_rad, -2.5 * M_PI / 180.0, 1e-12);
  EXPECT_NEAR(RollPitchYaw(v.T_imu_lidar.R).z(), M_PI / 2, 1e-12);
  EXPECT_NEAR(v.T_imu_radar.p.x(), 1.20, 1e-12);
}

TEST(ParamReader, ScalarsDefaultsAndEffectiveValues) {
  auto r = ParamReader::FromString("a: 1.5\nb: {c: 3, d: true, e: text}\nv: [1, 2, 3]\n", "fixture.yaml");
  double a = 0;
  int c = 0;
  bool d = false;
  std::string e;
  Vec3 v;
  double opt = 9.0;
  r.Get("a", &a);
  r.Get("b.c", &c);
  r.Get("b.d", &d);
  r.Get("b.e", &e);
  r.Get("v", &v);
  r.GetOr("missing", &opt);
  r.Finish();
  EXPECT_EQ(a, 1.5);
  EXPECT_EQ(c, 3);
  EXPECT_TRUE(d);
  EXPECT_EQ(e, "text");
  EXPECT_EQ(v, Vec3(1, 2, 3));
  EXPECT_EQ(opt, 9.0);
  const std::string eff = FormatEffective(r);
  EXPECT_NE(eff.find("b.c = 3"), std::string::npos);
  EXPECT_NE(eff.find("missing = 9 (default)"), std::string::npos);
}

TEST(ParamReader, MissingKeyWrongTypeAndUnknownKeyNameFileAndKey) {
  auto r = ParamReader::FromString("a: abc\nb: {c: 1}\nextra: 1\n", "fixture.yaml");
  double a = 0;
  EXPECT_EQ(ErrorOf([&] { r.Get("a", &a); }), "fixture.yaml: key 'a': expected a number, got 'abc'");
  EXPECT_EQ(ErrorOf([&] { r.Get("b.x", &a); }), "fixture.yaml: key 'b.x': missing key");
  int c = 0;
  r.Get("b.c", &c);
  EXPECT_EQ(ErrorOf([&] { r.Finish(); }), "fixture.yaml: unknown key(s): a, extra");
}

TEST(ParamReader, OverridesApplyBeforeReads) {
  auto r = ParamReader::FromString("a: 1\nb: {c: 1}\n", "fixture.yaml");
  r.Override("b.c", "5");
  r.Override("b.new", "[1, 2]");
  int c = 0;
  r.Get("b.c", &c);
  EXPECT_EQ(c, 5);
  std::vector<double> n;
  r.Get("b.new", &n);
  EXPECT_EQ(n.size(), 2u);
  EXPECT_NE(ErrorOf([&] { r.Override("a.x", "1"); }).find("'a' is not a map"), std::string::npos);
}

TEST(ParamReader, BadFilesGiveOneClearLine) {
  EXPECT_EQ(ErrorOf([] { ParamReader::FromFile("/nonexistent/x.yaml"); }), "/nonexistent/x.yaml: cannot open file");
  EXPECT_NE(ErrorOf([] { ParamReader::FromString("a: [1, 2", "bad.yaml"); }).find("bad.yaml: YAML syntax error"),
            std::string::npos);
  auto r = ParamReader::FromString("T: {translation_m: [1, 2], rotation_rpy_deg: [0, 0, 0]}\n", "pose.yaml");
  Pose3 T;
  EXPECT_EQ(ErrorOf([&] { r.Get("T", &T); }), "pose.yaml: key 'T.translation_m': expected 3 numbers, got 2");
}
