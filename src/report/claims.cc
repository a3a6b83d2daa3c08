// The paper's quantitative claims, one row each, against the experiments'
// results. The tolerances are stated in each verdict.
#include <cmath>

#include "report_parts.h"
#include "tetrabot/analysis/power.h"
#include "tetrabot/analysis/resonance.h"
#include "tetrabot/model/paper.h"

namespace tetrabot::report {

namespace {

// the kind's part of the first experiment of that kind, or null
template <class K>
const K* Find(const Results& r, std::optional<K> records::ExperimentResult::*part) {
  for (const auto& [name, j] : r) {
    if (j.*part) return &*(j.*part);
  }
  return nullptr;
}

// the scale of the first experiment of a kind
std::string ScaleOf(const Results& r, experiment::Kind kind) {
  for (const auto& [name, j] : r) {
    if (j.kind == kind) return j.scale;
  }
  return "";
}

std::string NotRun(const std::string& experiment) {
  return "not run (experiments/" + experiment + ".yaml)";
}

// within a relative tolerance of the paper's value
std::string Near(double ours, double paper, double tolerance, const std::string& reason) {
  const double rel = (ours - paper) / paper;
  const std::string pct = Signed(100 * rel, 0) + " %";
  if (std::fabs(rel) <= tolerance) {
    return "reproduced (" + pct + ", within ±" + Fmt(100 * tolerance, 0) + " %)";
  }
  return "differs (" + pct + "; tolerance ±" + Fmt(100 * tolerance, 0) + " %)" +
         (reason.empty() ? "" : ": " + reason);
}

}  // namespace

std::vector<Claim> Claims(const Results& results) {
  std::vector<Claim> out;
  using records::ExperimentResult;
  const records::OptimisersResult* opt = Find(results, &ExperimentResult::optimisers);
  const records::BestGaitResult* best = Find(results, &ExperimentResult::best_gait);
  const records::PrototypeGaitResult* proto = Find(results, &ExperimentResult::prototype_gait);
  const records::SurfacesResult* surf = Find(results, &ExperimentResult::surfaces);
  const records::RobotResult* robot = Find(results, &ExperimentResult::robot_result);
  const std::string model_reason =
      "the paper does not give every model parameter (servo speed, spring rest length, disk "
      "geometry, contact); ours are stated assumptions (README, 'The model and its assumptions')";

  // 1. the best simulated gait
  {
    Claim c{"Fittest simulated gait: distance in 7.5 s and speed (III.A)", "56 cm, 4.48 m/min", "",
            ""};
    if (best) {
      const sim::EpisodeResult& e = best->episode;
      const double cm = e.distance_m * 100;
      c.ours = Fmt(cm, 1) + " cm, " + Fmt(e.speed_m_per_min, 2) + " m/min (" +
               best->controller.source + ")";
      c.verdict = Near(cm, 100 * paper::kBestSimulatedDistanceM, 0.15, model_reason);
    } else {
      c.ours = NotRun("best-gait");
      c.verdict = "not run";
    }
    out.push_back(c);
  }
  // 2, 3. GA against the hill climber
  {
    Claim every{"The GA ends better than the hill climber for 2, 4 and 8 sines (II.C, Fig. 2)",
                "GA better in every case", "", ""};
    Claim grows{"The GA's advantage grows with the number of sines (II.C)", "grows with n", "", ""};
    if (opt) {
      std::string gaps;
      int better = 0;
      int pairs = 0;
      for (const records::SinesSummary& s : opt->summary) {
        gaps += (gaps.empty() ? "" : ", ") + std::string("n = ") + std::to_string(s.sines) + ": " +
                Signed(s.gap_cm, 1) + " cm";
      }
      using optimise::Algorithm;
      for (const records::OptimiserRun& r : opt->runs) {
        if (r.algorithm != Algorithm::kHillClimb) continue;
        for (const records::OptimiserRun& g : opt->runs) {
          if (g.algorithm == Algorithm::kGa && g.sines == r.sines && g.seed == r.seed) {
            ++pairs;
            if (g.best_cm > r.best_cm) ++better;
          }
        }
      }
      const std::string scale = ScaleOf(results, experiment::Kind::kOptimisers);
      const std::string note = scale == "paper" ? "" : " (scale " + scale + ", not the paper's)";
      every.ours = "GA better in " + std::to_string(better) + " of " + std::to_string(pairs) +
                   " seed pairs at equal simulations; mean GA − HC: " + gaps;
      every.verdict = (opt->ga_better_in_every_case ? "reproduced" : "not reproduced") + note;
      grows.ours = "mean GA − HC: " + gaps;
      grows.verdict = (opt->gap_grows_with_sines ? "reproduced" : "not reproduced") + note;
    } else {
      every.ours = grows.ours = NotRun("optimisers");
      every.verdict = grows.verdict = "not run";
    }
    out.push_back(every);
    out.push_back(grows);
  }
  // 4. resonance
  {
    Claim c{"The fittest controller drives the robot close to a natural frequency (III.A)",
            "resonance present", "", ""};
    if (best) {
      const records::FrequencyMatch& s = best->resonance.sphere;
      c.ours = "sphere at " + Fmt(s.frequency_hz, 3) + " Hz";
      if (s.natural) {
        c.ours += " = " + Fmt(s.ratio, 3) + " × " +
                  (s.multiple == 1.0 ? "" : Fmt(s.multiple, 1) + " × ") + *s.natural + " mode (" +
                  Fmt(s.natural_hz, 3) + " Hz)";
      }
      const std::string within = Fmt(100 * analysis::kNearNaturalTolerance, 0) + " %";
      c.verdict = best->resonance.resonant
                      ? "reproduced (within " + within + " of a natural frequency)"
                      : "not reproduced (no natural frequency within " + within + ")";
    } else {
      c.ours = NotRun("best-gait");
      c.verdict = "not run";
    }
    out.push_back(c);
  }
  // 5. gait kind
  {
    Claim c{"Gaits: hopping, sliding of the vertices, or both; no rolling (III.A, III.D)",
            "hopping and sliding", "", ""};
    if (best) {
      const analysis::GaitShares& g = best->gait;
      const std::string label = g.label;
      c.ours = label + " (airborne " + Fmt(100 * g.airborne, 0) + " %, sliding " +
               Fmt(100 * g.sliding, 0) + " %, rolling " + Fmt(100 * g.rolling, 0) + " %)";
      c.verdict = (label == "mixed" || label == "hopping" || label == "sliding")
                      ? "reproduced"
                      : "not reproduced (" + label + ")";
    } else {
      c.ours = NotRun("best-gait");
      c.verdict = "not run";
    }
    out.push_back(c);
  }
  // 6. hop height
  {
    Claim c{"The prototype hops up to 5 cm off the ground (III.B)", "up to 5 cm", "", ""};
    if (proto || best) {
      double hop = 0;
      std::string parts;
      if (best) {
        const double h = best->episode.max_hop_m * 100;
        hop = std::max(hop, h);
        parts += "fittest gait " + Fmt(h, 1) + " cm";
      }
      if (proto) {
        const double h = proto->episode.max_hop_m * 100;
        hop = std::max(hop, h);
        parts += std::string(parts.empty() ? "" : ", ") + "prototype gait " + Fmt(h, 1) + " cm";
      }
      c.ours = parts;
      c.verdict = Near(hop, 100 * paper::kPrototypeHopHeightM, 0.5,
                       "a simulated gait, not the prototype's; the paper's 5 cm is an "
                       "observation from video");
    } else {
      c.ours = NotRun("prototype-gait");
      c.verdict = "not run";
    }
    out.push_back(c);
  }
  // 7, 8, 9. the prototype gait
  {
    Claim speed{
        "The prototype gait (best 2-sine controller, one common frequency) moves at "
        "2.3 m/min (III.B)",
        "2.3 m/min", "", ""};
    Claim curve{"Its path curves slightly to the right (III.B, III.C)", "slightly right", "", ""};
    Claim dirs{
        "The three rotations of the base motors move in three directions 120 deg apart "
        "(III.B)",
        "120 deg apart", "", ""};
    if (proto) {
      const sim::EpisodeResult& e = proto->episode;
      const double v = e.speed_m_per_min;
      speed.ours = Fmt(v, 2) + " m/min over " + Fmt(e.duration_s, 0) + " s, at " +
                   Fmt(proto->common_frequency_hz, 2) + " Hz";
      speed.verdict = Near(v, paper::kPrototypeSpeedMPerMin, 0.25,
                           "simulation against the prototype on a real floor; " + model_reason);
      const records::PathShapeRecord& ps = proto->path_shape;
      const double k = ps.shape.curvature_per_m;
      const double turn = ps.shape.turn_deg;
      curve.ours = Signed(k, 3) + " 1/m (" + ps.Curves() + "), turned " + Signed(turn, 0) +
                   " deg over " + Fmt(ps.shape.length_m, 2) + " m";
      const bool right = k < 0;
      const bool slight = std::fabs(turn) <= 90.0;
      curve.verdict = right && slight ? "reproduced (curves right, less than 90 deg)"
                      : right         ? "differs (curves right, but by more than 90 deg)"
                                      : "not reproduced (curves left or not at all)";
      std::string heads;
      std::string gaps;
      bool all = true;
      for (const records::PermutationRun& p : proto->permutations) {
        heads += (heads.empty() ? "" : ", ") + Fmt(p.heading_deg, 0);
      }
      for (double g : proto->gaps_deg) {
        gaps += (gaps.empty() ? "" : ", ") + Signed(g, 0);
        all = all && std::fabs(std::fabs(g) - paper::kDirectionSpacingDeg) <= 15.0;
      }
      dirs.ours = "headings " + heads + " deg; gaps " + gaps + " deg";
      dirs.verdict = all ? "reproduced (every gap within 120 ± 15 deg)"
                         : "not reproduced (a gap outside 120 ± 15 deg): the top disk swings in "
                           "one vertical plane and breaks the 3-fold symmetry (README)";
    } else {
      speed.ours = curve.ours = dirs.ours = NotRun("prototype-gait");
      speed.verdict = curve.verdict = dirs.verdict = "not run";
    }
    out.push_back(speed);
    out.push_back(curve);
    out.push_back(dirs);
  }
  // 10. surfaces
  {
    Claim c{"The gait moves on soft carpet and on smooth tile (III.B)", "moves on both", "", ""};
    if (surf) {
      const records::SurfaceController& first = surf->controllers.at(0);
      const double worst = first.worst_relative_speed;
      const double share = first.share_at_least_half_speed;
      c.ours = "fittest controller: at least half its speed on " + Fmt(100 * share, 0) +
               " % of mu " + Fmt(surf->mu.front(), 2) + "–" + Fmt(surf->mu.back(), 1) + " × CFM " +
               Fmt(surf->cfm.front(), 2) + "–" + Fmt(surf->cfm.back(), 2) +
               "; the slowest surface keeps " + Fmt(100 * worst, 0) + " %";
      c.verdict = worst >= 0.25 ? "reproduced (at least 25 % of its speed on every surface tried)"
                                : "differs (below 25 % of its speed on some surfaces)";
    } else {
      c.ours = NotRun("surfaces");
      c.verdict = "not run";
    }
    out.push_back(c);
  }
  // 11. tipping
  {
    Claim c{"Rolling over an edge needs the sphere to move at 1.4 m/s (III.D)", "1.4 m/s", "", ""};
    if (robot) {
      const records::RollingRecord& r = robot->rolling;
      const double v = r.threshold_m_per_s;
      c.ours = Fmt(v, 2) + " m/s (energy bounds " + Fmt(r.energy_bound_frame_m_per_s, 2) + "–" +
               Fmt(r.energy_bound_both_m_per_s, 2) + " m/s)";
      c.verdict = Near(v, paper::kTippingSpeedMPerS, 0.15,
                       "the paper's masses and geometry with our assumed spring rest length and "
                       "the sphere's full dynamics; the paper's derivation is not given in full");
    } else {
      c.ours = NotRun("robot");
      c.verdict = "not run";
    }
    out.push_back(c);
  }
  // 12, 13, 14. power
  {
    Claim avg{"Average power of the gaits 3.00 W (III.C, Table III)", "3.00 W", "", ""};
    Claim rest{"Power at rest 0.77 W (III.C, Table III)", "0.77 W", "", ""};
    Claim life{"22 h of operation from 2 × 2200 mAh packs (III.C)", "22 h", "", ""};
    if (best || proto) {
      double sum = 0;
      int n = 0;
      std::string parts;
      const std::pair<const char*, const analysis::PowerResult*> gaits[] = {
          {"fittest ", best ? &best->power : nullptr},
          {"prototype ", proto ? &proto->power : nullptr}};
      for (const auto& [label, power] : gaits) {
        if (!power) continue;
        const double w = power->mean_power_w;
        sum += w;
        ++n;
        parts += (parts.empty() ? "" : ", ") + std::string(label) + Fmt(w, 2) + " W";
      }
      const double mean = sum / n;
      avg.ours = Fmt(mean, 2) + " W (" + parts + ")";
      avg.verdict = Near(mean, paper::kAveragePowerW, 0.15,
                         "a DC-motor estimate for simulated gaits that drive the servos much "
                         "harder than the prototype's; rotor inertia and the supply limit are "
                         "not modelled (README)");
      if (robot) {
        const double energy = robot->battery_energy_wh;
        life.ours = Fmt(robot->battery_life_at_paper_gait_power_h, 1) + " h at 3.00 W; " +
                    Fmt(analysis::BatteryLifeHours(energy, mean), 1) + " h at our gaits' " +
                    Fmt(mean, 2) + " W";
        life.verdict = "reproduced at the paper's power (the arithmetic: " + Fmt(energy, 0) +
                       " Wh / 3.00 W); our gaits' power gives less";
      }
    } else {
      avg.ours = NotRun("best-gait");
      avg.verdict = "not run";
    }
    if (robot) {
      const double w = robot->rest.mean_power_w;
      rest.ours = Fmt(w, 3) + " W";
      rest.verdict = std::fabs(w - paper::kStandingPowerW) <= 0.01
                         ? "reproduced (the spec's standing power is the paper's measurement, so "
                           "this checks only that the model adds nothing at rest)"
                         : "differs";
      if (life.ours.empty()) {
        life.ours = Fmt(robot->battery_life_at_paper_gait_power_h, 1) + " h at 3.00 W";
        life.verdict = "reproduced at the paper's power (the arithmetic)";
      }
    } else {
      rest.ours = NotRun("robot");
      rest.verdict = "not run";
      if (life.ours.empty()) {
        life.ours = NotRun("robot");
        life.verdict = "not run";
      }
    }
    out.push_back(avg);
    out.push_back(rest);
    out.push_back(life);
  }
  // not the paper's: this project's robustness target (issue 15), a row only
  // where the robust experiment ran
  if (const records::RobustResult* rob = Find(results, &ExperimentResult::robust)) {
    const auto pct = [](double x) { return Fmt(100 * x, 0) + " %"; };
    Claim c{"A robust gait keeps >= 50 % of its nominal speed on X % of held-out conditions "
            "(nominal gait: Y %) (issue 15, not the paper)",
            ">= 90 % (nominal about 30 %)", "", ""};
    const double x = rob->robust.keeps_half.mean, y = rob->nominal.keeps_half.mean;
    c.ours = "X = " + pct(x) + " (" + pct(rob->robust.keeps_half.min) + "–" +
             pct(rob->robust.keeps_half.max) + "), Y = " + pct(y) + ", over " +
             std::to_string(rob->robust.keeps_half.n) + " seeds";
    c.verdict = x >= 0.9 ? "met (mean over the seeds >= 90 %)"
                         : "not met (mean over the seeds < 90 %)";
    out.push_back(c);
  }
  // not the paper's: this project's steering target, a row only where the
  // steering experiment ran
  if (const records::SteeringResult* st = Find(results, &ExperimentResult::steering)) {
    const records::SteeringMission& n = st->nominal;
    Claim c{
        "Steering by gait switches: every waypoint reached within 15 cm on the default "
        "robot (not the paper)",
        "no figure (the paper does not steer); target: every waypoint within 15 cm", "", ""};
    std::string misses, times;
    bool within = n.healthy && !n.waypoints.empty();
    for (const records::SteeringWaypoint& w : n.waypoints) {
      misses += (misses.empty() ? "" : " / ") + Fmt(w.miss_cm, 1);
      times += (times.empty() ? "" : " / ") + (w.reached ? Fmt(w.time_s, 1) : std::string("-"));
      within = within && w.reached && w.miss_cm <= 15.0 + 1e-9;
    }
    const std::string scale = ScaleOf(results, experiment::Kind::kSteering);
    c.ours = std::to_string(n.waypoints.size()) + " waypoints: misses " + misses + " cm at " +
             times + " s; held-out: " + std::to_string(st->held_out_complete) + " of " +
             std::to_string(st->held_out.size()) + " reach every waypoint" +
             (scale == "paper" ? "" : " (scale " + scale + ", not the paper's)");
    c.verdict = within ? "met (every waypoint within 15 cm)"
                       : "not met (a waypoint missed by more than 15 cm, or not reached)";
    out.push_back(c);
  }
  // not the paper's either: the library's optimisers at equal simulations
  // (issue 16), a row per number of sines where that experiment ran; the
  // paper's GA-against-hill-climber rows stay as they are
  if (const records::OptimisersLibraryResult* lib =
          Find(results, &ExperimentResult::optimisers_library)) {
    const std::string scale = ScaleOf(results, experiment::Kind::kOptimisersLibrary);
    const std::string note = scale == "paper" ? "" : " (scale " + scale + ", not the paper's)";
    using optimise::Algorithm;
    for (const records::LibrarySines& x : lib->summary) {
      const records::LibraryAlgorithm *best = nullptr, *ga = nullptr, *cmaes = nullptr;
      for (const records::LibraryAlgorithm& a : x.algorithms) {
        if (a.algorithm == x.best) best = &a;
        if (a.algorithm == Algorithm::kGa) ga = &a;
        if (a.algorithm == Algorithm::kCmaes) cmaes = &a;
      }
      Claim c{"The best optimiser at equal simulations, " + std::to_string(x.sines) +
                  " sines (issue 16, not the paper)",
              "the paper's GA; expected: CMA-ES beats it", "", ""};
      const std::string over = "means over " + std::to_string(ga->budget_best_cm.n) +
                               " seeds at " + std::to_string(lib->settings.budget) +
                               " simulations";
      c.ours = std::string(optimise::ToString(x.best)) +
               (best == ga ? ", the GA itself: " + Fmt(best->budget_best_cm.mean, 1) + " cm"
                           : " " + Fmt(best->budget_best_cm.mean, 1) + " cm, the GA " +
                                 Fmt(ga->budget_best_cm.mean, 1) + " cm");
      if (!cmaes) {
        c.ours += "; " + over;
        c.verdict = "not run (cmaes is not among the algorithms)";
      } else {
        const records::UTest& t = *cmaes->against_ga;
        const std::string test = PEquals(t.p) + ", r = " + Signed(t.rank_biserial, 2);
        c.ours += (cmaes != best ? "; cmaes " + Fmt(cmaes->budget_best_cm.mean, 1) + " cm" : "") +
                  " (" + test + " against the GA); " + over;
        const bool ahead = cmaes->budget_best_cm.mean > ga->budget_best_cm.mean;
        const bool significant = t.p < 0.05;
        c.verdict = ahead && significant ? "met: CMA-ES beats the GA, significant at the 0.05 level (" + test + ")"
                    : ahead ? "not met: CMA-ES ahead of the GA, not significantly (" + test + ")"
                    : significant ? "not met: the GA beats CMA-ES, significant at the 0.05 level (" + test + ")"
                                  : "not met: CMA-ES does not beat the GA (" + test + ")";
        c.verdict += note;
      }
      out.push_back(c);
    }
  }
  return out;
}

}  // namespace tetrabot::report
