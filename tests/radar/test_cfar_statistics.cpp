// Statistical behaviour of the CA-CFAR (Richards, Fundamentals of Radar Signal Processing, ch. 6,
// §6.5 "Cell-averaging CFAR").
//
// Square-law noise samples are exponential with mean σ². The sum S of N i.i.d. reference cells
// is Gamma(N, σ²), whose moment generating function is E[e^{−sS}] = (1 + sσ²)^{−N}.
//   P_FA = P(x > αS/N) = E[e^{−αS/(Nσ²)}] = (1 + α/N)^{−N}  ⇒  α = N(P_FA^{−1/N} − 1).
// A Swerling-1 target of SNR χ in the CUT makes x exponential with mean σ²(1 + χ), so
//   P_D = E[e^{−αS/(Nσ²(1+χ))}] = (1 + α / (N(1 + χ)))^{−N}
// (Richards eq. 6.70 form). Both are exact for any N, so they also hold at clipped edges where N
// and α are recomputed.
//
// Detections in neighbouring cells share reference cells and are weakly correlated, so the
// binomial σ slightly understates the spread; the bounds below are 5 binomial σ.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "roamer/radar/cfar.h"

namespace roamer::radar {
namespace {

constexpr int kNr = 256, kNd = 512;

void NoiseMap(std::mt19937_64* rng, float scale, std::vector<float>* m) {
  std::exponential_distribution<float> noise(1.0f);
  m->resize(kNr * kNd);
  for (float& x : *m) x = scale * noise(*rng);
}

struct FaCase {
  double pfa;
  int maps;
  CfarEdgePolicy edge;
};

class FalseAlarmRate : public ::testing::TestWithParam<FaCase> {};

TEST_P(FalseAlarmRate, MatchesDesignPfaWithinBinomialBounds) {
  const FaCase c = GetParam();
  CfarParams p;
  p.pfa = c.pfa;
  p.edge = c.edge;
  CaCfar cfar(p);
  std::mt19937_64 rng(1234);
  std::vector<float> map;
  std::vector<uint8_t> det(kNr * kNd);
  double tested = 0, alarms = 0;
  for (int i = 0; i < c.maps; ++i) {
    NoiseMap(&rng, 3.7f, &map);  // arbitrary noise level: CFAR must not care
    alarms += cfar.Detect(map.data(), kNr, kNd, CellRect{0, kNr, 0, kNd}, det.data());
    for (int r = 0; r < kNr; ++r)
      for (int k = 0; k < kNd; ++k) tested += CfarReferenceCount(p, kNr, kNd, r, k) > 0;
  }
  const double expected = tested * c.pfa;
  const double sigma = std::sqrt(tested * c.pfa * (1.0 - c.pfa));
  EXPECT_NEAR(alarms, expected, 5.0 * sigma)
      << "measured P_FA " << alarms / tested << " design " << c.pfa << " over " << tested
      << " cells";
  RecordProperty("measured_pfa", std::to_string(alarms / tested));
}

INSTANTIATE_TEST_SUITE_P(
    Pfa, FalseAlarmRate,
    ::testing::Values(FaCase{1e-2, 4, CfarEdgePolicy::kClip}, FaCase{1e-3, 16, CfarEdgePolicy::kClip},
                      FaCase{1e-3, 16, CfarEdgePolicy::kSkip},
                      FaCase{1e-4, 48, CfarEdgePolicy::kClip}));

TEST(FalseAlarmRate, EdgeCellsAloneKeepDesignPfa) {
  // Only cells with a clipped window (N < full): α recomputed per N must keep P_FA there too.
  CfarParams p;
  p.pfa = 1e-2;
  CaCfar cfar(p);
  std::mt19937_64 rng(99);
  std::vector<float> map;
  std::vector<uint8_t> det(kNr * kNd);
  double tested = 0, alarms = 0;
  for (int i = 0; i < 8; ++i) {
    NoiseMap(&rng, 1.0f, &map);
    cfar.Detect(map.data(), kNr, kNd, CellRect{0, kNr, 0, kNd}, det.data());
    for (int r = 0; r < kNr; ++r)
      for (int k = 0; k < kNd; ++k) {
        const int n = CfarReferenceCount(p, kNr, kNd, r, k);
        if (n < p.FullReferenceCells() && n >= p.min_reference_cells) {
          ++tested;
          alarms += det[r * kNd + k];
        }
      }
  }
  ASSERT_GT(tested, 10000);
  EXPECT_NEAR(alarms, tested * p.pfa, 5.0 * std::sqrt(tested * p.pfa * (1 - p.pfa)));
}

TEST(DetectionRate, SwerlingOneTargetMatchesClosedForm) {
  CfarParams p;  // N = 248 with the defaults
  p.pfa = 1e-4;
  const int n = p.FullReferenceCells();
  const double alpha = CaCfarAlpha(n, p.pfa);
  CaCfar cfar(p);
  std::mt19937_64 rng(4321);
  std::vector<float> map;
  std::vector<uint8_t> det(kNr * kNd);
  // Targets on a grid far enough apart that no target is in another's window.
  const int step_r = 2 * p.OuterHalfRange() + 2, step_k = 2 * p.OuterHalfDoppler() + 2;
  for (double snr : {5.0, 10.0, 30.0}) {
    std::exponential_distribution<float> target(static_cast<float>(1.0 / (1.0 + snr)));
    double trials = 0, hits = 0;
    for (int m = 0; m < 12; ++m) {
      NoiseMap(&rng, 1.0f, &map);
      for (int r = p.OuterHalfRange(); r + p.OuterHalfRange() < kNr; r += step_r)
        for (int k = p.OuterHalfDoppler(); k + p.OuterHalfDoppler() < kNd; k += step_k)
          map[r * kNd + k] = target(rng);  // CUT: noise + target, exponential, mean 1 + χ
      cfar.Detect(map.data(), kNr, kNd, CellRect{0, kNr, 0, kNd}, det.data());
      for (int r = p.OuterHalfRange(); r + p.OuterHalfRange() < kNr; r += step_r)
        for (int k = p.OuterHalfDoppler(); k + p.OuterHalfDoppler() < kNd; k += step_k) {
          ++trials;
          hits += det[r * kNd + k];
        }
    }
    const double pd = std::pow(1.0 + alpha / (n * (1.0 + snr)), -n);
    EXPECT_NEAR(hits / trials, pd, 5.0 * std::sqrt(pd * (1 - pd) / trials))
        << "SNR " << snr << " trials " << trials;
  }
}

TEST(CaCfar, ScalingThePowerByAPowerOfTwoChangesNothing) {
  // CFAR: the decision depends only on ratios (exact in binary floating point for 2^k).
  CfarParams p;
  p.pfa = 1e-2;
  CaCfar cfar(p);
  std::mt19937_64 rng(5);
  std::vector<float> map;
  NoiseMap(&rng, 1.0f, &map);
  std::vector<uint8_t> a(kNr * kNd), b(kNr * kNd);
  cfar.Detect(map.data(), kNr, kNd, CellRect{0, kNr, 0, kNd}, a.data());
  for (float& x : map) x *= 1024.0f;
  cfar.Detect(map.data(), kNr, kNd, CellRect{0, kNr, 0, kNd}, b.data());
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace roamer::radar
