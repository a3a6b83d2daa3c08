// Randomised conditions: the worlds a gait is scored in besides the nominal
// one. A `conditions` section (in an evolve config or an experiment file)
// names parameters to vary and a distribution for each; K conditions drawn
// from it score every genome of a generation (common random numbers: the same
// K for all of them, drawn from the run's seed and the generation), and a
// held-out set drawn from another seed measures the final gaits.
//
//   conditions:
//     samples: 16               # K episodes per evaluation
//     aggregate: quantile       # mean | quantile | worst
//     quantile: 0.25            # with quantile: (0, 1]
//     held_out_seed: 2011       # the held-out set's seed
//     held_out_samples: 100     # conditions in the held-out set
//     vary:                     # parameter: distribution
//       contact.mu: {share: 0.5}                # nominal x (1 +- 0.5), uniform
//       contact.stiffness: {log_uniform: [1000, 8000]}
//       engine: {list: [native, ode]}
//       start_yaw: {uniform: [-3.1416, 3.1416]}  # rad
//       latency: {uniform: [0, 0.02]}           # s
//
// A parameter is any real-valued robot spec field ("spring.stiffness",
// "frame.mass", "actuator.max_speed", ...; `tetrabot robot default` lists
// them), or one of the episode's: `engine` (a list of engine names),
// `start_yaw` (rad, the settled robot turned about the vertical at t = 0) and
// `latency` (s, every set point late by that much: the open-loop
// controller's phases shifted by -C * latency).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "tetrabot/common/names.h"
#include "tetrabot/control/controller.h"
#include "tetrabot/model/model.h"
#include "tetrabot/model/spec.h"
#include "tetrabot/sim/episode.h"

namespace YAML {
class Node;
}

namespace tetrabot::robust {

// How a parameter is drawn.
enum class Distribution {
  kShare,       // {share: s}: the nominal value times 1 + s * U(-1, 1)
  kUniform,     // {uniform: [lo, hi]}: U(lo, hi)
  kLogUniform,  // {log_uniform: [lo, hi]}: exp(U(ln lo, ln hi)), 0 < lo
  kList,        // {list: [a, b, ...]}: one of them, each equally likely
};
inline constexpr NameTable<Distribution, 4> kDistributionNames{
    {"share", "uniform", "log_uniform", "list"}};

// How the K episodes of one genome make its fitness.
enum class Aggregate {
  kMean,      // the mean distance
  kQuantile,  // the `quantile`-th of the K distances (nearest rank, from below)
  kWorst,     // the shortest distance
};
inline constexpr NameTable<Aggregate, 3> kAggregateNames{{"mean", "quantile", "worst"}};

// The episode's own parameters (the rest are robot spec fields).
inline constexpr const char* kEngineParameter = "engine";
inline constexpr const char* kStartYawParameter = "start_yaw";
inline constexpr const char* kLatencyParameter = "latency";

struct Varied {
  std::string parameter;  // a spec field path, or engine, start_yaw, latency
  Distribution distribution = Distribution::kShare;
  // share: {s}; uniform, log_uniform: {lo, hi}; list: the values (for the
  // engine, sim::EngineKind numbers)
  std::vector<double> values;
};

struct ConditionsSpec {
  int samples = 1;  // K
  Aggregate aggregate = Aggregate::kMean;
  double quantile = 0.25;            // with kQuantile
  long long held_out_seed = 2011;    // the held-out set's seed
  int held_out_samples = 100;        // conditions in the held-out set
  std::vector<Varied> vary;          // in the file's order
  // nothing varied and one sample: the nominal episode alone
  bool Nominal() const { return vary.empty() && samples == 1; }
};

// The parameter's value on the nominal robot and settings (latency: 0; the
// engine: its number).
double NominalValue(const Varied& v, const model::RobotSpec& robot,
                    const sim::EpisodeSettings& settings);

// Reads a `conditions` map. `where` names it in messages ("evolve.yaml:
// field 'conditions'"); throws io::InputError naming the file, the line and
// the field for an unknown key or parameter, an empty or reversed range,
// K < 1, a quantile outside (0, 1], an unknown engine, and anything not of
// the documented shape.
ConditionsSpec ParseConditions(const YAML::Node& node, const std::string& source,
                               const std::string& where);
// A conditions section from YAML text (ToYaml's, or a file's): `source`
// and `where` as for ParseConditions; malformed YAML is refused naming
// `source`.
ConditionsSpec ParseConditionsText(const std::string& text, const std::string& source,
                                   const std::string& where);

// A conditions file (`tetrabot robustness --conditions`):
//   format: tetrabot-conditions
//   version: 1
//   conditions: {samples: ..., vary: {...}}   # as the section above
// Throws io::InputError naming the file and the field for another format or
// version, an unknown or repeated key, a missing `conditions`, and whatever
// ParseConditions refuses.
inline constexpr const char* kConditionsFormat = "tetrabot-conditions";
inline constexpr int kConditionsVersion = 1;
ConditionsSpec ReadConditionsFile(const std::string& path);
// ReadConditionsFile of a conditions file's text; `source` names it in messages.
ConditionsSpec ParseConditionsFile(const std::string& text, const std::string& source);

// Checks a spec against `robot`: every parameter's extremes (each alone on
// the nominal robot) must make a valid robot spec, and every engine must be
// built; with a `duration` (s, > 0), an episode at either end of a varied
// simulation.dt must take 1 to model::kMaxEpisodeSteps steps. Throws
// io::InputError "SOURCE: field 'conditions.vary.X': ...".
void CheckAgainst(const ConditionsSpec& c, const model::RobotSpec& robot,
                  const std::string& source, double duration = 0.0);
// YAML of the section (without the key `conditions:`), each line indented by
// `indent`; ParseConditions reads it back exactly.
std::string ToYaml(const ConditionsSpec& c, const std::string& indent);

// One drawn condition: a value per varied parameter, in the spec's order
// (absolute values: for share, the nominal value already multiplied).
struct Condition {
  std::vector<double> values;
};

// The stream of the training conditions of generation g, and of the
// held-out set: independent streams of one generator family.
std::uint64_t TrainingStream(int generation);
inline constexpr std::uint64_t kHeldOutStream = 0x48454c444f5554ull;  // "HELDOUT"

// `count` conditions of stream `stream` from `seed`, for the nominal robot
// and settings (a share multiplies their value). Condition i depends only on
// (seed, stream, i): the first k of a larger draw are the same k.
std::vector<Condition> Draw(const ConditionsSpec& c, const model::RobotSpec& robot,
                            const sim::EpisodeSettings& settings, std::uint64_t seed,
                            std::uint64_t stream, int count);
// The held-out set: held_out_samples conditions from held_out_seed.
std::vector<Condition> HeldOut(const ConditionsSpec& c, const model::RobotSpec& robot,
                               const sim::EpisodeSettings& settings);
// An identity of a set of conditions (a hash of their values), never 0:
// what the fitness cache keys on besides genome and engine (0 is the nominal
// episode's).
std::uint64_t SetId(std::span<const Condition> conditions);

// What a condition means for one episode.
struct Setup {
  model::RobotSpec robot;
  sim::EpisodeSettings settings;
  double latency = 0.0;  // s
};
// The condition applied to the nominal robot and settings. Throws
// io::InputError naming `source` when the drawn robot is not a valid spec
// (a combination of values CheckAgainst's extremes did not cover).
Setup Apply(const ConditionsSpec& c, const Condition& condition, const model::RobotSpec& robot,
            const sim::EpisodeSettings& settings, const std::string& source);

// The controller as a robot with `latency` s of set-point delay runs it:
// every term's phase D shifted by -C * latency (an open-loop controller's
// delay is a phase shift of each sine).
control::Controller Delayed(const control::Controller& c, double latency);

// The worlds of a set of setups: one compiled robot and one settled start
// per setup, made once and shared read-only by every thread.
class Scenarios {
 public:
  // Compiles and settles each setup (throws what model::Compile and
  // sim::Start throw).
  explicit Scenarios(std::vector<Setup> setups);
  // The nominal scenario alone: `model` settled for `settings`.
  Scenarios(std::shared_ptr<const model::Model> model, const sim::EpisodeSettings& settings);
  ~Scenarios();
  int size() const { return static_cast<int>(entries_.size()); }
  // episodes scenario i runs side by side (SIMD lanes of its engine)
  int lanes(int i) const;
  const sim::Start& start(int i) const;
  double latency(int i) const;
  // The episodes of `controllers` in scenario i (the latency applied),
  // results[j] for controllers[j], bit-identical one by one or batched.
  std::vector<sim::EpisodeResult> Run(int i,
                                      const std::vector<control::Controller>& controllers) const;

 private:
  struct Entry;
  std::vector<std::unique_ptr<Entry>> entries_;
};

// The aggregate of one genome's K distances (m; the caller puts an
// unhealthy episode's score in its place): the mean (their sum / K in index
// order, deterministic), the quantile (nearest rank: the ceil(q K)-th
// smallest) or the smallest. K = 1 gives the distance itself, bit for bit.
double AggregateOf(const ConditionsSpec& c, std::vector<double> distances);

}  // namespace tetrabot::robust
