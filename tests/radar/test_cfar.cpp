// CaCfar (summed-area table) against a direct CA-CFAR written here from the definition: for each
// cell, loop over the window, skip the guard rectangle, average the rest, compare with α·mean.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "roamer/radar/cfar.h"
#include "roamer/radar/synthetic_beam.h"

namespace roamer::radar {
namespace {

// Obviously-correct reference. Edge: kClip uses whatever reference cells are inside the map
// (N counted here by the loop itself); kSkip tests only cells whose whole window is inside.
std::vector<uint8_t> DirectCfar(const CfarParams& p, const std::vector<float>& map, int nr,
                                int nd) {
  std::vector<uint8_t> det(map.size(), 0);
  const int wr = p.guard_range + p.ref_range, wd = p.guard_doppler + p.ref_doppler;
  for (int r = 0; r < nr; ++r) {
    for (int k = 0; k < nd; ++k) {
      const bool fits = r - wr >= 0 && r + wr < nr && k - wd >= 0 && k + wd < nd;
      if (p.edge == CfarEdgePolicy::kSkip && !fits) continue;
      double sum = 0.0;
      int n = 0;
      for (int i = r - wr; i <= r + wr; ++i) {
        for (int j = k - wd; j <= k + wd; ++j) {
          if (i < 0 || i >= nr || j < 0 || j >= nd) continue;
          if (std::abs(i - r) <= p.guard_range && std::abs(j - k) <= p.guard_doppler) continue;
          sum += map[i * nd + j];
          ++n;
        }
      }
      if (n < p.min_reference_cells) continue;
      const double alpha = n * (std::pow(p.pfa, -1.0 / n) - 1.0);
      const double threshold = alpha * (sum / n);
      det[r * nd + k] = map[r * nd + k] > threshold ? 1 : 0;
    }
  }
  return det;
}

std::vector<float> RandomMap(int nr, int nd, uint64_t seed, int targets) {
  std::mt19937_64 rng(seed);
  std::exponential_distribution<float> noise(1.0f);
  std::vector<float> m(static_cast<size_t>(nr) * nd);
  for (float& x : m) x = noise(rng);
  // Bright cells everywhere, including on the edges and corners, so that edge cells are tested
  // with detections present.
  std::uniform_int_distribution<int> rr(0, nr - 1), kk(0, nd - 1);
  std::exponential_distribution<float> bright(1.0f / 30.0f);
  for (int t = 0; t < targets; ++t) m[rr(rng) * nd + kk(rng)] += bright(rng);
  for (int r : {0, nr - 1})
    for (int k : {0, 1, nd - 2, nd - 1}) m[r * nd + k] += 50.0f;
  return m;
}

int Count(const std::vector<uint8_t>& d) {
  int n = 0;
  for (uint8_t x : d) n += x;
  return n;
}

TEST(CaCfarAlpha, MatchesClosedForm) {
  for (int n : {1, 8, 100, 5000})
    for (double pfa : {1e-2, 1e-4, 1e-6})
      EXPECT_NEAR(CaCfarAlpha(n, pfa), n * (std::pow(pfa, -1.0 / n) - 1.0),
                  1e-9 * CaCfarAlpha(n, pfa));
  // As N → ∞, α → −ln P_FA (the known-noise threshold).
  EXPECT_NEAR(CaCfarAlpha(1000000, 1e-4), -std::log(1e-4), 1e-3);
}

struct Case {
  CfarParams p;
  int nr, nd;
};

class CfarVsDirect : public ::testing::TestWithParam<int> {};

TEST_P(CfarVsDirect, IdenticalDetectionsOnRandomMapsIncludingEdges) {
  std::vector<Case> cases;
  CfarParams a;  // defaults
  cases.push_back({a, 64, 96});
  CfarParams b;
  b.guard_range = 0; b.guard_doppler = 1; b.ref_range = 3; b.ref_doppler = 2; b.pfa = 1e-2;
  b.min_reference_cells = 4;
  cases.push_back({b, 40, 50});
  CfarParams c = b;
  c.edge = CfarEdgePolicy::kSkip;
  cases.push_back({c, 40, 50});
  CfarParams d;
  d.guard_range = 1; d.guard_doppler = 0; d.ref_range = 0; d.ref_doppler = 5; d.pfa = 1e-3;
  d.min_reference_cells = 3;  // 1-D window along Doppler
  cases.push_back({d, 30, 70});
  CfarParams e;  // window larger than a small map: every cell is an edge cell
  e.guard_range = 3; e.guard_doppler = 3; e.ref_range = 10; e.ref_doppler = 10; e.pfa = 1e-2;
  e.min_reference_cells = 20;
  cases.push_back({e, 12, 15});
  const int seed = GetParam();
  for (size_t ci = 0; ci < cases.size(); ++ci) {
    const Case& cs = cases[ci];
    ASSERT_TRUE(cs.p.Validate()) << cs.p.Validate().reason;
    const auto map = RandomMap(cs.nr, cs.nd, 1000 * seed + ci, cs.nr * cs.nd / 50);
    const auto want = DirectCfar(cs.p, map, cs.nr, cs.nd);
    std::vector<uint8_t> got(map.size(), 7);
    CaCfar cfar(cs.p);
    const int n = cfar.Detect(map.data(), cs.nr, cs.nd, CellRect{0, cs.nr, 0, cs.nd}, got.data());
    EXPECT_EQ(n, Count(want)) << "case " << ci;
    EXPECT_EQ(got, want) << "case " << ci;
    EXPECT_GT(Count(want), 0) << "case " << ci << " tests nothing";
    // The library's direct implementation agrees too (it is the benchmark's reference).
    std::vector<uint8_t> direct(map.size(), 7);
    CaCfarDirect(cs.p, map.data(), cs.nr, cs.nd, CellRect{0, cs.nr, 0, cs.nd}, direct.data());
    EXPECT_EQ(direct, want) << "case " << ci;
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, CfarVsDirect, ::testing::Values(1, 2, 3));

TEST(CaCfar, EdgeCellsDetectedUnderClipAndNeverUnderSkip) {
  CfarParams p;
  p.guard_range = 1; p.guard_doppler = 1; p.ref_range = 2; p.ref_doppler = 2; p.pfa = 1e-3;
  p.min_reference_cells = 12;
  const int nr = 20, nd = 20;
  std::vector<float> map(nr * nd, 1.0f);
  map[0] = 1000.0f;  // corner: clipped window has 4·4 − 2·2 = 12 reference cells
  std::vector<uint8_t> det(map.size(), 0);
  CaCfar clip(p);
  clip.Detect(map.data(), nr, nd, CellRect{0, nr, 0, nd}, det.data());
  EXPECT_EQ(det[0], 1);
  EXPECT_EQ(CfarReferenceCount(p, nr, nd, 0, 0), 12);
  EXPECT_EQ(CfarReferenceCount(p, nr, nd, 10, 10), p.FullReferenceCells());
  p.min_reference_cells = 13;  // now the corner has too few reference cells
  CaCfar clip13(p);
  clip13.Detect(map.data(), nr, nd, CellRect{0, nr, 0, nd}, det.data());
  EXPECT_EQ(det[0], 0);
  p.edge = CfarEdgePolicy::kSkip;
  CaCfar skip(p);
  map[3 * nd + 3] = 1000.0f;  // first cell whose full window fits
  skip.Detect(map.data(), nr, nd, CellRect{0, nr, 0, nd}, det.data());
  EXPECT_EQ(det[0], 0);
  EXPECT_EQ(det[3 * nd + 3], 1);
  for (int r = 0; r < nr; ++r) {
    for (int k = 0; k < nd; ++k) {
      if (r < 3 || k < 3 || r >= nr - 3 || k >= nd - 3) {
        EXPECT_EQ(det[r * nd + k], 0);
      }
    }
  }
}

TEST(CaCfar, RoiGivesSameDetectionsInsideAndLeavesOutsideUntouched) {
  CfarParams p;
  const int nr = 128, nd = 160;
  const auto map = RandomMap(nr, nd, 77, 400);
  std::vector<uint8_t> full(map.size(), 0);
  CaCfar cfar(p);
  cfar.Detect(map.data(), nr, nd, CellRect{0, nr, 0, nd}, full.data());
  for (const CellRect roi : {CellRect{10, 90, 30, 100}, CellRect{0, 5, 150, 160},
                             CellRect{-4, 300, 80, 81}, CellRect{50, 50, 0, 10}}) {
    std::vector<uint8_t> part(map.size(), 9);
    cfar.Detect(map.data(), nr, nd, roi, part.data());
    for (int r = 0; r < nr; ++r)
      for (int k = 0; k < nd; ++k) {
        const bool inside = r >= roi.r0 && r < roi.r1 && k >= roi.k0 && k < roi.k1;
        ASSERT_EQ(part[r * nd + k], inside ? full[r * nd + k] : 9) << r << "," << k;
      }
  }
}

TEST(CaCfar, IdenticalToDirectOnSynthesisedBeam) {
  RadarWaveform wf;
  wf.n_range = 96;
  wf.n_doppler = 128;
  wf.doppler_res_mps = 0.3;
  SyntheticBeamSpec spec;
  spec.v_radar_mps = Vec3(8.0, 1.0, 0.0);
  spec.last_target_range_bin = 90;
  spec.interferers = 20;
  RadarBeam beam;
  SynthesizeBeam(wf, spec, 0.1, -0.04, 1, 1, 5, &beam);
  CfarParams p;
  p.pfa = 1e-3;
  CaCfar cfar(p);
  int total = 0;
  for (int i = 0; i < wf.pixels(); ++i) {
    const std::vector<float> map(beam.pixel(i), beam.pixel(i) + wf.cells_per_pixel());
    const auto want = DirectCfar(p, map, wf.n_range, wf.n_doppler);
    std::vector<uint8_t> got(map.size(), 0);
    cfar.Detect(map.data(), wf.n_range, wf.n_doppler, CellRect{0, wf.n_range, 0, wf.n_doppler},
                got.data());
    EXPECT_EQ(got, want) << "pixel " << i;
    total += Count(want);
  }
  EXPECT_GT(total, 12 * 10);
}

TEST(CfarParams, ValidateNamesTheProblem) {
  CfarParams p;
  EXPECT_TRUE(p.Validate());
  p.pfa = 0.0;
  EXPECT_FALSE(p.Validate());
  EXPECT_NE(p.Validate().reason.find("pfa"), std::string::npos);
  p = CfarParams{};
  p.ref_range = 0;
  p.ref_doppler = 0;
  EXPECT_FALSE(p.Validate());
  p = CfarParams{};
  p.min_reference_cells = p.FullReferenceCells() + 1;
  EXPECT_FALSE(p.Validate());
  p = CfarParams{};
  p.guard_range = -1;
  EXPECT_FALSE(p.Validate());
}

}  // namespace
}  // namespace roamer::radar
