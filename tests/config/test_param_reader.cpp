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

// GIVEN a map that names a key twice WHEN it is loaded THEN it is rejected naming the key and
// its line (yaml-cpp alone would silently use one of the two values).
TEST(ParamReader, DuplicateKeysAreRejected) {
  EXPECT_EQ(ErrorOf([] { ParamReader::FromString("a: 1\nb:\n  c: 1\n  c: 2\n", "dup.yaml"); }),
            "dup.yaml: key 'b.c': appears twice (line 4)");
  EXPECT_EQ(ErrorOf([] { ParamReader::FromString("a: 1\na: 1\n", "dup.yaml"); }),
            "dup.yaml: key 'a': appears twice (line 2)");
  // Inside a sequence of maps too.
  EXPECT_NE(ErrorOf([] { ParamReader::FromString("l:\n  - {x: 1, x: 2}\n", "dup.yaml"); }).find("'l[0].x'"),
            std::string::npos);
  auto r = ParamReader::FromString("a: 1\n", "ok.yaml");
  EXPECT_NE(ErrorOf([&] { r.Override("b", "{c: 1, c: 2}"); }).find("appears twice"), std::string::npos);
  int a = 0;
  r.Get("a", &a);  // the good key around it still reads
  EXPECT_EQ(a, 1);
}

// GIVEN NaN or inf in any float of a file (scalars, lists, poses) WHEN read THEN a clear error
// names the key; a non-unit quaternion names its norm.
TEST(ParamReader, NonFiniteNumbersAreRejectedEverywhere) {
  auto r = ParamReader::FromString("s: .nan\nl: [1, .inf, 3]\nv: [0, -.inf, 0]\n", "nan.yaml");
  double s = 0;
  EXPECT_EQ(ErrorOf([&] { r.Get("s", &s); }), "nan.yaml: key 's': must be finite");
  std::vector<double> l;
  EXPECT_EQ(ErrorOf([&] { r.Get("l", &l); }), "nan.yaml: key 'l': element 1 must be finite, got '.inf'");
  Vec3 v;
  EXPECT_EQ(ErrorOf([&] { r.Get("v", &v); }), "nan.yaml: key 'v': element 1 must be finite, got '-.inf'");
}

TEST(ParamReader, VehiclePosesWithNanInfOrNonUnitRotationsNameTheKey) {
  const std::string base = std::string(ROAMER_CONFIG_DIR) + "/vehicle.yaml";
  auto load = [&](const std::string& key, const std::string& value) {
    auto r = ParamReader::FromFile(base);
    r.Override(key, value);
    return ErrorOf([&] { LoadVehicle(r); });
  };
  EXPECT_NE(load("extrinsics.T_imu_radar.translation_m", "[1.2, .nan, 0.35]")
                .find("key 'extrinsics.T_imu_radar.translation_m': element 1 must be finite"),
            std::string::npos);
  EXPECT_NE(load("extrinsics.T_imu_lidar.rotation_rpy_deg", "[0, .inf, 90]")
                .find("key 'extrinsics.T_imu_lidar.rotation_rpy_deg': element 1 must be finite"),
            std::string::npos);
  EXPECT_NE(load("extrinsics.T_imu_radar.translation_m", "[1e9, 0, 0]")
                .find("key 'extrinsics.T_imu_radar.translation_m': each component must be within"),
            std::string::npos);
  // A quaternion instead of roll/pitch/yaw: NaN and non-unit both rejected.
  auto with_quat = [&](const std::string& q) {
    auto r = ParamReader::FromFile(base);
    r.Override("extrinsics.T_imu_radar", "{translation_m: [1, 0, 0], rotation_quat_wxyz: " + q + "}");
    return ErrorOf([&] { LoadVehicle(r); });
  };
  EXPECT_NE(with_quat("[.nan, 0, 0, 0]").find("key 'extrinsics.T_imu_radar.rotation_quat_wxyz': element 0 must be finite"),
            std::string::npos);
  EXPECT_NE(with_quat("[0.9, 0, 0, 0]").find("key 'extrinsics.T_imu_radar.rotation_quat_wxyz': quaternion is not unit (norm 0.9)"),
            std::string::npos);
  EXPECT_EQ(with_quat("[1, 0, 0, 0]"), "");  // the good file around it still loads
  // Measurement ranges are range-checked too.
  EXPECT_NE(load("imu.gyro_range_radps", "-1").find("imu.gyro_range_radps"), std::string::npos);
}
