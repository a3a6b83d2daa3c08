// Experiment kind "steering": visit waypoints by switching between the six
// permutations of one gait (steer/steer.h), on the experiment's robot and
// on the first held-out conditions of the experiment's conditions section
// (each its own robot, start heading and latency). Every mission is a pure
// function of its inputs and takes seconds: an interrupted experiment keeps
// nothing and reruns every mission when resumed.
#include <algorithm>
#include <cmath>

#include "kinds.h"
#include "tetrabot/io/error.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/robust/robustness.h"
#include "tetrabot/steer/steer.h"

namespace tetrabot::experiment {

namespace {

records::SteeringMission Record(const std::string& condition, const std::vector<double>& values,
                                const steer::MissionResult& r,
                                const std::vector<steer::Point>& offsets) {
  records::SteeringMission m;
  m.condition = condition;
  m.values = values;
  m.complete = r.complete;
  m.healthy = r.status == sim::Status::kOk;
  m.reason = r.reason;
  m.duration_s = r.duration_s;
  m.switches = static_cast<int>(r.switches.size());
  m.model_resets = r.resets;
  for (size_t i = 0; i < r.waypoints.size(); ++i) {
    const steer::WaypointResult& w = r.waypoints[i];
    m.waypoints.push_back({.x_m = offsets[i].x,
                           .y_m = offsets[i].y,
                           .reached = w.reached,
                           .miss_cm = w.miss_m * 100,
                           .time_s = w.reached_s});
  }
  return m;
}

}  // namespace

records::SteeringResult RunSteering(Context& c) {
  const Experiment& e = c.experiment;
  if (!e.conditions) {
    throw io::InputError(e.file +
                         ": conditions: missing (kind steering runs its missions on the first "
                         "held-out conditions of the section)");
  }
  const ControllerRef ref = e.Controller("controller");
  const std::vector<double> xs =
      e.Numbers("waypoints_x", -steer::kMaxWaypointOffset, steer::kMaxWaypointOffset);
  const std::vector<double> ys =
      e.Numbers("waypoints_y", -steer::kMaxWaypointOffset, steer::kMaxWaypointOffset);
  if (xs.size() != ys.size() || xs.size() > static_cast<size_t>(steer::kMaxWaypoints)) {
    throw io::InputError(
        e.file + ": settings.waypoints_x, settings.waypoints_y: " + std::to_string(xs.size()) +
        " and " + std::to_string(ys.size()) + " values: expected as many of each, at most " +
        std::to_string(steer::kMaxWaypoints));
  }
  std::vector<steer::Point> offsets;
  for (size_t i = 0; i < xs.size(); ++i) offsets.push_back({xs[i], ys[i]});
  steer::SteerSettings s;
  s.episode.engine = c.engine;
  s.keep_path = false;  // no path is drawn or replayed
  // the ranges are steer's table (tetrabot steer's too), checked by
  // steer::Validate naming the file and the key (a scale's where it gives it)
  steer::SettingNames names;
  const auto number = [&](const std::string& key, std::string& name) {
    const double x = e.Number(key, -INFINITY, INFINITY);  // one number (always finite)
    name = e.file + ": " + e.settings.at(key).key_path;
    return x;
  };
  s.tolerance_m = number("tolerance", names.tolerance);
  s.measure_s = number("measure", names.measure);
  s.max_segment_s = number("max_segment", names.max_segment);
  s.max_time_s = number("max_time", names.max_time);
  s.adapt = number("adapt", names.adapt);
  s.switch_cost_m = number("switch_cost", names.switch_cost);
  steer::Validate(s, c.model.spec.simulation.dt, names);
  // the held-out set's size is a setting, so that a scale changes it; the
  // conditions section must give the paper scale's (as kind robust's)
  robust::ConditionsSpec conditions = *e.conditions;
  const int held_out = e.Integer("held_out_samples", 0, 1000);
  if (e.scale == "paper" && held_out != conditions.held_out_samples) {
    throw io::InputError(e.file +
                         ": settings.held_out_samples: the paper scale's must equal "
                         "conditions.held_out_samples (" +
                         std::to_string(conditions.held_out_samples) + ")");
  }
  conditions.held_out_samples = held_out;
  const model::RobotSpec robot = model::ResolveRobotSpec(e.robot);
  if (held_out > 0) {
    robust::CheckAgainst(conditions, robot, e.file, std::max(s.measure_s, s.max_time_s));
  }
  if (c.check_only) return {};

  const ResolvedController rc = ResolveRef(c, ref);
  // the first held_out of the set: condition i depends only on the seed and
  // i, so a smaller scale's are the paper scale's first
  const std::vector<robust::Condition> drawn = held_out > 0
                                                   ? robust::HeldOut(conditions, robot, s.episode)
                                                   : std::vector<robust::Condition>{};
  const int total = 1 + held_out;
  c.board.Begin(e.name, total);
  const auto unit = [](int k) {
    return k == 0 ? std::string("nominal") : "held-out " + std::to_string(k);
  };
  std::vector<steer::MissionResult> results(total);
  // a mission that throws stops the others being started, and is rethrown
  ParallelFor(total, c.threads, [&](int k) {
    if (c.Interrupted()) return;
    c.board.Set(unit(k), "running");
    if (k == 0) {
      results[0] = steer::RunMission(c.model, rc.controller, offsets, s);
    } else {
      results[k] = steer::RunMissionOn(conditions, drawn[k - 1], robot, rc.controller, offsets, s,
                                       e.file + ": held-out condition " + std::to_string(k));
    }
    c.board.Done(unit(k));
  });
  if (c.Interrupted()) throw Interrupted{};

  records::SteeringResult out;
  out.settings = {.controller = rc.ToRecord(),
                  .waypoints_x_m = xs,
                  .waypoints_y_m = ys,
                  .tolerance_m = s.tolerance_m,
                  .measure_s = s.measure_s,
                  .max_segment_s = s.max_segment_s,
                  .max_time_s = s.max_time_s,
                  .adapt = s.adapt,
                  .switch_cost_m = s.switch_cost_m,
                  .held_out_samples = held_out,
                  .conditions = robust::ToYaml(conditions, "")};
  out.nominal = Record("nominal", {}, results[0], offsets);
  for (int k = 1; k < total; ++k) {
    out.held_out.push_back(
        Record("held-out " + std::to_string(k), drawn[k - 1].values, results[k], offsets));
    out.held_out_complete += results[k].complete ? 1 : 0;
  }
  return out;
}

}  // namespace tetrabot::experiment
