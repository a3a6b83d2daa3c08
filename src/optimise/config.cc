#include "tetrabot/optimise/config.h"

#include <cctype>

#include "../io/yaml_fields.h"
#include "registry.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"

namespace tetrabot::optimise {
namespace {

using io::InputError;
using io::yaml::Range;

// The firmware section (version 6).
template <class V, class C>
void VisitFirmware(V& v, C& c) {
  v.Section("firmware",
            "firmware in the loop: the servos commanded as the firmware will (all 0: a set "
            "point every step, the paper's)");
  v.Field("firmware.update_rate_hz", c.firmware.update_rate_hz, Range{0, 1000}, "Hz",
          "goals sent per second, sampled at j / rate; 0 = every step");
  v.Field("firmware.position_steps", c.firmware.position_steps, Range{0, 1048576}, "1",
          "goal positions over position_range_deg (DX-117: 1024); 0 = continuous, else >= 2");
  v.Field("firmware.position_range_deg", c.firmware.position_range_deg, Range{0, 360, true}, "deg",
          "the span of the goal positions (DX-117: 300)");
  v.Field("firmware.latency_ms", c.firmware.latency_ms, Range{0, 1000}, "ms",
          "from sampling a goal to its effect");
}

// The field table: the run's fields, each registered algorithm's section (in
// the order of Algorithms()), the caps.
template <class V, class C>
void VisitConfig(V& v, C& c) {
  EnumChoice(v, "algorithm", c.algorithm, kAlgorithmNames,
             "paper II.C: GA, hill climber to compare");
  EnumChoice(v, "engine", c.engine, sim::kEngineNames,
             "physics engine; the paper's is ODE (a run never mixes two)");
  v.Field("sines_per_motor", c.sines_per_motor, Range{1, 64}, "1",
          "paper: n = 2 (2, 4, 8 in the optimiser comparison)");
  v.Field("seed", c.seed, Range{0, 9.2e18}, "1", "random generator seed");
  v.Field("duration", c.duration, Range{0, 3600, true}, "s", "paper II.C: 7.5 s from rest");
  v.Field("cache_capacity", c.cache_capacity, Range{0, 1e8}, "1",
          "genomes whose fitness is remembered (survivors, repeated children)");
  EnumChoice(v, "symmetric", c.symmetric, kSymmetricNames,
             "true: the top motor idle (A = B = 0), gaits turn 120 deg by permutation");
  for (const AlgorithmEntry* a : Algorithms()) a->section.Visit(v, c);
  v.Section("stop", "caps besides convergence");
  v.Field("stop.max_generations", c.stop.max_generations, Range{0, 1e9}, "1",
          "0 = none; the default keeps the main job under 15 min on 2 cores");
  v.Field("stop.eval_budget", c.stop.eval_budget, Range{0, 1e15}, "1", "simulations; 0 = none");
  v.Field("stop.time_budget", c.stop.time_budget, Range{0, 1e9}, "s",
          "wall time; 0 = none (a time cap makes the end point depend on the machine)");
  VisitFirmware(v, c);
}

auto Visit = [](auto& v, auto& c) { VisitConfig(v, c); };

// Version 1 had no mutation settings in the hillclimb section: its hill
// climber mutated with the ga section's. Copying those into the hillclimb
// section makes the file read as version 2 with the same runs (a version-1
// run directory resumes bit for bit).
void UpgradeFromVersion1(YAML::Node& root, const std::string& source) {
  const YAML::Node& in = root;
  const YAML::Node ga = in["ga"];
  for (const char* key : {"mutation", "mutation_rate", "gaussian_sigma"}) {
    const YAML::Node hc = in["hillclimb"];
    if (hc && hc[key]) {
      throw InputError(io::yaml::At(source, hc[key]) + ": unknown field 'hillclimb." + key +
                       "' (new in version 2: give version: 2)");
    }
    if (ga && ga[key]) root["hillclimb"][key] = ga[key];
  }
}

// Version 2 had no engine: its runs are ODE's.
void UpgradeFromVersion2(YAML::Node& root, const std::string& source) {
  const YAML::Node& in = root;
  if (in["engine"]) {
    throw InputError(io::yaml::At(source, in["engine"]) +
                     ": unknown field 'engine' (new in version 3: give version: 3)");
  }
  root["engine"] = sim::ToString(sim::EngineKind::kOde);
}

// Version 5 and older had neither `symmetric` nor the firmware section:
// their runs drove every motor freely, with a set point every step (the
// section's defaults).
void UpgradeFromVersion5(YAML::Node& root, const std::string& source) {
  const YAML::Node& in = root;
  for (const char* key : {"symmetric", "firmware"}) {
    if (in[key]) {
      throw InputError(io::yaml::At(source, in[key]) + ": unknown field '" + key +
                       "' (new in version 6: give version: 6)");
    }
  }
  root["symmetric"] = kSymmetricNames(false);
  std::ostringstream out;
  io::yaml::Writer writer{out};
  EvolveConfig defaults;
  VisitFirmware(writer, defaults);
  root["firmware"] = YAML::Load(out.str())["firmware"];
}

// Sections new in a later version than the file's (pagmo2's algorithms, new
// in version 4): refused if the file gives one, else taken from the
// defaults, so that an older file's run is what it was.
void AddSectionsNewerThan(YAML::Node& root, int version, const std::string& source) {
  const YAML::Node& in = root;
  std::ostringstream out;
  io::yaml::Writer writer{out};
  EvolveConfig defaults;
  for (const AlgorithmEntry* a : Algorithms()) {
    if (a->since_version <= version) continue;
    out.str("");
    a->section.Visit(writer, defaults);
    const YAML::Node written = YAML::Load(out.str());
    for (const auto& kv : written) {
      const std::string key = kv.first.Scalar();
      for (const auto& given : in) {
        if (given.first.IsScalar() && given.first.Scalar() == key) {
          throw InputError(io::yaml::At(source, given.first) + ": unknown field '" + key +
                           "' (new in version " + std::to_string(a->since_version) +
                           ": give version: " + std::to_string(a->since_version) + ")");
        }
      }
      root[key] = kv.second;
    }
  }
}

}  // namespace

sim::EpisodeSettings EpisodeSettingsOf(const EvolveConfig& c) {
  sim::EpisodeSettings s;
  s.engine = c.engine;
  s.duration = c.duration;
  s.link = LinkOf(c.firmware);
  if (SecondObjectiveOf(c) == SecondObjective::kPower) s.record_stride = 1;
  return s;
}

control::ServoLink LinkOf(const FirmwareConfig& f) {
  control::ServoLink link;
  link.update_rate_hz = f.update_rate_hz;
  link.position_steps = f.position_steps;
  link.position_range_deg = f.position_range_deg;
  link.latency_s = f.latency_ms * 1e-3;
  return link;
}

SecondObjective SecondObjectiveOf(const EvolveConfig& c) {
  return c.algorithm == Algorithm::kNsga2 ? c.nsga2.objective : SecondObjective::kNone;
}

std::shared_ptr<const robust::Scenarios> ScenariosOf(const EvolveConfig& c,
                                                     const model::RobotSpec& robot,
                                                     const std::vector<robust::Condition>& drawn,
                                                     const std::string& source) {
  const sim::EpisodeSettings settings = EpisodeSettingsOf(c);
  std::vector<robust::Setup> setups;
  setups.reserve(drawn.size());
  for (const robust::Condition& d : drawn) {
    setups.push_back(robust::Apply(*c.conditions, d, robot, settings, source));
  }
  return std::make_shared<const robust::Scenarios>(std::move(setups));
}

TrainingSet TrainingSetOf(const EvolveConfig& c, const model::RobotSpec& robot, int generation,
                          const std::string& source) {
  TrainingSet t;
  t.drawn = robust::Draw(*c.conditions, robot, EpisodeSettingsOf(c),
                         static_cast<std::uint64_t>(c.seed), robust::TrainingStream(generation),
                         c.conditions->samples);
  t.scenarios = ScenariosOf(c, robot, t.drawn, source);
  return t;
}

void Validate(const EvolveConfig& c, const std::string& source) {
  // ranges of every section first (an unknown algorithm is refused here,
  // named '?'), then the rules of the algorithm that runs
  io::yaml::RangeChecker checker{source};
  VisitConfig(checker, c);
  const AlgorithmEntry* a = FindAlgorithm(c.algorithm);
  if (a == nullptr) {
    throw InputError(source + ": field 'algorithm': not allowed, allowed " +
                     kAlgorithmNames.List());
  }
  if (c.firmware.position_steps == 1) {
    throw InputError(source +
                     ": field 'firmware.position_steps': 1 is not allowed, allowed 0 "
                     "(continuous) or [2, 1048576]");
  }
  a->validate(c, source);
  if (c.symmetric && c.algorithm == Algorithm::kNsga2) {
    throw InputError(source +
                     ": field 'symmetric': not with algorithm nsga2 (pagmo's NSGA-II refuses the "
                     "zero-width bounds that hold the top motor idle)");
  }
  if (!sim::EngineBuilt(c.engine)) {
    throw InputError(source + ": field 'engine': '" + sim::ToString(c.engine) +
                     "' is not in this build: " + sim::EngineHint(c.engine));
  }
}

void CheckWithRobot(const EvolveConfig& c, const model::RobotSpec& robot,
                    const std::string& source) {
  model::CheckEpisodeSteps(c.duration, robot.simulation.dt, source + ": field 'duration'");
  if (c.conditions) robust::CheckAgainst(*c.conditions, robot, source, c.duration);
  const model::GenomeSpec& g = robot.genome;
  if (c.symmetric && !(g.offset_min <= 0 && g.offset_max >= 0 && g.amplitude_min <= 0)) {
    throw InputError(source +
                     ": field 'symmetric': the top motor idle needs genome.offset_min <= 0 <= "
                     "genome.offset_max and genome.amplitude_min <= 0 in the robot");
  }
}

EvolveConfig ParseEvolveConfig(const std::string& text, const std::string& source) {
  YAML::Node root = io::yaml::LoadMap(text, source);
  // the version the file says if this program reads it, else the current one
  // (whose check then names what the file says)
  const YAML::Node& in = root;
  const YAML::Node v = in["version"];
  const int version = v && v.IsScalar() &&
                              (v.Scalar() == "1" || v.Scalar() == "2" || v.Scalar() == "3" ||
                               v.Scalar() == "4" || v.Scalar() == "5")
                          ? std::stoi(v.Scalar())
                          : kEvolveFormatVersion;
  io::yaml::CheckKeys<EvolveConfig>(root, source, kEvolveFormat, version,
                                    {"extends", "conditions"}, Visit);
  if (version == 1) UpgradeFromVersion1(root, source);
  if (version <= 2) UpgradeFromVersion2(root, source);
  if (version <= 5) UpgradeFromVersion5(root, source);
  AddSectionsNewerThan(root, version, source);
  EvolveConfig c;
  const YAML::Node extends = in["extends"];
  if (extends && !(extends.IsScalar() && extends.Scalar() == "default")) {
    throw InputError(source + ": field 'extends': only 'default' is known");
  }
  io::yaml::Reader reader{in, source, !extends,
                          "; give it, or start the file with 'extends: default'"};
  VisitConfig(reader, c);
  if (const YAML::Node cond = in["conditions"]) {
    if (version < 3) {
      throw InputError(io::yaml::At(source, cond) +
                       ": unknown field 'conditions' (version 3 has it: give version: 3)");
    }
    c.conditions = robust::ParseConditions(cond, source, "conditions");
  }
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
  if (c.conditions) {
    out << "\n# randomised conditions: K episodes per evaluation, fitness their aggregate\n"
        << "conditions:\n"
        << robust::ToYaml(*c.conditions, "  ");
  }
  return out.str();
}

Algorithm ParseAlgorithm(const std::string& name, const std::string& where) {
  if (const auto a = kAlgorithmNames.Parse(name)) return *a;
  throw InputError(where + ": '" + name + "' is not allowed, allowed " + kAlgorithmNames.List());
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
        case 's':
          unit = 1;
          break;
        case 'm':
          unit = 60;
          break;
        case 'h':
          unit = 3600;
          break;
        case 'd':
          unit = 86400;
          break;
        default:
          throw bad();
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
