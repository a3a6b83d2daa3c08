#include "tetrabot/records/run.h"

#include "tetrabot/io/files.h"
#include "tetrabot/records/robustness.h"

namespace tetrabot::records {

using io::Json;
using io::Where;

namespace {

const io::Table<optimise::EvaluationCounts>& CountsFields() {
  using R = optimise::EvaluationCounts;
  static const io::Table<R> t{
      io::Member("evaluations", "1", "fitness requests by the algorithm", &R::evaluations),
      io::Member("simulations", "1", "episodes simulated", &R::simulations),
      // (a part is never more than its whole)
      io::Checked<R>(io::Member("cache_hits", "1", "requests answered by the cache", &R::cache_hits),
                     [](const R& r, const Where& w) {
                       if (r.cache_hits > r.evaluations) {
                         w.Fail("is " + std::to_string(r.cache_hits) + ", allowed at most the " +
                                std::to_string(r.evaluations) + " evaluations");
                       }
                     }),
      io::Checked<R>(io::Member("unhealthy", "1", "simulated episodes that blew up", &R::unhealthy),
                     [](const R& r, const Where& w) {
                       if (r.unhealthy > r.simulations) {
                         w.Fail("is " + std::to_string(r.unhealthy) + ", allowed at most the " +
                                std::to_string(r.simulations) + " simulations");
                       }
                     }),
  };
  return t;
}

const io::Table<optimise::VerifiedPopulation>& VerifiedPopulationFields() {
  using R = optimise::VerifiedPopulation;
  static const io::Table<R> t{
      io::AtLeastOne(io::Member("count", "1", "members of the final population", &R::count)),
      io::Member("run_healthy", "1", "of them healthy in the run's engine", &R::run_healthy),
      io::Member("healthy", "1", "of them healthy in the verify engine", &R::healthy),
      io::Member("healthy_in_both", "1", "the pairs of the paired statistics", &R::healthy_in_both),
      io::Scaled("run_mean_fitness_cm", "cm", "mean fitness in the run's engine (healthy)",
                 &R::run_mean, 100.0),
      io::Scaled("mean_fitness_cm", "cm", "mean fitness in the verify engine (healthy)", &R::mean,
                 100.0),
      io::Scaled("run_median_fitness_cm", "cm", "median fitness in the run's engine (healthy)",
                 &R::run_median, 100.0),
      io::Scaled("median_fitness_cm", "cm", "median fitness in the verify engine (healthy)",
                 &R::median, 100.0),
      io::OptionalMember("median_ratio", "1",
                         "median of verify / run fitness (healthy in both, run fitness > 0; "
                         "absent: none)",
                         &R::median_ratio),
      io::OptionalMember("spearman", "1",
                         "rank correlation of the two fitness lists (healthy in both; absent: "
                         "undefined)",
                         &R::spearman),
  };
  return t;
}

const io::Table<optimise::VerifiedFittest>& VerifiedFittestFields() {
  using R = optimise::VerifiedFittest;
  static const io::Table<R> t{
      io::AtLeastOne(io::Member("count", "1", "distinct genomes, the fittest of the final population", &R::count)),
      io::Member("healthy", "1", "of them healthy in the verify engine", &R::healthy),
      io::Scaled("run_mean_fitness_cm", "cm", "their mean fitness in the run's engine",
                 &R::run_mean, 100.0),
      io::Scaled("mean_fitness_cm", "cm", "their mean in the verify engine (unhealthy: 0)",
                 &R::mean, 100.0),
      io::OptionalMember("ratio", "1", "mean in the verify engine / in the run's (absent: "
                         "the run's mean is not above 0)", &R::ratio),
  };
  return t;
}

}  // namespace

// result.json's verify block: the summary (the members are verify.json's)
const io::Table<optimise::Verification>& VerificationFields() {
  using R = optimise::Verification;
  static const io::Table<R> t{
      io::NamedMember<R>("run_engine", "the run's engine", &R::run_engine, sim::kEngineNames),
      io::NamedMember<R>("engine", "the verify engine", &R::engine, sim::kEngineNames),
      io::Nested<R, optimise::FitnessPair>("best", "the run's best in both engines", &R::best,
                                           FitnessPairFields),
      io::Nested<R, optimise::VerifiedPopulation>("population",
                                                  "the final population in both engines",
                                                  &R::population, VerifiedPopulationFields),
      io::Nested<R, optimise::VerifiedFittest>(
          "fittest", "the fittest distinct genomes (at most 10) in both engines", &R::fittest,
          VerifiedFittestFields),
  };
  return t;
}

namespace {

// verify.json
const io::Table<optimise::Verification>& VerifyFileFields() {
  using R = optimise::Verification;
  static const io::Table<R> t{
      io::NamedMember<R>("run_engine", "the run's engine", &R::run_engine, sim::kEngineNames),
      io::NamedMember<R>("engine", "the verify engine", &R::engine, sim::kEngineNames),
      io::List<R, optimise::FitnessPair>("members",
                                         "the final population in population.json's order",
                                         &R::members, FitnessPairFields),
  };
  return t;
}

}  // namespace

const io::Table<FrontMember>& FrontMemberFields() {
  using R = FrontMember;
  static const io::Table<R> t{
      io::Member("distance_cm", "cm", "distance in the episode (the nominal one)", &R::distance_cm),
      io::OptionalMember("power_w", "W", "mean electrical power (the power front)", &R::power_w),
      io::OptionalMember("robustness_cm", "cm",
                         "aggregate distance over the conditions (the robustness front)",
                         &R::robustness_cm),
      io::Member("genome", "", "its genes", &R::genome),
  };
  return t;
}

const io::Table<FrontRecord>& FrontFields() {
  using R = FrontRecord;
  static const io::Table<R> t{
      io::NamedMember<R>("objective", "the second objective", &R::objective,
                         optimise::kSecondObjectiveNames),
      io::Member("generation", "1", "the generation it is of", &R::generation),
      io::Member("sines_per_motor", "1", "n of its genomes", &R::sines_per_motor),
      io::Member("duration_s", "s", "each episode", &R::duration_s),
      io::List<R, FrontMember>("members", "the non-dominated members, fastest first", &R::members,
                               FrontMemberFields),
  };
  return t;
}

std::string FrontJson(const FrontRecord& r) {
  Json j = {{"format", kFrontFormat}, {"version", kFrontVersion}};
  j.update(io::Write(r, FrontFields()));
  return j.dump(1) + "\n";
}

FrontRecord ReadFront(const std::string& path) { return ParseFront(io::ReadTextFile(path), path); }

namespace {

// A record file of one format and version: its fields, and no other key.
template <class R>
R ParseVersioned(const std::string& text, const std::string& path, const char* format,
                 int version, const io::Table<R>& fields) {
  const Json j = io::ParseRecordFile(text, path, format);
  if (j.value("version", Json()) != version) {
    Where{path, "version"}.Fail("this program reads " + std::to_string(version));
  }
  const R r = io::ReadFields<R>(j, fields, {path, ""});
  std::vector<std::string> known{"format", "version"};
  io::AddNames(known, fields);
  io::RefuseUnknownKeys(j, known, {path, ""});
  return r;
}

}  // namespace

FrontRecord ParseFront(const std::string& text, const std::string& path) {
  return ParseVersioned(text, path, kFrontFormat, kFrontVersion, FrontFields());
}

const io::Table<optimise::FitnessPair>& FitnessPairFields() {
  using R = optimise::FitnessPair;
  // the fitness in m in the struct, in cm in files (as result.json's best)
  const auto cm = [](optimise::Evaluation R::*e) {
    return std::pair{[e](const R& r) { return io::detail::ToJsonValue((r.*e).fitness * 100.0); },
                     [e](R& r, const Json& j, const Where& w) {
                       (r.*e).fitness = io::detail::FromJsonValue<double>(j, w) / 100.0;
                     }};
  };
  const auto flag = [](optimise::Evaluation R::*e) {
    return std::pair{[e](const R& r) { return Json((r.*e).healthy); },
                     [e](R& r, const Json& j, const Where& w) {
                       (r.*e).healthy = io::detail::FromJsonValue<bool>(j, w);
                     }};
  };
  static const io::Table<R> t{
      io::Custom<R>("run_fitness_cm", "cm", "fitness in the run's engine", cm(&R::run).first,
                    cm(&R::run).second),
      io::Custom<R>("run_healthy", "", "healthy in the run's engine", flag(&R::run).first,
                    flag(&R::run).second),
      io::Custom<R>("fitness_cm", "cm", "fitness in the verify engine", cm(&R::verify).first,
                    cm(&R::verify).second),
      io::Custom<R>("healthy", "", "healthy in the verify engine", flag(&R::verify).first,
                    flag(&R::verify).second),
  };
  return t;
}

const io::Table<RunResultRecord>& RunResultFields() {
  using R = RunResultRecord;
  static const io::Table<R> t{
      io::NamedMember<R>("reason", "why the run stopped", &R::reason, optimise::kStopReasonNames),
      io::Member("finished", "", "false only when interrupted", &R::finished),
      io::NamedMember<R>("algorithm", "the optimiser", &R::algorithm, optimise::kAlgorithmNames),
      io::NamedMember<R>("engine", "the physics engine", &R::engine, sim::kEngineNames),
      io::Member("generations", "1", "generations or steps", &R::generations),
      io::Nested<R, optimise::EvaluationCounts>("counts", "evaluation counts", &R::counts,
                                                CountsFields),
      io::Member("best_fitness_cm", "cm", "best fitness", &R::best_fitness_cm),
      io::Member("elapsed_s", "s", "wall time, resumes included", &R::elapsed_s),
      io::Optional(io::NestedOrNull<R, optimise::Verification>(
                       "verify", "the final best and population in the verify engine", &R::verify,
                       VerificationFields),
                   [](const R& r) { return r.verify.has_value(); }),
      io::Optional(io::NestedOrNull<R, robust::HeldOutFigures>(
                       "held_out", "the final best over the held-out conditions", &R::held_out,
                       HeldOutFields),
                   [](const R& r) { return r.held_out.has_value(); }),
  };
  return t;
}

RunResultRecord ReadRunResult(const std::string& path) {
  return ParseRunResult(io::ReadTextFile(path), path);
}

RunResultRecord ParseRunResult(const std::string& text, const std::string& path) {
  Json j = io::ParseRecordFile(text, path, "tetrabot-result");
  const Json version = j.value("version", Json());
  if (version == 1) {
    if (j.contains("engine")) Where{path, "engine"}.Fail("unknown field in version 1");
    j["engine"] = sim::ToString(sim::EngineKind::kOde);
  } else if (version != kRunResultVersion) {
    Where{path, "version"}.Fail("this program reads 1 and " + std::to_string(kRunResultVersion));
  }
  const RunResultRecord r = io::ReadFields<RunResultRecord>(j, RunResultFields(), {path, ""});
  std::vector<std::string> known{"format", "version"};
  io::AddNames(known, RunResultFields());
  io::RefuseUnknownKeys(j, known, {path, ""});
  return r;
}

std::string VerifyJson(const optimise::Verification& v) {
  Json j = {{"format", kVerifyFormat}, {"version", kVerifyVersion}};
  j.update(io::Write(v, VerifyFileFields()));
  return j.dump(1) + "\n";
}

optimise::Verification ReadVerify(const std::string& path) {
  return ParseVerify(io::ReadTextFile(path), path);
}

optimise::Verification ParseVerify(const std::string& text, const std::string& path) {
  return ParseVersioned(text, path, kVerifyFormat, kVerifyVersion, VerifyFileFields());
}

}  // namespace tetrabot::records
