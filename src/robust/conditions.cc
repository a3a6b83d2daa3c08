#include "tetrabot/robust/conditions.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "../io/yaml_fields.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
#include "tetrabot/io/hash.h"
#include "tetrabot/io/number.h"
#include "tetrabot/optimise/rng.h"

namespace tetrabot::robust {
namespace {

using io::InputError;
using io::yaml::At;

bool IsEpisodeParameter(const std::string& p) {
  return p == kEngineParameter || p == kStartYawParameter || p == kLatencyParameter;
}

std::string AllowedParameters() {
  std::string out = std::string(kEngineParameter) + ", " + kStartYawParameter + ", " +
                    kLatencyParameter;
  for (const std::string& p : model::NumberFieldPaths()) out += ", " + p;
  return out;
}

double Number(const YAML::Node& n, const std::string& source, const std::string& field) {
  if (!n.IsScalar()) throw InputError(At(source, n) + ": field '" + field + "': expected a number");
  try {
    const double x = n.as<double>();
    if (!std::isfinite(x)) throw YAML::Exception(YAML::Mark(), "not finite");
    return x;
  } catch (const YAML::Exception&) {
    throw InputError(At(source, n) + ": field '" + field + "': expected a number, got '" +
                     n.Scalar() + "'");
  }
}

long long Integer(const YAML::Node& n, const std::string& source, const std::string& field,
                  long long lo, long long hi) {
  const double x = Number(n, source, field);
  if (x != std::floor(x) || x < double(lo) || x > double(hi)) {
    throw InputError(At(source, n) + ": field '" + field + "': " + n.Scalar() +
                     " is out of range, allowed an integer in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  }
  return static_cast<long long>(x);
}

Varied ParseVaried(const std::string& parameter, const YAML::Node& n, const std::string& source,
                   const std::string& field) {
  Varied v;
  v.parameter = parameter;
  if (!IsEpisodeParameter(parameter)) {
    model::RobotSpec probe;
    if (!model::FindNumberField(probe, parameter)) {
      throw InputError(At(source, n) + ": field '" + field + "': unknown parameter, allowed " +
                       AllowedParameters());
    }
  }
  if (!n.IsMap() || n.size() != 1) {
    throw InputError(At(source, n) + ": field '" + field +
                     "': expected one distribution, allowed {share: s}, {uniform: [lo, hi]}, "
                     "{log_uniform: [lo, hi]}, {list: [...]}");
  }
  const auto kv = *n.begin();
  const std::string kind = kv.first.Scalar();
  const auto d = kDistributionNames.Parse(kind);
  const std::string sub = field + "." + kind;
  if (!d) {
    throw InputError(At(source, kv.first) + ": field '" + sub + "': unknown distribution, allowed " +
                     kDistributionNames.List());
  }
  v.distribution = *d;
  const YAML::Node& x = kv.second;
  const bool engine = parameter == kEngineParameter;
  if (engine != (*d == Distribution::kList)) {
    throw InputError(At(source, x) + ": field '" + sub + "': " +
                     (engine ? "the engine is drawn from a list, allowed {list: [ode, ...]}"
                             : "a list is for the engine; allowed share, uniform, log_uniform"));
  }
  switch (*d) {
    case Distribution::kShare: {
      const double s = Number(x, source, sub);
      if (!(s > 0 && s < 1)) {
        throw InputError(At(source, x) + ": field '" + sub + "': " + io::Shortest(s) +
                         " is out of range, allowed (0, 1): the nominal value times 1 +- share");
      }
      v.values = {s};
      break;
    }
    case Distribution::kUniform:
    case Distribution::kLogUniform: {
      if (!x.IsSequence() || x.size() != 2) {
        throw InputError(At(source, x) + ": field '" + sub + "': expected [lo, hi]");
      }
      const double lo = Number(x[0], source, sub), hi = Number(x[1], source, sub);
      if (!(lo < hi)) {
        throw InputError(At(source, x) + ": field '" + sub + "': the range [" + io::Shortest(lo) +
                         ", " + io::Shortest(hi) + "] is empty, allowed lo < hi");
      }
      if (*d == Distribution::kLogUniform && !(lo > 0)) {
        throw InputError(At(source, x) + ": field '" + sub + "': " + io::Shortest(lo) +
                         " is out of range, allowed lo > 0 for a log-uniform range");
      }
      v.values = {lo, hi};
      break;
    }
    case Distribution::kList: {
      if (!x.IsSequence() || x.size() == 0) {
        throw InputError(At(source, x) + ": field '" + sub + "': expected a non-empty list");
      }
      for (const YAML::Node& e : x) {
        const std::string name = e.IsScalar() ? e.Scalar() : "";
        const auto k = sim::kEngineNames.Parse(name);
        if (!k) {
          throw InputError(At(source, e) + ": field '" + sub + "': '" + name +
                           "' is not allowed, allowed " + sim::kEngineNames.List());
        }
        v.values.push_back(static_cast<double>(*k));
      }
      break;
    }
  }
  return v;
}

// SplitMix64's finaliser: a well-mixed 64-bit function of x.
std::uint64_t Mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// The values a parameter can take at its ends (a list: each).
std::vector<double> Extremes(const Varied& v, double nominal) {
  switch (v.distribution) {
    case Distribution::kShare:
      return {nominal * (1 - v.values[0]), nominal * (1 + v.values[0])};
    case Distribution::kList:
      return v.values;
    default:
      return {v.values[0], v.values[1]};
  }
}

void Set(const Varied& v, double value, model::RobotSpec& robot, sim::EpisodeSettings& settings,
         double& latency) {
  if (v.parameter == kEngineParameter) {
    settings.engine = static_cast<sim::EngineKind>(static_cast<int>(value));
  } else if (v.parameter == kStartYawParameter) {
    settings.start_yaw = value;
  } else if (v.parameter == kLatencyParameter) {
    latency = value;
  } else {
    *model::FindNumberField(robot, v.parameter)->value = value;
  }
}

}  // namespace

double NominalValue(const Varied& v, const model::RobotSpec& robot,
                    const sim::EpisodeSettings& settings) {
  if (v.parameter == kStartYawParameter) return settings.start_yaw;
  if (v.parameter == kLatencyParameter) return 0.0;
  if (v.parameter == kEngineParameter) return static_cast<double>(settings.engine);
  model::RobotSpec copy = robot;
  return *model::FindNumberField(copy, v.parameter)->value;
}

ConditionsSpec ParseConditions(const YAML::Node& node, const std::string& source,
                               const std::string& where) {
  if (!node.IsMap()) throw InputError(At(source, node) + ": field '" + where + "': expected a map");
  ConditionsSpec c;
  bool has_samples = false;
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    const std::string field = where + "." + key;
    const YAML::Node& x = kv.second;
    if (key == "samples") {
      c.samples = static_cast<int>(Integer(x, source, field, 1, 100000));
      has_samples = true;
    } else if (key == "aggregate") {
      const auto a = kAggregateNames.Parse(x.IsScalar() ? x.Scalar() : "");
      if (!a) {
        throw InputError(At(source, x) + ": field '" + field + "': not allowed, allowed " +
                         kAggregateNames.List());
      }
      c.aggregate = *a;
    } else if (key == "quantile") {
      c.quantile = Number(x, source, field);
      if (!(c.quantile > 0 && c.quantile <= 1)) {
        throw InputError(At(source, x) + ": field '" + field + "': " + io::Shortest(c.quantile) +
                         " is out of range, allowed (0, 1]");
      }
    } else if (key == "held_out_seed") {
      c.held_out_seed = Integer(x, source, field, 0, 9000000000000000000ll);
    } else if (key == "held_out_samples") {
      c.held_out_samples = static_cast<int>(Integer(x, source, field, 1, 1000000));
    } else if (key == "vary") {
      if (!x.IsMap()) throw InputError(At(source, x) + ": field '" + field + "': expected a map");
      for (const auto& p : x) {
        const std::string name = p.first.Scalar();
        c.vary.push_back(ParseVaried(name, p.second, source, field + "." + name));
      }
    } else {
      throw InputError(At(source, kv.first) + ": unknown field '" + field +
                       "', allowed samples, aggregate, quantile, held_out_seed, "
                       "held_out_samples, vary");
    }
  }
  if (!has_samples) {
    throw InputError(At(source, node) + ": field '" + where + ".samples' is missing (K >= 1)");
  }
  return c;
}

ConditionsSpec ParseConditionsText(const std::string& text, const std::string& source,
                                   const std::string& where) {
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(source + ": field '" + where + "': malformed YAML: " + e.msg);
  }
  return ParseConditions(node, source, where);
}

ConditionsSpec ReadConditionsFile(const std::string& path) {
  return ParseConditionsFile(io::ReadTextFile(path), path);
}

ConditionsSpec ParseConditionsFile(const std::string& text, const std::string& path) {
  const YAML::Node root = io::yaml::LoadMap(text, path);
  const YAML::Node f = root["format"];
  const std::string format = f && f.IsScalar() ? f.Scalar() : "";
  if (format != kConditionsFormat) {
    throw InputError(path + ": field 'format': expected '" + kConditionsFormat + "', got '" +
                     format + "'");
  }
  const YAML::Node v = root["version"];
  const std::string version = v && v.IsScalar() ? v.Scalar() : "";
  if (version != std::to_string(kConditionsVersion)) {
    throw InputError(path + ": field 'version': this program reads version " +
                     std::to_string(kConditionsVersion) + ", got '" + version + "'");
  }
  for (const auto& kv : root) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "";
    if (key != "format" && key != "version" && key != "conditions") {
      throw InputError(At(path, kv.first) + ": unknown field '" + key +
                       "', allowed format, version, conditions");
    }
  }
  if (!root["conditions"]) throw InputError(path + ": field 'conditions': missing");
  return ParseConditions(root["conditions"], path, "conditions");
}

namespace {

// Why varying `path` would change no episode of `robot`, or "" when it would.
std::string Inert(const std::string& path, const model::RobotSpec& robot) {
  if (path.rfind("genome.", 0) == 0) return "the genome's bounds are the search space, not the robot";
  if (path.rfind("health.", 0) == 0) return "the health bounds judge an episode, they are no physics";
  const bool dc = robot.actuator.servo == model::ServoKind::kDc;
  if (path.rfind("power.", 0) == 0 &&
      !(dc && (path == "power.supply_voltage" || path == "power.gear_ratio"))) {
    return dc ? "only power.supply_voltage and power.gear_ratio reach the dc servo"
              : "the power section only estimates power after an episode of the ideal servo";
  }
  const bool dc_field = path == "actuator.rated_voltage" || path == "actuator.stall_torque" ||
                        path == "actuator.stall_current" || path == "actuator.no_load_speed" ||
                        path == "actuator.compliance_slope" || path == "actuator.velocity_gain" ||
                        path == "actuator.rotor_inertia";
  const bool ideal_field = path == "actuator.max_speed" || path == "actuator.max_acceleration";
  if (dc && ideal_field) return "the robot's servo is dc: it has no speed or acceleration bound";
  if (!dc && dc_field) return "the robot's servo is ideal: it has no motor constants";
  return "";
}

}  // namespace

void CheckAgainst(const ConditionsSpec& c, const model::RobotSpec& robot,
                  const std::string& source, double duration) {
  const sim::EpisodeSettings nominal;
  // the varied spec fields' ranges: every corner of their box must be a
  // valid robot (the spec's rules are linear in its fields, so then every
  // draw inside is)
  struct Box {
    const Varied* v;
    double lo, hi;
  };
  std::vector<Box> box;
  for (const Varied& v : c.vary) {
    const std::string field = "conditions.vary." + v.parameter;
    if (v.distribution == Distribution::kShare && NominalValue(v, robot, nominal) == 0.0) {
      throw InputError(source + ": field '" + field + ".share': the nominal value is 0, so a " +
                       "share varies nothing; allowed {uniform: [lo, hi]}");
    }
    if (v.parameter == kEngineParameter) {
      for (const double e : v.values) {
        const auto kind = static_cast<sim::EngineKind>(static_cast<int>(e));
        if (!sim::EngineBuilt(kind)) {
          throw InputError(source + ": field '" + field + "': '" + sim::ToString(kind) +
                           "' is not in this build: " + sim::EngineHint(kind));
        }
      }
      continue;
    }
    if (v.parameter == kLatencyParameter) {
      for (const double x : Extremes(v, 0.0)) {
        if (!(x >= 0 && x <= 1)) {
          throw InputError(source + ": field '" + field + "': a latency of " + io::Shortest(x) +
                           " s is out of range, allowed [0, 1] s");
        }
      }
      continue;
    }
    if (v.parameter == kStartYawParameter) continue;  // any angle
    if (const std::string why = Inert(v.parameter, robot); !why.empty()) {
      throw InputError(source + ": field '" + field + "': varies nothing (" + why + ")");
    }
    const std::vector<double> ends = Extremes(v, NominalValue(v, robot, nominal));
    box.push_back({&v, std::min(ends[0], ends[1]), std::max(ends[0], ends[1])});
    // each end alone first: the message names one field
    for (const double x : ends) {
      model::RobotSpec drawn = robot;
      *model::FindNumberField(drawn, v.parameter)->value = x;
      try {
        model::Validate(drawn, "drawn robot");
        if (duration > 0.0 && v.parameter == "simulation.dt") {
          model::CheckEpisodeSteps(duration, x, "the episode");
        }
      } catch (const InputError& e) {
        throw InputError(source + ": field '" + field + "': its value " + io::Shortest(x) +
                         " makes an invalid robot (" + e.what() + ")");
      }
    }
  }
  // then every corner (up to 2^16 of them; beyond 16 fields, the ends alone)
  if (box.size() < 2 || box.size() > 16) return;
  for (std::uint32_t corner = 0; corner < (1u << box.size()); ++corner) {
    model::RobotSpec drawn = robot;
    std::string where;
    for (size_t j = 0; j < box.size(); ++j) {
      const double x = (corner >> j) & 1u ? box[j].hi : box[j].lo;
      *model::FindNumberField(drawn, box[j].v->parameter)->value = x;
      where += (where.empty() ? "" : ", ") + box[j].v->parameter + " " + io::Shortest(x);
    }
    try {
      model::Validate(drawn, "drawn robot");
    } catch (const InputError& e) {
      throw InputError(source + ": field 'conditions.vary': together the ranges reach an invalid "
                       "robot (" + where + ": " + e.what() + ")");
    }
  }
}

std::string ToYaml(const ConditionsSpec& c, const std::string& indent) {
  std::ostringstream out;
  out << indent << "samples: " << c.samples << "  # K episodes per evaluation\n"
      << indent << "aggregate: " << kAggregateNames(c.aggregate) << "  # "
      << kAggregateNames.List() << "\n"
      << indent << "quantile: " << io::Shortest(c.quantile) << "  # with aggregate quantile\n"
      << indent << "held_out_seed: " << c.held_out_seed << "\n"
      << indent << "held_out_samples: " << c.held_out_samples << "\n";
  if (c.vary.empty()) {
    out << indent << "vary: {}\n";
    return out.str();
  }
  out << indent << "vary:\n";
  for (const Varied& v : c.vary) {
    out << indent << "  " << v.parameter << ": {" << kDistributionNames(v.distribution) << ": ";
    if (v.distribution == Distribution::kShare) {
      out << io::Shortest(v.values[0]);
    } else {
      out << "[";
      for (size_t i = 0; i < v.values.size(); ++i) {
        out << (i ? ", " : "")
            << (v.distribution == Distribution::kList
                    ? std::string(sim::ToString(static_cast<sim::EngineKind>(int(v.values[i]))))
                    : io::Shortest(v.values[i]));
      }
      out << "]";
    }
    out << "}\n";
  }
  return out.str();
}

std::uint64_t TrainingStream(int generation) {
  return 0x545241494eull + static_cast<std::uint64_t>(generation);  // "TRAIN" + g
}

std::vector<Condition> Draw(const ConditionsSpec& c, const model::RobotSpec& robot,
                            const sim::EpisodeSettings& settings, std::uint64_t seed,
                            std::uint64_t stream, int count) {
  std::vector<double> nominal;
  for (const Varied& v : c.vary) nominal.push_back(NominalValue(v, robot, settings));
  std::vector<Condition> out(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) {
    optimise::Rng rng(Mix(Mix(seed) ^ Mix(stream + 0x1234567ull) ^ static_cast<std::uint64_t>(i)));
    Condition& cond = out[static_cast<size_t>(i)];
    for (size_t j = 0; j < c.vary.size(); ++j) {
      const Varied& v = c.vary[j];
      double x = 0;
      switch (v.distribution) {
        case Distribution::kShare:
          x = nominal[j] * (1 + v.values[0] * rng.Uniform(-1, 1));
          break;
        case Distribution::kUniform:
          x = rng.Uniform(v.values[0], v.values[1]);
          break;
        case Distribution::kLogUniform:
          x = std::exp(rng.Uniform(std::log(v.values[0]), std::log(v.values[1])));
          x = std::clamp(x, v.values[0], v.values[1]);
          break;
        case Distribution::kList:
          x = v.values[rng.Below(v.values.size())];
          break;
      }
      cond.values.push_back(x);
    }
  }
  return out;
}

std::vector<Condition> HeldOut(const ConditionsSpec& c, const model::RobotSpec& robot,
                               const sim::EpisodeSettings& settings) {
  return Draw(c, robot, settings, static_cast<std::uint64_t>(c.held_out_seed), kHeldOutStream,
              c.held_out_samples);
}

std::uint64_t SetId(std::span<const Condition> conditions) {
  io::Fnv1a64 h;  // over the values' bits
  h.Add64(conditions.size());
  for (const Condition& c : conditions) {
    h.Add64(c.values.size());
    for (const double v : c.values) {
      std::uint64_t bits;
      std::memcpy(&bits, &v, sizeof bits);
      h.Add64(bits);
    }
  }
  return h.value() == 0 ? 1 : h.value();
}

Setup Apply(const ConditionsSpec& c, const Condition& condition, const model::RobotSpec& robot,
            const sim::EpisodeSettings& settings, const std::string& source) {
  Setup s{robot, settings, 0.0};
  for (size_t j = 0; j < c.vary.size(); ++j) {
    Set(c.vary[j], condition.values[j], s.robot, s.settings, s.latency);
  }
  model::Validate(s.robot, source);
  return s;
}

control::Controller Delayed(const control::Controller& c, double latency) {
  if (latency == 0.0) return c;
  control::Controller d = c;
  for (size_t k = 0; k + control::kParamsPerTerm <= d.genome.size(); k += control::kParamsPerTerm) {
    d.genome[k + control::kPhase] -= d.genome[k + control::kFrequency] * latency;
  }
  return d;
}

// ---------------------------------------------------------------- scenarios

struct Scenarios::Entry {
  Entry(std::shared_ptr<const model::Model> m, const sim::EpisodeSettings& s, double l)
      : model(std::move(m)), start(*model, s), latency(l) {}
  std::shared_ptr<const model::Model> model;
  sim::Start start;
  double latency;
};

Scenarios::Scenarios(std::vector<Setup> setups) {
  for (Setup& s : setups) {
    auto model = std::make_shared<const model::Model>(model::Compile(s.robot, "drawn robot"));
    entries_.push_back(std::make_unique<Entry>(std::move(model), s.settings, s.latency));
  }
}

Scenarios::Scenarios(std::shared_ptr<const model::Model> model,
                     const sim::EpisodeSettings& settings) {
  entries_.push_back(std::make_unique<Entry>(std::move(model), settings, 0.0));
}

Scenarios::~Scenarios() = default;

int Scenarios::lanes(int i) const { return entries_.at(static_cast<size_t>(i))->start.lanes(); }
const sim::Start& Scenarios::start(int i) const { return entries_.at(static_cast<size_t>(i))->start; }
double Scenarios::latency(int i) const { return entries_.at(static_cast<size_t>(i))->latency; }

std::vector<sim::EpisodeResult> Scenarios::Run(
    int i, const std::vector<control::Controller>& controllers) const {
  const Entry& e = *entries_.at(static_cast<size_t>(i));
  if (e.latency == 0.0) {
    if (controllers.size() == 1) return {sim::RunEpisode(e.start, controllers[0])};
    return sim::RunEpisodes(e.start, controllers);
  }
  std::vector<control::Controller> late;
  late.reserve(controllers.size());
  for (const control::Controller& c : controllers) late.push_back(Delayed(c, e.latency));
  if (late.size() == 1) return {sim::RunEpisode(e.start, late[0])};
  return sim::RunEpisodes(e.start, late);
}

double AggregateOf(const ConditionsSpec& c, std::vector<double> distances) {
  const size_t k = distances.size();
  switch (c.aggregate) {
    case Aggregate::kMean: {
      double sum = 0;
      for (const double d : distances) sum += d;
      return sum / static_cast<double>(k);
    }
    case Aggregate::kWorst:
      return *std::min_element(distances.begin(), distances.end());
    case Aggregate::kQuantile: {
      std::sort(distances.begin(), distances.end());
      const double rank = std::ceil(c.quantile * static_cast<double>(k));
      const size_t i = static_cast<size_t>(std::max(1.0, rank)) - 1;
      return distances[std::min(i, k - 1)];
    }
  }
  return 0;
}

}  // namespace tetrabot::robust
