#include "tetrabot/optimise/config.h"

#include <cctype>

#include "../io/yaml_fields.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"

namespace tetrabot::optimise {
namespace {

using io::InputError;
using io::yaml::Range;

template <class V, class C>
void VisitConfig(V& v, C& c) {
  v.Choice("algorithm", c.algorithm, {"ga", "hillclimb"}, "paper II.C: GA, hill climber to compare");
  v.Field("sines_per_motor", c.sines_per_motor, Range{1, 64}, "1",
          "paper: n = 2 (2, 4, 8 in the optimiser comparison)");
  v.Field("seed", c.seed, Range{0, 9.2e18}, "1", "random generator seed");
  v.Field("duration", c.duration, Range{0, 3600, true}, "s", "paper II.C: 7.5 s from rest");
  v.Field("cache_capacity", c.cache_capacity, Range{0, 1e8}, "1",
          "genomes whose fitness is remembered (survivors, repeated children)");
  v.Section("ga", "genetic algorithm, paper II.C");
  v.Field("ga.population", c.ga.population, Range{2, 1e6}, "1", "paper: 100");
  v.Field("ga.survivors", c.ga.survivors, Range{2, 1e6}, "1", "paper: the best 50 survive and mate");
  v.Field("ga.mutation_rate", c.ga.mutation_rate, Range{0, 1}, "1", "paper: 5 % per gene");
  v.Choice("ga.mutation", c.ga.mutation, {"uniform", "gaussian"},
           "uniform: a new value within the bounds (paper: random mutation)");
  v.Field("ga.gaussian_sigma", c.ga.gaussian_sigma, Range{0, 10, true}, "1",
          "step size as a share of the gene's range (gaussian mutation only)");
  v.Field("ga.convergence_share", c.ga.convergence_share, Range{0, 1, true}, "1",
          "paper: converged when 95 % share one value at every gene");
  v.Section("hillclimb", "hill climber, paper II.C comparison");
  v.Field("hillclimb.patience", c.hillclimb.patience, Range{1, 1e9}, "1",
          "tries without improvement that count as a local maximum");
  v.Field("hillclimb.batch", c.hillclimb.batch, Range{1, 1e4}, "1",
          "mutants per step, the best taken; 1 is the classic climber");
  v.Choice("hillclimb.at_local_maximum", c.hillclimb.at_local_maximum, {"stop", "continue"},
           "stop the run at the first local maximum, or continue to a budget or cap");
  v.Section("stop", "caps besides convergence");
  v.Field("stop.max_generations", c.stop.max_generations, Range{0, 1e9}, "1",
          "0 = none; the default keeps the main job under 15 min on 2 cores");
  v.Field("stop.eval_budget", c.stop.eval_budget, Range{0, 1e15}, "1",
          "simulations; 0 = none");
  v.Field("stop.time_budget", c.stop.time_budget, Range{0, 1e9}, "s",
          "wall time; 0 = none (a time cap makes the end point depend on the machine)");
}

auto Visit = [](auto& v, auto& c) { VisitConfig(v, c); };

}  // namespace

void Validate(const EvolveConfig& c, const std::string& source) {
  io::yaml::RangeChecker checker{source};
  VisitConfig(checker, c);
  if (c.ga.survivors > c.ga.population) {
    throw InputError(source + ": field 'ga.survivors': " + std::to_string(c.ga.survivors) +
                     " is more than ga.population (" + std::to_string(c.ga.population) + ")");
  }
  if (c.ga.survivors % 2 != 0) {
    throw InputError(source + ": field 'ga.survivors': " + std::to_string(c.ga.survivors) +
                     " is odd; the survivors mate in pairs, allowed an even number >= 2");
  }
  if (c.ga.population - c.ga.survivors > c.ga.survivors) {
    throw InputError(source + ": field 'ga.population': the " +
                     std::to_string(c.ga.survivors / 2) + " pairs of survivors make " +
                     std::to_string(c.ga.survivors) + " children, fewer than the " +
                     std::to_string(c.ga.population - c.ga.survivors) +
                     " places; allowed population <= 2 * survivors");
  }
  if (c.cache_capacity != 0 && c.cache_capacity < c.ga.population) {
    throw InputError(source + ": field 'cache_capacity': must be 0 or >= ga.population (" +
                     std::to_string(c.ga.population) + ")");
  }
}

EvolveConfig ParseEvolveConfig(const std::string& text, const std::string& source) {
  const YAML::Node root = io::yaml::LoadMap(text, source);
  io::yaml::CheckKeys<EvolveConfig>(root, source, kEvolveFormat, kEvolveFormatVersion,
                                    {"extends"}, Visit);
  EvolveConfig c;
  const YAML::Node extends = root["extends"];
  if (extends && !(extends.IsScalar() && extends.Scalar() == "default")) {
    throw InputError(source + ": field 'extends': only 'default' is known");
  }
  io::yaml::Reader reader{root, source, !extends,
                          "; give it, or start the file with 'extends: default'"};
  VisitConfig(reader, c);
  Validate(c, source);
  return c;
}

EvolveConfig LoadEvolveConfig(const std::string& path) {
  return ParseEvolveConfig(io::ReadTextFile(path), path);
}

std::string ToYaml(const EvolveConfig& c) {
  std::ostringstream out;
  out << "# Tetrabot evolution config. Every field: value  # unit; meaning.\n"
      << "format: " << kEvolveFormat << "\n"
      << "version: " << kEvolveFormatVersion << "\n";
  io::yaml::Writer writer{out};
  VisitConfig(writer, c);
  return out.str();
}

double ParseDuration(const std::string& text, const std::string& option) {
  double total = 0;
  size_t i = 0;
  bool any = false;
  const auto bad = [&] {
    return InputError(option + ": '" + text + "' is not a duration (e.g. 90s, 10m, 1h30m)");
  };
  while (i < text.size()) {
    size_t used = 0;
    double value = 0;
    try {
      value = std::stod(text.substr(i), &used);
    } catch (const std::exception&) {
      throw bad();
    }
    if (!(value >= 0) || !std::isfinite(value)) throw bad();
    i += used;
    double unit = 1.0;
    if (i < text.size()) {
      switch (text[i]) {
        case 's': unit = 1; break;
        case 'm': unit = 60; break;
        case 'h': unit = 3600; break;
        case 'd': unit = 86400; break;
        default: throw bad();
      }
      ++i;
    } else if (any) {
      throw bad();  // "1h30" is ambiguous
    }
    total += value * unit;
    any = true;
  }
  if (!any) throw bad();
  return total;
}

}  // namespace tetrabot::optimise
