// The run's random generator: a seeded std::mt19937_64 (its output sequence
// is fixed by the C++ standard) with distributions written here, because the
// standard library's distributions may differ between implementations. The
// state saves to and loads from text for checkpoints.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

namespace tetrabot::optimise {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  // uniform in [0, 1), 53 random bits
  double Uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  // uniform in [lo, hi]
  double Uniform(double lo, double hi) {
    const double x = lo + (hi - lo) * Uniform01();
    return x > hi ? hi : x;
  }

  // uniform integer in [0, n), n >= 1, without modulo bias (rejection)
  std::uint64_t Below(std::uint64_t n) {
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    std::uint64_t x;
    do {
      x = engine_();
    } while (x >= limit);
    return x % n;
  }

  bool Bernoulli(double p) { return Uniform01() < p; }

  // standard normal (Box-Muller; uses two uniforms every call)
  double Normal() {
    const double u1 = 1.0 - Uniform01();  // (0, 1]
    const double u2 = Uniform01();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
  }

  // Fisher-Yates shuffle of [first, last)
  template <class It>
  void Shuffle(It first, It last) {
    const auto n = static_cast<std::uint64_t>(last - first);
    for (std::uint64_t i = n; i > 1; --i) {
      std::swap(first[i - 1], first[Below(i)]);
    }
  }

  std::string Save() const {
    std::ostringstream out;
    out << engine_;
    return out.str();
  }
  void Load(const std::string& state) {
    std::istringstream in(state);
    in >> engine_;
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace tetrabot::optimise
