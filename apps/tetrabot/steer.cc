// tetrabot steer: visit waypoints by switching between the permutations of
// one gait, in one continuous simulation (steer/steer.h).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <optional>

#include "commands.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/formats/replay.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
#include "tetrabot/io/number.h"
#include "tetrabot/io/record.h"
#include "tetrabot/io/svg.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/robust/conditions.h"
#include "tetrabot/robust/robustness.h"
#include "tetrabot/sim/episode_inputs.h"
#include "tetrabot/steer/steer.h"

namespace tetrabot::cli {
namespace {

constexpr double kRadToDeg = 180 / std::numbers::pi;

struct SteerOptions {
  std::string robot = "default";
  std::string controller;
  std::string waypoints;
  std::optional<std::string> engine;
  double tolerance = 0.15;   // m
  double max_time = 600.0;   // s
  double max_segment = 2.5;  // s
  double adapt = 0.5;        // share each segment moves its gait's model
  double switch_cost = 0.0;  // m
  std::string out;
  sim::ServoLinkOptions link;  // firmware in the loop
  int held_out = 0;            // held-out conditions the mission is run on too
  std::string conditions;      // their spec (default: tetrabot robustness's)
};

// The mission on one held-out condition.
struct ConditionRun {
  robust::Condition condition;
  steer::MissionResult result;
};

std::string PermutationName(const control::Permutation& p) {
  std::string s;
  for (int m : p) s += static_cast<char>('0' + m);
  return s;
}

std::string PathSvg(const steer::MissionResult& r, double tolerance, const std::string& title) {
  io::Plot plot;
  plot.title = title;
  plot.x_label = "x (m)";
  plot.y_label = "y (m)";
  plot.equal_axes = true;
  io::PlotSeries path{"frame centre", {}, {}, "#1f77b4", false};
  for (const sim::Sample& s : r.samples) {
    path.x.push_back(s.frame.position.x());
    path.y.push_back(s.frame.position.y());
  }
  plot.series.push_back(std::move(path));
  io::PlotSeries switches{"gait switches", {}, {}, "#555555", true};
  for (const steer::Switch& s : r.switches) {
    switches.x.push_back(s.from.x);
    switches.y.push_back(s.from.y);
  }
  plot.series.push_back(std::move(switches));
  io::PlotSeries targets{"waypoints", {}, {}, "#d62728", true};
  for (const steer::WaypointResult& w : r.waypoints) {
    targets.x.push_back(w.target.x);
    targets.y.push_back(w.target.y);
  }
  plot.series.push_back(std::move(targets));
  for (size_t i = 0; i < r.waypoints.size(); ++i) {
    io::PlotSeries circle{i == 0 ? "tolerance" : "", {}, {}, "#d62728", false};
    for (int k = 0; k <= 64; ++k) {
      const double a = 2 * std::numbers::pi * k / 64;
      circle.x.push_back(r.waypoints[i].target.x + tolerance * std::cos(a));
      circle.y.push_back(r.waypoints[i].target.y + tolerance * std::sin(a));
    }
    plot.series.push_back(std::move(circle));
  }
  return io::ToSvg(plot);
}

std::string SwitchesCsv(const steer::MissionResult& r) {
  std::string out =
      "t_s,gait,permutation,waypoint,planned_s,ran_s,from_x_m,from_y_m,from_yaw_deg,"
      "predicted_x_m,predicted_y_m,predicted_yaw_deg,to_x_m,to_y_m,to_yaw_deg\n";
  for (const steer::Switch& s : r.switches) {
    const double cells[] = {s.from.x,      s.from.y,      s.from.yaw * kRadToDeg,
                            s.predicted.x, s.predicted.y, s.predicted.yaw * kRadToDeg,
                            s.to.x,        s.to.y,        s.to.yaw * kRadToDeg};
    out += io::Shortest(s.t_s) + "," + std::to_string(s.gait) + "," +
           PermutationName(s.permutation) + "," + std::to_string(s.waypoint + 1) + "," +
           io::Shortest(s.planned_s) + "," + io::Shortest(s.ran_s);
    for (double c : cells) out += "," + io::Shortest(c);
    out += "\n";
  }
  return out;
}

io::Json WaypointsJson(const steer::MissionResult& r, const std::vector<steer::Point>& offsets) {
  io::Json ws = io::Json::array();
  for (size_t i = 0; i < r.waypoints.size(); ++i) {
    const steer::WaypointResult& w = r.waypoints[i];
    io::Json wj;
    wj["offset_m"] = {offsets[i].x, offsets[i].y};
    wj["target_m"] = {w.target.x, w.target.y};
    wj["reached"] = w.reached;
    wj["miss_m"] = w.miss_m;
    wj["time_s"] = w.reached_s;
    ws.push_back(wj);
  }
  return ws;
}

io::Json ResultJson(const steer::MissionResult& r, const SteerOptions& o, const std::string& engine,
                    const std::vector<steer::Point>& offsets, const robust::ConditionsSpec& spec,
                    const std::vector<ConditionRun>& runs) {
  io::Json j;
  j["format"] = "tetrabot-steer";
  j["version"] = 1;
  j["robot"] = o.robot;
  j["controller"] = o.controller;
  j["engine"] = engine;
  j["waypoints_file"] = o.waypoints;
  j["tolerance_m"] = o.tolerance;
  j["max_time_s"] = o.max_time;
  j["max_segment_s"] = o.max_segment;
  j["complete"] = r.complete;
  j["status"] = sim::ToString(r.status);
  j["reason"] = r.reason;
  j["duration_s"] = r.duration_s;
  j["switches"] = r.switches.size();
  j["model_resets"] = r.resets;
  j["adapt"] = o.adapt;
  j["switch_cost_m"] = o.switch_cost;
  const auto models = [](const std::vector<steer::GaitModel>& gs, bool measured) {
    io::Json out = io::Json::array();
    for (const steer::GaitModel& g : gs) {
      io::Json gj;
      gj["permutation"] = g.permutation;
      gj["healthy"] = g.healthy();
      gj["vx_m_per_s"] = g.vx;
      gj["vy_m_per_s"] = g.vy;
      gj["turn_rate_deg_per_s"] = g.turn_rate * kRadToDeg;
      if (measured) {
        gj["heading_deg"] = g.heading_deg;
        gj["distance_m"] = g.distance_m;
      }
      out.push_back(gj);
    }
    return out;
  };
  j["gaits"] = models(r.measured, true);
  j["gaits_learned"] = models(r.gaits, false);
  j["waypoints"] = WaypointsJson(r, offsets);
  if (!runs.empty()) {
    io::Json h;
    h["conditions"] = o.conditions.empty() ? "tetrabot robustness's default" : o.conditions;
    h["held_out_seed"] = spec.held_out_seed;
    io::Json parameters = io::Json::array();
    for (const robust::Varied& v : spec.vary) parameters.push_back(v.parameter);
    h["parameters"] = parameters;
    io::Json list = io::Json::array();
    for (const ConditionRun& c : runs) {
      io::Json cj;
      cj["values"] = c.condition.values;
      cj["complete"] = c.result.complete;
      cj["status"] = sim::ToString(c.result.status);
      cj["reason"] = c.result.reason;
      cj["duration_s"] = c.result.duration_s;
      cj["waypoints"] = WaypointsJson(c.result, offsets);
      list.push_back(cj);
    }
    h["runs"] = list;
    j["held_out"] = h;
  }
  return j;
}

int Run(const SteerOptions& o) {
  // ---- every input checked before anything is simulated or written
  const model::RobotSpec spec = model::ResolveRobotSpec(o.robot);
  const control::Controller controller = control::ResolveController(o.controller);
  const std::vector<steer::Point> offsets = steer::LoadWaypoints(o.waypoints);
  steer::SteerSettings s;
  s.tolerance_m = o.tolerance;
  s.max_time_s = o.max_time;
  s.max_segment_s = o.max_segment;
  s.adapt = o.adapt;
  s.switch_cost_m = o.switch_cost;
  // the ranges are steer's table, the experiment file's too; --max-time at
  // most an hour (the replay holds the whole mission) and 1e7 steps
  steer::Validate(s, spec.simulation.dt);
  sim::EpisodeSettings check;
  check.duration = std::max(s.measure_s, s.max_time_s);
  sim::CheckEpisodeInputs(spec, controller, check,
                          {.duration = "--max-time", .controller = o.controller});
  const sim::EngineChoice engine = sim::ChooseEngine(o.engine, o.controller);
  if (o.held_out < 0 || o.held_out > 1000) {
    throw io::InputError("--held-out: " + std::to_string(o.held_out) +
                         " is out of range, allowed [0, 1000] conditions");
  }
  if (!o.conditions.empty() && o.held_out == 0) {  // else ignored
    throw io::InputError("--conditions: " + o.conditions +
                         " is used only with --held-out N (N >= 1), which is not given");
  }
  robust::ConditionsSpec cspec =
      o.conditions.empty() ? robust::DefaultConditions() : robust::ReadConditionsFile(o.conditions);
  const std::string source = o.conditions.empty() ? "default conditions" : o.conditions;
  if (o.held_out > 0) {
    cspec.held_out_samples = o.held_out;
    robust::CheckAgainst(cspec, spec, source, std::max(s.measure_s, s.max_time_s));
  }
  const std::filesystem::path dir = OutDirectory(o.out);  // refused now, not after the mission
  const model::Model model = model::Compile(spec, o.robot);
  s.episode.engine = engine.engine;
  // firmware in the loop: the options, else the controller file's episode.link
  s.episode.link = sim::ChooseLink(o.link, o.controller);

  const steer::MissionResult r = steer::RunMission(model, controller, offsets, s);
  // the same mission on each held-out condition (the first o.held_out of
  // the set: condition i depends only on the seed and i)
  std::vector<ConditionRun> runs;
  if (o.held_out > 0) {
    for (const robust::Condition& c : robust::HeldOut(cspec, spec, s.episode)) {
      // (only the nominal mission's path is drawn and replayed)
      runs.push_back({c, steer::RunMissionOn(cspec, c, spec, controller, offsets, s, source)});
    }
  }

  // ---- files
  std::filesystem::create_directories(dir);
  const std::string title = "steer " + o.controller + " on " + o.robot + " (" + engine.name + ")";
  io::WriteFileAtomically(dir / "path.svg", PathSvg(r, o.tolerance, title));
  io::WriteFileAtomically(dir / "switches.csv", SwitchesCsv(r));
  if (!r.samples.empty()) {
    sim::EpisodeResult er;
    er.status = r.status;
    er.reason = r.reason;
    er.dt_s = r.dt_s;
    er.duration_s = r.duration_s;
    er.steps = static_cast<int>(std::lround(r.duration_s / r.dt_s));
    const sim::Sample& last = r.samples.back();
    const double dx = last.frame.position.x() - r.start.x, dy = last.frame.position.y() - r.start.y;
    er.distance_m = std::hypot(dx, dy);
    er.heading_deg = std::atan2(dy, dx) * kRadToDeg;
    formats::ReplayOptions ro;
    ro.title = title;
    ro.robot = o.robot;
    ro.controller = o.controller;
    ro.engine = engine.engine;
    io::WriteFileAtomically(dir / "replay.json", formats::ReplayJson(model, r.samples, er, ro));
  } else {
    std::filesystem::remove(dir / "replay.json");  // not an earlier mission's
  }
  io::WriteFileAtomically(dir / "result.json",
                          ResultJson(r, o, engine.name, offsets, cspec, runs).dump(2) + "\n");

  // ---- summary
  std::printf("robot       %s, controller %s, engine %s\n", o.robot.c_str(), o.controller.c_str(),
              engine.name.c_str());
  std::printf("gaits       (measured from rest over %.1f s)\n", s.measure_s);
  for (const steer::GaitModel& g : r.measured) {
    if (!g.healthy()) {
      std::printf("  %s  unhealthy: %s\n", PermutationName(g.permutation).c_str(),
                  g.reason.c_str());
      continue;
    }
    std::printf("  %s  %.1f cm/s heading %+6.1f deg, turning %+6.2f deg/s\n",
                PermutationName(g.permutation).c_str(), std::hypot(g.vx, g.vy) * 100,
                std::atan2(g.vy, g.vx) * kRadToDeg, g.turn_rate * kRadToDeg);
  }
  for (size_t i = 0; i < r.waypoints.size(); ++i) {
    const steer::WaypointResult& w = r.waypoints[i];
    std::printf("waypoint %zu  (%+.2f, %+.2f) m  %s  miss %.1f cm at t = %.2f s\n", i + 1,
                offsets[i].x, offsets[i].y, w.reached ? "reached" : "MISSED ", w.miss_m * 100,
                w.reached_s);
  }
  std::printf("mission     %.2f s, %zu switches, %s\n", r.duration_s, r.switches.size(),
              r.complete ? "every waypoint reached" : ("FAILED: " + r.reason).c_str());
  if (!runs.empty()) {
    std::printf("held-out    %zu conditions (seed %lld), miss per waypoint (cm), time (s):\n",
                runs.size(), static_cast<long long>(cspec.held_out_seed));
    int complete = 0;
    for (size_t k = 0; k < runs.size(); ++k) {
      const steer::MissionResult& c = runs[k].result;
      complete += c.complete;
      std::printf("  %2zu ", k + 1);
      for (const steer::WaypointResult& w : c.waypoints) {
        std::printf(" %6.1f%s", w.miss_m * 100, w.reached ? " " : "*");
      }
      std::printf("  %7.2f s  %s\n", c.duration_s, c.complete ? "complete" : c.reason.c_str());
    }
    std::printf("            %d of %zu complete (* not reached)\n", complete, runs.size());
  }
  std::printf("files       %s/{path.svg,switches.csv,%sresult.json}\n", dir.string().c_str(),
              r.samples.empty() ? "" : "replay.json,");  // no path: no replay
  if (r.status != sim::Status::kOk) return kExitUnhealthy;
  return r.complete ? kExitOk : kExitMissionIncomplete;
}

}  // namespace

void AddSteer(CLI::App& app, Action& action) {
  auto o = std::make_shared<SteerOptions>();
  CLI::App* sub = app.add_subcommand(
      "steer",
      "visit waypoints by switching between a gait's permutations, re-planning at each switch, "
      "in one continuous simulation");
  sub->add_option("--controller", o->controller,
                  "controller file or built-in name (best of evolve --symmetric)")
      ->required();
  sub->add_option("--waypoints", o->waypoints,
                  "YAML or JSON list of [x, y] waypoints, m from the start")
      ->required();
  sub->add_option("--tolerance", o->tolerance, "m, a waypoint is reached within this")
      ->capture_default_str();
  sub->add_option("--robot", o->robot, "robot spec file or built-in name")->capture_default_str();
  sub->add_option("--engine", o->engine,
                  std::string("physics engine: ") + sim::kEngineNames.List() + " (default ode)");
  sub->add_option("--max-time", o->max_time,
                  "s, the mission gives up after this long, (0, 3600] (and 1e7 steps)")
      ->capture_default_str();
  sub->add_option("--max-segment", o->max_segment,
                  "s, the longest run of one gait between re-plans")
      ->capture_default_str();
  sub->add_option("--adapt", o->adapt,
                  "share [0, 1] each segment moves its gait's model toward what it did (0: never)")
      ->capture_default_str();
  sub->add_option("--switch-cost", o->switch_cost,
                  "m a plan must gain to switch to another gait than the running one")
      ->capture_default_str();
  sub->add_option("--held-out", o->held_out,
                  "run the mission on this many held-out conditions too (the first of "
                  "tetrabot robustness's set, seed 2011; result.json 'held_out')")
      ->capture_default_str();
  sub->add_option("--conditions", o->conditions,
                  "conditions file for --held-out N (default: tetrabot robustness's; refused "
                  "without --held-out)");
  AddLinkOptions(sub, o->link);
  sub->add_option("--out", o->out, "directory for path.svg, switches.csv, replay.json, result.json")
      ->required();
  sub->callback([o, &action] { action = [o] { return Run(*o); }; });
}

}  // namespace tetrabot::cli
