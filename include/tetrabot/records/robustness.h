// Records of a gait's robustness (robust/robustness.h) in files: the
// robustness.json of `tetrabot robustness` and the "held_out" block of a
// robust evolve run's result.json. Distances are in m in the structs and in
// cm in files (every key says so: median_cm, distances_cm); a distance of an
// episode that blew up is NaN in the struct and null in files.
#pragma once

#include <cstdint>
#include <string>

#include "tetrabot/io/record.h"
#include "tetrabot/robust/conditions.h"
#include "tetrabot/robust/robustness.h"

namespace tetrabot::records {

// ---- the tables of robust/robustness.h's structs

// robust::Spread: count, unhealthy, min_cm ... max_cm, mean_cm, sd_cm.
const io::Table<robust::Spread>& SpreadFields();
// robust::HeldOutFigures: nominal_cm, distance (a Spread), keeps_half_share,
// distances_cm (per held-out condition, null when unhealthy). What a robust
// evolve run's result.json writes as its "held_out" block.
const io::Table<robust::HeldOutFigures>& HeldOutFields();
// robust::Sweep: parameter, values (in the parameter's unit; the engine's
// are sim::EngineKind numbers), distances_cm (null when unhealthy), low_cm,
// high_cm.
const io::Table<robust::Sweep>& SweepFields();
// robust::Jitter: phase and start_time (Spreads), their spreads as shares.
const io::Table<robust::Jitter>& JitterFields();
// robust::EngineDistance: engine, distance_cm, healthy.
const io::Table<robust::EngineDistance>& EngineDistanceFields();
// robust::RobustnessReport: engine, held_out, sweeps, jitter, engines.
const io::Table<robust::RobustnessReport>& RobustnessReportFields();

// ---- robustness.json

inline constexpr const char* kRobustnessFormat = "tetrabot-robustness";
inline constexpr int kRobustnessVersion = 1;

// What was measured: written beside the figures so that a file says how to
// measure it again.
struct RobustnessSetup {
  std::string controller;  // the controller's label (a built-in name or the file given)
  std::string robot;       // the robot spec's label (a built-in name or the file given)
  // the conditions (their held-out set and ranges; held_out_samples is the
  // samples measured), written as their YAML text (robust::ToYaml), read back
  // with robust::ParseConditions
  robust::ConditionsSpec conditions;
  int sweep_points = 0;     // per parameter
  int jitter_samples = 0;   // episodes per jitter
  double phase_jitter = 0;  // rad
  double time_jitter = 0;   // s
  std::uint64_t jitter_seed = 0;
};
const io::Table<RobustnessSetup>& RobustnessSetupFields();

// The whole file.
struct RobustnessRecord {
  RobustnessSetup setup;
  robust::RobustnessReport report;
};

// The text of robustness.json: format, version, the setup's fields, then the
// report's (pretty-printed, key order fixed by the tables, so the same report
// gives the same bytes).
std::string RobustnessJson(const robust::RobustnessReport& report, const RobustnessSetup& setup);

// Reads a robustness.json; throws io::InputError naming the file and the
// field for a malformed file, another format, another version or a missing
// or mistyped field.
RobustnessRecord ReadRobustness(const std::string& path);
// ReadRobustness of a robustness.json's text; `file` names it in messages.
RobustnessRecord ParseRobustness(const std::string& text, const std::string& file);

}  // namespace tetrabot::records
