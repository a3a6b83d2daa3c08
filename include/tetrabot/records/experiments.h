// The result records of `tetrabot experiment` (DIR/NAME/result.json), one
// struct and one field table per kind, written by the experiments and read,
// typed, by `tetrabot report`. A result file is the header's fields followed
// by the kind's.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tetrabot/analysis/power.h"
#include "tetrabot/analysis/resonance.h"
#include "tetrabot/experiment/experiment.h"
#include "tetrabot/io/record.h"
#include "tetrabot/optimise/algorithm.h"
#include "tetrabot/optimise/config.h"
#include "tetrabot/optimise/run.h"
#include "tetrabot/records/analysis.h"
#include "tetrabot/records/robustness.h"
#include "tetrabot/sim/episode.h"

namespace tetrabot::records {

inline constexpr const char* kExperimentResultFormat = "tetrabot-experiment-result";
inline constexpr int kExperimentResultVersion = 1;

// A controller an experiment used, and where it came from.
struct ControllerUsed {
  std::string label;   // as written in the experiment file
  std::string source;  // built-in name, file, or run directory
  int sines_per_motor = 0;
  io::Json controller;  // the controller file's JSON
};
const io::Table<ControllerUsed>& ControllerUsedFields();

// ---------------------------------------------------------------- optimisers (II.C)

struct OptimisersSettings {
  std::vector<int> sines;
  std::vector<long long> seeds;
  int population = 0, survivors = 0;
  double mutation_rate = 0, convergence_share = 0;
  int max_generations = 0, patience = 0;
  double duration_s = 0;
};
struct LocalMaximum {
  int step = 0;
  long long simulations = 0;
  double best_cm = 0;
};
struct BestCurve {  // best fitness against simulations, where it changes
  std::vector<long long> simulations;
  std::vector<double> best_cm;
};
struct OptimiserRun {
  std::string id;  // e.g. ga-n2-s1
  optimise::Algorithm algorithm = optimise::Algorithm::kGa;
  int sines = 0;
  long long seed = 0;
  optimise::StopReason reason = optimise::StopReason::kConverged;  // why the run stopped
  int generations = 0;
  long long evaluations = 0, simulations = 0, unhealthy = 0;
  double best_cm = 0;
  double final_mean_cm = 0;  // of the final population (a climber's: its chromosome)
  std::optional<double> final_converged;  // none for an algorithm without the measure
  std::string best;  // its best.json, relative to the experiment directory
  // hill climbers only: the simulations it was given (its GA's), and its
  // first local maximum (none within the budget: nullopt)
  std::optional<long long> budget;
  std::optional<LocalMaximum> first_local_maximum;
  BestCurve curve;
  // with `experiment --verify-engine`: the run's result.json verify block
  // (its best and final population in the verify engine); absent otherwise
  std::optional<optimise::Verification> verify;
};
struct Stats {  // over the seeds
  double mean = 0, sd = 0, min = 0, max = 0;
  int n = 0;
};
struct SinesSummary {
  int sines = 0;
  Stats ga_best_cm, ga_final_mean_cm, ga_generations, ga_simulations, hc_best_cm,
      hc_first_local_maximum_cm, hc_first_local_maximum_simulations;
  double gap_cm = 0;  // mean GA best - mean HC best
};
struct OptimisersResult {
  OptimisersSettings settings;
  std::vector<OptimiserRun> runs;
  std::vector<SinesSummary> summary;
  bool ga_better_in_every_case = false;
  bool gap_grows_with_sines = false;
};
const io::Table<OptimisersResult>& OptimisersFields();
// Mean, sample standard deviation, min, max and n of x (not empty).
Stats StatsOf(const std::vector<double>& x);

// ---------------------------------------------------------------- best-gait (III.A)

struct MotorDrive {
  int motor = 0;
  FrequencyMatch genes;          // the controller's largest term
  FrequencyMatch angle;          // the simulated motor angle
  FrequencyMatch spring_length;  // the simulated spring length
};
struct ResonanceRecord {
  std::vector<analysis::NaturalFrequency> natural;
  std::vector<MotorDrive> motors;
  FrequencyMatch sphere;  // the sphere relative to the frame
  bool resonant = false;
  std::string rule;  // the rule `resonant` follows, in words
};
struct BestGaitResult {
  double duration_s = 0, power_duration_s = 0;
  ControllerUsed controller;
  sim::EpisodeResult episode;
  analysis::GaitShares gait;
  PathXY path;
  ResonanceRecord resonance;
  analysis::PowerResult power;
};
const io::Table<BestGaitResult>& BestGaitFields();

// ---------------------------------------------------------------- prototype-gait (III.B)

struct TermFrequency {
  double frequency_hz = 0;
  double amplitude_rad = 0;
};
struct FrequencyCandidate {
  double frequency_hz = 0;
  double distance_7_5s_cm = 0;
};
struct PermutationRun {
  std::array<int, 4> permutation{};
  bool healthy = false;
  double distance_cm = 0, speed_m_per_min = 0, heading_deg = 0;
  PathXY path;
};
struct PrototypeGaitResult {
  double duration_s = 0, frequency_step_hz = 0, window_s = 0, power_duration_s = 0;
  ControllerUsed controller;
  std::vector<std::vector<TermFrequency>> original_frequencies;  // per motor, per term
  double weighted_mean_hz = 0, weighted_spread_hz = 0;
  std::vector<FrequencyCandidate> candidates;
  double common_frequency_hz = 0;
  io::Json prototype_controller;  // the controller file's JSON
  sim::EpisodeResult original_7_5s, rounded_7_5s, episode;
  analysis::GaitShares gait;
  PathShapeRecord path_shape;
  PathXY path;
  std::vector<PermutationRun> permutations;
  std::vector<double> gaps_deg;
  analysis::PowerResult power;
};
const io::Table<PrototypeGaitResult>& PrototypeGaitFields();

// ---------------------------------------------------------------- surfaces (III.B)

struct SurfaceCell {
  double mu = 0, cfm = 0, stiffness_n_per_m = 0, damping_ns_per_m = 0;
  bool healthy = false;
  std::string reason;
  double distance_cm = 0, speed_m_per_min = 0, relative_speed = 0, max_hop_cm = 0;
};
struct SurfaceController {
  ControllerUsed controller;
  double nominal_speed_m_per_min = 0, nominal_distance_cm = 0;
  std::vector<SurfaceCell> grid;
  double worst_relative_speed = 0, share_at_least_half_speed = 0;
};
struct SurfacesResult {
  std::vector<double> mu, cfm;
  double erp = 0, duration_s = 0, dt_s = 0, nominal_cfm = 0, nominal_erp = 0, nominal_mu = 0;
  std::vector<SurfaceController> controllers;
};
const io::Table<SurfacesResult>& SurfacesFields();

// ---------------------------------------------------------------- robot

struct RollingRecord {
  double threshold_m_per_s = 0, direction_deg = 0, threshold_half_dt_m_per_s = 0,
         energy_bound_frame_m_per_s = 0, energy_bound_both_m_per_s = 0, edge_min_normal_n = 0,
         edge_max_friction = 0;
};
struct RobotResult {
  int rolling_directions = 0;
  double power_duration_s = 0, paper_gait_power_w = 0;
  std::vector<analysis::NaturalFrequency> natural;
  double eq4_sphere_hz = 0, eq4_frame_hz = 0;
  RollingRecord rolling;
  analysis::PowerResult rest;
  double battery_energy_wh = 0, battery_life_at_paper_gait_power_h = 0, battery_life_at_rest_h = 0;
};
const io::Table<RobotResult>& RobotFields();

// ---------------------------------------------------------------- engines

// One gait in one engine.
struct EngineEpisode {
  bool healthy = false;
  double distance_cm = 0, heading_deg = 0, airborne_fraction = 0, max_hop_cm = 0;
};
// The fittest gait of one optimiser run, in every engine.
struct EngineGait {
  std::string run;  // the run's id, e.g. ga-n2-s1
  int sines = 0;
  double recorded_cm = 0;              // its fitness as the run recorded it
  std::vector<EngineEpisode> engines;  // in the order of EnginesResult::engines
};
// How another engine agrees with the engine the gaits were evolved in.
struct EngineAgreement {
  std::string engine;
  int healthy = 0;                  // gaits healthy in both
  std::optional<double> spearman;   // rank correlation of distance over those gaits; absent
                                    // when undefined (under two gaits, or constant distances)
  double median_ratio = 0;          // of distance, this engine over the evolving one
  double min_ratio = 0, max_ratio = 0;
  double share_at_least_half = 0;   // share of gaits keeping at least half their distance
};
struct EnginesResult {
  double duration_s = 0;
  std::string evolved_in;            // the engine of the optimiser runs
  std::vector<std::string> engines;  // every engine, the evolving one first
  bool reproduces_records = false;   // the evolving engine gives every recorded fitness exactly
  std::vector<EngineGait> gaits;
  std::vector<EngineAgreement> agreement;  // each other engine against the evolving one
};
const io::Table<EnginesResult>& EnginesFields();

// ---------------------------------------------------------------- robust (issue 15)

// Nominal against robust evolution at an equal number of simulations, both
// measured on the same held-out conditions.
struct RobustSettings {
  std::vector<long long> seeds;
  int sines = 0, population = 0, survivors = 0;
  long long simulations = 0;  // each run's budget
  double duration_s = 0;
  std::string conditions;     // the conditions section, as YAML (robust::ToYaml)
};
struct RobustRun {
  std::string id;       // nominal-s1, robust-s1
  bool robust = false;  // evolved over the conditions (else the nominal episode)
  long long seed = 0;
  int generations = 0;
  long long simulations = 0;
  double best_cm = 0;  // its fitness as the run scored it (robust: the aggregate)
  std::string best;    // its best.json, relative to the experiment directory
  robust::RobustnessReport robustness;  // of its best, on the held-out set
};
struct RobustSide {  // over the seeds of one side (nominal or robust)
  Stats nominal_cm, held_out_median_cm, keeps_half, phase_spread, start_time_spread;
  // distance in each other engine over the run's engine, per engine name
  std::vector<std::string> engines;
  std::vector<Stats> engine_ratio;
};
struct RobustResult {
  RobustSettings settings;
  std::vector<RobustRun> runs;
  RobustSide nominal, robust;
};
const io::Table<RobustResult>& RobustFields();

// ---------------------------------------------------------------- optimisers-library (issue 16)

// The optimisers of the library (the paper's GA, the hill climber, pagmo2's
// CMA-ES, xNES, DE, SADE, PSO) at an equal budget of simulations.
struct LibrarySettings {
  std::vector<optimise::Algorithm> algorithms;  // the GA among them: the others are compared with it
  std::vector<int> sines;
  std::vector<long long> seeds;
  long long budget = 0;  // simulations per run, every algorithm's
  double duration_s = 0;
  int ga_population = 0, ga_survivors = 0;
  int cache = 0;  // fitness cache entries of every run
};
struct LibraryRun {
  std::string id;  // its directory under runs/, e.g. cmaes-n2-s1
  optimise::Algorithm algorithm = optimise::Algorithm::kGa;
  int sines = 0;
  long long seed = 0;
  optimise::StopReason reason = optimise::StopReason::kEvalBudget;  // why it stopped
  int generations = 0;
  long long evaluations = 0, simulations = 0, unhealthy = 0;
  double best_cm = 0;  // at its end: its last generation may pass the budget
  // its last generation within the budget (its first one if even that passed
  // it): the simulations there and its best so far, what the comparison uses
  long long budget_simulations = 0;
  double budget_best_cm = 0;
  std::string best;  // its best.json, relative to the experiment directory
  BestCurve curve;   // best against simulations, where it changes
  std::optional<optimise::Verification> verify;  // with `experiment --verify-engine`
};
// A Mann-Whitney U test (common/statistics.h) of an algorithm's bests at the
// budget against the GA's, over the seeds.
struct UTest {
  double u = 0;              // U of the algorithm: the seed pairs it wins, a tie one half
  double p = 1;              // two-sided
  bool exact = false;        // the p-value exact, else the normal approximation
  double rank_biserial = 0;  // 2 U / (n_a n_GA) - 1: > 0 when the algorithm does better
};
struct LibraryAlgorithm {  // one algorithm at one number of sines, over the seeds
  optimise::Algorithm algorithm = optimise::Algorithm::kGa;
  Stats budget_best_cm;  // best at the budget
  Stats simulations;     // simulations used (a generation may pass the budget)
  std::optional<UTest> against_ga;  // none for the GA itself
  // the mean over the seeds of the best at k budget / G simulations (G =
  // min(budget, 100)), from where every seed's run has its first generation
  BestCurve mean_curve;
};
struct LibrarySines {
  int sines = 0;
  std::vector<LibraryAlgorithm> algorithms;  // in the settings' order
  optimise::Algorithm best = optimise::Algorithm::kGa;  // the highest mean best at the budget
};
struct OptimisersLibraryResult {
  LibrarySettings settings;
  std::vector<LibraryRun> runs;
  std::vector<LibrarySines> summary;  // per number of sines, ascending
};
const io::Table<OptimisersLibraryResult>& OptimisersLibraryFields();

// ---------------------------------------------------------------- steering

// Waypoints visited by gait switches (steer::RunMission), on the default
// robot and on the first held-out conditions of the conditions section.
struct SteeringSettings {
  ControllerUsed controller;
  std::vector<double> waypoints_x_m, waypoints_y_m;  // m, offsets from the start, in order
  double tolerance_m = 0, measure_s = 0, max_segment_s = 0, max_time_s = 0, adapt = 0,
         switch_cost_m = 0;
  int held_out_samples = 0;  // missions on held-out conditions
  std::string conditions;    // the conditions section, as YAML (robust::ToYaml)
};
struct SteeringWaypoint {
  double x_m = 0, y_m = 0;  // m, its offset from the start
  bool reached = false;     // within the tolerance
  double miss_cm = 0;       // cm, the closest approach while it was the target
  double time_s = 0;        // s, mission time it was reached (or of the closest approach)
};
struct SteeringMission {
  std::string condition;       // nominal, held-out 1, held-out 2, ...
  std::vector<double> values;  // the condition's value per varied parameter (nominal: none)
  bool complete = false;       // every waypoint reached
  bool healthy = false;
  std::string reason;     // why it stopped short (unhealthy, or the time cap); empty when complete
  double duration_s = 0;  // s, mission time at its end
  int switches = 0, model_resets = 0;
  std::vector<SteeringWaypoint> waypoints;
};
struct SteeringResult {
  SteeringSettings settings;
  SteeringMission nominal;
  std::vector<SteeringMission> held_out;  // in the set's order
  int held_out_complete = 0;              // of them, those that reached every waypoint
};
const io::Table<SteeringResult>& SteeringFields();

// ---------------------------------------------------------------- provenance.json, timing.json

// What made an experiment's results: the command, file, scale, version and
// source commit ("-dirty" when the tracked sources differed), and each
// resume. An operator may add notes (text), which the report prints.
struct Resume {
  std::string command, source_commit, utc;
};
struct Provenance {
  std::string command, file, scale, tetrabot_version, source_commit, started_utc;
  sim::EngineKind engine = sim::EngineKind::kOde;  // of every episode
  // an optimisers experiment's verify engine (--verify-engine); written when given
  std::optional<sim::EngineKind> verify_engine;
  std::vector<Resume> resumed;     // written when not empty
  std::vector<std::string> notes;  // written when not empty
};
inline constexpr const char* kProvenanceFormat = "tetrabot-provenance";
// 2: the engine (a version-1 file is ODE's, the only engine there was)
inline constexpr int kProvenanceVersion = 2;
std::string ToJson(const Provenance& p);
// Throws io::InputError naming `file` and the field.
Provenance ParseProvenance(const std::string& text, const std::string& file);

// The wall time of each session that worked on an experiment (the first run
// and each resume). A session still "running" when the next opens was killed:
// its time is not known.
struct Session {
  std::string started_utc;
  int threads = 0;
  std::string end;               // running, finished, interrupted, failed, killed
  std::optional<double> wall_s;  // s; once it ended
  std::optional<std::string> ended_utc;
};
struct Timing {
  std::vector<Session> sessions;
  double wall_s = 0;     // s, the sessions' sum (of those whose time is known)
  bool complete = true;  // no session was killed: wall_s is the whole time
  int threads = 0;       // of the last session
  // wall_s, complete and threads from the sessions
  void Total();
};
std::string ToJson(const Timing& t);
// Throws io::InputError naming `file` and the field.
Timing ParseTiming(const std::string& text, const std::string& file);

// ---------------------------------------------------------------- the file

struct ExperimentResult {
  std::string experiment;  // its name (the directory)
  experiment::Kind kind = experiment::Kind::kOptimisers;
  std::string title, description, scale, robot;
  // the kind's part: the one of `kind` is set
  std::optional<OptimisersResult> optimisers;
  std::optional<BestGaitResult> best_gait;
  std::optional<PrototypeGaitResult> prototype_gait;
  std::optional<SurfacesResult> surfaces;
  std::optional<RobotResult> robot_result;
  std::optional<EnginesResult> engines;
  std::optional<RobustResult> robust;
  std::optional<OptimisersLibraryResult> optimisers_library;
  std::optional<SteeringResult> steering;
};

// The result file's text (JSON, two-space indent, newline at the end).
std::string ToJson(const ExperimentResult& r);
// Reads a result file's text; throws io::InputError naming `file` and the
// field that is missing, of the wrong type or unknown.
ExperimentResult ParseExperimentResult(const std::string& text, const std::string& file);

}  // namespace tetrabot::records
