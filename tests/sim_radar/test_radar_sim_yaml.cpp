// Loader of RadarSimParams: fixture values, YAML round trip, and errors that name the key.
#include <gtest/gtest.h>

#include "roamer/config/radar_sim_yaml.h"

namespace roamer::config {
namespace {

TEST(RadarSimYaml, GivenFixtureThenItsValuesAndDefaultsElsewhere) {
  const sim::RadarSimParams p =
      LoadRadarSimFile(std::string(ROAMER_SOURCE_DIR) + "/tests/sim_radar/radar_sim_fixture.yaml");
  const sim::RadarSimParams d;
  EXPECT_FALSE(p.interference_enabled);
  EXPECT_TRUE(p.speckle_enabled);
  EXPECT_DOUBLE_EQ(p.noise_floor_power, 2.5);
  EXPECT_DOUBLE_EQ(p.noise_pixel_sigma_db, 0.5);
  EXPECT_DOUBLE_EQ(p.clutter_gamma_db, -18.0);
  EXPECT_DOUBLE_EQ(p.clutter_critical_grazing_deg, 2.0);
  EXPECT_DOUBLE_EQ(p.antenna_el_sidelobe_db, -30.0);
  EXPECT_DOUBLE_EQ(p.object_corridor_m, 60.0);
  EXPECT_DOUBLE_EQ(p.bush.density_per_m2, 0.02);
  EXPECT_EQ(p.bush.swerling, 3);
  EXPECT_DOUBLE_EQ(p.movers_per_minute, 0.5);
  EXPECT_EQ(p.range_window, sim::RadarWindow::kTaylor);
  EXPECT_DOUBLE_EQ(p.range_window_sll_db, -40.0);
  EXPECT_EQ(p.sidelobe_extent_bins, 16);
  EXPECT_DOUBLE_EQ(p.zero_doppler_ridge_db, 6.0);
  EXPECT_DOUBLE_EQ(p.interference_probability, 0.1);
  // Untouched keys keep their defaults.
  EXPECT_DOUBLE_EQ(p.snr_1m2_at_10m_db, d.snr_1m2_at_10m_db);
  EXPECT_DOUBLE_EQ(p.rock.density_per_m2, d.rock.density_per_m2);
  EXPECT_EQ(p.doppler_window, d.doppler_window);
}

TEST(RadarSimYaml, GivenParamsWrittenAsYamlThenLoadingGivesThemBack) {
  sim::RadarSimParams p;
  p.leakage_enabled = false;
  p.noise_temporal_period_s = 7.25;
  p.tree.rcs_median_dbsm = 8.125;
  p.post.density_per_m2 = 0.001;
  p.doppler_window = sim::RadarWindow::kHann;
  p.sidelobe_extent_bins = 30;
  p.interference_inr_max_db = 17.3;
  const std::string yaml = RadarSimToYaml(p);
  const sim::RadarSimParams q = LoadRadarSimString(yaml, "roundtrip");
  EXPECT_EQ(RadarSimToYaml(q), yaml);
  EXPECT_FALSE(q.leakage_enabled);
  EXPECT_DOUBLE_EQ(q.noise_temporal_period_s, 7.25);
  EXPECT_DOUBLE_EQ(q.tree.rcs_median_dbsm, 8.125);
  EXPECT_DOUBLE_EQ(q.post.density_per_m2, 0.001);
  EXPECT_EQ(q.doppler_window, sim::RadarWindow::kHann);
  EXPECT_EQ(q.sidelobe_extent_bins, 30);
  EXPECT_DOUBLE_EQ(q.interference_inr_max_db, 17.3);
}

void ExpectError(const std::string& yaml, const std::string& must_contain) {
  try {
    LoadRadarSimString(yaml, "bad.yaml");
    ADD_FAILURE() << "no error for: " << yaml;
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find(must_contain), std::string::npos) << what;
  }
}

TEST(RadarSimYaml, GivenBadKeyOrValueThenErrorNamesFileAndKey) {
  ExpectError("noise:\n  floor_powr: 1.0\n", "floor_powr");                 // misspelt key
  ExpectError("noise:\n  floor_power: abc\n", "noise.floor_power");         // not a number
  ExpectError("windows:\n  range: kaiser\n", "windows.range");              // unknown window
  ExpectError("clutter:\n  range_exponent: 9\n", "range_exponent");         // fails Validate
  ExpectError("objects:\n  tree:\n    swerling: 2\n", "tree.swerling");     // fails Validate
}

}  // namespace
}  // namespace roamer::config
