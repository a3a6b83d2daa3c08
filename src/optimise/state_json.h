// JSON of individuals for checkpoints: doubles round-trip exactly.
#pragma once

#include <nlohmann/json.hpp>

#include "tetrabot/optimise/algorithm.h"

namespace tetrabot::optimise::detail {

inline nlohmann::json ToJson(const Individual& x) {
  nlohmann::json j = {
      {"genome", x.genome}, {"fitness", x.eval.fitness}, {"healthy", x.eval.healthy}};
  if (x.eval.second) j["second"] = *x.eval.second;  // only where a problem has one
  return j;
}

inline Individual IndividualFromJson(const nlohmann::json& j) {
  Individual x;
  x.genome = j.at("genome").get<Genome>();
  x.eval.fitness = j.at("fitness").get<double>();
  x.eval.healthy = j.at("healthy").get<bool>();
  if (j.contains("second")) x.eval.second = j.at("second").get<double>();
  return x;
}

// Statistics over the healthy individuals (median of an even count: the mean of the middle two).
inline Summary Summarise(const std::vector<Individual>& xs) {
  Summary s;
  std::vector<double> f;
  for (const Individual& x : xs) {
    if (x.eval.healthy) {
      f.push_back(x.eval.fitness);
    } else {
      ++s.unhealthy;
    }
  }
  if (f.empty()) {
    s.best = s.mean = s.median = s.worst = kUnhealthyFitness;
    return s;
  }
  std::sort(f.begin(), f.end());
  s.worst = f.front();
  s.best = f.back();
  double sum = 0;
  for (double v : f) sum += v;
  s.mean = sum / static_cast<double>(f.size());
  const size_t n = f.size();
  s.median = n % 2 ? f[n / 2] : 0.5 * (f[n / 2 - 1] + f[n / 2]);
  return s;
}

}  // namespace tetrabot::optimise::detail
