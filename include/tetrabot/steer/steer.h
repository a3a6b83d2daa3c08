// Steering by gait switching: a gait of the top motor idle (evolve
// --symmetric) has six versions, its three cyclic permutations of the base
// motors and the mirror of each (motors 2 and 3 swapped), which head six
// ways. Each is measured once from rest (its velocity in the frame's body
// frame and its turn rate); a planner then visits waypoints by switching
// between them, re-planning at each switch from the simulated pose as a
// robot with a position estimate would, in one continuous simulation
// (sim::Mission). Deterministic: a pure function of its inputs.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "tetrabot/control/controller.h"
#include "tetrabot/model/model.h"
#include "tetrabot/robust/conditions.h"
#include "tetrabot/sim/episode.h"
#include "tetrabot/sim/mission.h"

namespace tetrabot::steer {

struct Point {
  double x = 0.0;  // m
  double y = 0.0;  // m
};

// The six gaits' permutations, composed after the controller's own: the
// three cyclic ones ({0,1,2,3}, {0,2,3,1}, {0,3,1,2}) and their mirrors
// (motors 2 and 3 swapped: {0,1,3,2}, {0,2,1,3}, {0,3,2,1}).
inline constexpr int kGaits = 6;
std::array<control::Permutation, kGaits> GaitPermutations();
// `c` with `p` applied after its own permutation (motor i driven by what
// drove motor p[i]), as analyze directions composes them.
control::Controller Permuted(const control::Controller& c, const control::Permutation& p);

// One gait's motion as measured: a constant body-frame velocity and a
// constant turn rate (a circular arc).
struct GaitModel {
  control::Permutation permutation{};
  sim::Status status = sim::Status::kOk;  // of its measurement (unhealthy: never planned)
  std::string reason;                     // why its measurement failed; empty when healthy
  bool healthy() const { return status == sim::Status::kOk; }
  double vx = 0.0;           // m/s, body frame at the start: along the frame's heading
  double vy = 0.0;           // m/s, to its left
  double turn_rate = 0.0;    // rad/s, counter-clockwise
  double heading_deg = 0.0;  // deg, direction of the measured displacement, from the start heading
  double distance_m = 0.0;   // m, of the measured displacement
};

// Where a gait takes the frame from `from` in `duration` s: the arc of its
// velocity turning at its turn rate.
sim::Pose Predict(const GaitModel& g, const sim::Pose& from, double duration);

// The arc's body-frame velocity whose displacement over `duration` at
// `turn_rate` is (dx, dy) in the start's body frame (Predict inverted).
void FitVelocity(double dx, double dy, double turn_rate, double duration, double& vx, double& vy);

struct SteerSettings {
  sim::EpisodeSettings episode;  // engine, dt, start_yaw, ...; its duration is not used
  double measure_s = 7.5;        // s, each gait measured from rest over this long
  double tolerance_m = 0.15;     // m, a waypoint is reached within this distance
  double max_segment_s = 2.5;    // s, the longest segment between two re-plans
  double min_segment_s = 0.25;   // s, the shortest (and the planner's step of durations)
  double check_s = 0.05;         // s, how often the position is checked against the waypoint
  double max_time_s = 600.0;     // s, the mission gives up after this long
  int record_stride = 10;        // steps between recorded samples (path, replay)
  bool keep_path = true;         // MissionResult::samples kept (false: empty, the memory spared)
  // After each segment of at least min_segment_s the gait's model moves
  // this share of the way to what the segment did (its fitted velocity and
  // turn rate), as a robot that tracks its position can learn: a gait's
  // motion from rest (its measurement) is not its motion later in a mission.
  // 0: the measured models are never changed.
  double adapt = 0.5;
  // m added to the predicted miss of a gait other than the running one: a
  // switch costs a transient the models do not see, so a plan keeps its
  // gait unless another is this much better
  double switch_cost_m = 0.0;
};

// A setting's allowed range: [lo, hi], or (lo, hi] when lo_open.
struct SettingRange {
  double lo = 0.0;
  double hi = 0.0;
  bool lo_open = false;
  const char* unit = "";  // in messages ("" for none)
};
// The one table of the settings' ranges, the CLI's (tetrabot steer) and the
// experiment file's (kind steering) alike. The durations measure_s and
// max_time_s are also at most model::kMaxEpisodeSteps steps of the time
// step (Validate), and max_time_s at most an hour: a mission's replay.json
// holds the whole mission, and simulate --replay's limit is the same hour.
inline constexpr SettingRange kToleranceRange{0.0, 10.0, true, "m"};
inline constexpr SettingRange kMeasureRange{0.1, 600.0, false, "s"};
inline constexpr SettingRange kMaxTimeRange{0.0, 3600.0, true, "s"};
inline constexpr SettingRange kMaxSegmentRange{0.25, 60.0, false, "s"};
inline constexpr SettingRange kAdaptRange{0.0, 1.0, false, ""};
inline constexpr SettingRange kSwitchCostRange{0.0, 1.0, false, "m"};

// How a front end names the settings in messages: the CLI's flags by
// default; an experiment file gives "FILE: settings.KEY".
struct SettingNames {
  std::string tolerance = "--tolerance";
  std::string measure = "measure duration";
  std::string max_time = "--max-time";
  std::string max_segment = "--max-segment";
  std::string adapt = "--adapt";
  std::string switch_cost = "--switch-cost";
};

// Throws io::InputError ("NAME: X is out of range, allowed RANGE UNIT",
// NAME from `names`) for a setting outside its range of the table above,
// the durations' upper bounds lowered to model::kMaxEpisodeSteps steps of
// `dt` (s, the time step the missions run at) where that is less.
void Validate(const SteerSettings& s, double dt, const SettingNames& names = {});

// The six gaits' models: each from rest for s.measure_s in its own mission.
std::vector<GaitModel> MeasureGaits(const model::Model& model, const control::Controller& c,
                                    const SteerSettings& s);

// The plan for one segment: which gait, for how long, and where it is
// expected to take the frame.
struct Choice {
  int gait = 0;  // index into the gaits
  double duration_s = 0.0;
  sim::Pose predicted;
  double predicted_miss_m = 0.0;  // m, predicted distance to the target at its end
};

// The gait and duration whose predicted end lies nearest `target` (plus the
// switch cost), the
// durations min_segment_s, 2 min_segment_s, ... up to max_segment_s; ties
// go to the earlier gait and the shorter duration. Unhealthy gaits are
// never chosen (std::invalid_argument if none is healthy).
// `current`: the running gait (-1 for none), whose rivals pay
// s.switch_cost_m. The returned predicted_miss_m is without that cost.
Choice Plan(const std::vector<GaitModel>& gaits, const sim::Pose& from, const Point& target,
            const SteerSettings& s, int current = -1);

// One gait switch as run.
struct Switch {
  double t_s = 0.0;  // s, mission time of the switch
  int gait = 0;
  control::Permutation permutation{};
  int waypoint = 0;        // index of the waypoint it heads for
  double planned_s = 0.0;  // s, the planned duration
  double ran_s = 0.0;      // s, how long it ran (shorter when the waypoint was reached)
  sim::Pose from;
  sim::Pose predicted;  // the end the plan expected (after planned_s)
  sim::Pose to;         // where it ended (when the mission failed in it: its last finite pose)
  GaitModel model;      // the gait's model the plan used
};

struct WaypointResult {
  Point target;  // m, world (the start's frame centre plus the file's offset)
  bool reached = false;
  double miss_m = 0.0;     // m, the closest approach while it was the target (always finite)
  double reached_s = 0.0;  // s, mission time it was reached (or the closest approach)
};

struct MissionResult {
  std::vector<GaitModel> measured;  // the six gaits as measured from rest
  std::vector<GaitModel> gaits;     // as learned by the end (SteerSettings::adapt)
  int resets = 0;  // times the learned models expected no progress and were forgotten
  std::vector<Switch> switches;
  std::vector<WaypointResult> waypoints;
  sim::Pose start;
  double duration_s = 0.0;  // s, mission time at the end
  sim::Status status = sim::Status::kOk;
  // why the mission stopped short: unhealthy (status says how: the
  // mission's, or when no gait was healthy when measured the first gait's),
  // or the time cap
  std::string reason;
  bool complete = false;             // every waypoint reached
  std::vector<sim::Sample> samples;  // the path, every s.record_stride steps
  double dt_s = 0.0;
};

// Visits `waypoints` (offsets in m from the frame's centre at t = 0, in the
// world's axes) in order in one mission. Throws std::invalid_argument for
// an empty list and what MeasureGaits throws.
MissionResult RunMission(const model::Model& model, const control::Controller& c,
                         const std::vector<Point>& waypoints, const SteerSettings& s);

// The same mission on one held-out condition of `spec`: the condition's
// robot, episode settings and latency (robust::Apply, the latency as the
// controller's delay: robust::Delayed), its path not kept. `source` names
// the condition in what Apply and Compile throw.
MissionResult RunMissionOn(const robust::ConditionsSpec& spec, const robust::Condition& condition,
                           const model::RobotSpec& robot, const control::Controller& c,
                           const std::vector<Point>& waypoints, const SteerSettings& s,
                           const std::string& source);

// Reads a waypoints file: YAML or JSON, a list of [x, y] pairs (m, relative
// to the start), 1 to kMaxWaypoints of them, each finite and within
// kMaxWaypointOffset m. Throws io::InputError naming the file and the item.
inline constexpr int kMaxWaypoints = 100;
inline constexpr double kMaxWaypointOffset = 100.0;  // m
std::vector<Point> ParseWaypoints(const std::string& text, const std::string& source);
std::vector<Point> LoadWaypoints(const std::string& path);

}  // namespace tetrabot::steer
