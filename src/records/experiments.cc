#include "tetrabot/records/experiments.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>

#include "tetrabot/control/controller_io.h"
#include "tetrabot/records/episode.h"
#include "tetrabot/records/run.h"

namespace tetrabot::records {

using io::Custom;
using io::Json;
using io::List;
using io::Member;
using io::Nested;
using io::OptionalMember;
using io::Optional;
using io::Table;
using io::Where;

namespace {

// A group of the record's members written as one object ("settings": {...}),
// for files whose nesting is not a struct of its own.
template <class R>
io::Field<R> Group(std::string name, std::string meaning, Table<R> inner) {
  auto t = std::make_shared<Table<R>>(std::move(inner));
  return Custom<R>(
      std::move(name), "", std::move(meaning), [t](const R& r) { return io::Write(r, *t); },
      [t](R& r, const Json& j, const Where& w) { r = io::Read<R>(j, *t, w, r); }, false);
}

// A member holding a controller file's whole object, read as the controller
// reader reads a file (a damaged controller in a record is refused there).
template <class R>
io::Field<R> Raw(std::string name, std::string meaning, Json R::*m) {
  return Custom<R>(
      std::move(name), "", std::move(meaning), [m](const R& r) { return r.*m; },
      [m](R& r, const Json& j, const Where& w) {
        if (!j.is_object()) w.Fail("expected an object");
        control::ParseController(j.dump(), w.file + ", in field '" + w.path + "'");
        r.*m = j;
      },
      false);
}

}  // namespace

const Table<ControllerUsed>& ControllerUsedFields() {
  using R = ControllerUsed;
  static const Table<R> t{
      Member("label", "", "as written in the experiment file", &R::label),
      Member("source", "", "built-in name, file, or run directory", &R::source),
      io::AtLeastOne(Member("sines_per_motor", "1", "n of equation (5)", &R::sines_per_motor)),
      Raw<R>("controller", "the controller file", &R::controller),
  };
  return t;
}

// ---------------------------------------------------------------- optimisers

Stats StatsOf(const std::vector<double>& x) {
  Stats s;
  for (double v : x) s.mean += v;
  s.mean /= static_cast<double>(x.size());
  double var = 0;
  for (double v : x) var += (v - s.mean) * (v - s.mean);
  s.sd = x.size() > 1 ? std::sqrt(var / static_cast<double>(x.size() - 1)) : 0.0;
  s.min = *std::min_element(x.begin(), x.end());
  s.max = *std::max_element(x.begin(), x.end());
  s.n = static_cast<int>(x.size());
  return s;
}

namespace {

const Table<Stats>& StatsFields() {
  static const Table<Stats> t{
      Member("mean", "", "mean over the seeds", &Stats::mean),
      Member("sd", "", "sample standard deviation (0 for one seed)", &Stats::sd),
      Member("min", "", "smallest", &Stats::min),
      Member("max", "", "largest", &Stats::max),
      Member("n", "1", "seeds", &Stats::n),
  };
  return t;
}

const Table<LocalMaximum>& LocalMaximumFields() {
  static const Table<LocalMaximum> t{
      Member("step", "1", "the step at which `patience` tries had failed", &LocalMaximum::step),
      Member("simulations", "1", "simulations to it", &LocalMaximum::simulations),
      Member("best_cm", "cm", "its fitness", &LocalMaximum::best_cm),
  };
  return t;
}

const Table<BestCurve>& CurveFields() {
  static const Table<BestCurve> t{
      Member("simulations", "1", "simulations at each change", &BestCurve::simulations),
      io::Checked<BestCurve>(Member("best_cm", "cm", "best fitness from there", &BestCurve::best_cm),
                             [](const BestCurve& c, const Where& w) {
                               if (c.best_cm.size() != c.simulations.size()) {
                                 w.Fail("has " + std::to_string(c.best_cm.size()) +
                                        " values for " + std::to_string(c.simulations.size()) +
                                        " of simulations, allowed one each");
                               }
                             }),
  };
  return t;
}

// The fields an evolution run's record (OptimiserRun, LibraryRun) begins
// with: which run, why it stopped, its counts and its best.
template <class R>
Table<R> RunHeadFields() {
  return {
      Member("id", "", "run directory under runs/", &R::id),
      io::NamedMember<R>("algorithm", "the evolve config's algorithm", &R::algorithm,
                         optimise::kAlgorithmNames, "not an algorithm"),
      io::AtLeastOne(Member("sines", "1", "sines per motor", &R::sines)),
      Member("seed", "1", "the run's seed", &R::seed),
      io::NamedMember<R>("reason", "why the run stopped", &R::reason, optimise::kStopReasonNames,
                         "not a stop reason"),
      Member("generations", "1", "generations (GA) or steps (hill climber)", &R::generations),
      Member("evaluations", "1", "fitness evaluations, cache hits included", &R::evaluations),
      Member("simulations", "1", "episodes simulated", &R::simulations),
      Member("unhealthy", "1", "unhealthy episodes", &R::unhealthy),
      Member("best_cm", "cm", "best fitness", &R::best_cm),
  };
}

// ... and ends with: its best against simulations and its verification.
template <class R>
Table<R> RunTailFields() {
  return {
      Nested<R, BestCurve>("curve", "best fitness against simulations", &R::curve, CurveFields),
      Optional(io::NestedOrNull<R, optimise::Verification>(
                   "verify", "its best and final population in the verify engine", &R::verify,
                   VerificationFields),
               [](const R& r) { return r.verify.has_value(); }),
  };
}

template <class R>
Table<R> Joined(std::initializer_list<Table<R>> parts) {
  Table<R> out;
  for (const Table<R>& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

const Table<OptimiserRun>& RunFields() {
  using R = OptimiserRun;
  const auto climber = [](const R& r) { return r.algorithm == optimise::Algorithm::kHillClimb; };
  static const Table<R> t = Joined<R>({
      RunHeadFields<R>(),
      {
          Member("final_mean_cm", "cm", "mean fitness of the final population", &R::final_mean_cm),
          OptionalMember("final_converged", "1",
                         "share of genes converged at the end (none for pagmo's algorithms)",
                         &R::final_converged),
          Member("best", "", "its best.json, relative to the experiment directory", &R::best),
          Optional(Custom<R>(
                       "budget", "1", "simulations given (those of its GA run)",
                       [](const R& r) { return Json(r.budget.value()); },
                       [](R& r, const Json& j, const Where& w) {
                         r.budget = io::detail::FromJsonValue<long long>(j, w);
                       }),
                   climber),
          Optional(io::NestedOrNull<R, LocalMaximum>("first_local_maximum",
                                                     "null: none within the budget",
                                                     &R::first_local_maximum, LocalMaximumFields),
                   climber),
      },
      RunTailFields<R>(),
  });
  return t;
}

const Table<OptimisersSettings>& OptimisersSettingsFields() {
  using R = OptimisersSettings;
  static const Table<R> t{
      io::AtLeastOne(Member("sines", "1", "sines per motor of the runs", &R::sines)),
      Member("seeds", "1", "seeds of the runs", &R::seeds),
      io::AtLeastOne(Member("population", "1", "GA population", &R::population)),
      io::AtLeastOne(Member("survivors", "1", "GA survivors", &R::survivors)),
      Member("mutation_rate", "1", "GA mutation rate per gene", &R::mutation_rate),
      Member("convergence_share", "1", "GA convergence share", &R::convergence_share),
      Member("max_generations", "1", "GA generation cap", &R::max_generations),
      Member("patience", "1", "hill climber's tries to a local maximum", &R::patience),
      Member("duration_s", "s", "episode length", &R::duration_s),
  };
  return t;
}

const Table<SinesSummary>& SummaryFields() {
  using R = SinesSummary;
  static const Table<R> t{
      io::AtLeastOne(Member("sines", "1", "sines per motor", &R::sines)),
      Nested<R, Stats>("ga_best_cm", "cm", &R::ga_best_cm, StatsFields),
      Nested<R, Stats>("ga_final_mean_cm", "cm", &R::ga_final_mean_cm, StatsFields),
      Nested<R, Stats>("ga_generations", "1", &R::ga_generations, StatsFields),
      Nested<R, Stats>("ga_simulations", "1", &R::ga_simulations, StatsFields),
      Nested<R, Stats>("hc_best_cm", "cm", &R::hc_best_cm, StatsFields),
      Nested<R, Stats>("hc_first_local_maximum_cm", "cm", &R::hc_first_local_maximum_cm,
                       StatsFields),
      Nested<R, Stats>("hc_first_local_maximum_simulations", "1",
                       &R::hc_first_local_maximum_simulations, StatsFields),
      Member("gap_cm", "cm", "mean GA best minus mean hill-climber best", &R::gap_cm),
  };
  return t;
}

}  // namespace

const Table<OptimisersResult>& OptimisersFields() {
  using R = OptimisersResult;
  static const Table<R> t{
      Nested<R, OptimisersSettings>("settings", "the runs' settings", &R::settings,
                                    OptimisersSettingsFields),
      List<R, OptimiserRun>("runs", "every run", &R::runs, RunFields),
      List<R, SinesSummary>("summary", "per number of sines", &R::summary, SummaryFields),
      Group<R>("claims", "the paper's claims II.C",
               {Member("ga_better_in_every_case", "", "GA beats its hill climber in every pair",
                       &R::ga_better_in_every_case),
                Member("gap_grows_with_sines", "", "the mean gap grows with the sines",
                       &R::gap_grows_with_sines)}),
  };
  return t;
}

}  // namespace tetrabot::records

namespace tetrabot::records {

namespace {

// ---------------------------------------------------------------- best-gait

const Table<MotorDrive>& MotorDriveFields() {
  using R = MotorDrive;
  static const Table<R> t{
      Member("motor", "1", "motor index", &R::motor),
      Nested<R, FrequencyMatch>("genes", "the controller's largest term", &R::genes, MatchFields),
      Nested<R, FrequencyMatch>("angle", "the simulated motor angle", &R::angle, MatchFields),
      Nested<R, FrequencyMatch>("spring_length", "the simulated spring length", &R::spring_length,
                                MatchFields),
  };
  return t;
}

const Table<ResonanceRecord>& ResonanceFields() {
  using R = ResonanceRecord;
  static const Table<R> t{
      List<R, analysis::NaturalFrequency>("natural", "the natural frequencies", &R::natural,
                                          NaturalFields),
      io::Checked<R>(List<R, MotorDrive>("motors", "each motor's drive", &R::motors,
                                         MotorDriveFields),
                     [](const R& r, const Where& w) {
                       if (r.motors.size() != static_cast<size_t>(model::kMotors)) {
                         w.Fail("has " + std::to_string(r.motors.size()) +
                                " motors, allowed 4");
                       }
                     }),
      Nested<R, FrequencyMatch>("sphere", "the sphere relative to the frame", &R::sphere,
                                MatchFields),
      Member("resonant", "", "the rule holds", &R::resonant),
      Member("rule", "", "the rule, in words", &R::rule),
  };
  return t;
}

}  // namespace

const Table<BestGaitResult>& BestGaitFields() {
  using R = BestGaitResult;
  static const Table<R> t{
      Group<R>("settings", "the experiment's settings",
               {Member("duration_s", "s", "the episode analysed", &R::duration_s),
                Member("power_duration_s", "s", "the episode of the power estimate",
                       &R::power_duration_s)}),
      Nested<R, ControllerUsed>("controller", "the gait", &R::controller, ControllerUsedFields),
      Nested<R, sim::EpisodeResult>("episode", "its episode", &R::episode, EpisodeFields),
      Nested<R, analysis::GaitShares>("gait", "its gait phases", &R::gait, GaitFields),
      Nested<R, PathXY>("path", "its path, every 0.05 s", &R::path, PathFields),
      Nested<R, ResonanceRecord>("resonance", "drive against natural frequencies", &R::resonance,
                                 ResonanceFields),
      Nested<R, analysis::PowerResult>("power", "its power", &R::power, PowerFields),
  };
  return t;
}

// ---------------------------------------------------------------- prototype-gait

namespace {

const Table<TermFrequency>& TermFrequencyFields() {
  static const Table<TermFrequency> t{
      Member("frequency_hz", "Hz", "C / 2 pi", &TermFrequency::frequency_hz),
      Member("amplitude_rad", "rad", "|B|", &TermFrequency::amplitude_rad),
  };
  return t;
}

const Table<FrequencyCandidate>& CandidateFields() {
  static const Table<FrequencyCandidate> t{
      Member("frequency_hz", "Hz", "the common frequency tried", &FrequencyCandidate::frequency_hz),
      Member("distance_7_5s_cm", "cm", "distance in 7.5 s with it (0 when unhealthy)",
             &FrequencyCandidate::distance_7_5s_cm),
  };
  return t;
}

const Table<PermutationRun>& PermutationFields() {
  using R = PermutationRun;
  static const Table<R> t{
      Custom<R>(
          "permutation", "", "motor i driven by channel P[i]",
          [](const R& r) { return Json(r.permutation); },
          [](R& r, const Json& j, const Where& w) {
            r.permutation = io::detail::FromJsonValue<decltype(r.permutation)>(j, w);
            std::array<bool, model::kMotors> seen{};
            for (const int p : r.permutation) {
              if (p < 0 || p >= model::kMotors || seen[p]) {
                w.Fail("must be a permutation of 0, 1, 2, 3, is " + j.dump());
              }
              seen[p] = true;
            }
          },
          false),
      Member("healthy", "", "the episode stayed healthy", &R::healthy),
      Member("distance_cm", "cm", "distance over the long run", &R::distance_cm),
      Member("speed_m_per_min", "m/min", "speed over the long run", &R::speed_m_per_min),
      Member("heading_deg", "deg", "direction of travel", &R::heading_deg),
      Nested<R, PathXY>("path", "its path (at most about 400 points)", &R::path, PathFields),
  };
  return t;
}

}  // namespace

const Table<PrototypeGaitResult>& PrototypeGaitFields() {
  using R = PrototypeGaitResult;
  static const Table<R> t{
      Group<R>("settings", "the experiment's settings",
               {Member("duration_s", "s", "the long run", &R::duration_s),
                Member("frequency_step_hz", "Hz", "the common frequency's rounding",
                       &R::frequency_step_hz),
                Member("window_s", "s", "window of the path's headings", &R::window_s),
                Member("power_duration_s", "s", "the episode of the power estimate",
                       &R::power_duration_s)}),
      Nested<R, ControllerUsed>("controller", "the evolved controller", &R::controller,
                                ControllerUsedFields),
      Custom<R>(
          "original_frequencies", "", "each motor's terms as evolved",
          [](const R& r) {
            Json a = Json::array();
            for (const auto& motor : r.original_frequencies) {
              Json m = Json::array();
              for (const TermFrequency& x : motor) m.push_back(io::Write(x, TermFrequencyFields()));
              a.push_back(m);
            }
            return a;
          },
          [](R& r, const Json& j, const Where& w) {
            if (!j.is_array()) w.Fail("expected a list");
            r.original_frequencies.clear();
            for (size_t i = 0; i < j.size(); ++i) {
              if (!j[i].is_array()) w.At(i).Fail("expected a list");
              std::vector<TermFrequency> m;
              for (size_t k = 0; k < j[i].size(); ++k) {
                m.push_back(io::Read<TermFrequency>(j[i][k], TermFrequencyFields(), w.At(i).At(k)));
              }
              r.original_frequencies.push_back(m);
            }
          },
          false),
      Member("weighted_mean_hz", "Hz", "amplitude-weighted mean term frequency",
             &R::weighted_mean_hz),
      Member("weighted_spread_hz", "Hz", "amplitude-weighted standard deviation",
             &R::weighted_spread_hz),
      List<R, FrequencyCandidate>("candidates", "every common frequency tried", &R::candidates,
                                  CandidateFields),
      Member("common_frequency_hz", "Hz", "the farthest candidate", &R::common_frequency_hz),
      Raw<R>("prototype_controller", "the controller at the common frequency",
             &R::prototype_controller),
      Nested<R, sim::EpisodeResult>("original_7_5s", "the evolved controller, 7.5 s",
                                    &R::original_7_5s, EpisodeFields),
      Nested<R, sim::EpisodeResult>("rounded_7_5s", "the prototype gait, 7.5 s", &R::rounded_7_5s,
                                    EpisodeFields),
      Nested<R, sim::EpisodeResult>("episode", "the prototype gait, the long run", &R::episode,
                                    EpisodeFields),
      Nested<R, analysis::GaitShares>("gait", "its gait phases", &R::gait, GaitFields),
      Nested<R, PathShapeRecord>("path_shape", "its path's shape", &R::path_shape, PathShapeFields),
      Nested<R, PathXY>("path", "its path, every 0.25 s", &R::path, PathFields),
      List<R, PermutationRun>("permutations", "the three rotations of the base motors",
                              &R::permutations, PermutationFields),
      Member("gaps_deg", "deg", "heading of rotation k+1 minus k", &R::gaps_deg),
      Nested<R, analysis::PowerResult>("power", "its power", &R::power, PowerFields),
  };
  return t;
}

// ---------------------------------------------------------------- surfaces

namespace {

const Table<SurfaceCell>& SurfaceCellFields() {
  using R = SurfaceCell;
  static const Table<R> t{
      Member("mu", "1", "Coulomb friction, both directions", &R::mu),
      Member("cfm", "1", "ODE's soft CFM at the spec's time step", &R::cfm),
      Member("stiffness_n_per_m", "N/m", "contact stiffness it gives", &R::stiffness_n_per_m),
      Member("damping_ns_per_m", "N*s/m", "contact damping it gives", &R::damping_ns_per_m),
      Member("healthy", "", "the episode stayed healthy", &R::healthy),
      Member("reason", "", "why not", &R::reason),
      Member("distance_cm", "cm", "distance (0 when unhealthy)", &R::distance_cm),
      Member("speed_m_per_min", "m/min", "speed (0 when unhealthy)", &R::speed_m_per_min),
      Member("relative_speed", "1", "speed over the default ground's", &R::relative_speed),
      Member("max_hop_cm", "cm", "highest hop", &R::max_hop_cm),
  };
  return t;
}

const Table<SurfaceController>& SurfaceControllerFields() {
  using R = SurfaceController;
  static const Table<R> t{
      Nested<R, ControllerUsed>("controller", "the gait", &R::controller, ControllerUsedFields),
      Member("nominal_speed_m_per_min", "m/min", "speed on the default ground",
             &R::nominal_speed_m_per_min),
      Member("nominal_distance_cm", "cm", "distance on the default ground",
             &R::nominal_distance_cm),
      List<R, SurfaceCell>("grid", "every surface", &R::grid, SurfaceCellFields),
      Member("worst_relative_speed", "1", "the slowest surface's relative speed",
             &R::worst_relative_speed),
      Member("share_at_least_half_speed", "1", "share of surfaces with at least half the speed",
             &R::share_at_least_half_speed),
  };
  return t;
}

}  // namespace

const Table<SurfacesResult>& SurfacesFields() {
  using R = SurfacesResult;
  static const Table<R> t{
      Group<R>("settings", "the surfaces",
               {Member("mu", "1", "friction values", &R::mu),
                Member("cfm", "1", "soft CFM values", &R::cfm),
                Member("erp", "1", "ERP of every surface", &R::erp),
                Member("duration_s", "s", "each episode", &R::duration_s),
                Member("dt_s", "s", "the spec's time step", &R::dt_s),
                Member("nominal_cfm", "1", "the default ground's CFM", &R::nominal_cfm),
                Member("nominal_erp", "1", "the default ground's ERP", &R::nominal_erp),
                Member("nominal_mu", "1", "the default ground's friction", &R::nominal_mu)}),
      List<R, SurfaceController>("controllers", "each gait on every surface", &R::controllers,
                                 SurfaceControllerFields),
  };
  return t;
}

// ---------------------------------------------------------------- robot

namespace {

const Table<RollingRecord>& RollingFields() {
  using R = RollingRecord;
  static const Table<R> t{
      Member("threshold_m_per_s", "m/s", "least sphere speed that tips the frame",
             &R::threshold_m_per_s),
      Member("direction_deg", "deg", "its direction above the outward horizontal",
             &R::direction_deg),
      Member("threshold_half_dt_m_per_s", "m/s", "the same at half the time step",
             &R::threshold_half_dt_m_per_s),
      Member("energy_bound_frame_m_per_s", "m/s", "energy bound, frame centroid lifted",
             &R::energy_bound_frame_m_per_s),
      Member("energy_bound_both_m_per_s", "m/s", "energy bound, both bodies lifted",
             &R::energy_bound_both_m_per_s),
      Member("edge_min_normal_n", "N", "least normal force on the edge", &R::edge_min_normal_n),
      Member("edge_max_friction", "1", "friction coefficient the edge needs",
             &R::edge_max_friction),
  };
  return t;
}

}  // namespace

const Table<RobotResult>& RobotFields() {
  using R = RobotResult;
  static const Table<R> t{
      Group<R>("settings", "the experiment's settings",
               {Member("rolling_directions", "1", "directions of the tipping search",
                       &R::rolling_directions),
                Member("power_duration_s", "s", "the episode at rest", &R::power_duration_s),
                Member("paper_gait_power_w", "W", "the paper's gait power, for battery life",
                       &R::paper_gait_power_w)}),
      List<R, analysis::NaturalFrequency>("natural", "natural frequencies", &R::natural,
                                          NaturalFields),
      Group<R>("eq4", "equation (4)",
               {Member("sphere_hz", "Hz", "sqrt(4k/m_s) / 2 pi", &R::eq4_sphere_hz),
                Member("frame_hz", "Hz", "the same for the frame", &R::eq4_frame_hz)}),
      Nested<R, RollingRecord>("rolling", "tipping over an edge", &R::rolling, RollingFields),
      Nested<R, analysis::PowerResult>("rest", "power at rest", &R::rest, PowerFields),
      Group<R>("battery", "battery",
               {Member("energy_wh", "W*h", "energy of the packs", &R::battery_energy_wh),
                Member("life_at_paper_gait_power_h", "h", "at the paper's gait power",
                       &R::battery_life_at_paper_gait_power_h),
                Member("life_at_rest_h", "h", "at rest", &R::battery_life_at_rest_h)}),
  };
  return t;
}

// ---------------------------------------------------------------- provenance, timing

namespace {

const Table<Resume>& ResumeFields() {
  static const Table<Resume> t{
      Member("command", "", "the command that resumed", &Resume::command),
      Member("source_commit", "", "its source commit", &Resume::source_commit),
      Member("utc", "", "when", &Resume::utc),
  };
  return t;
}

const Table<Provenance>& ProvenanceFields() {
  using R = Provenance;
  static const Table<R> t{
      io::Derived<R>("format", "", kProvenanceFormat,
                     [](const R&) { return Json(kProvenanceFormat); }),
      io::Derived<R>("version", "", "2", [](const R&) { return Json(kProvenanceVersion); }),
      Member("command", "", "the command line that began it", &R::command),
      io::NamedMember<R>("engine", "the physics engine of every episode", &R::engine,
                         sim::kEngineNames),
      Member("file", "", "the experiment file", &R::file),
      Member("scale", "", "the scale", &R::scale),
      Member("tetrabot_version", "", "the program's version", &R::tetrabot_version),
      Member("source_commit", "", "the source commit it was built from", &R::source_commit),
      Member("started_utc", "", "when it began", &R::started_utc),
      Optional(Custom<R>(
                   "verify_engine", "", "the engine the runs' final populations are verified in",
                   [](const R& r) { return Json(sim::ToString(*r.verify_engine)); },
                   [](R& r, const Json& j, const Where& w) {
                     const auto e =
                         sim::kEngineNames.Parse(io::detail::FromJsonValue<std::string>(j, w));
                     if (!e) w.Fail("not allowed, allowed " + sim::kEngineNames.List());
                     r.verify_engine = *e;
                   }),
               [](const R& r) { return r.verify_engine.has_value(); }),
      Optional(List<R, Resume>("resumed", "each resume", &R::resumed, ResumeFields),
               [](const R& r) { return !r.resumed.empty(); }),
      Optional(Member("notes", "", "an operator's notes, printed by the report", &R::notes),
               [](const R& r) { return !r.notes.empty(); }),
  };
  return t;
}

const Table<Session>& SessionFields() {
  using R = Session;
  static const Table<R> t{
      Member("started_utc", "", "when it began", &R::started_utc),
      Member("threads", "1", "its threads", &R::threads),
      Member("end", "", "running, finished, interrupted, failed or killed", &R::end),
      io::OptionalMember("wall_s", "s", "its wall time, once it ended", &R::wall_s),
      io::OptionalMember("ended_utc", "", "when it ended", &R::ended_utc),
  };
  return t;
}

const Table<Timing>& TimingFields() {
  using R = Timing;
  static const Table<R> t{
      List<R, Session>("sessions", "every session", &R::sessions, SessionFields),
      Member("wall_s", "s", "the sessions' known wall times, summed", &R::wall_s),
      Member("complete", "", "no session was killed", &R::complete),
      Member("threads", "1", "threads of the last session", &R::threads),
  };
  return t;
}

}  // namespace

std::string ToJson(const Provenance& p) { return io::Write(p, ProvenanceFields()).dump(2) + "\n"; }

Provenance ParseProvenance(const std::string& text, const std::string& file) {
  Json j = io::ParseRecordFile(text, file, kProvenanceFormat);
  const Json version = j.value("version", Json());
  if (version == 1) {
    if (j.contains("engine")) io::Where{file, "engine"}.Fail("unknown field in version 1");
    j["engine"] = sim::ToString(sim::EngineKind::kOde);
    j["version"] = kProvenanceVersion;
  } else if (version != kProvenanceVersion) {
    io::Where{file, "version"}.Fail("this program reads 1 and " +
                                    std::to_string(kProvenanceVersion));
  }
  return io::Read<Provenance>(j, ProvenanceFields(), {file, ""});
}

void Timing::Total() {
  wall_s = 0;
  complete = true;
  for (const Session& s : sessions) {
    if (s.wall_s) wall_s += *s.wall_s;
    if (s.end == "killed") complete = false;
  }
  threads = sessions.empty() ? 0 : sessions.back().threads;
}

std::string ToJson(const Timing& t) { return io::Write(t, TimingFields()).dump(2) + "\n"; }

Timing ParseTiming(const std::string& text, const std::string& file) {
  const Timing t = io::Read<Timing>(io::ParseRecordFile(text, file), TimingFields(), {file, ""});
  // the totals follow from the sessions: a hand-edited file that disagrees is refused
  Timing total = t;
  total.Total();
  if (total.wall_s != t.wall_s || total.complete != t.complete || total.threads != t.threads) {
    throw io::InputError(file + ": field 'wall_s': the sessions give wall_s " +
                         io::Json(total.wall_s).dump() + ", complete " +
                         (total.complete ? "true" : "false") + ", threads " +
                         std::to_string(total.threads) + "; the file says otherwise");
  }
  return t;
}

// ---------------------------------------------------------------- engines

namespace {

const Table<EngineEpisode>& EngineEpisodeFields() {
  using R = EngineEpisode;
  static const Table<R> t{
      Member("healthy", "", "the episode stayed healthy", &R::healthy),
      Member("distance_cm", "cm", "distance (0 when unhealthy)", &R::distance_cm),
      Member("heading_deg", "deg", "direction of travel", &R::heading_deg),
      Member("airborne_fraction", "1", "share of steps with no vertex on the ground",
             &R::airborne_fraction),
      Member("max_hop_cm", "cm", "highest hop", &R::max_hop_cm),
  };
  return t;
}

const Table<EngineGait>& EngineGaitFields() {
  using R = EngineGait;
  static const Table<R> t{
      Member("run", "", "the optimiser run", &R::run),
      io::AtLeastOne(Member("sines", "1", "its sines per motor", &R::sines)),
      Member("recorded_cm", "cm", "its fitness as the run recorded it", &R::recorded_cm),
      List<R, EngineEpisode>("engines", "its episode in each engine", &R::engines,
                             EngineEpisodeFields),
  };
  return t;
}

const Table<EngineAgreement>& EngineAgreementFields() {
  using R = EngineAgreement;
  static const Table<R> t{
      Member("engine", "", "the engine", &R::engine),
      Member("healthy", "1", "gaits healthy in both engines", &R::healthy),
      io::OptionalMember("spearman", "1", "rank correlation of distance (absent: undefined)",
                         &R::spearman),
      Member("median_ratio", "1", "median distance ratio, this engine over the evolving one",
             &R::median_ratio),
      Member("min_ratio", "1", "smallest ratio", &R::min_ratio),
      Member("max_ratio", "1", "largest ratio", &R::max_ratio),
      Member("share_at_least_half", "1", "share of gaits keeping at least half their distance",
             &R::share_at_least_half),
  };
  return t;
}

}  // namespace

const Table<EnginesResult>& EnginesFields() {
  using R = EnginesResult;
  static const Table<R> t{
      Member("duration_s", "s", "each episode", &R::duration_s),
      Member("evolved_in", "", "the engine of the optimiser runs", &R::evolved_in),
      Member("engines", "", "every engine, the evolving one first", &R::engines),
      Member("reproduces_records", "", "the evolving engine gives every recorded fitness exactly",
             &R::reproduces_records),
      List<R, EngineGait>("gaits", "the fittest gait of every run", &R::gaits, EngineGaitFields),
      List<R, EngineAgreement>("agreement", "each other engine against the evolving one",
                               &R::agreement, EngineAgreementFields),
  };
  return t;
}

// ---------------------------------------------------------------- robust

namespace {

const Table<RobustSettings>& RobustSettingsFields() {
  using R = RobustSettings;
  static const Table<R> t{
      Member("seeds", "1", "seeds of the runs (each a nominal and a robust run)", &R::seeds),
      io::AtLeastOne(Member("sines", "1", "sines per motor", &R::sines)),
      io::AtLeastOne(Member("population", "1", "GA population", &R::population)),
      io::AtLeastOne(Member("survivors", "1", "GA survivors", &R::survivors)),
      Member("simulations", "1", "each run's budget of simulated episodes", &R::simulations),
      Member("duration_s", "s", "episode length", &R::duration_s),
      Member("conditions", "", "the conditions section (YAML)", &R::conditions),
  };
  return t;
}

const Table<RobustRun>& RobustRunFields() {
  using R = RobustRun;
  static const Table<R> t{
      Member("id", "", "the run's directory under runs/", &R::id),
      Member("robust", "", "evolved over the conditions (else the nominal episode)", &R::robust),
      Member("seed", "1", "the run's seed", &R::seed),
      Member("generations", "1", "generations done", &R::generations),
      Member("simulations", "1", "episodes simulated", &R::simulations),
      Member("best_cm", "cm", "its fitness as the run scored it (robust: the aggregate)",
             &R::best_cm),
      Member("best", "", "its best.json, relative to the experiment directory", &R::best),
      Nested<R, robust::RobustnessReport>("robustness", "its best on the held-out set",
                                          &R::robustness, RobustnessReportFields),
  };
  return t;
}

const Table<RobustSide>& RobustSideFields() {
  using R = RobustSide;
  static const Table<R> t{
      Nested<R, Stats>("nominal_cm", "cm", &R::nominal_cm, StatsFields),
      Nested<R, Stats>("held_out_median_cm", "cm", &R::held_out_median_cm, StatsFields),
      Nested<R, Stats>("keeps_half", "1", &R::keeps_half, StatsFields),
      Nested<R, Stats>("phase_spread", "1", &R::phase_spread, StatsFields),
      Nested<R, Stats>("start_time_spread", "1", &R::start_time_spread, StatsFields),
      Member("engines", "", "the other engines", &R::engines),
      List<R, Stats>("engine_ratio", "distance in each other engine over the run's engine",
                     &R::engine_ratio, StatsFields),
  };
  return t;
}

}  // namespace

const Table<RobustResult>& RobustFields() {
  using R = RobustResult;
  static const Table<R> t{
      Nested<R, RobustSettings>("settings", "the runs' settings", &R::settings,
                                RobustSettingsFields),
      List<R, RobustRun>("runs", "every run", &R::runs, RobustRunFields),
      Nested<R, RobustSide>("nominal", "the nominal runs, over the seeds", &R::nominal,
                            RobustSideFields),
      Nested<R, RobustSide>("robust", "the robust runs, over the seeds", &R::robust,
                            RobustSideFields),
  };
  return t;
}

// ---------------------------------------------------------------- optimisers-library

namespace {

inline constexpr NameTable<bool, 2> kPValueMethods{{"normal", "exact"}};

const Table<LibrarySettings>& LibrarySettingsFields() {
  using R = LibrarySettings;
  static const Table<R> t{
      Custom<R>(
          "algorithms", "", "the optimisers compared (the GA among them)",
          [](const R& r) {
            Json a = Json::array();
            for (const optimise::Algorithm x : r.algorithms) a.push_back(optimise::ToString(x));
            return a;
          },
          [](R& r, const Json& j, const Where& w) {
            r.algorithms.clear();
            for (const std::string& name : io::detail::FromJsonValue<std::vector<std::string>>(j, w)) {
              const auto a = optimise::kAlgorithmNames.Parse(name);
              if (!a) w.Fail("'" + name + "' is not an algorithm, allowed " +
                             optimise::kAlgorithmNames.List());
              r.algorithms.push_back(*a);
            }
          },
          false),
      io::AtLeastOne(Member("sines", "1", "sines per motor of the runs", &R::sines)),
      Member("seeds", "1", "seeds of the runs (each algorithm and sines)", &R::seeds),
      io::AtLeastOne(Member("budget", "1", "simulations per run, every algorithm's", &R::budget)),
      Member("duration_s", "s", "episode length", &R::duration_s),
      io::AtLeastOne(Member("ga_population", "1", "GA population", &R::ga_population)),
      io::AtLeastOne(Member("ga_survivors", "1", "GA survivors", &R::ga_survivors)),
      Member("cache", "1", "fitness cache entries of every run", &R::cache),
  };
  return t;
}

const Table<LibraryRun>& LibraryRunFields() {
  using R = LibraryRun;
  static const Table<R> t = Joined<R>({
      RunHeadFields<R>(),
      {
          Member("budget_simulations", "1",
                 "simulations at its last generation within the budget (its first if none is)",
                 &R::budget_simulations),
          Member("budget_best_cm", "cm", "best fitness there: what the comparison uses",
                 &R::budget_best_cm),
          Member("best", "", "its best.json, relative to the experiment directory", &R::best),
      },
      RunTailFields<R>(),
  });
  return t;
}

const Table<UTest>& UTestFields() {
  using R = UTest;
  static const Table<R> t{
      Member("u", "1", "U of the algorithm: seed pairs it wins, ties one half", &R::u),
      Member("p", "1", "two-sided p-value", &R::p),
      io::NamedMember<R>("method", "of the p-value: exact or normal (approximation)", &R::exact,
                         kPValueMethods),
      Member("rank_biserial", "1", "2 U / (n n_GA) - 1: > 0 when the algorithm does better",
             &R::rank_biserial),
  };
  return t;
}

const Table<LibraryAlgorithm>& LibraryAlgorithmFields() {
  using R = LibraryAlgorithm;
  static const Table<R> t{
      io::NamedMember<R>("algorithm", "the optimiser", &R::algorithm, optimise::kAlgorithmNames,
                         "not an algorithm"),
      Nested<R, Stats>("budget_best_cm", "cm, best at the budget", &R::budget_best_cm,
                       StatsFields),
      Nested<R, Stats>("simulations", "1, simulations used", &R::simulations, StatsFields),
      Optional(io::NestedOrNull<R, UTest>("against_ga",
                                          "Mann-Whitney U test of its bests against the GA's",
                                          &R::against_ga, UTestFields),
               [](const R& r) { return r.algorithm != optimise::Algorithm::kGa; }),
      Nested<R, BestCurve>("mean_curve", "mean best over the seeds against simulations",
                           &R::mean_curve, CurveFields),
  };
  return t;
}

const Table<LibrarySines>& LibrarySinesFields() {
  using R = LibrarySines;
  static const Table<R> t{
      io::AtLeastOne(Member("sines", "1", "sines per motor", &R::sines)),
      List<R, LibraryAlgorithm>("algorithms", "each algorithm, in the settings' order",
                                &R::algorithms, LibraryAlgorithmFields),
      io::NamedMember<R>("best", "the highest mean best at the budget", &R::best,
                         optimise::kAlgorithmNames, "not an algorithm"),
  };
  return t;
}

}  // namespace

const Table<OptimisersLibraryResult>& OptimisersLibraryFields() {
  using R = OptimisersLibraryResult;
  static const Table<R> t{
      Nested<R, LibrarySettings>("settings", "the runs' settings", &R::settings,
                                 LibrarySettingsFields),
      List<R, LibraryRun>("runs", "every run", &R::runs, LibraryRunFields),
      List<R, LibrarySines>("summary", "per number of sines", &R::summary, LibrarySinesFields),
  };
  return t;
}

// ---------------------------------------------------------------- steering

namespace {

const Table<SteeringSettings>& SteeringSettingsFields() {
  using R = SteeringSettings;
  static const Table<R> t{
      Nested<R, ControllerUsed>("controller", "the gait whose permutations steer", &R::controller,
                                ControllerUsedFields),
      Member("waypoints_x_m", "m", "each waypoint's x offset from the start", &R::waypoints_x_m),
      Member("waypoints_y_m", "m", "each waypoint's y offset from the start", &R::waypoints_y_m),
      Member("tolerance_m", "m", "a waypoint is reached within this", &R::tolerance_m),
      Member("measure_s", "s", "each gait measured from rest over this long", &R::measure_s),
      Member("max_segment_s", "s", "the longest segment between re-plans", &R::max_segment_s),
      Member("max_time_s", "s", "a mission gives up after this long", &R::max_time_s),
      Member("adapt", "1", "share each segment moves its gait's model", &R::adapt),
      Member("switch_cost_m", "m", "what a plan must gain to switch gait", &R::switch_cost_m),
      Member("held_out_samples", "1", "missions on held-out conditions", &R::held_out_samples),
      Member("conditions", "", "the conditions section (YAML)", &R::conditions),
  };
  return t;
}

const Table<SteeringWaypoint>& SteeringWaypointFields() {
  using R = SteeringWaypoint;
  static const Table<R> t{
      Member("x_m", "m", "offset from the start", &R::x_m),
      Member("y_m", "m", "offset from the start", &R::y_m),
      Member("reached", "", "within the tolerance", &R::reached),
      Member("miss_cm", "cm", "closest approach while it was the target", &R::miss_cm),
      Member("time_s", "s", "mission time reached (or of the closest approach)", &R::time_s),
  };
  return t;
}

const Table<SteeringMission>& SteeringMissionFields() {
  using R = SteeringMission;
  static const Table<R> t{
      Member("condition", "", "nominal, or held-out N (the set's N-th)", &R::condition),
      Member("values", "", "the condition's value per varied parameter", &R::values),
      Member("complete", "", "every waypoint reached", &R::complete),
      Member("healthy", "", "the simulation stayed healthy", &R::healthy),
      Member("reason", "", "why it stopped short", &R::reason),
      Member("duration_s", "s", "mission time at its end", &R::duration_s),
      Member("switches", "1", "gait switches", &R::switches),
      Member("model_resets", "1", "times the learned gait models were forgotten", &R::model_resets),
      List<R, SteeringWaypoint>("waypoints", "each waypoint", &R::waypoints,
                                SteeringWaypointFields),
  };
  return t;
}

}  // namespace

const Table<SteeringResult>& SteeringFields() {
  using R = SteeringResult;
  static const Table<R> t{
      Nested<R, SteeringSettings>("settings", "the missions' settings", &R::settings,
                                  SteeringSettingsFields),
      Nested<R, SteeringMission>("nominal", "the mission on the experiment's robot", &R::nominal,
                                 SteeringMissionFields),
      List<R, SteeringMission>("held_out", "the mission on each held-out condition", &R::held_out,
                               SteeringMissionFields),
      Member("held_out_complete", "1", "held-out missions that reached every waypoint",
             &R::held_out_complete),
  };
  return t;
}

// ---------------------------------------------------------------- the file

namespace {

const Table<ExperimentResult>& HeaderFields() {
  using R = ExperimentResult;
  static const Table<R> t{
      io::Derived<R>("format", "", "tetrabot-experiment-result",
                     [](const R&) { return Json(kExperimentResultFormat); }),
      io::Derived<R>("version", "", "1", [](const R&) { return Json(kExperimentResultVersion); }),
      Member("experiment", "", "its name", &R::experiment),
      io::NamedMember<R>("kind", "what it does", &R::kind, experiment::kKindNames, "not a kind"),
      Member("title", "", "for the report", &R::title),
      Member("description", "", "for the report", &R::description),
      Member("scale", "", "the scale it ran at", &R::scale),
      Member("robot", "", "the robot", &R::robot),
  };
  return t;
}

template <class K>
void Append(Json& j, const std::optional<K>& part, const Table<K>& table) {
  if (!part) return;
  j.update(io::Write(*part, table));
}

}  // namespace

std::string ToJson(const ExperimentResult& r) {
  Json j = io::Write(r, HeaderFields());
  Append(j, r.optimisers, OptimisersFields());
  Append(j, r.best_gait, BestGaitFields());
  Append(j, r.prototype_gait, PrototypeGaitFields());
  Append(j, r.surfaces, SurfacesFields());
  Append(j, r.robot_result, RobotFields());
  Append(j, r.engines, EnginesFields());
  Append(j, r.robust, RobustFields());
  Append(j, r.optimisers_library, OptimisersLibraryFields());
  Append(j, r.steering, SteeringFields());
  return j.dump(2) + "\n";
}

ExperimentResult ParseExperimentResult(const std::string& text, const std::string& file) {
  const Json j = io::ParseRecordFile(text, file, kExperimentResultFormat);
  const Where w{file, ""};
  if (!j.contains("version") || !j["version"].is_number_integer() ||
      j["version"].get<int>() != kExperimentResultVersion) {
    throw io::InputError(file + ": field 'version': this program reads version " +
                         std::to_string(kExperimentResultVersion));
  }
  ExperimentResult r = io::ReadFields<ExperimentResult>(j, HeaderFields(), w);
  switch (r.kind) {
    case experiment::Kind::kOptimisers:
      r.optimisers = io::ReadFields<OptimisersResult>(j, OptimisersFields(), w);
      break;
    case experiment::Kind::kBestGait:
      r.best_gait = io::ReadFields<BestGaitResult>(j, BestGaitFields(), w);
      break;
    case experiment::Kind::kPrototypeGait:
      r.prototype_gait = io::ReadFields<PrototypeGaitResult>(j, PrototypeGaitFields(), w);
      break;
    case experiment::Kind::kSurfaces:
      r.surfaces = io::ReadFields<SurfacesResult>(j, SurfacesFields(), w);
      break;
    case experiment::Kind::kRobot:
      r.robot_result = io::ReadFields<RobotResult>(j, RobotFields(), w);
      break;
    case experiment::Kind::kRobust:
      r.robust = io::ReadFields<RobustResult>(j, RobustFields(), w);
      break;
    case experiment::Kind::kOptimisersLibrary:
      r.optimisers_library =
          io::ReadFields<OptimisersLibraryResult>(j, OptimisersLibraryFields(), w);
      break;
    case experiment::Kind::kSteering:
      r.steering = io::ReadFields<SteeringResult>(j, SteeringFields(), w);
      break;
    case experiment::Kind::kEngines: {
      r.engines = io::ReadFields<EnginesResult>(j, EnginesFields(), w);
      // every gait has one episode per engine, and each agreement names one
      const EnginesResult& e = *r.engines;
      for (const EngineGait& g : e.gaits) {
        if (g.engines.size() != e.engines.size()) {
          Where{file, "gaits"}.Fail("run '" + g.run + "' has " + std::to_string(g.engines.size()) +
                                    " episodes for " + std::to_string(e.engines.size()) +
                                    " engines");
        }
      }
      for (const EngineAgreement& a : e.agreement) {
        if (std::find(e.engines.begin() + 1, e.engines.end(), a.engine) == e.engines.end()) {
          Where{file, "agreement"}.Fail("'" + a.engine + "' is not one of the compared engines");
        }
      }
      break;
    }
  }
  // the file holds the header's fields and its kind's, nothing else (checked
  // after them: a misspelt field is reported as the field missing)
  std::vector<std::string> known;
  io::AddNames(known, HeaderFields());
  switch (r.kind) {
    case experiment::Kind::kOptimisers: io::AddNames(known, OptimisersFields()); break;
    case experiment::Kind::kBestGait: io::AddNames(known, BestGaitFields()); break;
    case experiment::Kind::kPrototypeGait: io::AddNames(known, PrototypeGaitFields()); break;
    case experiment::Kind::kSurfaces: io::AddNames(known, SurfacesFields()); break;
    case experiment::Kind::kRobot: io::AddNames(known, RobotFields()); break;
    case experiment::Kind::kRobust: io::AddNames(known, RobustFields()); break;
    case experiment::Kind::kOptimisersLibrary:
      io::AddNames(known, OptimisersLibraryFields());
      break;
    case experiment::Kind::kEngines: io::AddNames(known, EnginesFields()); break;
    case experiment::Kind::kSteering:
      io::AddNames(known, SteeringFields());
      break;
  }
  io::RefuseUnknownKeys(j, known, w);
  return r;
}

}  // namespace tetrabot::records
