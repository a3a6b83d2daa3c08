#include "tetrabot/steer/steer.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
#include "tetrabot/io/number.h"
#include "tetrabot/model/spec.h"

namespace tetrabot::steer {
namespace {

constexpr double kPi = std::numbers::pi;
// m, the least progress toward the target a plan must expect
constexpr double kMinProgress = 0.005;

// the angle in (-pi, pi]
double Wrap(double a) {
  a = std::remainder(a, 2 * kPi);
  return a <= -kPi ? a + 2 * kPi : a;
}

// The arc integral: displacement in the start's body frame is
// [[s, -c], [c, s]] v for a body velocity v turning at w for tau.
void Arc(double w, double tau, double& s, double& c) {
  const double a = w * tau;
  if (std::abs(a) < 1e-6) {
    s = tau;
    c = 0.5 * a * tau;
  } else {
    s = std::sin(a) / w;
    c = (1.0 - std::cos(a)) / w;
  }
}

double Distance(const sim::Pose& p, const Point& q) { return std::hypot(q.x - p.x, q.y - p.y); }

bool Finite(const sim::Pose& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw);
}

// x within r, else io::InputError naming `name`; with dt > 0, r's upper
// bound lowered to model::kMaxEpisodeSteps steps of dt where that is less
void CheckSetting(const std::string& name, double x, const SettingRange& r, double dt = 0.0) {
  double hi = r.hi;
  std::string shown = io::Shortest(hi), why;
  if (dt > 0.0 && model::kMaxEpisodeSteps * dt < hi) {
    hi = model::kMaxEpisodeSteps * dt;
    char text[32];
    std::snprintf(text, sizeof text, "%.10g", hi);  // 1e7 x 1e-5 is 100.00000000000001
    shown = text;
    why = " (" + io::Shortest(model::kMaxEpisodeSteps) + " steps of " + io::Shortest(dt) + " s)";
  }
  if (!(std::isfinite(x) && (r.lo_open ? x > r.lo : x >= r.lo) && x <= hi)) {
    throw io::InputError(name + ": " + io::Shortest(x) + " is out of range, allowed " +
                         (r.lo_open ? "(" : "[") + io::Shortest(r.lo) + ", " + shown + "]" +
                         (*r.unit != '\0' ? std::string(" ") + r.unit : "") + why);
  }
}

}  // namespace

std::array<control::Permutation, kGaits> GaitPermutations() {
  return {{{0, 1, 2, 3}, {0, 2, 3, 1}, {0, 3, 1, 2}, {0, 1, 3, 2}, {0, 2, 1, 3}, {0, 3, 2, 1}}};
}

control::Controller Permuted(const control::Controller& c, const control::Permutation& p) {
  control::Controller out = c;
  for (int i = 0; i < model::kMotors; ++i) out.permutation[i] = c.permutation[p[i]];
  return out;
}

sim::Pose Predict(const GaitModel& g, const sim::Pose& from, double duration) {
  double s = 0, c = 0;
  Arc(g.turn_rate, duration, s, c);
  const double bx = s * g.vx - c * g.vy, by = c * g.vx + s * g.vy;  // start's body frame
  const double cy = std::cos(from.yaw), sy = std::sin(from.yaw);
  return sim::Pose{from.x + cy * bx - sy * by, from.y + sy * bx + cy * by,
                   Wrap(from.yaw + g.turn_rate * duration)};
}

void FitVelocity(double dx, double dy, double turn_rate, double duration, double& vx, double& vy) {
  double s = 0, c = 0;
  Arc(turn_rate, duration, s, c);
  const double det = s * s + c * c;
  if (!(det > 1e-12 * duration * duration)) {  // whole turns: no arc to fit
    vx = dx / duration;
    vy = dy / duration;
    return;
  }
  vx = (s * dx + c * dy) / det;
  vy = (-c * dx + s * dy) / det;
}

void Validate(const SteerSettings& s, double dt, const SettingNames& names) {
  if (!(dt > 0.0)) throw std::invalid_argument("steer::Validate: dt must be > 0");
  CheckSetting(names.tolerance, s.tolerance_m, kToleranceRange);
  CheckSetting(names.measure, s.measure_s, kMeasureRange, dt);
  CheckSetting(names.max_time, s.max_time_s, kMaxTimeRange, dt);
  CheckSetting(names.max_segment, s.max_segment_s, kMaxSegmentRange);
  CheckSetting("min segment", s.min_segment_s, {0.0, s.max_segment_s, true, "s"});
  CheckSetting("check interval", s.check_s, {0.0, s.min_segment_s, true, "s"});
  if (s.record_stride < 1) throw io::InputError("record stride: must be >= 1");
  CheckSetting(names.adapt, s.adapt, kAdaptRange);
  CheckSetting(names.switch_cost, s.switch_cost_m, kSwitchCostRange);
}

std::vector<GaitModel> MeasureGaits(const model::Model& model, const control::Controller& c,
                                    const SteerSettings& s) {
  std::vector<GaitModel> out;
  sim::EpisodeSettings es = s.episode;
  es.record_stride = s.record_stride;
  for (const control::Permutation& p : GaitPermutations()) {
    sim::Mission mission(model, es);
    const control::Controller pc = Permuted(c, p);
    std::vector<sim::Sample> samples;
    const sim::Segment seg = mission.Run(pc, s.measure_s, &samples);
    GaitModel g;
    g.permutation = p;
    g.status = seg.status;
    g.reason = seg.reason;
    if (g.healthy()) {
      // the turn unwrapped over the recorded samples (each stride turns far
      // less than half a turn)
      double turned = 0, last = seg.start.yaw;
      auto add = [&](double yaw) {
        turned += Wrap(yaw - last);
        last = yaw;
      };
      for (const sim::Sample& smp : samples) {
        const sim::Mat3 r = smp.frame.orientation.toRotationMatrix();
        add(std::atan2(r(1, 0), r(0, 0)));
      }
      add(seg.end.yaw);
      const double T = seg.end_s - seg.start_s;
      g.turn_rate = turned / T;
      const double wx = seg.end.x - seg.start.x, wy = seg.end.y - seg.start.y;
      const double cy = std::cos(seg.start.yaw), sy = std::sin(seg.start.yaw);
      const double dx = cy * wx + sy * wy, dy = -sy * wx + cy * wy;
      FitVelocity(dx, dy, g.turn_rate, T, g.vx, g.vy);
      g.distance_m = std::hypot(dx, dy);
      g.heading_deg = std::atan2(dy, dx) * 180 / kPi;
    }
    out.push_back(g);
  }
  return out;
}

Choice Plan(const std::vector<GaitModel>& gaits, const sim::Pose& from, const Point& target,
            const SteerSettings& s, int current) {
  Choice best;
  double best_cost = INFINITY;
  bool any = false;
  const int n = std::max(1, static_cast<int>(std::floor(s.max_segment_s / s.min_segment_s + 1e-9)));
  for (int g = 0; g < static_cast<int>(gaits.size()); ++g) {
    if (!gaits[g].healthy()) continue;
    for (int k = 1; k <= n; ++k) {
      const double tau = k * s.min_segment_s;
      const sim::Pose end = Predict(gaits[g], from, tau);
      const double miss = Distance(end, target);
      const double cost = miss + (current >= 0 && g != current ? s.switch_cost_m : 0.0);
      if (!any || cost < best_cost) {
        best = Choice{g, tau, end, miss};
        best_cost = cost;
        any = true;
      }
    }
  }
  if (!any) throw std::invalid_argument("steer::Plan: no healthy gait");
  return best;
}

MissionResult RunMission(const model::Model& model, const control::Controller& c,
                         const std::vector<Point>& waypoints, const SteerSettings& s) {
  if (waypoints.empty()) throw std::invalid_argument("steer::RunMission: no waypoints");
  MissionResult r;
  r.measured = MeasureGaits(model, c, s);
  r.gaits = r.measured;
  sim::EpisodeSettings es = s.episode;
  es.record_stride = s.record_stride;
  sim::Mission mission(model, es);
  r.dt_s = mission.dt();
  r.start = mission.pose();
  // a robot that blew up while settling: the waypoints are offsets from
  // where it was placed (every pose recorded is finite)
  if (!Finite(r.start)) r.start = sim::Pose{0.0, 0.0, s.episode.start_yaw};
  // the last finite pose of the mission (a blow-up's pose is not finite)
  sim::Pose last = r.start;
  for (const Point& w : waypoints) {
    WaypointResult wr;
    wr.target = Point{r.start.x + w.x, r.start.y + w.y};
    wr.miss_m = INFINITY;
    r.waypoints.push_back(wr);
  }
  bool any_healthy = false;
  for (const GaitModel& g : r.gaits) any_healthy = any_healthy || g.healthy();
  if (!any_healthy) {  // the first gait's failure (each of the six failed)
    r.status = r.gaits[0].status;
    r.reason = "no gait was healthy when measured (" + std::string(sim::ToString(r.status)) + ": " +
               r.gaits[0].reason + ")";
  }
  std::vector<control::Controller> controllers;
  for (const GaitModel& g : r.gaits) controllers.push_back(Permuted(c, g.permutation));

  size_t target = 0;
  int current = -1;  // the running gait
  // the checks happen on the step grid: whole steps per check
  const double dt = mission.dt();
  const long check_steps = std::max(1L, std::lround(s.check_s / dt));
  while (any_healthy && target < waypoints.size() && mission.healthy() &&
         mission.time() < s.max_time_s) {
    WaypointResult& w = r.waypoints[target];
    Choice plan = Plan(r.gaits, mission.pose(), w.target, s, current);
    // learned models that expect no progress (a gait that stalled once is
    // learned as standing still, and then never tried again): forget what
    // was learned and plan with the measured models
    if (plan.predicted_miss_m > Distance(mission.pose(), w.target) - kMinProgress) {
      r.gaits = r.measured;
      plan = Plan(r.gaits, mission.pose(), w.target, s, current);
      ++r.resets;
    }
    current = plan.gait;
    Switch sw;
    sw.t_s = mission.time();
    sw.gait = plan.gait;
    sw.permutation = r.gaits[plan.gait].permutation;
    sw.waypoint = static_cast<int>(target);
    sw.planned_s = plan.duration_s;
    sw.from = mission.pose();
    sw.predicted = plan.predicted;
    const long planned_steps = std::lround(plan.duration_s / dt);
    const long first_step = mission.steps();
    long ran = 0;  // steps run (a failure stops its check's short)
    bool reached = false;
    double turned = 0.0;  // rad, the yaw's change over the segment, unwrapped check by check
    double last_yaw = sw.from.yaw;
    while (ran < planned_steps && mission.healthy() && mission.time() < s.max_time_s) {
      const long k = std::min(check_steps, planned_steps - ran);
      mission.Run(controllers[plan.gait], k * dt, s.keep_path ? &r.samples : nullptr);
      ran = mission.steps() - first_step;
      // failed (it stays so): a speed's pose is finite, a blow-up's not
      if (Finite(mission.pose())) last = mission.pose();
      if (!mission.healthy()) break;
      turned += Wrap(last.yaw - last_yaw);
      last_yaw = last.yaw;
      const double d = Distance(last, w.target);
      if (d < w.miss_m) {
        w.miss_m = d;
        w.reached_s = mission.time();
      }
      if (d <= s.tolerance_m) {
        reached = true;
        break;
      }
    }
    sw.ran_s = ran * dt;
    sw.to = last;
    sw.model = r.gaits[plan.gait];
    r.switches.push_back(sw);
    // learn what the gait does here
    if (s.adapt > 0 && mission.healthy() && sw.ran_s >= s.min_segment_s - dt / 2) {
      GaitModel& g = r.gaits[plan.gait];
      // the turn over the segment: the end's yaw against the start's while
      // under half a turn (where the two agree), else the unwrapped sum (a
      // long segment that turned 240 degrees did not turn -120)
      const double turn =
          (std::abs(turned) < kPi ? Wrap(sw.to.yaw - sw.from.yaw) : turned) / sw.ran_s;
      const double wx = sw.to.x - sw.from.x, wy = sw.to.y - sw.from.y;
      const double cy = std::cos(sw.from.yaw), sy = std::sin(sw.from.yaw);
      double vx = 0, vy = 0;
      FitVelocity(cy * wx + sy * wy, -sy * wx + cy * wy, turn, sw.ran_s, vx, vy);
      g.vx += s.adapt * (vx - g.vx);
      g.vy += s.adapt * (vy - g.vy);
      g.turn_rate += s.adapt * (turn - g.turn_rate);
    }
    if (reached) {
      w.reached = true;
      ++target;
    }
  }
  r.duration_s = mission.time();
  if (!mission.healthy()) {
    r.status = mission.status();
    r.reason = mission.reason();
  } else if (target < waypoints.size() && r.reason.empty()) {
    r.reason = "time cap: " + io::Shortest(s.max_time_s) + " s reached with " +
               std::to_string(waypoints.size() - target) + " waypoint(s) left";
  }
  // the waypoints never aimed at (and the one aimed at when it stopped):
  // their distance at the end, from the last finite pose
  for (size_t i = target; i < r.waypoints.size(); ++i) {
    WaypointResult& w = r.waypoints[i];
    const double d = Distance(last, w.target);
    if (!(w.miss_m <= d)) {
      w.miss_m = d;
      w.reached_s = r.duration_s;
    }
  }
  r.complete = target == waypoints.size();
  return r;
}

MissionResult RunMissionOn(const robust::ConditionsSpec& spec, const robust::Condition& condition,
                           const model::RobotSpec& robot, const control::Controller& c,
                           const std::vector<Point>& waypoints, const SteerSettings& s,
                           const std::string& source) {
  const robust::Setup setup = robust::Apply(spec, condition, robot, s.episode, source);
  const model::Model m = model::Compile(setup.robot, source);
  SteerSettings cs = s;
  cs.episode = setup.settings;
  cs.keep_path = false;
  return RunMission(m, robust::Delayed(c, setup.latency), waypoints, cs);
}

std::vector<Point> ParseWaypoints(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw io::InputError(source + ":" + std::to_string(e.mark.line + 1) + ":" +
                         std::to_string(e.mark.column + 1) + ": malformed YAML: " + e.msg);
  }
  const std::string expected = "expected a list of [x, y] waypoints in m relative to the start";
  if (!root.IsSequence()) throw io::InputError(source + ": " + expected);
  const size_t n = root.size();
  if (n < 1 || n > static_cast<size_t>(kMaxWaypoints)) {
    throw io::InputError(source + ": " + std::to_string(n) + " waypoints, allowed 1 to " +
                         std::to_string(kMaxWaypoints));
  }
  std::vector<Point> out;
  for (size_t i = 0; i < n; ++i) {
    const YAML::Node item = root[i];
    const std::string where = source + ": waypoint " + std::to_string(i + 1);
    if (!item.IsSequence() || item.size() != 2 || !item[0].IsScalar() || !item[1].IsScalar()) {
      throw io::InputError(where + ": expected [x, y] in m");
    }
    double xy[2];
    for (int k = 0; k < 2; ++k) {
      try {
        xy[k] = item[k].as<double>();
      } catch (const YAML::Exception&) {
        throw io::InputError(where + ": '" + item[k].Scalar() + "' is not a number (m)");
      }
      if (!(std::isfinite(xy[k]) && std::abs(xy[k]) <= kMaxWaypointOffset)) {
        throw io::InputError(where + ": " + (k == 0 ? "x" : "y") + " = " + item[k].Scalar() +
                             " is out of range, allowed [-" + io::Shortest(kMaxWaypointOffset) +
                             ", " + io::Shortest(kMaxWaypointOffset) + "] m");
      }
    }
    out.push_back(Point{xy[0], xy[1]});
  }
  return out;
}

std::vector<Point> LoadWaypoints(const std::string& path) {
  return ParseWaypoints(io::ReadTextFile(path), path);
}

}  // namespace tetrabot::steer
