// The physics engines side by side: how far the results this project reports
// depend on the engine. For each engine: the static sag of the sphere and its
// frame-fixed vertical vibration (against the compiled model's statics and
// linearisation); given controllers' gaits; and the distances of random
// genomes within the paper's gene bounds, compared between each pair of
// engines by rank correlation and by the size of their differences.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "tetrabot/common/statistics.h"
#include "tetrabot/control/controller.h"
#include "tetrabot/model/model.h"
#include "tetrabot/model/paper.h"
#include "tetrabot/sim/engine.h"

namespace tetrabot::analysis {

// ---------------------------------------------------------------- statistics

// AverageRanks and Spearman, in common/statistics.h since the run loop's
// verify step (optimise/) needs them too, are named here as before.
using tetrabot::AverageRanks;
using tetrabot::Spearman;

// The p-th quantile (p in [0, 1]) of `x` by linear interpolation between the
// order statistics at (n - 1) p (numpy's and R's default, type 7); NaN for an
// empty `x`. Throws std::invalid_argument for p outside [0, 1] or a
// non-finite element.
double Percentile(std::vector<double> x, double p);

// An angle (deg) folded into (-180, 180]. Throws nothing (NaN stays NaN).
double FoldDegrees(double deg);

// ---------------------------------------------------------------- the comparison

struct EnginesOptions {
  // the engines compared, in this order; empty: every built engine in the
  // order of sim::kEngineNames. The same engine twice is allowed (a
  // degenerate pair that agrees with itself exactly).
  std::vector<sim::EngineKind> engines;
  int random = 500;                            // 1, random genomes; 0 skips that part
  std::uint64_t seed = 1;                      // of the random genomes
  int sines_per_motor = 2;                     // of the random genomes (the paper's)
  double duration = paper::kEpisodeDurationS;  // s, of every gait episode (the paper's 7.5)
  int threads = 0;                             // 0: one per core; results do not depend on it
};

// The bounds a front end may set.
inline constexpr int kMaxEnginesRandom = 100000;
inline constexpr double kMaxEnginesDuration = 600.0;  // s
inline constexpr int kMaxEnginesSines = 64;

// Throws io::InputError naming the CLI's option and the allowed range
// ("--random: -1 is out of range, allowed [0, 100000]") unless 0 <= random <=
// kMaxEnginesRandom, 0 < duration <= kMaxEnginesDuration, 1 <=
// sines_per_motor <= kMaxEnginesSines, threads >= 0 and every engine (named
// by --engines) is built. Call it before anything is simulated.
void CheckEnginesOptions(const EnginesOptions& options);

// Every engine this build has, in the order of sim::kEngineNames.
std::vector<sim::EngineKind> BuiltEngines();

// Spring damping (N*s/m) the static sag is measured with: heavy, so that the
// sphere comes to rest within the episode.
inline constexpr double kSagDamping = 15.0;
inline constexpr double kSagDuration = 8.0;  // s

// One engine's statics and vibration, with the frame held fixed.
struct EngineStatics {
  sim::EngineKind engine = sim::EngineKind::kOde;
  // the sphere started at the frame's centroid, springs damped by
  // kSagDamping, gravity on, for kSagDuration: frame z - sphere z at the end
  bool sag_healthy = true;
  std::string sag_reason;                 // why the episode stopped, if unhealthy
  double sag_m = 0;                       // m, measured; NaN when unhealthy
  double model_sag_m = 0;                 // m, model.equilibrium.sag (the static solution)
  double sag_difference_m = 0;            // m, sag_m - model_sag_m
  double sag_residual_speed_m_per_s = 0;  // m/s, the sphere's speed at the end (0: at rest)
  // AnalyzeModes' first measured mode: the sphere's vertical free vibration
  double vertical_hz = 0;     // Hz, measured in this engine; NaN when unhealthy
  double linearised_hz = 0;   // Hz, the linearised frame-fixed vertical sphere translation
                              // (the mode nearest to vertical_hz if none is along z alone)
  std::string vertical_note;  // AnalyzeModes' excitation text (the reason when unhealthy)
};

// One controller's episode in one engine.
struct EngineGait {
  bool healthy = true;
  std::string reason;            // why the episode stopped, if unhealthy
  double distance_m = 0;         // m
  double heading_deg = 0;        // deg, from +x
  double airborne_fraction = 0;  // 1
  double max_hop_m = 0;          // m
};

// One controller between engines a and b of a pair (NaN where either episode
// is unhealthy; a ratio over 0 is inf or NaN).
struct GaitPair {
  double distance_ratio = 0;          // 1, distance_b / distance_a
  double hop_ratio = 0;               // 1, max_hop_b / max_hop_a
  double heading_difference_deg = 0;  // deg, heading_b - heading_a folded into (-180, 180]
};

// A controller to compare.
struct EnginesInput {
  std::string label;               // how outputs name it (the CLI: the argument)
  control::Controller controller;  // run from the settled rest
};

struct ControllerAcrossEngines {
  std::string label;
  int sines_per_motor = 0;
  std::vector<EngineGait> gaits;  // per engine, in EnginesResult::engines' order
  std::vector<GaitPair> pairs;    // per pair, in EnginesResult::pairs' order
};

// The random genomes between engines a and b of a pair.
struct RandomPair {
  int healthy_both = 0;                // 1, genomes healthy in both engines
  double spearman = 0;                 // 1, rank correlation of distance over those; NaN under 2
  double median_abs_difference_m = 0;  // m, median of |distance_a - distance_b| over those
  double p90_abs_difference_m = 0;     // m, 90th percentile of the same
};

struct EnginesResult {
  std::vector<sim::EngineKind> engines;    // those compared, in order
  std::vector<std::pair<int, int>> pairs;  // (a, b), indices into engines, a < b, in order
  int sines_per_motor = 0;                 // of the random genomes
  double duration_s = 0;                   // s, of every gait episode
  std::uint64_t seed = 0;                  // of the random genomes

  std::vector<EngineStatics> statics;                // per engine
  std::vector<ControllerAcrossEngines> controllers;  // per input, in order

  // the random genomes, uniform within control::Bounds(model.spec.genome, n),
  // drawn in order from optimise::Rng(seed), gene by gene
  std::vector<std::vector<double>> genomes;
  // [engine][genome]: m, distance; NaN where the episode was unhealthy
  std::vector<std::vector<double>> random_distance_m;
  std::vector<int> random_unhealthy;     // per engine
  std::vector<RandomPair> random_pairs;  // per pair

  bool controllers_healthy = true;  // every given controller healthy in every engine
};

// The comparison above. A pure function of its inputs: the same for any
// thread count. Throws EngineUnavailable for an engine this build lacks and
// what sim::RunEpisode throws (std::invalid_argument for a controller whose
// genome does not match its sines_per_motor); an unhealthy episode is data.
// Does not call CheckEnginesOptions.
EnginesResult CompareEngines(const model::Model& model, const std::vector<EnginesInput>& inputs,
                             const EnginesOptions& options = {});

}  // namespace tetrabot::analysis
