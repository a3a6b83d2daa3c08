#include "tetrabot/records/run.h"

#include "tetrabot/io/files.h"

namespace tetrabot::records {

using io::Json;
using io::Where;

namespace {

const io::Table<optimise::EvaluationCounts>& CountsFields() {
  using R = optimise::EvaluationCounts;
  static const io::Table<R> t{
      io::Member("evaluations", "1", "fitness requests by the algorithm", &R::evaluations),
      io::Member("simulations", "1", "episodes simulated", &R::simulations),
      io::Member("cache_hits", "1", "requests answered by the cache", &R::cache_hits),
      io::Member("unhealthy", "1", "simulated episodes that blew up", &R::unhealthy),
  };
  return t;
}

}  // namespace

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
  };
  return t;
}

RunResultRecord ReadRunResult(const std::string& path) {
  Json j = io::ParseRecordFile(io::ReadTextFile(path), path, "tetrabot-result");
  const Json version = j.value("version", Json());
  if (version == 1) {
    if (j.contains("engine")) Where{path, "engine"}.Fail("unknown field in version 1");
    j["engine"] = sim::ToString(sim::EngineKind::kOde);
  } else if (version != kRunResultVersion) {
    Where{path, "version"}.Fail("this program reads 1 and " + std::to_string(kRunResultVersion));
  }
  return io::Read<RunResultRecord>(j, RunResultFields(), {path, ""});
}

}  // namespace tetrabot::records
