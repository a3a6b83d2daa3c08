// The evolution runs of the experiment kinds that evolve (optimisers,
// optimisers-library, robust): ordinary evolve run directories under
// DIR/runs/, started or resumed, side by side or (MPI) one at a time.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "kinds.h"
#include "tetrabot/optimise/run.h"
#include "tetrabot/records/run.h"

namespace tetrabot::experiment {

namespace fs = std::filesystem;

std::string RunDir(const Context& c, const std::string& id) { return c.dir + "/runs/" + id; }

bool RunFinished(const Context& c, const std::string& id) {
  const std::string p = RunDir(c, id) + "/result.json";
  return fs::exists(p) && records::ReadRunResult(p).finished;
}

namespace {

// One run to its end (or an interrupt), from its checkpoint if it has one.
void RunOne(Context& c, const model::RobotSpec& robot, const Evolution& u,
            std::optional<sim::EngineKind> verify) {
  const optimise::EvolveConfig config = u.config();
  optimise::RunOptions o;
  o.threads = 1;
  o.interrupt = c.interrupt;
  o.write_interval_s = 10;
  o.verify_engine = verify;
  // distributed (MPI): its evaluator for this run; the verification on this
  // process's threads
  std::shared_ptr<optimise::Evaluator> distributed;
  if (c.run_evaluation != nullptr && *c.run_evaluation) {
    o.threads = c.threads;
    distributed = (*c.run_evaluation)(o);
  }
  const long budget = config.stop.eval_budget;
  const int cap = config.stop.max_generations;
  o.progress = [&c, &u, budget, cap](const optimise::Progress& p) {
    char buf[160];
    if (budget > 0) {
      std::snprintf(buf, sizeof buf, "%lld/%ld sims, best %.1f cm",
                    static_cast<long long>(p.counts.simulations), budget, p.summary.best * 100);
    } else {
      std::snprintf(buf, sizeof buf, "gen %d/%d, best %.1f cm", p.generation, cap,
                    p.summary.best * 100);
    }
    c.board.Set(u.id, buf);
  };
  const std::string dir = RunDir(c, u.id);
  if (fs::exists(dir + "/checkpoint.json")) {
    optimise::ResumeRun(dir, {}, o);
  } else {
    fs::remove_all(dir);  // a start killed before its first checkpoint
    optimise::StartRun(robot, config, dir, o);
  }
}

}  // namespace

void RunEvolutions(Context& c, const model::RobotSpec& robot,
                   const std::vector<std::vector<Evolution>>& chains,
                   std::optional<sim::EngineKind> verify) {
  fs::create_directories(c.dir + "/runs");
  for (const auto& chain : chains) {
    for (const Evolution& u : chain) {
      if (RunFinished(c, u.id)) c.board.Done("(finished earlier)");
    }
  }
  // a chain that failed stops the others at their next run (ParallelFor
  // itself only stops handing out chains); under MPI one run at a time, on
  // this thread (MPI is called from the thread that began it)
  const bool distributed = c.run_evaluation != nullptr && *c.run_evaluation;
  std::atomic<bool> failed{false};
  ParallelFor(static_cast<int>(chains.size()), distributed ? 1 : c.threads, [&](int i) {
    for (const Evolution& u : chains[static_cast<size_t>(i)]) {
      if (c.Interrupted() || failed.load()) return;
      if (RunFinished(c, u.id)) continue;
      try {
        RunOne(c, robot, u, verify);
      } catch (...) {
        failed.store(true);
        throw;
      }
      if (!RunFinished(c, u.id)) return;  // interrupted
      c.board.Done(u.id);
    }
  });
  for (const auto& chain : chains) {
    for (const Evolution& u : chain) {
      if (!RunFinished(c, u.id)) throw Interrupted{};
    }
  }
}

}  // namespace tetrabot::experiment
