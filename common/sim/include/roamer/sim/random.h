#pragma once
// Deterministic random streams. Every noise source has its own std::mt19937_64 seeded from
// (run seed, stream name) so adding a stream never reshuffles another, and a run is reproducible
// bit for bit from its seed. The distributions used (normal, uniform, exponential) are
// implementation-defined in the standard but fixed within libstdc++, which is all a dataset needs.
#include <cstdint>
#include <random>
#include <string>

#include "roamer/core/lie.h"

namespace roamer::sim {

/// FNV-1a-64 of a string (used to name streams).
uint64_t HashName(const std::string& s);
/// splitmix64 finaliser: a well-mixed 64-bit value from any input.
uint64_t Mix64(uint64_t x);
/// The seed of stream `name` of run `seed`.
uint64_t StreamSeed(uint64_t seed, const std::string& name);

/// One random stream with the few draws the simulator needs.
class RandomStream {
 public:
  RandomStream(uint64_t seed, const std::string& name) : gen_(StreamSeed(seed, name)) {}
  /// N(0, sigma²)
  double Normal(double sigma = 1.0) { return sigma * normal_(gen_); }
  /// U[lo, hi)
  double Uniform(double lo = 0.0, double hi = 1.0) {
    return lo + (hi - lo) * std::generate_canonical<double, 53>(gen_);
  }
  /// Exponential with the given mean.
  double Exponential(double mean) { return mean * exponential_(gen_); }
  std::mt19937_64& engine() { return gen_; }

 private:
  std::mt19937_64 gen_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::exponential_distribution<double> exponential_{1.0};
};

/// Three independent N(0, sigma²) draws. Which draw lands on which axis is the compiler's order
/// of evaluating constructor arguments (unspecified in C++); the datasets were made with it, so it
/// stays as it is (gcc: a fixed order, so a dataset is reproducible per compiler).
inline Vec3 NormalVec(RandomStream* r, double sigma) {
  return Vec3(r->Normal(sigma), r->Normal(sigma), r->Normal(sigma));
}

}  // namespace roamer::sim
