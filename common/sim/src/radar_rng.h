#pragma once
// Counter-based random numbers for the radar model: every draw is a pure function of
// (seed, stream, index...), so beams come out identical whatever order or thread asks for them.
// SplitMix64 (Steele, Lea, Flood 2014) as the mixer and generator; no std:: distributions, whose
// algorithms differ between standard libraries.
#include <cmath>
#include <cstdint>
#include <cstring>

namespace roamer::sim::radar_rng {

inline uint64_t Mix(uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
inline uint64_t Key(uint64_t a, uint64_t b) { return Mix(a ^ Mix(b)); }
inline uint64_t Key(uint64_t a, uint64_t b, uint64_t c) { return Key(Key(a, b), c); }

/// Streams, so that adding an effect never shifts the draws of another.
enum Stream : uint64_t {
  kNoiseBank = 1,  // unused (kept so the other streams keep their draws)
  kPixelFloor = 2,
  kNoiseRows = 3,
  kSpeckle = 4,
  kObjects = 5,
  kInterference = 6,
  kSceneRock = 10,
  kSceneBush = 11,
  kSceneTree = 12,
  kScenePost = 13,
  kSceneMover = 14,
  kLeakage = 15,
};

/// lowbias32 integer hash (C. Wellons): a cheap 32-bit mixer that vectorises.
inline uint32_t Hash32(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}

/// −ln(u) for u in (0, 1): exponent plus a degree-6 polynomial for ln of the mantissa
/// (|error| < 3.1e-6 absolute), branch-free so loops of it vectorise.
inline float NegLogUnit(float u) {
  uint32_t i;
  std::memcpy(&i, &u, 4);
  const float e = static_cast<float>(static_cast<int>(i >> 23) - 127);
  const uint32_t mi = (i & 0x007FFFFFu) | 0x3F800000u;
  float m;
  std::memcpy(&m, &mi, 4);
  const float t = m - 1.0f;
  const float p =
      t * (0.99987661f + t * (-0.49760924f + t * (0.31669491f + t * (-0.19225480f + t * (0.08450444f + t * -0.01806778f)))));
  return -(e * 0.69314718f + p);
}

/// Exponential variate (mean 1) from a 32-bit hash: u = (24 high bits + ½) / 2^24, so the
/// largest value is ln 2^25 ≈ 17.3 (a tail probability of 3e-8 is cut).
inline float ExpFromHash(uint32_t h) {
  return NegLogUnit((static_cast<float>(h >> 8) + 0.5f) * (1.0f / 16777216.0f));
}

/// out[k] = scale · E_k (add = false) or out[k] += scale · E_k, E_k = Exp(1) from (key, k):
/// counter-based thermal noise, so no row ever repeats another and nothing is stored.
/// Defined in radar_beam_synthesizer.cpp with an AVX2 clone (the hot loop of the synthesis).
void ExponentialRow(uint32_t key, float scale, float* __restrict out, int n, bool add);

class Rng {
 public:
  explicit Rng(uint64_t key) : state_(key) {}
  uint64_t Next() {
    state_ += 0x9E3779B97F4A7C15ULL;
    uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  /// Uniform in (0, 1): never 0, so −log is finite.
  double Uniform() { return (static_cast<double>(Next() >> 11) + 0.5) * (1.0 / 9007199254740992.0); }
  double Uniform(double a, double b) { return a + (b - a) * Uniform(); }
  /// Exponential with mean 1 (chi-square 2 dof / 2).
  double Exponential() { return -std::log(Uniform()); }
  /// Standard normal (Box–Muller, one of the pair).
  double Normal() {
    const double u1 = Uniform(), u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  /// Poisson with mean lambda (inversion for small means, normal approximation above 500).
  uint64_t Poisson(double lambda) {
    if (!(lambda > 0.0)) return 0;
    if (lambda > 500.0) {
      const double x = std::round(lambda + std::sqrt(lambda) * Normal());
      return x < 0.0 ? 0 : static_cast<uint64_t>(x);
    }
    const double L = std::exp(-lambda);
    uint64_t k = 0;
    double p = Uniform();
    while (p > L) {
      ++k;
      p *= Uniform();
    }
    return k;
  }

 private:
  uint64_t state_;
};

}  // namespace roamer::sim::radar_rng
