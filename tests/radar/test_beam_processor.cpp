// Per-pixel column choice, consensus rules, trimming and the whole beam pipeline.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "roamer/radar/beam_processor.h"
#include "roamer/radar/synthetic_beam.h"

namespace roamer::radar {
namespace {

RadarWaveform SmallWaveform() {
  RadarWaveform wf;
  wf.n_range = 80;
  wf.n_doppler = 128;
  wf.range_res_m = 0.5;
  wf.doppler_res_mps = 0.25;
  return wf;
}

TEST(ChooseColumn, PicksTheColumnWithMostDetections) {
  ConsensusParams p;
  p.min_detections_per_pixel = 2;
  std::vector<int> c(20, 0);
  c[3] = 1; c[7] = 4; c[12] = 2;
  const PixelDetail d = ChooseColumn(p, c.data(), 0, 20, 20);
  EXPECT_EQ(d.best_bin, 7);
  EXPECT_EQ(d.best_count, 4);
  EXPECT_EQ(d.detections_in_envelope, 7);
  EXPECT_TRUE(d.voted);
  EXPECT_FALSE(d.tie);
  // Outside [k0, k1) is ignored (trimmed).
  const PixelDetail t = ChooseColumn(p, c.data(), 8, 20, 20);
  EXPECT_EQ(t.best_bin, 12);
  EXPECT_EQ(t.detections_in_envelope, 2);
}

TEST(ChooseColumn, TieRules) {
  std::vector<int> c(20, 0);  // zero Doppler is bin 10
  c[4] = 3; c[13] = 3;        // speeds −6 and +3 bins
  ConsensusParams p;
  p.min_detections_per_pixel = 1;
  p.pixel_tie = TieRule::kLowestBin;
  EXPECT_EQ(ChooseColumn(p, c.data(), 0, 20, 20).best_bin, 4);
  p.pixel_tie = TieRule::kHighestBin;
  EXPECT_EQ(ChooseColumn(p, c.data(), 0, 20, 20).best_bin, 13);
  p.pixel_tie = TieRule::kLargestSpeed;
  EXPECT_EQ(ChooseColumn(p, c.data(), 0, 20, 20).best_bin, 4);
  c[4] = 0; c[17] = 3;        // +3 and +7 bins
  EXPECT_EQ(ChooseColumn(p, c.data(), 0, 20, 20).best_bin, 17);
  p.pixel_tie = TieRule::kAbstain;
  const PixelDetail d = ChooseColumn(p, c.data(), 0, 20, 20);
  EXPECT_TRUE(d.tie);
  EXPECT_FALSE(d.voted);
}

TEST(ChooseColumn, AbstainsBelowMinDetections) {
  std::vector<int> c(20, 0);
  c[5] = 2;
  ConsensusParams p;
  p.min_detections_per_pixel = 3;
  const PixelDetail d = ChooseColumn(p, c.data(), 0, 20, 20);
  EXPECT_EQ(d.best_bin, 5);
  EXPECT_FALSE(d.voted);
  std::vector<int> none(20, 0);
  EXPECT_EQ(ChooseColumn(p, none.data(), 0, 20, 20).best_bin, -1);
}

RadarVelocityMeasurement RunConsensus(const ConsensusParams& p, std::vector<int> bins,
                                      int with_detections = 12, double az = 0.0) {
  RadarWaveform wf = SmallWaveform();
  RadarVelocityMeasurement m;
  m.azimuth_rad = az;
  Consensus(p, wf, bins, with_detections, &m);
  return m;
}

TEST(Consensus, ExactModeAcceptedWithEnoughVotes) {
  ConsensusParams p;
  p.pool_radius_bins = 0;
  p.min_votes = 4;
  p.min_pixels = 6;
  const auto m = RunConsensus(p, {20, 20, 20, 20, 21, 30, -1, 22, 20, -1, -1, -1});
  EXPECT_TRUE(m.valid);
  EXPECT_EQ(m.reason, RadarRejectReason::kNone);
  EXPECT_EQ(m.doppler_bin, 20);
  EXPECT_EQ(m.votes, 5);
  EXPECT_EQ(m.pixels_with_detections, 12);
  EXPECT_DOUBLE_EQ(m.radial_speed_mps, (20 - 64) * 0.25);
  EXPECT_DOUBLE_EQ(m.forward_speed_mps, -m.radial_speed_mps);
}

TEST(Consensus, TooFewVotesIsNoConsensus) {
  ConsensusParams p;
  p.pool_radius_bins = 0;
  p.min_votes = 6;
  p.min_pixels = 6;
  const auto m = RunConsensus(p, {20, 20, 20, 21, 21, 30, 31, 22, 20, 40, 41, 42});
  EXPECT_FALSE(m.valid);
  EXPECT_EQ(m.reason, RadarRejectReason::kNoConsensus);
  EXPECT_EQ(m.votes, 4);
}

TEST(Consensus, PoolingMergesNeighbouringBinsAndRefinesTheSpeed) {
  ConsensusParams p;
  p.min_votes = 6;
  p.min_pixels = 6;
  const std::vector<int> bins = {20, 20, 20, 21, 21, 21, 50, 51, -1, -1, -1, -1};
  p.pool_radius_bins = 0;
  const auto exact = RunConsensus(p, bins);
  EXPECT_EQ(exact.reason, RadarRejectReason::kNoConsensus);  // 3 vs 3
  p.pool_radius_bins = 1;
  const auto pooled = RunConsensus(p, bins);
  EXPECT_TRUE(pooled.valid);
  EXPECT_EQ(pooled.votes, 6);
  EXPECT_NEAR(pooled.radial_speed_mps, (20.5 - 64) * 0.25, 1e-12);
}

TEST(Consensus, TieBetweenDifferentSupportersFollowsTheRule) {
  ConsensusParams p;
  p.pool_radius_bins = 0;
  p.min_votes = 3;
  p.min_pixels = 6;
  const std::vector<int> bins = {20, 20, 20, 40, 40, 40, -1, -1, -1, -1, -1, -1};
  p.consensus_tie = TieRule::kAbstain;
  EXPECT_EQ(RunConsensus(p, bins).reason, RadarRejectReason::kNoConsensus);
  p.consensus_tie = TieRule::kLowestBin;
  EXPECT_EQ(RunConsensus(p, bins).doppler_bin, 20);
  p.consensus_tie = TieRule::kHighestBin;
  EXPECT_EQ(RunConsensus(p, bins).doppler_bin, 40);
  p.consensus_tie = TieRule::kLargestSpeed;  // zero is bin 64: 20 is farther
  EXPECT_EQ(RunConsensus(p, bins).doppler_bin, 20);
  EXPECT_TRUE(RunConsensus(p, bins).valid);
}

TEST(Consensus, PooledCandidatesWithSameSupportersAreNoTie) {
  ConsensusParams p;
  p.pool_radius_bins = 1;
  p.min_votes = 6;
  p.min_pixels = 6;
  p.consensus_tie = TieRule::kAbstain;
  const auto m = RunConsensus(p, {30, 30, 30, 31, 31, 31, -1, -1, -1, -1, -1, -1});
  EXPECT_TRUE(m.valid);
  EXPECT_NEAR(m.radial_speed_mps, (30.5 - 64) * 0.25, 1e-12);
}

TEST(Consensus, RejectionReasons) {
  ConsensusParams p;
  p.min_votes = 3;
  p.min_pixels = 5;
  std::vector<int> none(12, -1);
  EXPECT_EQ(RunConsensus(p, none, 0).reason, RadarRejectReason::kNoDetections);
  EXPECT_EQ(RunConsensus(p, none, 3).reason, RadarRejectReason::kTooFewPixels);
  EXPECT_EQ(RunConsensus(p, {20, 20, 20, 20, -1, -1, -1, -1, -1, -1, -1, -1}, 9).reason,
            RadarRejectReason::kTooFewPixels);
  EXPECT_EQ(RunConsensus(p, {20, 20, 20, 20, 20, -1, -1, -1, -1, -1, -1, -1}, 9).reason,
            RadarRejectReason::kNone);
}

TEST(Consensus, ForwardSpeedDividesByCosAzimuth) {
  ConsensusParams p;
  p.min_votes = 1;
  p.min_pixels = 1;
  const double az = 0.5;
  const auto m = RunConsensus(p, {10, 10, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1}, 2, az);
  ASSERT_TRUE(m.valid);
  EXPECT_LT(m.radial_speed_mps, 0.0);
  EXPECT_NEAR(m.forward_speed_mps, -m.radial_speed_mps / std::cos(az), 1e-12);
  EXPECT_GT(m.forward_speed_mps, 0.0);
}

TEST(TrimParams, EnvelopeInBins) {
  RadarWaveform wf = SmallWaveform();
  TrimParams t;
  t.min_range_m = 1.0;   // bin 2
  t.max_range_m = 10.2;  // bin 20
  t.min_radial_speed_mps = -5.0;  // bin 64 − 20 = 44
  t.max_radial_speed_mps = 1.1;   // bin 68.4 → 68
  const CellRect e = t.Envelope(wf);
  EXPECT_EQ(e.r0, 2);
  EXPECT_EQ(e.r1, 21);
  EXPECT_EQ(e.k0, 44);
  EXPECT_EQ(e.k1, 69);
  t.max_range_m = 1e6;
  t.min_radial_speed_mps = -1e6;
  const CellRect c = t.Envelope(wf);
  EXPECT_EQ(c.r1, wf.n_range);
  EXPECT_EQ(c.k0, 0);
  TrimParams bad;
  bad.min_range_m = 1.0;
  bad.max_range_m = 0.5;
  EXPECT_FALSE(bad.Validate());
}

RadarProcessorParams TestParams() {
  RadarProcessorParams p;
  p.cfar.pfa = 1e-4;
  p.trim.min_range_m = 1.0;
  p.trim.zero_doppler_notch_bins = 0;
  p.trim.max_range_m = 35.0;
  p.trim.min_radial_speed_mps = -12.0;
  p.trim.max_radial_speed_mps = 4.0;
  p.consensus.min_votes = 6;
  p.consensus.min_pixels = 6;
  return p;
}

TEST(BeamProcessor, RecoversRadialSpeedOfSynthesisedBeam) {
  const RadarWaveform wf = SmallWaveform();
  BeamProcessor proc(TestParams(), wf);
  SyntheticBeamSpec spec;
  spec.last_target_range_bin = 65;
  spec.interferers = 5;
  int accepted = 0;
  for (int i = 0; i < 20; ++i) {
    const double az = -0.3 + 0.03 * i, el = -0.04;
    spec.v_radar_mps = Vec3(3.0 + 0.4 * i, 0.3, -0.1);
    RadarBeam beam;
    SynthesizeBeam(wf, spec, az, el, 1000 + i, i, 42 + i, &beam);
    BeamDetails details;
    const auto m = proc.Process(beam, &details);
    EXPECT_EQ(m.seq, static_cast<uint32_t>(i));
    EXPECT_EQ(m.stamp_ns, 1000 + i);
    if (!m.valid) continue;
    ++accepted;
    const double truth = -RadarBearing(az, el).dot(spec.v_radar_mps);
    // Within the pixels' angular spread (~2.5°) plus one bin.
    EXPECT_NEAR(m.radial_speed_mps, truth, wf.doppler_res_mps + 0.05 * spec.v_radar_mps.norm())
        << "beam " << i;
    EXPECT_EQ(details.consensus_bin, m.doppler_bin);
    EXPECT_EQ(details.pixels.size(), 12u);
  }
  EXPECT_GE(accepted, 18);
}

TEST(BeamProcessor, EnvelopeOnlyCfarGivesSameResultAsFullMap) {
  const RadarWaveform wf = SmallWaveform();
  RadarProcessorParams a = TestParams(), b = TestParams();
  a.trim.cfar_envelope_only = true;
  b.trim.cfar_envelope_only = false;
  BeamProcessor pa(a, wf), pb(b, wf);
  SyntheticBeamSpec spec;
  spec.interferers = 30;
  spec.v_radar_mps = Vec3(6.0, 0.0, 0.0);
  RadarBeam beam;
  SynthesizeBeam(wf, spec, 0.1, 0.0, 1, 1, 7, &beam);
  BeamDetails da, db;
  const auto ma = pa.Process(beam, &da), mb = pb.Process(beam, &db);
  EXPECT_EQ(ma.valid, mb.valid);
  EXPECT_EQ(ma.doppler_bin, mb.doppler_bin);
  EXPECT_EQ(ma.radial_speed_mps, mb.radial_speed_mps);
  EXPECT_EQ(ma.votes, mb.votes);
  EXPECT_EQ(da.column_counts, db.column_counts);
  const CellRect e = da.envelope;
  for (int i = 0; i < wf.pixels(); ++i)
    for (int r = e.r0; r < e.r1; ++r)
      for (int k = e.k0; k < e.k1; ++k) {
        const size_t idx = (static_cast<size_t>(i) * wf.n_range + r) * wf.n_doppler + k;
        ASSERT_EQ(da.detections[idx], db.detections[idx]);
      }
}

TEST(BeamProcessor, TargetsOutsideTheEnvelopeDoNotVote) {
  const RadarWaveform wf = SmallWaveform();
  RadarProcessorParams p = TestParams();
  BeamProcessor proc(p, wf);
  SyntheticBeamSpec spec;
  spec.v_radar_mps = Vec3(14.0, 0.0, 0.0);  // −14 m/s: below min_radial_speed −12
  RadarBeam beam;
  SynthesizeBeam(wf, spec, 0.0, 0.0, 1, 1, 3, &beam);
  const auto m = proc.Process(beam);
  EXPECT_FALSE(m.valid);
  p.trim.min_radial_speed_mps = -15.0;
  BeamProcessor wide(p, wf);
  const auto w = wide.Process(beam);
  EXPECT_TRUE(w.valid);
  EXPECT_NEAR(w.radial_speed_mps, -14.0, 0.3);
}

TEST(BeamProcessor, NoiseOnlyBeamIsRejected) {
  const RadarWaveform wf = SmallWaveform();
  BeamProcessor proc(TestParams(), wf);
  SyntheticBeamSpec spec;
  spec.target_probability = 0.0;
  RadarBeam beam;
  SynthesizeBeam(wf, spec, 0.0, 0.0, 1, 1, 11, &beam);
  const auto m = proc.Process(beam);
  EXPECT_FALSE(m.valid);
  EXPECT_NE(m.reason, RadarRejectReason::kNone);
}

TEST(BeamProcessor, WrongDimensionsAreMalformedNotACrash) {
  const RadarWaveform wf = SmallWaveform();
  BeamProcessor proc(TestParams(), wf);
  RadarBeam beam;
  beam.n_range = wf.n_range;
  beam.n_doppler = wf.n_doppler;
  beam.n_pixels = 12;
  beam.power.resize(10);
  EXPECT_EQ(proc.Process(beam).reason, RadarRejectReason::kMalformed);
  beam.n_doppler = 64;
  EXPECT_EQ(proc.Process(beam).reason, RadarRejectReason::kMalformed);
}

TEST(RadarProcessorParams, ValidateCatchesBadValues) {
  RadarProcessorParams p;
  EXPECT_TRUE(p.Validate());
  p.consensus.min_votes = 8;
  p.consensus.min_pixels = 6;
  EXPECT_FALSE(p.Validate());
  p = RadarProcessorParams{};
  p.consensus.min_detections_per_pixel = 0;
  EXPECT_FALSE(p.Validate());
  p = RadarProcessorParams{};
  p.trim.min_radial_speed_mps = 3.0;
  p.trim.max_radial_speed_mps = 2.0;
  EXPECT_FALSE(p.Validate());
  TieRule t;
  EXPECT_TRUE(ParseTieRule("largest_speed", &t));
  EXPECT_EQ(t, TieRule::kLargestSpeed);
  EXPECT_FALSE(ParseTieRule("random", &t));
}

}  // namespace
}  // namespace roamer::radar

namespace roamer::radar {
namespace {

TEST(BeamProcessor, ZeroDopplerNotchRemovesTheRidgeFromVoting) {
  RadarWaveform wf = SmallWaveform();
  RadarProcessorParams p = TestParams();
  p.consensus.pool_radius_bins = 0;
  SyntheticBeamSpec spec;
  spec.v_radar_mps = Vec3(5.0, 0.0, 0.0);
  spec.target_probability = 0.15;
  RadarBeam beam;
  SynthesizeBeam(wf, spec, 0.0, 0.0, 1, 1, 21, &beam);
  // A strong ridge along zero Doppler (bin 64) over many range bins in every pixel.
  for (int i = 0; i < wf.pixels(); ++i)
    for (int r = 2; r < 70; ++r) beam.pixel(i)[r * wf.n_doppler + 64] += 500.0f;
  BeamProcessor plain(p, wf);
  const auto m0 = plain.Process(beam);
  EXPECT_EQ(m0.doppler_bin, 64);  // the ridge wins without a notch
  p.trim.zero_doppler_notch_bins = 2;  // bins 63, 64, 65 excluded
  BeamProcessor notched(p, wf);
  BeamDetails d;
  const auto m1 = notched.Process(beam, &d);
  ASSERT_TRUE(m1.valid) << ToString(m1.reason);
  EXPECT_NEAR(m1.radial_speed_mps, -5.0, 0.3);
  for (int i = 0; i < wf.pixels(); ++i)
    for (int k = 63; k <= 65; ++k) EXPECT_EQ(d.column_counts[i * wf.n_doppler + k], 0);
}

}  // namespace
}  // namespace roamer::radar
