// Experiment kinds "best-gait" (paper III.A) and "prototype-gait" (III.B).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "kinds.h"
#include "tetrabot/analysis/directions.h"
#include "tetrabot/analysis/gait.h"
#include "tetrabot/analysis/power.h"
#include "tetrabot/analysis/resonance.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/io/number.h"
#include "tetrabot/records/experiments.h"
#include "tetrabot/sim/episode.h"

namespace tetrabot::experiment {

namespace {

// a share as "5 %"
std::string Percent(double share) { return io::Shortest(100 * share) + " %"; }

// the path every `every_s` (and its last point), relative to the start,
// rounded to 0.01 mm: a figure needs no more
records::PathXY PathOf(const std::vector<sim::Sample>& samples, double every_s) {
  records::PathXY p;
  double next = 0;
  if (samples.empty()) return p;
  const auto& start = samples.front().frame.position;
  for (const sim::Sample& s : samples) {
    if (s.t + 1e-9 < next && &s != &samples.back()) continue;
    p.x_m.push_back(std::round((s.frame.position.x() - start.x()) * 1e5) / 1e5);
    p.y_m.push_back(std::round((s.frame.position.y() - start.y()) * 1e5) / 1e5);
    next += every_s;
  }
  return p;
}

}  // namespace

records::BestGaitResult RunBestGait(Context& c) {
  const Experiment& e = c.experiment;
  const ControllerRef ref = e.Controller("controller");
  // the resonance analysis leaves out a 2 s transient and needs 1 s more
  const double duration = EpisodeDuration(c, "duration", 3.5, 3600);
  const double power_duration = EpisodeDuration(c, "power_duration", 1, 3600);
  if (c.check_only) return {};
  const ResolvedController rc = ResolveRef(c, ref);
  c.board.Begin(e.name, 3);

  c.board.Set("episode", "simulating");
  sim::EpisodeSettings s;
  s.engine = c.engine;
  s.duration = duration;
  s.record_stride = 1;
  std::vector<sim::Sample> samples;
  const sim::EpisodeResult r = sim::RunEpisode(c.model, rc.controller, s, &samples);
  const analysis::GaitShares gait = analysis::ClassifyGait(c.model, samples);
  c.board.Done("episode");
  if (c.Interrupted()) throw Interrupted{};

  c.board.Set("resonance", "natural frequencies and spectra");
  const std::vector<analysis::NaturalFrequency> natural =
      analysis::NaturalFrequencies(c.model, true, c.engine);
  analysis::DriveOptions d;
  d.engine = c.engine;
  d.duration = duration;
  const analysis::DriveResult drive = analysis::AnalyzeDrive(c.model, rc.controller, d);
  records::BestGaitResult out;
  records::ResonanceRecord& res = out.resonance;
  res.natural = natural;
  for (int i = 0; i < model::kMotors; ++i) {
    const analysis::MotorResonance& m = drive.motors[i];
    res.motors.push_back({i, records::Match(m.term.frequency_hz, natural),
                          records::Match(m.angle.frequency_hz, natural),
                          records::Match(m.spring_length.frequency_hz, natural)});
  }
  res.sphere = records::Match(drive.sphere.frequency_hz, natural);
  // the sphere near a natural frequency itself (not a half or a double of it)
  res.resonant = analysis::IsNear(analysis::MatchNatural(drive.sphere.frequency_hz, natural)) &&
                 res.sphere.multiple == 1.0;
  res.rule = "sphere's dominant frequency within " + Percent(analysis::kNearNaturalTolerance) +
             " of a natural frequency";
  c.board.Done("resonance");
  if (c.Interrupted()) throw Interrupted{};

  c.board.Set("power", "20 s of power");
  analysis::PowerOptions po;
  po.engine = c.engine;
  po.duration = power_duration;
  const analysis::PowerResult power = analysis::AnalyzePower(c.model, rc.controller, po);
  c.board.Done("power");

  out.duration_s = duration;
  out.power_duration_s = power_duration;
  out.controller = rc.ToRecord();
  out.episode = r;
  out.gait = gait;
  out.path = PathOf(samples, 0.05);
  out.power = power;
  return out;
}

records::PrototypeGaitResult RunPrototypeGait(Context& c) {
  const Experiment& e = c.experiment;
  const ControllerRef ref = e.Controller("controller");
  const double duration = EpisodeDuration(c, "duration", 1, 3600);
  const double step_hz = e.Number("frequency_step_hz", 0.001, 10);
  const double window = e.Number("window_s", 0.1, 600);
  const double power_duration = EpisodeDuration(c, "power_duration", 1, 3600);
  if (c.check_only) return {};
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
  records::PrototypeGaitResult out;
  for (int m = 0; m < model::kMotors; ++m) {
    std::vector<records::TermFrequency> terms;
    for (int t = 0; t < n; ++t) {
      const double b = std::fabs(evolved.genome[control::GeneIndex(n, m, t, control::kAmplitude)]);
      const double f =
          evolved.genome[control::GeneIndex(n, m, t, control::kFrequency)] / (2 * std::numbers::pi);
      sum_w += b;
      sum_wf += b * f;
      sum_wff += b * f * f;
      const double rounded = std::round(f / step_hz) * step_hz;
      if (rounded > 0 &&
          std::find(candidates.begin(), candidates.end(), rounded) == candidates.end()) {
        candidates.push_back(rounded);
      }
      terms.push_back({f, b});
    }
    out.original_frequencies.push_back(terms);
  }
  std::sort(candidates.begin(), candidates.end());
  const double mean_hz = sum_w > 0 ? sum_wf / sum_w : 0.0;
  const double spread_hz =
      sum_w > 0 ? std::sqrt(std::max(0.0, sum_wff / sum_w - mean_hz * mean_hz)) : 0.0;
  auto with_frequency = [&](double hz) {
    control::Controller x = evolved;
    for (int m = 0; m < model::kMotors; ++m) {
      for (int t = 0; t < n; ++t) {
        x.genome[control::GeneIndex(n, m, t, control::kFrequency)] = 2 * std::numbers::pi * hz;
      }
    }
    return x;
  };
  c.board.Set("frequency", "candidates");
  std::vector<sim::EpisodeResult> tried(candidates.size());
  sim::EpisodeSettings candidate;
  candidate.engine = c.engine;
  ParallelFor(static_cast<int>(candidates.size()), c.threads, [&](int i) {
    tried[i] = sim::RunEpisode(c.model, with_frequency(candidates[i]), candidate);
  });
  double common_hz = candidates.empty() ? 0.0 : candidates[0];
  double best_cm = -1;

  for (size_t i = 0; i < candidates.size(); ++i) {
    const double cm = tried[i].healthy() ? tried[i].distance_m * 100 : 0.0;
    out.candidates.push_back({candidates[i], cm});
    if (cm > best_cm) {
      best_cm = cm;
      common_hz = candidates[i];
    }
  }
  const control::Controller proto = with_frequency(common_hz);

  c.board.Set("original", "7.5 s");
  sim::EpisodeSettings s7;
  s7.engine = c.engine;
  const sim::EpisodeResult before = sim::RunEpisode(c.model, rc.controller, s7);
  const sim::EpisodeResult rounded = sim::RunEpisode(c.model, proto, s7);
  c.board.Done("original");
  if (c.Interrupted()) throw Interrupted{};

  c.board.Set("long run", std::to_string(static_cast<int>(duration)) + " s");
  sim::EpisodeSettings s;
  s.engine = c.engine;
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
      analysis::AnalyzeDirections(c.model, proto, duration, false, c.engine);
  for (const analysis::DirectionRun& d : dirs.runs) {
    records::PermutationRun run{.permutation = d.permutation,
                                .healthy = d.healthy,
                                .distance_cm = d.distance_m * 100,
                                .speed_m_per_min = d.distance_m / duration * 60,
                                .heading_deg = d.heading_deg,
                                .path = {}};
    const size_t stride = std::max<size_t>(1, d.path_x.size() / 400);
    for (size_t i = 0; i < d.path_x.size(); i += stride) {
      run.path.x_m.push_back(std::round(d.path_x[i] * 1e5) / 1e5);
      run.path.y_m.push_back(std::round(d.path_y[i] * 1e5) / 1e5);
    }
    out.permutations.push_back(run);
  }
  c.board.Done("permutations");
  if (c.Interrupted()) throw Interrupted{};

  c.board.Set("power", "20 s of power");
  analysis::PowerOptions po;
  po.engine = c.engine;
  po.duration = power_duration;
  const analysis::PowerResult power = analysis::AnalyzePower(c.model, proto, po);
  c.board.Done("power");

  out.duration_s = duration;
  out.frequency_step_hz = step_hz;
  out.window_s = window;
  out.power_duration_s = power_duration;
  out.controller = rc.ToRecord();
  out.weighted_mean_hz = mean_hz;
  out.weighted_spread_hz = spread_hz;
  out.common_frequency_hz = common_hz;
  out.prototype_controller = io::Json::parse(control::ToJson(proto));
  out.original_7_5s = before;
  out.rounded_7_5s = rounded;
  out.episode = r;
  out.gait = gait;
  out.path_shape.shape = path;
  out.path = PathOf(samples, 0.25);
  out.gaps_deg = dirs.gaps_deg;
  out.power = power;
  return out;
}

}  // namespace tetrabot::experiment
