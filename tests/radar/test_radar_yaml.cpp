// Radar driver YAML loader: round trip against a fixture, the shipped file, and bad keys.
#include <gtest/gtest.h>

#include <string>

#include "roamer/config/radar_yaml.h"

namespace roamer::config {
namespace {

const char* kFixture = R"(
radar:
  cfar:
    guard_range: 1
    guard_doppler: 3
    ref_range: 5
    ref_doppler: 7
    pfa: 2.5e-3
    edge: skip
    min_reference_cells: 20
  trim:
    min_range_m: 2.5
    max_range_m: 80.0
    min_radial_speed_mps: -15.0
    max_radial_speed_mps: 3.0
    zero_doppler_notch_bins: 2
    cfar_envelope_only: false
  consensus:
    min_detections_per_pixel: 4
    pixel_tie: lowest_bin
    pool_radius_bins: 0
    min_votes: 5
    min_pixels: 7
    consensus_tie: highest_bin
source:
  kind: beam_file
  rate_factor: 0.0
  beam_file: beams/run1.rbeam
  start_beam: 10
  max_beams: 500
  stop_at_end: false
  restamp_to_now: true
  tcp_bind_address: 127.0.0.2
  tcp_port: 6000
)";

TEST(RadarYaml, RoundTripOfEveryField) {
  const ParamReader r = ParamReader::FromString(kFixture, "fixture.yaml");
  const RadarDriverParams p = LoadRadarDriver(r, "/base");
  r.Finish();
  const auto& c = p.processing.cfar;
  EXPECT_EQ(c.guard_range, 1);
  EXPECT_EQ(c.guard_doppler, 3);
  EXPECT_EQ(c.ref_range, 5);
  EXPECT_EQ(c.ref_doppler, 7);
  EXPECT_DOUBLE_EQ(c.pfa, 2.5e-3);
  EXPECT_EQ(c.edge, radar::CfarEdgePolicy::kSkip);
  EXPECT_EQ(c.min_reference_cells, 20);
  const auto& t = p.processing.trim;
  EXPECT_DOUBLE_EQ(t.min_range_m, 2.5);
  EXPECT_DOUBLE_EQ(t.max_range_m, 80.0);
  EXPECT_DOUBLE_EQ(t.min_radial_speed_mps, -15.0);
  EXPECT_DOUBLE_EQ(t.max_radial_speed_mps, 3.0);
  EXPECT_EQ(t.zero_doppler_notch_bins, 2);
  EXPECT_FALSE(t.cfar_envelope_only);
  const auto& k = p.processing.consensus;
  EXPECT_EQ(k.min_detections_per_pixel, 4);
  EXPECT_EQ(k.pixel_tie, radar::TieRule::kLowestBin);
  EXPECT_EQ(k.pool_radius_bins, 0);
  EXPECT_EQ(k.min_votes, 5);
  EXPECT_EQ(k.min_pixels, 7);
  EXPECT_EQ(k.consensus_tie, radar::TieRule::kHighestBin);
  const auto& s = p.source;
  EXPECT_EQ(s.kind, radar::BeamSourceKind::kBeamFile);
  EXPECT_DOUBLE_EQ(s.rate_factor, 0.0);
  EXPECT_EQ(s.beam_file, "/base/beams/run1.rbeam");
  EXPECT_EQ(s.start_beam, 10u);
  EXPECT_EQ(s.max_beams, 500u);
  EXPECT_FALSE(s.stop_at_end);
  EXPECT_TRUE(s.restamp_to_now);
  EXPECT_EQ(s.tcp_bind_address, "127.0.0.2");
  EXPECT_EQ(s.tcp_port, 6000);
  EXPECT_TRUE(p.Validate());
  // Every value is logged (effective values).
  const std::string log = FormatEffective(r);
  EXPECT_NE(log.find("radar.cfar.pfa"), std::string::npos) << log;
  EXPECT_NE(log.find("source.tcp_port"), std::string::npos) << log;
}

TEST(RadarYaml, ShippedFileLoadsAndMatchesInClassDefaults) {
  const std::string path = std::string(ROAMER_CONFIG_DIR) + "/radar_driver.yaml";
  // The shipped file's source is the vehicle's (tcp; replays set simulation and dataset_dir per
  // run); the DSP part must load and equal the in-class defaults.
  const ParamReader r = ParamReader::FromFile(path);
  const radar::RadarProcessorParams p = LoadRadarProcessor(r.Child("radar"));
  const radar::RadarProcessorParams d;
  EXPECT_EQ(p.cfar.guard_range, d.cfar.guard_range);
  EXPECT_EQ(p.cfar.ref_doppler, d.cfar.ref_doppler);
  EXPECT_DOUBLE_EQ(p.cfar.pfa, d.cfar.pfa);
  EXPECT_EQ(p.consensus.min_votes, d.consensus.min_votes);
  EXPECT_EQ(p.consensus.pool_radius_bins, d.consensus.pool_radius_bins);
  EXPECT_EQ(p.trim.zero_doppler_notch_bins, d.trim.zero_doppler_notch_bins);
  EXPECT_DOUBLE_EQ(p.trim.min_range_m, d.trim.min_range_m);
  EXPECT_DOUBLE_EQ(p.trim.max_range_m, d.trim.max_range_m);
  EXPECT_DOUBLE_EQ(p.trim.min_radial_speed_mps, d.trim.min_radial_speed_mps);
  EXPECT_EQ(p.consensus.pixel_tie, d.consensus.pixel_tie);
  EXPECT_EQ(p.consensus.consensus_tie, d.consensus.consensus_tie);
  EXPECT_TRUE(p.Validate());
}

TEST(RadarYaml, PointCloudFrontEndOfTheShippedFileIsTheInClassDefaults) {
  const std::string path = std::string(ROAMER_CONFIG_DIR) + "/radar_driver.yaml";
  const radar::PointCloudEgoVelocityParams p = LoadPointCloudFrontEndFromDriverFile(path);
  const radar::PointCloudEgoVelocityParams d;
  EXPECT_DOUBLE_EQ(p.min_range_m, d.min_range_m);
  EXPECT_DOUBLE_EQ(p.max_range_m, d.max_range_m);
  EXPECT_DOUBLE_EQ(p.min_snr_db, d.min_snr_db);
  EXPECT_DOUBLE_EQ(p.max_abs_radial_speed_mps, d.max_abs_radial_speed_mps);
  EXPECT_EQ(p.ransac_iterations, d.ransac_iterations);
  EXPECT_DOUBLE_EQ(p.inlier_threshold_mps, d.inlier_threshold_mps);
  EXPECT_EQ(p.min_inliers, d.min_inliers);
  EXPECT_DOUBLE_EQ(p.min_azimuth_spread_deg, d.min_azimuth_spread_deg);
  EXPECT_DOUBLE_EQ(p.min_elevation_spread_deg, d.min_elevation_spread_deg);
  EXPECT_DOUBLE_EQ(p.min_information_ratio, d.min_information_ratio);
  EXPECT_DOUBLE_EQ(p.sigma_floor_mps, d.sigma_floor_mps);
  EXPECT_EQ(p.max_radial_per_scan, d.max_radial_per_scan);
  EXPECT_EQ(p.seed, d.seed);
  // Values other than the defaults are read, and a bad one names its key.
  const ParamReader r = ParamReader::FromString("inlier_threshold_mps: 0.3\nmin_inliers: 12\nseed: 7\n", "pc.yaml");
  const radar::PointCloudEgoVelocityParams q = LoadPointCloudFrontEnd(r);
  EXPECT_DOUBLE_EQ(q.inlier_threshold_mps, 0.3);
  EXPECT_EQ(q.min_inliers, 12);
  EXPECT_EQ(q.seed, 7u);
  try {
    (void)LoadPointCloudFrontEnd(ParamReader::FromString("min_inliers: 2\n", "pc.yaml"));
    ADD_FAILURE() << "min_inliers 2 accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("min_inliers"), std::string::npos) << e.what();
  }
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

std::string ErrorOf(const std::string& yaml) {
  try {
    const ParamReader r = ParamReader::FromString(yaml, "bad.yaml");
    LoadRadarDriver(r, "");
    r.Finish();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RadarYaml, BadFilesNameTheKey) {
  std::string e = ErrorOf(Replace(kFixture, "    pfa: 2.5e-3\n", "    pfa: 2.5e-3\n    pfa_typo: 1\n"));
  EXPECT_NE(e.find("pfa_typo"), std::string::npos) << e;
  e = ErrorOf(Replace(kFixture, "pixel_tie: lowest_bin", "pixel_tie: random"));
  EXPECT_NE(e.find("pixel_tie"), std::string::npos) << e;
  e = ErrorOf(Replace(kFixture, "edge: skip", "edge: wrap"));
  EXPECT_NE(e.find("edge"), std::string::npos) << e;
  e = ErrorOf(Replace(kFixture, "    guard_range: 1\n", ""));
  EXPECT_NE(e.find("guard_range"), std::string::npos) << e;
  e = ErrorOf(Replace(kFixture, "ref_range: 5", "ref_range: five"));
  EXPECT_NE(e.find("ref_range"), std::string::npos) << e;
  e = ErrorOf(Replace(kFixture, "pfa: 2.5e-3", "pfa: 1.5"));
  EXPECT_NE(e.find("pfa"), std::string::npos) << e;
  e = ErrorOf(Replace(kFixture, "min_votes: 5", "min_votes: 9"));
  EXPECT_NE(e.find("min_votes"), std::string::npos) << e;
  e = ErrorOf(Replace(kFixture, "kind: beam_file", "kind: serial"));
  EXPECT_NE(e.find("kind"), std::string::npos) << e;
  e = ErrorOf(Replace(kFixture, "beam_file: beams/run1.rbeam", "beam_file: \"\""));
  EXPECT_NE(e.find("beam_file"), std::string::npos) << e;
}

}  // namespace
}  // namespace roamer::config
