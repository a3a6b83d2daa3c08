// tetrabot experiment: the paper's experiments from experiments/*.yaml, end to
// end, into one output directory (see include/tetrabot/experiment/experiment.h).
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "commands.h"
#include "tetrabot/experiment/experiment.h"
#include "tetrabot/io/error.h"
#include "tetrabot/optimise/run.h"
#ifdef TETRABOT_HAVE_MPI
#include "tetrabot/model/spec_io.h"
#include "tetrabot/optimise/mpi_evaluator.h"
#endif

namespace tetrabot::cli {
namespace {

std::atomic<bool> g_interrupt{false};

extern "C" void OnExperimentSignal(int) {
  g_interrupt.store(true);
  std::signal(SIGINT, SIG_DFL);  // a second signal ends the process at once
  std::signal(SIGTERM, SIG_DFL);
}

struct ExperimentCliOptions {
  std::vector<std::string> files;
  std::string out;
  std::string scale = "quick";
  std::string engine = sim::ToString(sim::EngineKind::kOde);
  std::optional<std::string> verify_engine;
  int threads = 0;
  bool resume = false;
  bool quiet = false;
  bool mpi = false;
};

// One progress line on stderr for all runs: rewritten in place on a terminal
// (at most twice a second); in a log, a line at the start of each experiment,
// at its end and at most every 30 s between.
experiment::ExperimentProgressFn ProgressLine() {
  using Event = experiment::ExperimentProgress::Event;
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  auto last = std::make_shared<std::chrono::steady_clock::time_point>();
  return [tty, last](const experiment::ExperimentProgress& p) {
    if (p.event == Event::kEnd) {
      if (tty) std::fprintf(stderr, "\n");
      return;
    }
    bool force = p.event != Event::kUpdate;
    if (!tty && force && p.done > 0 && p.done < p.total) force = false;
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - *last).count();
    if (!force && since < (tty ? 0.5 : 30.0)) return;
    *last = now;
    const int elapsed = static_cast<int>(p.elapsed_s);
    std::string line = "[" + p.experiment + "] " + std::to_string(p.done) + "/" +
                       std::to_string(p.total) + " done";
    for (const auto& [u, s] : p.running) line += " | " + u + ": " + s;
    char t[32];
    std::snprintf(t, sizeof t, " | %dm%02ds", elapsed / 60, elapsed % 60);
    line += t;
    if (tty) {
      if (line.size() > 200) {
        line.resize(197);
        line += "...";
      }
      std::fprintf(stderr, "\r%s\033[K", line.c_str());
    } else {
      std::fprintf(stderr, "%s\n", line.c_str());
    }
    std::fflush(stderr);
  };
}

#ifdef TETRABOT_HAVE_MPI
// Under mpirun (--mpi): rank 0 runs the experiments and writes every file;
// each evolution run, one at a time, hands its evaluations to the other
// ranks through an MpiEvaluator of its own, which the workers serve in turn.
// Once rank 0 is done (or fails), the workers are told there is no more.
class MpiRuns {
 public:
  MpiRuns(const optimise::MpiSession& session, int threads)
      : session_(session), threads_(threads) {}
  ~MpiRuns() {
    // an unstarted evaluator tells the workers there is no job
    if (!workers_gone_) optimise::MpiEvaluator none(session_, threads_);
  }
  experiment::RunEvaluationFn Fn() {
    return [this](optimise::RunOptions& o) {
      auto* ev = new optimise::MpiEvaluator(session_, threads_);
      o.evaluator = ev;
      o.on_start = [ev](const model::RobotSpec& robot, const optimise::EvolveConfig& c) {
        ev->Start(model::ToYaml(robot), c);
      };
      return std::shared_ptr<optimise::Evaluator>(ev, [this](optimise::Evaluator* e) {
        // a run that failed before it began told the workers there is none
        if (!static_cast<optimise::MpiEvaluator*>(e)->started()) workers_gone_ = true;
        delete e;
      });
    };
  }

 private:
  const optimise::MpiSession& session_;
  int threads_;
  bool workers_gone_ = false;
};
#endif

int Run(const ExperimentCliOptions& o) {
#ifdef TETRABOT_HAVE_MPI
  std::unique_ptr<optimise::MpiSession> mpi;
  std::unique_ptr<MpiRuns> runs;
  if (o.mpi) {
    mpi = std::make_unique<optimise::MpiSession>();
    if (mpi->rank() != 0) {
      while (optimise::RunMpiWorker(*mpi, o.threads)) {
      }
      return kExitOk;
    }
    runs = std::make_unique<MpiRuns>(*mpi, o.threads);
  }
#else
  if (o.mpi) throw io::InputError(kNoMpiInThisBuild);
#endif
  experiment::ExperimentOptions opts;
#ifdef TETRABOT_HAVE_MPI
  if (runs) opts.run_evaluation = runs->Fn();
#endif
  opts.scale = o.scale;
  opts.engine = sim::ParseEngine(o.engine, "--engine");
  if (o.verify_engine) opts.verify_engine = sim::ParseEngine(*o.verify_engine, "--verify-engine");
  opts.threads = o.threads;
  opts.resume = o.resume;
  if (!o.quiet) opts.progress = ProgressLine();
  opts.interrupt = &g_interrupt;
  opts.command = "tetrabot experiment";
  for (const auto& f : o.files) opts.command += " " + f;
  opts.command += " --out " + o.out + " --scale " + o.scale;
  if (opts.engine != sim::EngineKind::kOde) opts.command += " --engine " + o.engine;
  if (o.verify_engine) opts.command += " --verify-engine " + *o.verify_engine;
  if (o.mpi) opts.command += " --mpi";
  std::signal(SIGINT, OnExperimentSignal);
  std::signal(SIGTERM, OnExperimentSignal);
  const experiment::ExperimentsResult r = experiment::RunExperiments(o.files, o.out, opts);
  if (r.interrupted) {
    std::fprintf(stderr, "interrupted: continue with the same command and --resume\n");
    return 130;
  }
  std::printf("experiments done in %s:", o.out.c_str());
  for (const auto& n : r.done) std::printf(" %s", n.c_str());
  std::printf("\nreport: tetrabot report %s\n", o.out.c_str());
  return kExitOk;
}

}  // namespace

void AddExperiment(CLI::App& app, Action& action) {
  auto opts = std::make_shared<ExperimentCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "experiment", "run experiment files (experiments/*.yaml) into one output directory");
  sub->add_option("files", opts->files, "experiment YAML files")->required();
  sub->add_option("--out", opts->out, "output directory (one subdirectory per experiment)")
      ->required();
  sub->add_option("--scale", opts->scale,
                  "a scale the files define: quick (minutes), paper (the paper's settings), ...")
      ->capture_default_str();
  sub->add_option("--engine", opts->engine,
                  std::string("physics engine of every episode: ") + sim::kEngineNames.List() +
                      " (ode: the paper's)")
      ->capture_default_str();
  sub->add_option("--verify-engine", opts->verify_engine,
                  "optimisers and optimisers-library experiments: re-evaluate each run's final "
                  "best and population in "
                  "this engine too (" +
                      sim::kEngineNames.List() +
                      "); in result.json and the report; a resume must give the same");
  sub->add_option("--threads", opts->threads,
                  "threads, 0 = every core (results do not depend on it)")
      ->capture_default_str();
  sub->add_flag("--resume", opts->resume, "continue the experiments in --out");
  sub->add_flag("--mpi", opts->mpi,
                "under mpirun: the evolution runs (optimisers, optimisers-library, robust) one "
                "at a time, each run's evaluations over the ranks (--threads per rank); the "
                "same files");
  sub->add_flag("--quiet", opts->quiet, "no progress line");
  sub->callback([opts, &action] { action = [opts] { return Run(*opts); }; });
}

}  // namespace tetrabot::cli
