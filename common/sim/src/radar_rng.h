#pragma once
// Counter-based random numbers for the radar model: every draw is a pure function of
// (seed, stream, index...), so beams come out identical whatever order or thread asks for them.
// SplitMix64 (Steele, Lea, Flood 2014) as the mixer and generator; no std:: distributions, whose
// algorithms differ between standard libraries.
#include <cmath>
#include <cstdint>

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
  kNoiseBank = 1,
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
