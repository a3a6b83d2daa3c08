// Experiment kinds "best-gait" (paper III.A) and "prototype-gait" (III.B).
#include <algorithm>
#include <cmath>

#include "kinds.h"
#include "tetrabot/analysis/directions.h"
#include "tetrabot/analysis/gait.h"
#include "tetrabot/analysis/power.h"
#include "tetrabot/analysis/resonance.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/sim/episode.h"

namespace tetrabot::experiment {

namespace {

constexpr double kPi = 3.14159265358979323846;

Json GaitJson(const analysis::GaitShares& g) {
  return Json{{"label", g.label},     {"airborne", g.airborne}, {"sliding", g.sliding},
              {"resting", g.resting}, {"rolling", g.rolling},   {"samples", g.samples}};
}

Json EpisodeJson(const sim::EpisodeResult& r) {
  return Json{{"healthy", r.healthy()},
              {"status", sim::ToString(r.status)},
              {"reason", r.reason},
              {"duration_s", r.duration},
              {"distance_cm", r.distance * 100},
              {"speed_m_per_min", r.speed},
              {"heading_deg", r.heading},
              {"yaw_deg", r.yaw},
              {"max_hop_cm", r.max_hop * 100},
              {"airborne_fraction", r.airborne_fraction},
              {"solver_warnings", r.solver_warnings}};
}

Json PathJson(const std::vector<sim::Sample>& samples, double every_s) {
  Json x = Json::array();
  Json y = Json::array();
  double next = 0;
  if (samples.empty()) return Json{{"x_m", x}, {"y_m", y}};
  const auto& start = samples.front().frame.position;
  for (const sim::Sample& s : samples) {
    if (s.t + 1e-9 < next && &s != &samples.back()) continue;
    x.push_back(std::round((s.frame.position.x() - start.x()) * 1e5) / 1e5);
    y.push_back(std::round((s.frame.position.y() - start.y()) * 1e5) / 1e5);
    next += every_s;
  }
  return Json{{"x_m", x}, {"y_m", y}};
}

Json PowerJson(const analysis::PowerResult& p) {
  return Json{{"healthy", p.healthy},
              {"duration_s", p.duration_s},
              {"mean_power_w", p.mean_power_w},
              {"standing_power_w", p.standing_power_w},
              {"motor_mean_power_w", p.motor_mean_power_w},
              {"speed_m_per_min", p.speed_m_min},
              {"cost_of_transport",
               std::isfinite(p.cost_of_transport) ? Json(p.cost_of_transport) : Json(nullptr)},
              {"battery_energy_wh", p.battery_energy_wh},
              {"battery_life_h", p.battery_life_h},
              {"voltage_limited_fraction", p.voltage_limited_fraction}};
}

Json MatchJson(double f, const std::vector<analysis::NaturalFrequency>& natural) {
  const analysis::NaturalMatch m = analysis::MatchNatural(f, natural);
  if (m.index < 0) return Json{{"frequency_hz", f}, {"natural", nullptr}};
  return Json{{"frequency_hz", f},
              {"natural", natural[m.index].label},
              {"natural_hz", natural[m.index].frequency_hz},
              {"multiple", m.multiple},
              {"ratio", m.ratio}};
}

}  // namespace

Json RunBestGait(Context& c) {
  const Experiment& e = c.experiment;
  const ControllerRef ref = e.Controller("controller");
  // the resonance analysis leaves out a 2 s transient and needs 1 s more
  const double duration = e.Number("duration", 3.5, 3600);
  const double power_duration = e.Number("power_duration", 1, 3600);
  if (c.check_only) return Json();
  const ResolvedController rc = ResolveRef(c, ref);
  c.board.Begin(e.name, 3);

  c.board.Set("episode", "simulating");
  sim::EpisodeSettings s;
  s.duration = duration;
  s.record_stride = 1;
  std::vector<sim::Sample> samples;
  const sim::EpisodeResult r = sim::RunEpisode(c.model, rc.controller, s, &samples);
  const analysis::GaitShares gait = analysis::ClassifyGait(c.model, samples);
  c.board.Done("episode");
  if (c.Interrupted()) throw Interrupted{};

  c.board.Set("resonance", "natural frequencies and spectra");
  const std::vector<analysis::NaturalFrequency> natural =
      analysis::NaturalFrequencies(c.model, true);
  analysis::DriveOptions d;
  d.duration = duration;
  const analysis::DriveResult drive = analysis::AnalyzeDrive(c.model, rc.controller, d);
  Json motors = Json::array();
  for (int i = 0; i < model::kMotors; ++i) {
    const analysis::MotorResonance& m = drive.motors[i];
    motors.push_back(Json{{"motor", i},
                          {"genes", MatchJson(m.term.frequency_hz, natural)},
                          {"angle", MatchJson(m.angle.frequency_hz, natural)},
                          {"spring_length", MatchJson(m.spring_length.frequency_hz, natural)}});
  }
  Json nat = Json::array();
  for (const auto& n : natural) {
    nat.push_back(Json{{"label", n.label}, {"source", n.source}, {"frequency_hz", n.frequency_hz}});
  }
  const Json sphere = MatchJson(drive.sphere.frequency_hz, natural);
  const bool resonant = sphere.contains("ratio") && sphere["multiple"].get<double>() == 1.0 &&
                        std::fabs(sphere["ratio"].get<double>() - 1.0) <= 0.05;
  c.board.Done("resonance");
  if (c.Interrupted()) throw Interrupted{};

  c.board.Set("power", "20 s of power");
  analysis::PowerOptions po;
  po.duration = power_duration;
  const analysis::PowerResult power = analysis::AnalyzePower(c.model, rc.controller, po);
  c.board.Done("power");

  return Json{{"settings", Json{{"duration_s", duration}, {"power_duration_s", power_duration}}},
              {"controller", rc.ToJson()},
              {"episode", EpisodeJson(r)},
              {"gait", GaitJson(gait)},
              {"path", PathJson(samples, 0.05)},
              {"resonance",
               Json{{"natural", nat},
                    {"motors", motors},
                    {"sphere", sphere},
                    {"resonant", resonant},
                    {"rule", "sphere's dominant frequency within 5 % of a natural frequency"}}},
              {"power", PowerJson(power)}};
}

Json RunPrototypeGait(Context& c) {
  const Experiment& e = c.experiment;
  const ControllerRef ref = e.Controller("controller");
  const double duration = e.Number("duration", 1, 3600);
  const double step_hz = e.Number("frequency_step_hz", 0.001, 10);
  const double window = e.Number("window_s", 0.1, 600);
  const double power_duration = e.Number("power_duration", 1, 3600);
  if (c.check_only) return Json();
  const ResolvedController rc = ResolveRef(c, ref);
  c.board.Begin(e.name, 5);

  // one common frequency for every term, as the paper did for the prototype
  // ("the already very similar frequencies of the different sine waves were
  // rounded to make them equal"). Evolved frequencies need not be similar, so
  // the candidates are the terms' own frequencies rounded to the step, and the
  // one whose controller goes farthest in 7.5 s is taken; every candidate's
  // distance is reported, and the amplitude-weighted spread says how similar
  // the frequencies were to begin with.
  const control::Controller& evolved = rc.controller;
  const int n = evolved.sines_per_motor;
  double sum_w = 0;
  double sum_wf = 0;
  double sum_wff = 0;
  std::vector<double> candidates;
  Json original = Json::array();
  for (int m = 0; m < model::kMotors; ++m) {
    Json terms = Json::array();
    for (int t = 0; t < n; ++t) {
      const double b = std::fabs(evolved.genome[control::GeneIndex(n, m, t, control::kAmplitude)]);
      const double f = evolved.genome[control::GeneIndex(n, m, t, control::kFrequency)] / (2 * kPi);
      sum_w += b;
      sum_wf += b * f;
      sum_wff += b * f * f;
      const double rounded = std::round(f / step_hz) * step_hz;
      if (rounded > 0 &&
          std::find(candidates.begin(), candidates.end(), rounded) == candidates.end()) {
        candidates.push_back(rounded);
      }
      terms.push_back(Json{{"frequency_hz", f}, {"amplitude_rad", b}});
    }
    original.push_back(terms);
  }
  std::sort(candidates.begin(), candidates.end());
  const double mean_hz = sum_w > 0 ? sum_wf / sum_w : 0.0;
  const double spread_hz =
      sum_w > 0 ? std::sqrt(std::max(0.0, sum_wff / sum_w - mean_hz * mean_hz)) : 0.0;
  auto with_frequency = [&](double hz) {
    control::Controller x = evolved;
    for (int m = 0; m < model::kMotors; ++m) {
      for (int t = 0; t < n; ++t) {
        x.genome[control::GeneIndex(n, m, t, control::kFrequency)] = 2 * kPi * hz;
      }
    }
    return x;
  };
  c.board.Set("frequency", "candidates");
  std::vector<sim::EpisodeResult> tried(candidates.size());
  ParallelFor(static_cast<int>(candidates.size()), c.threads, [&](int i) {
    tried[i] = sim::RunEpisode(c.model, with_frequency(candidates[i]), sim::EpisodeSettings{});
  });
  double common_hz = candidates.empty() ? 0.0 : candidates[0];
  double best_cm = -1;
  Json candidate_json = Json::array();
  for (size_t i = 0; i < candidates.size(); ++i) {
    const double cm = tried[i].healthy() ? tried[i].distance * 100 : 0.0;
    candidate_json.push_back(Json{{"frequency_hz", candidates[i]}, {"distance_7_5s_cm", cm}});
    if (cm > best_cm) {
      best_cm = cm;
      common_hz = candidates[i];
    }
  }
  const control::Controller proto = with_frequency(common_hz);

  c.board.Set("original", "7.5 s");
  sim::EpisodeSettings s7;
  const sim::EpisodeResult before = sim::RunEpisode(c.model, rc.controller, s7);
  const sim::EpisodeResult rounded = sim::RunEpisode(c.model, proto, s7);
  c.board.Done("original");
  if (c.Interrupted()) throw Interrupted{};

  c.board.Set("long run", std::to_string(static_cast<int>(duration)) + " s");
  sim::EpisodeSettings s;
  s.duration = duration;
  s.record_stride = 10;
  std::vector<sim::Sample> samples;
  const sim::EpisodeResult r = sim::RunEpisode(c.model, proto, s, &samples);
  const analysis::PathShape path = analysis::AnalyzePath(samples, window);
  const analysis::GaitShares gait = analysis::ClassifyGait(c.model, samples);
  c.board.Done("long run");
  if (c.Interrupted()) throw Interrupted{};

  c.board.Set("permutations", "three base rotations");
  const analysis::DirectionsResult dirs =
      analysis::AnalyzeDirections(c.model, proto, duration, false);
  Json perms = Json::array();
  for (const analysis::DirectionRun& d : dirs.runs) {
    Json px = Json::array();
    Json py = Json::array();
    const size_t stride = std::max<size_t>(1, d.path_x.size() / 400);
    for (size_t i = 0; i < d.path_x.size(); i += stride) {
      px.push_back(std::round(d.path_x[i] * 1e5) / 1e5);
      py.push_back(std::round(d.path_y[i] * 1e5) / 1e5);
    }
    perms.push_back(Json{{"permutation", d.permutation},
                         {"healthy", d.healthy},
                         {"distance_cm", d.distance_m * 100},
                         {"speed_m_per_min", d.distance_m / duration * 60},
                         {"heading_deg", d.heading_deg},
                         {"path", Json{{"x_m", px}, {"y_m", py}}}});
  }
  c.board.Done("permutations");
  if (c.Interrupted()) throw Interrupted{};

  c.board.Set("power", "20 s of power");
  analysis::PowerOptions po;
  po.duration = power_duration;
  const analysis::PowerResult power = analysis::AnalyzePower(c.model, proto, po);
  c.board.Done("power");

  const char* bends = path.curvature_per_m > 0   ? "left"
                      : path.curvature_per_m < 0 ? "right"
                                                 : "straight";
  return Json{{"settings", Json{{"duration_s", duration},
                                {"frequency_step_hz", step_hz},
                                {"window_s", window},
                                {"power_duration_s", power_duration}}},
              {"controller", rc.ToJson()},
              {"original_frequencies", original},
              {"weighted_mean_hz", mean_hz},
              {"weighted_spread_hz", spread_hz},
              {"candidates", candidate_json},
              {"common_frequency_hz", common_hz},
              {"prototype_controller", Json::parse(control::ToJson(proto))},
              {"original_7_5s", EpisodeJson(before)},
              {"rounded_7_5s", EpisodeJson(rounded)},
              {"episode", EpisodeJson(r)},
              {"gait", GaitJson(gait)},
              {"path_shape", Json{{"length_m", path.length_m},
                                  {"net_heading_deg", path.net_heading_deg},
                                  {"curvature_per_m", path.curvature_per_m},
                                  {"turn_deg", path.turn_deg},
                                  {"heading_spread_deg", path.heading_spread_deg},
                                  {"curves", bends},
                                  {"window_heading_deg", path.window_heading_deg}}},
              {"path", PathJson(samples, 0.25)},
              {"permutations", perms},
              {"gaps_deg", dirs.gaps_deg},
              {"power", PowerJson(power)}};
}

}  // namespace tetrabot::experiment
