// The report of an experiment directory: provenance, the comparison with the
// paper, and a section per experiment with its tables and figures.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <filesystem>
#include <map>

#include "document.h"
#include "report_parts.h"
#include "tetrabot/common/statistics.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
#include "tetrabot/io/svg.h"

namespace tetrabot::report {

namespace fs = std::filesystem;

std::string Fmt(double x, int decimals) {
  if (!std::isfinite(x)) return std::isnan(x) ? "n/a" : (x > 0 ? "inf" : "-inf");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  return buf;
}

std::string Signed(double x, int decimals) { return (x >= 0 ? "+" : "") + Fmt(x, decimals); }

std::string MeanSd(const records::Stats& s, int decimals) {
  std::string out = Fmt(s.mean, decimals);
  if (s.n > 1) out += " ± " + Fmt(s.sd, decimals);
  return out;
}

std::string Range(const records::Stats& s, int decimals) {
  return Fmt(s.min, decimals) + "–" + Fmt(s.max, decimals);
}

std::string PValue(double p) { return p < 0.001 ? "< 0.001" : Fmt(p, 3); }

std::string PEquals(double p) { return p < 0.001 ? "p < 0.001" : "p = " + Fmt(p, 3); }

namespace {

const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};

// ---------------------------------------------------------------- sections

// with --verify-engine: each run's best and final population in both
// engines (the runs of an optimisers or optimisers-library experiment)
template <class Run>
void VerifiedRuns(Document& d, const std::vector<Run>& runs) {
  std::vector<std::vector<std::string>> verified;
  std::string verify_engine, run_engine;
  for (const Run& r : runs) {
    if (!r.verify) continue;
    const optimise::Verification& v = *r.verify;
    const optimise::VerifiedPopulation& p = v.population;
    const auto cm = [](const optimise::Evaluation& e) {
      return e.healthy ? Fmt(e.fitness * 100, 2) : std::string("unhealthy");
    };
    verify_engine = sim::ToString(v.engine);
    run_engine = sim::ToString(v.run_engine);
    verified.push_back({r.id, cm(v.best.run), cm(v.best.verify),
                        std::to_string(p.healthy) + " of " + std::to_string(p.count),
                        Fmt(p.run_mean * 100, 2), Fmt(p.mean * 100, 2),
                        p.median_ratio ? Fmt(*p.median_ratio, 3) : "",
                        p.spearman ? Fmt(*p.spearman, 3) : "",
                        v.fittest.ratio ? Fmt(*v.fittest.ratio, 3) : ""});
  }
  if (!verified.empty()) {
    d.Heading(3, "Verified in " + verify_engine);
    d.Table({"run", "best in " + run_engine + " (cm)", "best in " + verify_engine + " (cm)",
             "healthy in " + verify_engine, "population mean in " + run_engine + " (cm)",
             "population mean in " + verify_engine + " (cm)",
             "median ratio " + verify_engine + "/" + run_engine, "Spearman",
             "fittest 10: mean ratio"},
            verified);
    d.Paragraph("Each run's final best and final population re-evaluated in " + verify_engine +
                " (experiment --verify-engine); means over the healthy members, the median "
                "ratio and the rank correlation over those healthy in both engines, and the "
                "ratio of the mean distances of the ten fittest distinct genomes (empty: "
                "undefined). The runs' own fitness is " +
                run_engine + "'s.");
  }
}

void Optimisers(Document& d, const records::OptimisersResult& j) {
  const records::OptimisersSettings& s = j.settings;
  d.Paragraph("Settings: population " + std::to_string(s.population) + ", survivors " +
              std::to_string(s.survivors) + ", mutation " + Fmt(100 * s.mutation_rate, 0) +
              " % per gene, converged at " + Fmt(100 * s.convergence_share, 0) +
              " % per gene, at most " + std::to_string(s.max_generations) +
              " generations; hill climber patience " + std::to_string(s.patience) +
              " tries; fitness = distance in " + Fmt(s.duration_s, 1) +
              " s. Each hill climber is given the simulations of the GA run with the same seed "
              "and number of sines, and is also read at its first local maximum.");
  std::vector<std::vector<std::string>> rows;
  for (const records::SinesSummary& x : j.summary) {
    rows.push_back(
        {std::to_string(x.sines), MeanSd(x.ga_best_cm, 1) + " (" + Range(x.ga_best_cm, 1) + ")",
         MeanSd(x.ga_final_mean_cm, 1), MeanSd(x.ga_generations, 0), MeanSd(x.ga_simulations, 0),
         MeanSd(x.hc_best_cm, 1) + " (" + Range(x.hc_best_cm, 1) + ")",
         MeanSd(x.hc_first_local_maximum_cm, 1), MeanSd(x.hc_first_local_maximum_simulations, 0),
         Signed(x.gap_cm, 1)});
  }
  d.Table({"sines", "GA best (cm)", "GA final population mean (cm)", "GA generations",
           "GA simulations", "HC best at the same budget (cm)", "HC at first local maximum (cm)",
           "HC simulations to it", "GA − HC (cm)"},
          rows);
  d.Paragraph(
      "Mean ± sample standard deviation over the seeds (range in brackets). "
      "Simulations are episodes actually run (cache hits excluded).");
  std::vector<std::vector<std::string>> runs;
  for (const records::OptimiserRun& r : j.runs) {
    std::string local = "";
    if (r.algorithm == optimise::Algorithm::kHillClimb) {
      const auto& l = r.first_local_maximum;
      local = !l ? "none within budget"
                 : Fmt(l->best_cm, 1) + " cm at " + std::to_string(l->simulations) + " sims";
    }
    runs.push_back({r.id, optimise::kAlgorithmNames(r.algorithm), std::to_string(r.sines),
                    std::to_string(r.seed), optimise::kStopReasonNames(r.reason),
                    std::to_string(r.generations), std::to_string(r.simulations), Fmt(r.best_cm, 2),
                    local});
  }
  d.Heading(3, "Every run");
  d.Table({"run", "algorithm", "sines", "seed", "stopped", "generations / steps", "simulations",
           "best (cm)", "first local maximum"},
          runs);
  VerifiedRuns(d, j.runs);
  for (const records::SinesSummary& x : j.summary) {
    const int n = x.sines;
    io::Plot p;
    p.title = "Best fitness against simulations, " + std::to_string(n) + " sines per motor";
    p.x_label = "simulations";
    p.y_label = "best distance in 7.5 s (cm)";
    int ga_k = 0;
    int hc_k = 0;
    for (const records::OptimiserRun& r : j.runs) {
      if (r.sines != n) continue;
      io::PlotSeries ser;
      const bool ga = r.algorithm == optimise::Algorithm::kGa;
      ser.label = (ga ? "GA seed " : "HC seed ") + std::to_string(r.seed);
      static const char* kGa[] = {"#1f77b4", "#2ca02c", "#9467bd"};
      static const char* kHc[] = {"#d62728", "#ff7f0e", "#8c564b"};
      ser.color = ga ? kGa[ga_k++ % 3] : kHc[hc_k++ % 3];
      const std::vector<long long>& cx = r.curve.simulations;
      const std::vector<double>& cy = r.curve.best_cm;
      for (size_t i = 0; i < cx.size(); ++i) {
        if (i > 0) {
          ser.x.push_back(static_cast<double>(cx[i]));
          ser.y.push_back(cy[i - 1]);
        }
        ser.x.push_back(static_cast<double>(cx[i]));
        ser.y.push_back(cy[i]);
      }
      p.series.push_back(ser);
    }
    d.Figure("figures/optimisers-n" + std::to_string(n) + ".svg", io::ToSvg(p),
             "Best fitness against simulations, " + std::to_string(n) +
                 " sines (GA: blue/green/purple, hill climber: red/orange/brown)");
  }
}

void PathFigure(Document& d, const std::string& file, const std::string& title,
                const std::vector<std::pair<std::string, records::PathXY>>& paths,
                const std::string& caption) {
  io::Plot p;
  p.title = title;
  p.x_label = "x (m)";
  p.y_label = "y (m)";
  p.equal_axes = true;
  int k = 0;
  for (const auto& [label, path] : paths) {
    io::PlotSeries s;
    s.label = label;
    s.color = kColors[k++ % 6];
    s.x = path.x_m;
    s.y = path.y_m;
    p.series.push_back(s);
  }
  d.Figure(file, io::ToSvg(p), caption);
}

std::string Pct(double share) { return Fmt(100 * share, 1) + " %"; }

void ControllerLine(Document& d, const records::ControllerUsed& c) {
  d.Paragraph("Controller: " + c.label + " — `" + c.source + "`, " +
              std::to_string(c.sines_per_motor) + " sines per motor.");
}

std::string Matched(const records::FrequencyMatch& m) {
  std::string s = Fmt(m.frequency_hz, 3) + " Hz";
  if (m.natural) {
    s += " = " + Fmt(m.ratio, 3) + " × " + (m.multiple == 1.0 ? "" : Fmt(m.multiple, 1) + " × ") +
         *m.natural + " (" + Fmt(m.natural_hz, 3) + " Hz)";
  }
  return s;
}

void BestGait(Document& d, const records::BestGaitResult& j) {
  ControllerLine(d, j.controller);
  const sim::EpisodeResult& e = j.episode;
  const analysis::GaitShares& g = j.gait;
  d.Table({"quantity", "value"},
          {{"healthy", e.healthy() ? "yes" : "no: " + e.reason},
           {"distance in " + Fmt(e.duration_s, 1) + " s", Fmt(e.distance_m * 100, 2) + " cm"},
           {"speed", Fmt(e.speed_m_per_min, 2) + " m/min"},
           {"heading (direction of travel)", Fmt(e.heading_deg, 1) + " deg"},
           {"highest hop (lowest vertex above the ground)", Fmt(e.max_hop_m * 100, 2) + " cm"},
           {"gait", g.label},
           {"time airborne (no vertex on the ground)", Pct(g.airborne)},
           {"time sliding (a touching vertex moving > 1 cm/s)", Pct(g.sliding)},
           {"time resting on the ground", Pct(g.resting)},
           {"time rolling (tilted past 54.7 deg)", Pct(g.rolling)}});
  const records::ResonanceRecord& res = j.resonance;
  std::vector<std::vector<std::string>> nat;
  for (const analysis::NaturalFrequency& n : res.natural) {
    nat.push_back({n.label, Fmt(n.frequency_hz, 3), n.source});
  }
  d.Heading(3, "Drive frequency against the natural frequencies");
  d.Table({"natural mode", "Hz", "from"}, nat);
  std::vector<std::vector<std::string>> drive;
  for (const records::MotorDrive& m : res.motors) {
    drive.push_back({"motor " + std::to_string(m.motor), Matched(m.genes), Matched(m.angle),
                     Matched(m.spring_length)});
  }
  drive.push_back({"sphere relative to the frame", "", "", Matched(res.sphere)});
  d.Table({"signal", "genes (largest term)", "simulated motor angle", "simulated spring length"},
          drive);
  d.Paragraph("Resonance (" + res.rule + "): " + (res.resonant ? "yes." : "no."));
  const analysis::PowerResult& pw = j.power;
  d.Paragraph("Power over " + Fmt(pw.duration_s, 0) + " s: " + Fmt(pw.mean_power_w, 2) +
              " W mean (standing " + Fmt(pw.standing_power_w, 2) + " W), battery life " +
              Fmt(pw.battery_life_h, 1) + " h (DC motor model, see README).");
  PathFigure(d, "figures/best-gait-path.svg", "Path of the fittest gait (top view)",
             {{"frame centre", j.path}}, "Top view of the frame centre's path, from the start");
}

void PrototypeGait(Document& d, const records::PrototypeGaitResult& j) {
  ControllerLine(d, j.controller);
  std::string freqs;
  for (const auto& motor : j.original_frequencies) {
    for (const records::TermFrequency& t : motor)
      freqs += (freqs.empty() ? "" : ", ") + Fmt(t.frequency_hz, 3);
  }
  std::string cands;
  for (const records::FrequencyCandidate& k : j.candidates) {
    cands += (cands.empty() ? "" : ", ") + Fmt(k.frequency_hz, 2) +
             " Hz: " + Fmt(k.distance_7_5s_cm, 1) + " cm";
  }
  d.Paragraph("Term frequencies of the controller (Hz): " + freqs + "; amplitude-weighted mean " +
              Fmt(j.weighted_mean_hz, 3) + " Hz, spread " + Fmt(j.weighted_spread_hz, 3) +
              " Hz. Every term set to one of them, rounded (distance in 7.5 s): " + cands +
              ". The farthest, " + Fmt(j.common_frequency_hz, 2) + " Hz, is the prototype gait.");
  const sim::EpisodeResult& a = j.original_7_5s;
  const sim::EpisodeResult& b = j.rounded_7_5s;
  const sim::EpisodeResult& e = j.episode;
  const analysis::PathShape& ps = j.path_shape.shape;
  d.Table(
      {"quantity", "value"},
      {{"distance in 7.5 s, as evolved", Fmt(a.distance_m * 100, 2) + " cm"},
       {"distance in 7.5 s, frequencies rounded", Fmt(b.distance_m * 100, 2) + " cm"},
       {"speed over " + Fmt(e.duration_s, 0) + " s", Fmt(e.speed_m_per_min, 2) + " m/min"},
       {"net heading", Fmt(ps.net_heading_deg, 1) + " deg"},
       {"heading turned (first to last window)", Signed(ps.turn_deg, 1) + " deg"},
       {"path curvature", Signed(ps.curvature_per_m, 3) + " 1/m (" + j.path_shape.Curves() + ")"},
       {"spread of the window headings", Fmt(ps.heading_spread_deg, 1) + " deg"},
       {"gait", j.gait.label + " (airborne " + Pct(j.gait.airborne) + ", sliding " +
                    Pct(j.gait.sliding) + ")"},
       {"highest hop", Fmt(e.max_hop_m * 100, 2) + " cm"},
       {"mean power", Fmt(j.power.mean_power_w, 2) + " W"}});
  std::vector<std::vector<std::string>> perms;
  std::vector<std::pair<std::string, records::PathXY>> paths;
  const std::vector<double>& gaps = j.gaps_deg;
  size_t i = 0;
  for (const records::PermutationRun& p : j.permutations) {
    std::string perm;
    for (int v : p.permutation) perm += std::to_string(v);
    perms.push_back({perm, Fmt(p.distance_cm, 1), Fmt(p.speed_m_per_min, 2), Fmt(p.heading_deg, 1),
                     i < gaps.size() ? Signed(gaps[i], 1) : ""});
    paths.emplace_back("motors " + perm, p.path);
    ++i;
  }
  d.Heading(3, "The three rotations of the base motors");
  d.Table(
      {"permutation", "distance (cm)", "speed (m/min)", "heading (deg)", "gap to the next (deg)"},
      perms);
  PathFigure(d, "figures/prototype-gait-paths.svg",
             "Paths of the prototype gait and its motor permutations (top view)", paths,
             "Top view of the three permutations' paths over the long run");
}

void Surfaces(Document& d, const records::SurfacesResult& j) {
  d.Paragraph("Each surface: Coulomb friction mu (both directions) and ODE's soft CFM at dt = " +
              Fmt(1e3 * j.dt_s, 1) + " ms with ERP " + Fmt(j.erp, 2) + " (the default ground: mu " +
              Fmt(j.nominal_mu, 1) + ", CFM " + Fmt(j.nominal_cfm, 3) +
              "); larger CFM is softer. Speed over " + Fmt(j.duration_s, 1) +
              " s, relative to the default ground.");
  for (const records::SurfaceController& c : j.controllers) {
    d.Heading(3, c.controller.label);
    ControllerLine(d, c.controller);
    std::vector<std::string> header{"mu \\ CFM"};
    for (double v : j.cfm) header.push_back(Fmt(v, 3));
    std::vector<std::vector<std::string>> rows;
    std::map<double, std::vector<std::string>> by_mu;
    for (const records::SurfaceCell& g : c.grid) {
      std::string cell =
          g.healthy ? Fmt(g.speed_m_per_min, 2) + " (" + Fmt(100 * g.relative_speed, 0) + " %)"
                    : "unhealthy";
      by_mu[g.mu].push_back(cell);
    }
    for (const auto& [mu, cells] : by_mu) {
      std::vector<std::string> r{Fmt(mu, 2)};
      r.insert(r.end(), cells.begin(), cells.end());
      rows.push_back(r);
    }
    d.Table(header, rows);
    d.Paragraph("Default ground: " + Fmt(c.nominal_speed_m_per_min, 2) +
                " m/min. At least half that speed on " + Pct(c.share_at_least_half_speed) +
                " of the surfaces; the slowest keeps " + Fmt(100 * c.worst_relative_speed, 0) +
                " %.");
  }
}

void Robot(Document& d, const records::RobotResult& j) {
  std::vector<std::vector<std::string>> rows;
  rows.push_back(
      {"eq. (4) sphere / frame", Fmt(j.eq4_sphere_hz, 3) + " / " + Fmt(j.eq4_frame_hz, 3) + " Hz"});
  for (const analysis::NaturalFrequency& n : j.natural) {
    rows.push_back({n.label, Fmt(n.frequency_hz, 3) + " Hz (" + n.source + ")"});
  }
  const records::RollingRecord& r = j.rolling;
  rows.push_back({"sphere speed that tips the frame over an edge",
                  Fmt(r.threshold_m_per_s, 2) + " m/s at " + Fmt(r.direction_deg, 0) +
                      " deg above the outward horizontal (half step: " +
                      Fmt(r.threshold_half_dt_m_per_s, 2) + ")"});
  rows.push_back({"energy bounds (frame centroid / both bodies lifted)",
                  Fmt(r.energy_bound_frame_m_per_s, 2) + " / " +
                      Fmt(r.energy_bound_both_m_per_s, 2) + " m/s"});
  rows.push_back(
      {"edge reaction at the threshold", "least normal force " + Fmt(r.edge_min_normal_n, 1) +
                                             " N, friction needed " + Fmt(r.edge_max_friction, 1)});
  rows.push_back({"power at rest", Fmt(j.rest.mean_power_w, 3) + " W"});
  rows.push_back({"battery energy", Fmt(j.battery_energy_wh, 1) + " Wh"});
  rows.push_back({"battery life at the paper's " + Fmt(j.paper_gait_power_w, 2) + " W",
                  Fmt(j.battery_life_at_paper_gait_power_h, 1) + " h"});
  d.Table({"quantity", "value"}, rows);
}

void Engines(Document& d, const records::EnginesResult& j) {
  d.Paragraph("The fittest gait of every optimiser run, evolved in " + j.evolved_in +
              ", re-evaluated in its " + Fmt(j.duration_s, 1) +
              " s episode in every engine. " +
              (j.reproduces_records
                   ? "The evolving engine gives every run's recorded fitness to the bit."
                   : "The evolving engine does NOT give every run's recorded fitness: the "
                     "records and this build disagree."));
  std::vector<std::string> header{"run", "recorded (cm)"};
  for (const std::string& e : j.engines) header.push_back(e + " (cm)");
  for (size_t k = 1; k < j.engines.size(); ++k) header.push_back(j.engines[k] + " / " + j.engines[0]);
  std::vector<std::vector<std::string>> rows;
  for (const records::EngineGait& g : j.gaits) {
    std::vector<std::string> r{g.run, Fmt(g.recorded_cm, 2)};
    for (const records::EngineEpisode& e : g.engines) {
      r.push_back(e.healthy ? Fmt(e.distance_cm, 2) : "unhealthy");
    }
    for (size_t k = 1; k < g.engines.size(); ++k) {
      const bool both = g.engines[0].healthy && g.engines[k].healthy && g.engines[0].distance_cm > 0;
      r.push_back(both ? Fmt(g.engines[k].distance_cm / g.engines[0].distance_cm, 2) : "");
    }
    rows.push_back(r);
  }
  d.Table(header, rows);
  for (const records::EngineAgreement& a : j.agreement) {
    d.Paragraph(a.engine + " against " + j.evolved_in + " over the " + std::to_string(a.healthy) +
                " gaits healthy in both: Spearman rank correlation of distance " +
                (a.spearman ? Fmt(*a.spearman, 2) : std::string("undefined")) +
                "; distance ratio median " + Fmt(a.median_ratio, 2) +
                " (range " + Fmt(a.min_ratio, 2) + "–" + Fmt(a.max_ratio, 2) + "); " +
                Pct(a.share_at_least_half) + " of the gaits keep at least half their distance.");
    io::Plot p;
    p.title = "Distance of the fittest gaits: " + a.engine + " against " + j.evolved_in;
    p.x_label = j.evolved_in + " distance (cm)";
    p.y_label = a.engine + " distance (cm)";
    p.equal_axes = true;
    const size_t k = static_cast<size_t>(
        std::find(j.engines.begin(), j.engines.end(), a.engine) - j.engines.begin());
    io::PlotSeries gaits{"gaits", {}, {}, "", true};
    double top = 0;
    for (const records::EngineGait& g : j.gaits) {
      if (!g.engines[0].healthy || !g.engines[k].healthy) continue;
      gaits.x.push_back(g.engines[0].distance_cm);
      gaits.y.push_back(g.engines[k].distance_cm);
      top = std::max({top, g.engines[0].distance_cm, g.engines[k].distance_cm});
    }
    p.series.push_back(gaits);
    p.series.push_back({"equal distance", {0, top}, {0, top}, "#888888", false});
    d.Figure("figures/engines-" + a.engine + ".svg", io::ToSvg(p),
             "Each point a run's fittest gait; on the grey line both engines agree.");
  }
}

void Robust(Document& d, const records::RobustResult& j) {
  const records::RobustSettings& s = j.settings;
  d.Paragraph("For each seed the GA evolves one gait in the nominal episode and one over the "
              "randomised conditions below, each with a budget of " +
              std::to_string(s.simulations) + " simulated episodes (population " +
              std::to_string(s.population) + ", " + std::to_string(s.sines) +
              " sines per motor, " + Fmt(s.duration_s, 1) +
              " s episodes); both bests are measured on the same held-out conditions (their "
              "own seed: never a training draw). \"Keeps half\": the share of held-out "
              "conditions on which the gait travels at least half its nominal distance. Jitter "
              "spreads: (max − min) / nominal distance under each phase ± 0.01 rad and the start "
              "± 1 ms.");
  d.Code(s.conditions);
  std::vector<std::string> header{"run", "simulations", "fitness (cm)", "nominal (cm)",
                                  "held-out q10 (cm)", "median (cm)", "keeps half",
                                  "phase jitter", "start jitter"};
  if (!j.runs.empty()) {
    for (const robust::EngineDistance& e : j.runs[0].robustness.engines) {
      header.push_back(std::string(sim::ToString(e.engine)) + " (cm)");
    }
  }
  std::vector<std::vector<std::string>> rows;
  for (const records::RobustRun& r : j.runs) {
    const robust::RobustnessReport& x = r.robustness;
    std::vector<std::string> row{r.id,
                                 std::to_string(r.simulations),
                                 Fmt(r.best_cm, 2),
                                 Fmt(x.held_out.nominal_m * 100, 2),
                                 Fmt(x.held_out.distance.q10 * 100, 2),
                                 Fmt(x.held_out.distance.median * 100, 2),
                                 Pct(x.held_out.keeps_half),
                                 Pct(x.jitter.phase_spread),
                                 Pct(x.jitter.start_time_spread)};
    for (const robust::EngineDistance& e : x.engines) {
      row.push_back(e.healthy ? Fmt(e.distance_m * 100, 2) : "unhealthy");
    }
    rows.push_back(row);
  }
  d.Table(header, rows);
  auto side = [&](const char* name, const records::RobustSide& x) {
    std::string text = std::string(name) + " gaits over " + std::to_string(x.keeps_half.n) +
                       " seeds: keep half their distance on " + Pct(x.keeps_half.mean) +
                       " of held-out conditions (range " + Pct(x.keeps_half.min) + "–" +
                       Pct(x.keeps_half.max) + "); held-out median " +
                       Fmt(x.held_out_median_cm.mean, 1) + " cm against " +
                       Fmt(x.nominal_cm.mean, 1) + " cm nominal; jitter spreads " +
                       Pct(x.phase_spread.mean) + " (phases) and " +
                       Pct(x.start_time_spread.mean) + " (start)";
    for (size_t k = 0; k < x.engines.size(); ++k) {
      text += "; " + x.engines[k] + " / run engine " + Fmt(x.engine_ratio[k].mean, 2);
    }
    d.Paragraph(text + ".");
  };
  side("Nominal", j.nominal);
  side("Robust", j.robust);
  io::Plot p;
  p.title = "Distance over the held-out conditions";
  p.x_label = "distance in the held-out condition / nominal distance";
  p.y_label = "share of conditions at or below";
  for (const records::RobustRun& r : j.runs) {
    const robust::HeldOutFigures& h = r.robustness.held_out;
    std::vector<double> ratio;
    for (const double x : h.distances) {
      // an unhealthy episode (NaN) counts as no distance
      ratio.push_back(std::isnan(x) || !(h.nominal_m > 0) ? 0.0 : x / h.nominal_m);
    }
    std::sort(ratio.begin(), ratio.end());
    io::PlotSeries c{r.id, {}, {}, r.robust ? "#1f77b4" : "#d62728", false};
    for (size_t i = 0; i < ratio.size(); ++i) {
      c.x.push_back(ratio[i]);
      c.y.push_back(static_cast<double>(i + 1) / static_cast<double>(ratio.size()));
    }
    p.series.push_back(c);
  }
  p.markers.push_back({0.5, "half"});
  d.Figure("figures/robust-held-out.svg", io::ToSvg(p),
           "Each curve a run's best (blue robust, red nominal): the share of held-out conditions "
           "at or below a distance ratio; a robust gait's curve stays right of the half line.");
}

void Steering(Document& d, const records::SteeringResult& j) {
  const records::SteeringSettings& s = j.settings;
  std::string targets;
  for (size_t i = 0; i < s.waypoints_x_m.size(); ++i) {
    targets += (i == 0 ? "" : ", ") + std::string("(") + Fmt(s.waypoints_x_m[i], 2) + ", " +
               Fmt(s.waypoints_y_m[i], 2) + ")";
  }
  d.Paragraph(
      "The gait's six permutations (its three cyclic ones of the base motors and their "
      "mirrors), each measured from rest over " +
      Fmt(s.measure_s, 1) + " s, visit the waypoints " + targets +
      " m from the start in order, in one continuous simulation: the planner re-plans from "
      "the simulated pose at each switch (segments of at most " +
      Fmt(s.max_segment_s, 2) + " s; each segment moves its gait's model " + Pct(s.adapt) +
      " of the way to what it did). A waypoint is reached within " + Fmt(100 * s.tolerance_m, 0) +
      " cm; a mission gives up after " + Fmt(s.max_time_s, 0) +
      " s. The same mission runs on the experiment's robot (nominal) and on the first " +
      std::to_string(s.held_out_samples) +
      " held-out conditions of the set below (its seed and what it varies; nothing is trained "
      "here), each its own robot, start heading and latency.");
  ControllerLine(d, s.controller);
  d.Code(s.conditions);
  std::vector<std::string> header{"mission"};
  for (size_t i = 0; i < s.waypoints_x_m.size(); ++i) {
    header.push_back("waypoint " + std::to_string(i + 1) + ": miss, time");
  }
  header.insert(header.end(), {"mission time (s)", "switches", "outcome"});
  std::vector<std::vector<std::string>> rows;
  const auto row = [&](const records::SteeringMission& m) {
    std::vector<std::string> r{m.condition};
    for (const records::SteeringWaypoint& w : m.waypoints) {
      r.push_back(Fmt(w.miss_cm, 1) + " cm, " +
                  (w.reached ? Fmt(w.time_s, 1) + " s" : std::string("not reached")));
    }
    r.push_back(Fmt(m.duration_s, 1));
    r.push_back(std::to_string(m.switches));
    r.push_back(m.complete ? "every waypoint reached" : m.reason);
    rows.push_back(r);
  };
  row(j.nominal);
  for (const records::SteeringMission& m : j.held_out) row(m);
  d.Table(header, rows);
  d.Paragraph(
      "Miss: the closest approach while the waypoint was the target; time: the mission "
      "time it was reached. Nominal: " +
      std::string(j.nominal.complete ? "every waypoint reached"
                                     : "NOT every waypoint reached (" + j.nominal.reason + ")") +
      " in " + Fmt(j.nominal.duration_s, 1) +
      " s. Held-out: " + std::to_string(j.held_out_complete) + " of " +
      std::to_string(j.held_out.size()) + " conditions reach every waypoint.");
}

// each algorithm's colour, the same in every figure (by the enum's order)
const char* kAlgorithmColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                  "#ff7f0e", "#8c564b", "#e377c2", "#7f7f7f"};
static_assert(std::size(kAlgorithmColors) == optimise::kAlgorithmNames.size());

void OptimisersLibrary(Document& d, const records::OptimisersLibraryResult& j) {
  const records::LibrarySettings& s = j.settings;
  std::string names;
  for (const optimise::Algorithm a : s.algorithms) {
    names += (names.empty() ? "" : ", ") + std::string(optimise::ToString(a));
  }
  d.Paragraph("Every run of " + names + " is given " + std::to_string(s.budget) +
              " simulations (episodes simulated; cache hits are free) at " +
              std::to_string(s.seeds.size()) + " seeds; fitness = distance in " +
              Fmt(s.duration_s, 1) + " s. The GA is the paper's (population " +
              std::to_string(s.ga_population) + ", survivors " + std::to_string(s.ga_survivors) +
              "), the hill climber climbs past local maxima to the budget, pagmo2's algorithms "
              "run at their defaults. A generation-based run's last generation may pass the "
              "budget: each run is read at its last generation within it (\"best at the "
              "budget\"). The algorithms keep their own stopping criteria (the GA's "
              "convergence, CMA-ES's and xNES's tolerances); a run that stops sooner keeps its "
              "best to the budget.");
  std::vector<std::vector<std::string>> rows;
  for (const records::LibrarySines& x : j.summary) {
    for (const records::LibraryAlgorithm& a : x.algorithms) {
      std::string u, p, r;
      if (a.against_ga) {
        u = Fmt(a.against_ga->u, 1);
        p = PValue(a.against_ga->p) + (a.against_ga->exact ? " (exact)" : " (normal)");
        r = Signed(a.against_ga->rank_biserial, 2);
      }
      rows.push_back({std::to_string(x.sines),
                      std::string(optimise::ToString(a.algorithm)) +
                          (a.algorithm == x.best ? " (best)" : ""),
                      MeanSd(a.budget_best_cm, 1), Range(a.budget_best_cm, 1),
                      MeanSd(a.simulations, 0), u, p, r});
    }
  }
  d.Table({"sines", "algorithm", "best at the budget (cm)", "range (cm)", "simulations used",
           "U against the GA", "p against the GA", "rank-biserial r"},
          rows);
  d.Paragraph("Mean ± sample standard deviation and range over the seeds. Against the GA: the "
              "two-sided Mann–Whitney U test of the algorithm's bests at the budget against the "
              "GA's (U: the seed pairs the algorithm wins, a tie one half; p exact for up to " +
              std::to_string(kMannWhitneyExactMax) +
              " seeds a side, else the normal approximation with the tie correction); its "
              "effect size the rank-biserial correlation r = 2U / (n n_GA) − 1, from −1 (every "
              "run below every GA run) to +1 (every run above).");
  for (const records::LibrarySines& x : j.summary) {
    const records::LibraryAlgorithm* best = nullptr;
    const records::LibraryAlgorithm* ga = nullptr;
    for (const records::LibraryAlgorithm& a : x.algorithms) {
      if (a.algorithm == x.best) best = &a;
      if (a.algorithm == optimise::Algorithm::kGa) ga = &a;
    }
    std::string text = std::to_string(x.sines) + " sines: the best at " +
                       std::to_string(s.budget) + " simulations is " +
                       optimise::ToString(x.best) + " (" + MeanSd(best->budget_best_cm, 1) +
                       " cm)";
    if (best != ga) {
      text += ", against the GA's " + MeanSd(ga->budget_best_cm, 1) + " cm (" +
              PEquals(best->against_ga->p) + ", r = " +
              Signed(best->against_ga->rank_biserial, 2) + ")";
    }
    d.Paragraph(text + ".");
  }
  std::vector<std::vector<std::string>> runs;
  for (const records::LibraryRun& r : j.runs) {
    runs.push_back({r.id, optimise::ToString(r.algorithm), std::to_string(r.sines),
                    std::to_string(r.seed), optimise::kStopReasonNames(r.reason),
                    std::to_string(r.generations), std::to_string(r.simulations),
                    std::to_string(r.budget_simulations), Fmt(r.budget_best_cm, 2),
                    Fmt(r.best_cm, 2)});
  }
  d.Heading(3, "Every run");
  d.Table({"run", "algorithm", "sines", "seed", "stopped", "generations / steps", "simulations",
           "simulations within the budget", "best at the budget (cm)", "best at its end (cm)"},
          runs);
  VerifiedRuns(d, j.runs);
  for (const records::LibrarySines& x : j.summary) {
    io::Plot p;
    p.title = "Mean best fitness against simulations, " + std::to_string(x.sines) +
              " sines per motor";
    p.x_label = "simulations";
    p.y_label = "mean best distance in " + Fmt(s.duration_s, 1) + " s (cm)";
    for (const records::LibraryAlgorithm& a : x.algorithms) {
      io::PlotSeries ser;
      ser.label = optimise::ToString(a.algorithm);
      ser.color = kAlgorithmColors[static_cast<size_t>(a.algorithm)];
      for (size_t i = 0; i < a.mean_curve.simulations.size(); ++i) {
        ser.x.push_back(static_cast<double>(a.mean_curve.simulations[i]));
        ser.y.push_back(a.mean_curve.best_cm[i]);
      }
      p.series.push_back(ser);
    }
    d.Figure("figures/optimisers-library-n" + std::to_string(x.sines) + ".svg", io::ToSvg(p),
             "The best so far against simulations, " + std::to_string(x.sines) +
                 " sines: each algorithm's mean over the " + std::to_string(s.seeds.size()) +
                 " seeds");
  }
}

}  // namespace

Results LoadResults(const std::string& dir) {
  Results r;
  auto load = [&](const fs::path& p) {
    records::ExperimentResult x =
        records::ParseExperimentResult(io::ReadTextFile(p.string()), p.string());
    const std::string name = x.experiment;
    r[name] = std::move(x);
  };
  if (fs::exists(fs::path(dir) / "result.json") && fs::exists(fs::path(dir) / "experiment.yaml")) {
    load(fs::path(dir) / "result.json");
    return r;
  }
  std::vector<fs::path> subs;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_directory() && fs::exists(e.path() / "result.json")) subs.push_back(e.path());
  }
  std::sort(subs.begin(), subs.end());
  for (const auto& s : subs) load(s / "result.json");
  return r;
}

namespace {

// The wall time of timing.json: the sum over its sessions (a first run and
// each resume), a lower bound where a session was killed and its time lost.
std::string Duration(double s) {
  if (s < 60) return Fmt(s, 1) + " s";
  if (s < 3600) return Fmt(s / 60, 1) + " min";
  const int m = static_cast<int>(std::lround(s / 60));
  return std::to_string(m / 60) + " h " + std::to_string(m % 60) + " min";
}

std::string WallTime(const std::optional<records::Timing>& t) {
  if (!t) return "";
  const std::string total = Duration(t->wall_s);
  if (t->sessions.size() <= 1) return total + " on " + std::to_string(t->threads) + " threads";
  std::string each;
  int killed = 0;
  for (const records::Session& s : t->sessions) {
    if (!s.wall_s) {
      ++killed;
      continue;
    }
    each += (each.empty() ? "" : ", ") + Duration(*s.wall_s) + " on " + std::to_string(s.threads) +
            " threads (" + s.end + ")";
  }
  std::string text = (killed > 0 ? "at least " : "") + total + " in " +
                     std::to_string(t->sessions.size()) + " sessions: " + each;
  if (killed > 0) {
    text += "; " + std::to_string(killed) + " killed, time not known";
  }
  return text;
}

}  // namespace

Document ExperimentReport(const std::string& dir, const Results& results) {
  Document d("Tetrabot experiments: the paper's claims against this implementation");
  // provenance
  std::vector<std::vector<std::string>> prov;
  std::vector<std::string> notes;
  for (const auto& [name, j] : results) {
    fs::path base = fs::path(dir) / name;
    if (!fs::exists(base / "provenance.json")) base = fs::path(dir);
    const fs::path prov_file = base / "provenance.json";
    const records::Provenance p =
        records::ParseProvenance(io::ReadTextFile(prov_file.string()), prov_file.string());
    std::optional<records::Timing> t;
    if (fs::exists(base / "timing.json")) {
      t = records::ParseTiming(io::ReadTextFile((base / "timing.json").string()),
                               (base / "timing.json").string());
    }
    // what an operator added to the record by hand (a moved directory, a
    // session reconstructed from file times), printed so no reader misses it
    for (const std::string& n : p.notes) notes.push_back(name + ": " + n);
    std::string commit = p.source_commit;
    for (const records::Resume& r : p.resumed) {
      commit += "; resumed " + r.utc +
                (r.source_commit == p.source_commit ? "" : " at " + r.source_commit);
    }
    // the engines kind runs every engine, whatever the session's engine
    const std::string engine =
        j.kind == experiment::Kind::kEngines ? "every" : sim::ToString(p.engine);
    prov.push_back({name, j.scale, engine, "`" + p.command + "`", commit,
                    p.started_utc, WallTime(t)});
  }
  d.Paragraph(
      "Made by `tetrabot report` from the result files of `tetrabot experiment`; "
      "nothing in it is edited by hand (notes added to a record are printed "
      "under the table). Every experiment reruns from its file in "
      "experiments/ with the command below, at the commit given.");
  d.Table({"experiment", "scale", "engine", "command", "source commit", "started (UTC)",
           "wall time"},
          prov);
  for (const std::string& n : notes) d.Paragraph("Note on the record of " + n);

  d.Heading(2, "Paper versus this implementation");
  std::vector<std::vector<std::string>> rows;
  for (const Claim& c : Claims(results)) rows.push_back({c.claim, c.paper, c.ours, c.verdict});
  d.Table({"Claim (paper section)", "Paper", "Ours", "Verdict"}, rows);
  d.Paragraph(
      "Verdicts: reproduced — within the stated tolerance or the same qualitative "
      "outcome; differs — the same kind of result with another value; not reproduced — "
      "the claim does not hold here; not run — the experiment is not in this directory.");

  // one section per experiment, the kinds in the paper's order
  for (size_t k = 0; k < experiment::kKindNames.size(); ++k) {
    const auto kind = static_cast<experiment::Kind>(k);
    for (const auto& [name, j] : results) {
      if (j.kind != kind) continue;
      d.Heading(2, j.title + " — `" + name + "`");
      if (!j.description.empty()) d.Paragraph(j.description);
      if (j.optimisers) Optimisers(d, *j.optimisers);
      if (j.best_gait) BestGait(d, *j.best_gait);
      if (j.prototype_gait) PrototypeGait(d, *j.prototype_gait);
      if (j.surfaces) Surfaces(d, *j.surfaces);
      if (j.robot_result) Robot(d, *j.robot_result);
      if (j.engines) Engines(d, *j.engines);
      if (j.robust) Robust(d, *j.robust);
      if (j.optimisers_library) OptimisersLibrary(d, *j.optimisers_library);
      if (j.steering) Steering(d, *j.steering);
    }
  }
  return d;
}

}  // namespace tetrabot::report
