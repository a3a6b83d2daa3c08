// The report of one evolve run directory: fitness history, convergence, the
// best controller's motor signals, its path, and its gait in 3D.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>
#include <sstream>

#include "report_parts.h"
#include "tetrabot/analysis/gait.h"
#include "tetrabot/analysis/resonance.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/formats/replay.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
#include "tetrabot/io/svg.h"
#include "tetrabot/model/paper.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/optimise/run.h"
#include "tetrabot/records/run.h"
#include "tetrabot/sim/episode.h"
#include "tetrabot/viewer/viewer.h"

namespace tetrabot::report {

namespace fs = std::filesystem;

namespace {

// a fitness in cm, or "unhealthy"
std::string FitnessCm(const optimise::Evaluation& e) {
  return e.healthy ? Fmt(e.fitness * 100, 2) + " cm" : "unhealthy";
}

// The run's final best and population in its engine and in the verify
// engine (result.json's verify block): how much of the gait is the engine's.
void VerifySection(Document& d, const optimise::Verification& v, double duration) {
  const std::string run = sim::ToString(v.run_engine), other = sim::ToString(v.engine);
  const optimise::VerifiedPopulation& p = v.population;
  d.Heading(2, "Verified in " + other);
  d.Paragraph("The final best and the final population of " + std::to_string(p.count) +
              " re-evaluated in " + other + " (" + Fmt(duration, 1) +
              " s episodes from rest, settled in " + other + "); the run's own fitness is " + run +
              "'s.");
  d.Table(
      {"quantity", "in " + run + " (the run)", "in " + other},
      {{"best", FitnessCm(v.best.run), FitnessCm(v.best.verify)},
       {"population: healthy", std::to_string(p.run_healthy) + " of " + std::to_string(p.count),
        std::to_string(p.healthy) + " of " + std::to_string(p.count)},
       {"population: mean", Fmt(p.run_mean * 100, 2) + " cm", Fmt(p.mean * 100, 2) + " cm"},
       {"population: median", Fmt(p.run_median * 100, 2) + " cm", Fmt(p.median * 100, 2) + " cm"},
       {"fittest " + std::to_string(v.fittest.count) + " distinct: mean",
        Fmt(v.fittest.run_mean * 100, 2) + " cm",
        Fmt(v.fittest.mean * 100, 2) + " cm" +
            (v.fittest.ratio ? " (" + Fmt(*v.fittest.ratio * 100, 0) + " %)" : std::string())}});
  d.Paragraph("Over the " + std::to_string(p.healthy_in_both) +
              " members healthy in both engines: median fitness ratio " + other + "/" + run + " " +
              (p.median_ratio ? Fmt(*p.median_ratio, 3) : std::string("undefined")) +
              ", Spearman rank correlation " +
              (p.spearman ? Fmt(*p.spearman, 3) : std::string("undefined")) +
              ". Every member's pair is in verify.json.");
}

// The final best over the held-out conditions (result.json's held_out
// block, a run scored over randomised conditions): what its fitness is worth
// on robots and starts it was not evolved on.
void HeldOutSection(Document& d, const robust::HeldOutFigures& h) {
  const robust::Spread& s = h.distance;
  const auto cm = [](double m) { return Fmt(m * 100, 2) + " cm"; };
  d.Heading(2, "Robustness on held-out conditions");
  d.Paragraph("The final best in " + std::to_string(h.distances.size()) +
              " conditions drawn from the held-out seed (none of them seen in the run), beside "
              "its nominal episode" +
              (s.unhealthy > 0 ? "; " + std::to_string(s.unhealthy) + " blew up" : std::string()) +
              ".");
  d.Table({"quantity", "distance"},
          {{"nominal", cm(h.nominal_m)},
           {"held out: q10", cm(s.q10)},
           {"held out: q25", cm(s.q25)},
           {"held out: median", cm(s.median)},
           {"held out: q75", cm(s.q75)},
           {"held out: q90", cm(s.q90)},
           {"keeps half the nominal distance", Fmt(h.keeps_half * 100, 0) + " % of conditions"}});
}

// An NSGA-II run's Pareto front (front.json): the front drawn, its gaits
// listed, and for the power front the fastest gait within the paper's
// average power.
void FrontSection(Document& d, const records::FrontRecord& f) {
  const bool power = f.objective == optimise::SecondObjective::kPower;
  const std::string second = power ? "mean electrical power (W)" : "robustness (cm)";
  const double duration = f.duration_s;
  d.Heading(2, power ? "Pareto front: distance against power"
                     : "Pareto front: distance against robustness");
  d.Paragraph(
      "The non-dominated members of generation " + std::to_string(f.generation) + " (" +
      std::to_string(f.members.size()) + " gaits): " +
      (power ? "no other member is at least as fast for at most as much power. The power is "
               "the mean electrical power of the episode (the standing power and the servos' "
               "motor model; the dc servo's own electrical state where the robot has it)."
             : "no other member is at least as fast in the nominal episode and at least as "
               "robust, the robustness being the conditions section's aggregate distance over "
               "the generation's randomised conditions."));
  io::Plot p;
  p.title = power ? "Distance against electrical power" : "Distance against robustness";
  p.x_label = second;
  p.y_label = "distance in " + Fmt(duration, 1) + " s (cm)";
  io::PlotSeries s;
  s.label = "front";
  s.points = true;
  for (const records::FrontMember& m : f.members) {
    s.x.push_back(power ? m.power_w.value_or(NAN) : m.robustness_cm.value_or(NAN));
    s.y.push_back(m.distance_cm);
  }
  p.series = {s};
  if (power) p.markers = {{paper::kAveragePowerW, "paper: 3 W"}};
  d.Figure("figures/front.svg", io::ToSvg(p),
           power ? "The front, with the prototype's average power (paper III.C)"
                 : "The front: nominal distance against the aggregate over the conditions");
  std::vector<std::vector<std::string>> rows;
  for (size_t i = 0; i < f.members.size(); ++i) {
    const records::FrontMember& m = f.members[i];
    rows.push_back({std::to_string(i + 1), Fmt(m.distance_cm, 2),
                    Fmt(m.distance_cm / duration * 0.6, 2),
                    power ? Fmt(m.power_w.value_or(NAN), 2) : Fmt(m.robustness_cm.value_or(NAN), 2)});
  }
  d.Table({"gait", "distance (cm)", "speed (m/min)", power ? "power (W)" : "robustness (cm)"},
          rows);
  if (!power) return;
  const records::FrontMember* within = nullptr;
  for (const records::FrontMember& m : f.members) {
    if (m.power_w && *m.power_w <= paper::kAveragePowerW &&
        (within == nullptr || m.distance_cm > within->distance_cm)) {
      within = &m;
    }
  }
  if (within == nullptr) {
    d.Paragraph("No gait of the front draws " + Fmt(paper::kAveragePowerW, 2) +
                " W or less (the prototype's average, paper III.C).");
  } else {
    d.Paragraph("The fastest gait of the front at or below the prototype's " +
                Fmt(paper::kAveragePowerW, 2) + " W (paper III.C): " +
                Fmt(within->distance_cm, 2) + " cm in " + Fmt(duration, 1) + " s, " +
                Fmt(within->distance_cm / duration * 0.6, 2) + " m/min, at " +
                Fmt(*within->power_w, 2) + " W; its genes are in front.json.");
  }
}

// What ran: the algorithm and its population.
std::string AlgorithmText(const optimise::EvolveConfig& c) {
  using optimise::Algorithm;
  switch (c.algorithm) {
    case Algorithm::kGa:
      return "genetic algorithm (population " + std::to_string(c.ga.population) + ", survivors " +
             std::to_string(c.ga.survivors) + ")";
    case Algorithm::kHillClimb:
      return "hill climber";
    case Algorithm::kNsga2:
      return "pagmo2's nsga2 (population " + std::to_string(c.nsga2.population) +
             ", against the " + optimise::kSecondObjectiveNames(c.nsga2.objective) + ")";
    default:
      return std::string("pagmo2's ") + optimise::ToString(c.algorithm);
  }
}

}  // namespace

bool IsRunDirectory(const std::string& dir) {
  for (const char* f : {"config.yaml", "robot.yaml", "history.csv", "best.json"}) {
    if (!fs::exists(fs::path(dir) / f)) return false;
  }
  return true;
}

Document RunReport(const std::string& dir) {
  const optimise::EvolveConfig config = optimise::LoadRunConfig(dir);
  const model::RobotSpec spec = model::LoadRobotSpec(dir + "/robot.yaml");
  const model::Model m = model::Compile(spec, dir + "/robot.yaml");
  const std::vector<optimise::HistoryCsvRow> h = optimise::ReadHistoryCsv(dir + "/history.csv");
  const std::string best_text = io::ReadTextFile(dir + "/best.json");
  const control::Controller best = control::ParseController(best_text, dir + "/best.json");
  std::optional<records::RunResultRecord> result;
  if (fs::exists(dir + "/result.json")) result = records::ReadRunResult(dir + "/result.json");
  const std::string name = fs::path(dir).lexically_normal().filename().string();
  Document d("Tetrabot evolve run " + name);
  const bool ga = config.algorithm == optimise::Algorithm::kGa;
  d.Table(
      {"quantity", "value"},
      {{"algorithm", AlgorithmText(config)},
       {"sines per motor", std::to_string(config.sines_per_motor)},
       {"seed", std::to_string(config.seed)},
       {"robot", spec.name},
       {"episode", Fmt(config.duration, 1) + " s"},
       {"engine", sim::ToString(config.engine)},
       {"state", !result ? "running or killed (no result.json)"
                         : std::string(optimise::kStopReasonNames(result->reason)) +
                               (result->finished ? "" : " (resumable)")},
       {ga ? "generations" : "steps", std::to_string(h.back().generation)},
       {"simulations", std::to_string(h.back().counts.simulations)},
       {"best", Fmt(h.back().best_cm, 2) + " cm in " + Fmt(config.duration, 1) + " s"},
       {"wall time", !result ? "" : Fmt(result->elapsed_s / 60, 1) + " min"}});
  if (result && result->verify) VerifySection(d, *result->verify, config.duration);
  if (result && result->held_out) HeldOutSection(d, *result->held_out);
  if (fs::exists(dir + "/front.json")) FrontSection(d, records::ReadFront(dir + "/front.json"));

  // fitness history
  {
    io::Plot p;
    p.title = "Fitness per generation";
    p.x_label = ga ? "generation" : "step";
    p.y_label = "distance in " + Fmt(config.duration, 1) + " s (cm)";
    io::PlotSeries b, mean, worst;
    b.label = "best";
    mean.label = "mean";
    worst.label = "worst";
    for (const optimise::HistoryCsvRow& r : h) {
      b.x.push_back(r.generation);
      b.y.push_back(r.best_cm);
      mean.x.push_back(r.generation);
      mean.y.push_back(r.mean_cm);
      worst.x.push_back(r.generation);
      worst.y.push_back(r.worst_cm);
    }
    p.series = {b, mean, worst};
    d.Heading(2, "Fitness history");
    d.Figure("figures/fitness.svg", io::ToSvg(p),
             "Best, mean and worst fitness of each generation (healthy individuals)");
    if (ga) {
      io::Plot q;
      q.title = "Converged genes";
      q.x_label = "generation";
      q.y_label = "share of genes converged";
      io::PlotSeries c;
      c.label = "converged";
      for (const optimise::HistoryCsvRow& r : h) {
        c.x.push_back(r.generation);
        c.y.push_back(r.converged.value_or(0));
      }
      q.series = {c};
      q.markers = {};
      d.Figure("figures/convergence.svg", io::ToSvg(q),
               "Share of gene positions where " + Fmt(100 * config.ga.convergence_share, 0) +
                   " % of the population share one value");
    }
  }

  // the best controller's motor signals over one period of its slowest drive
  {
    double period = 0;
    for (int i = 0; i < model::kMotors; ++i) {
      const analysis::TermDrive t = analysis::LargestTerm(best, i);
      if (t.frequency_hz > 0) period = std::max(period, 1.0 / t.frequency_hz);
    }
    period = std::clamp(period > 0 ? period : 1.0, 0.2, 3.0);
    io::Plot p;
    p.title = "Motor set points of the best controller";
    p.x_label = "t (s)";
    p.y_label = "set point (rad)";
    for (int i = 0; i < model::kMotors; ++i) {
      io::PlotSeries s;
      s.label = "motor " + std::to_string(i);
      for (int k = 0; k <= 400; ++k) {
        const double t = period * k / 400.0;
        s.x.push_back(t);
        s.y.push_back(best.SetPoint(i, t));
      }
      p.series.push_back(s);
    }
    d.Heading(2, "The best controller");
    d.Figure("figures/motors.svg", io::ToSvg(p),
             "Set points x(t) of equation (5) over " + Fmt(period, 3) +
                 " s (the longest period among the motors' largest terms)");
    std::vector<std::vector<std::string>> terms;
    const int n = best.sines_per_motor;
    for (int i = 0; i < model::kMotors; ++i) {
      for (int t = 0; t < n; ++t) {
        const auto g = [&](int p) { return best.genome[control::GeneIndex(n, i, t, p)]; };
        terms.push_back({std::to_string(i), std::to_string(t), Fmt(g(control::kOffset), 3),
                         Fmt(g(control::kAmplitude), 3),
                         Fmt(g(control::kFrequency) / (2 * std::numbers::pi), 3),
                         Fmt(g(control::kPhase), 3)});
      }
    }
    d.Table({"motor", "term", "A offset (rad)", "B amplitude (rad)", "C frequency (Hz)",
             "D phase (rad)"},
            terms);
  }

  // its episode: path, gait and the 3D replay
  {
    sim::EpisodeSettings s = optimise::EpisodeSettingsOf(config);
    s.record_stride = 1;
    std::vector<sim::Sample> samples;
    const sim::EpisodeResult r = sim::RunEpisode(m, best, s, &samples);
    const analysis::GaitShares g = analysis::ClassifyGait(m, samples);
    d.Heading(2, "Its gait");
    d.Paragraph(std::string(r.healthy() ? "Healthy" : "UNHEALTHY (" + r.reason + ")") + ": " +
                Fmt(r.distance_m * 100, 2) + " cm in " + Fmt(r.duration_s, 1) + " s (" +
                Fmt(r.speed_m_per_min, 2) + " m/min), heading " + Fmt(r.heading_deg, 1) +
                " deg; gait " + g.label + ": airborne " + Fmt(100 * g.airborne, 1) +
                " %, sliding " + Fmt(100 * g.sliding, 1) + " %, resting " +
                Fmt(100 * g.resting, 1) + " %; highest hop " + Fmt(r.max_hop_m * 100, 2) + " cm.");
    io::Plot p;
    p.title = "Path of the best gait (top view)";
    p.x_label = "x (m)";
    p.y_label = "y (m)";
    p.equal_axes = true;
    io::PlotSeries path;
    path.label = "frame centre";
    for (size_t i = 0; i < samples.size(); i += 10) {
      path.x.push_back(samples[i].frame.position.x() - samples.front().frame.position.x());
      path.y.push_back(samples[i].frame.position.y() - samples.front().frame.position.y());
    }
    p.series = {path};
    d.Figure("figures/path.svg", io::ToSvg(p), "Top view of the frame centre's path");
    formats::ReplayOptions ro;
    ro.title = "best of " + name;
    ro.robot = dir + "/robot.yaml";
    ro.controller = dir + "/best.json";
    ro.engine = config.engine;
    const std::string replay = formats::ReplayJson(m, samples, r, ro);
    d.Heading(2, "3D replay");
    d.Html(viewer::EmbedHtml({replay}, "replay"),
           "The 3D replay of this gait is in report.html (open it in a browser; it works "
           "offline).");
  }
  return d;
}

}  // namespace tetrabot::report
