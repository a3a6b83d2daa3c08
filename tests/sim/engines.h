// Test helpers shared by the tests that run in every engine this build has.
#pragma once

#include <string>
#include <vector>

#include "tetrabot/sim/engine.h"

namespace tetrabot::sim::testing {

// The engines this build has, in the order of kEngineNames (ODE first).
inline std::vector<EngineKind> BuiltEngines() {
  std::vector<EngineKind> out;
  for (std::size_t i = 0; i < kEngineNames.size(); ++i) {
    if (EngineBuilt(static_cast<EngineKind>(i))) out.push_back(static_cast<EngineKind>(i));
  }
  return out;
}

// A parameterised test's name suffix: the engine's name.
struct EngineName {
  template <class Info>
  std::string operator()(const Info& info) const {
    return ToString(info.param);
  }
};

// Frequency (Hz) of a sampled oscillation from its upward zero crossings,
// linearly interpolated, about the signal's mean; 0 with fewer than three.
inline double ZeroCrossingFrequency(const std::vector<double>& t, const std::vector<double>& x) {
  double mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  std::vector<double> crossings;
  for (std::size_t i = 1; i < x.size(); ++i) {
    const double a = x[i - 1] - mean, b = x[i] - mean;
    if (a < 0 && b >= 0) crossings.push_back(t[i - 1] + (t[i] - t[i - 1]) * (-a) / (b - a));
  }
  if (crossings.size() < 3) return 0.0;
  return static_cast<double>(crossings.size() - 1) / (crossings.back() - crossings.front());
}

}  // namespace tetrabot::sim::testing
