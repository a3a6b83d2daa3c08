// The run loop: an optimiser stepped until it finishes, a cap is reached or
// it is interrupted, with the run directory rewritten after generations.
// What is written and read is in run_files.cc.
#include "tetrabot/optimise/run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <unordered_set>

#include "run_files.h"
#include "state_json.h"
#include "tetrabot/common/statistics.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
#include "tetrabot/model/model.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/records/run.h"

namespace tetrabot::optimise {
namespace {

namespace fs = std::filesystem;
using io::InputError;

// Everything of a run: problem, evaluators, optimiser, history; and its files.
class Run {
 public:
  Run(const std::string& dir, const model::RobotSpec& robot, const EvolveConfig& config,
      const RunOptions& options)
      : dir_(dir),
        robot_(robot),
        config_(config),
        options_(options),
        model_(std::make_shared<const model::Model>(model::Compile(robot, dir + "/robot.yaml"))),
        problem_(model_, config.sines_per_motor, EpisodeSettingsOf(config), config.symmetric),
        owned_evaluator_(options.evaluator ? nullptr : MakeEvaluator(options.threads)),
        cached_(options.evaluator ? *options.evaluator : *owned_evaluator_, config.cache_capacity),
        optimiser_(MakeOptimiser(config, problem_)),
        verify_engine_(options.verify_engine) {
    CheckWithRobot(config, robot, dir + "/config.yaml");
    problem_.SetSecondObjective(SecondObjectiveOf(config));

    if (options.on_start) options.on_start(robot, config);
  }

  void Begin() {
    // the same two files StartRun put in place (the same bytes again): the
    // robot first, so a directory with a config has its robot (a resume
    // begins a run killed before its first checkpoint again from the two)
    io::WriteFileAtomically(dir_ + "/robot.yaml", model::ToYaml(robot_));
    io::WriteFileAtomically(dir_ + "/config.yaml", ToYaml(config_));
    UseConditionsOf(0);
    optimiser_->Initialise(cached_);
    Record();
  }

  void LoadCheckpoint() {
    const std::string path = dir_ + "/checkpoint.json";
    Checkpoint c = ReadCheckpoint(path);
    // fitness of two engines is never mixed in one run
    if (c.engine != config_.engine) {
      throw InputError(path + ": field 'engine': the checkpoint's fitness is of '" +
                       sim::ToString(c.engine) + "', the run's config says '" +
                       sim::ToString(config_.engine) + "'");
    }
    try {
      // the state is the algorithm's own; only its name is the loop's
      if (c.algorithm_state.at("algorithm").get<std::string>() != ToString(config_.algorithm)) {
        throw InputError(path + ": field 'algorithm': the checkpoint is not of '" +
                         ToString(config_.algorithm) + "'");
      }
      optimiser_->Load(c.algorithm_state);
    } catch (const nlohmann::json::exception& e) {
      throw InputError(path + ": malformed checkpoint: " + std::string(e.what()));
    } catch (const std::invalid_argument& e) {
      throw InputError(path + ": malformed checkpoint: " + std::string(e.what()));
    }
    cached_.counts() = c.counts;
    UseConditionsOf(optimiser_->generation());
    // inserted least recently used first, the cache is as it was: the same
    // hits, so the same simulation counts, as a run that never stopped (the
    // entries of earlier generations' conditions, whose keys name their
    // generation and can never hit again, are not kept)
    for (const auto& [g, e] : c.cache) {
      cached_.cache().Insert(config_.engine, problem_.condition_id(), g, e);
    }
    history_ = std::move(c.history);
    timing_ = std::move(c.timing);
    elapsed_before_ = c.elapsed_s;
    finished_ = c.finished;
    // the run's verify engine, unless this session gives one
    if (!verify_engine_) verify_engine_ = c.verify_engine;
    verify_engine_changed_ = verify_engine_ != c.verify_engine;
    if (verify_engine_ && !sim::EngineBuilt(*verify_engine_)) {
      throw InputError(path + ": field 'verify_engine': '" + sim::ToString(*verify_engine_) +
                       "' is not in this build: " + sim::EngineHint(*verify_engine_) +
                       " (or resume with another --verify-engine)");
    }
    if (history_.empty() || history_.back().generation != optimiser_->generation()) {
      throw InputError(path + ": malformed checkpoint: history does not end at its generation");
    }
    sims_at_start_ = cached_.counts().simulations;
    gens_at_start_ = optimiser_->generation();
    // the derived files are rewritten from the checkpoint: a kill between
    // two writes leaves nothing inconsistent behind
    WriteFiles();
  }

  RunResult Loop() {
    // stopped by the optimiser's own criterion: over for good (a raised cap
    // would not change that), and nothing is rewritten
    // (but a verify engine given now is recorded, and the run verified in it)
    if (finished_ && IsOptimiserStop(*finished_)) {
      if (verify_engine_changed_) WriteCheckpoint();
      return Result(*finished_);
    }
    StopReason reason;
    for (;;) {
      // the optimiser's criterion first, then the caps, then an interrupt:
      // a run that converges in the generation that reaches a cap is
      // recorded as converged
      if (const auto done = optimiser_->Finished()) {
        reason = *done;
        break;
      }
      if (const auto cap = CapReached()) {
        reason = *cap;
        break;
      }
      if (options_.interrupt != nullptr && options_.interrupt->load()) {
        reason = StopReason::kInterrupted;
        break;
      }
      const int before = optimiser_->generation();
      UseConditionsOf(before + 1);
      optimiser_->Step(cached_);
      if (optimiser_->generation() != before) Record();  // else it found it had finished
    }
    // an interrupted run is not finished: its checkpoint says "" and a
    // resume goes on from here
    finished_ = reason == StopReason::kInterrupted ? std::nullopt : std::optional(reason);
    WriteFiles();
    WriteCheckpoint();
    return Result(reason);
  }

 private:
  double Elapsed() const {
    return elapsed_before_ +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

  // The K conditions generation g is scored in (common random numbers:
  // the same for every genome of g, drawn from the run's seed and g); the
  // nominal episode without a conditions section.
  void UseConditionsOf(int generation) {
    if (!config_.conditions) return;
    TrainingSet t = TrainingSetOf(config_, robot_, generation, dir_ + "/config.yaml");
    problem_.SetConditions(std::move(t.scenarios), *config_.conditions, std::move(t.drawn),
                           static_cast<std::uint64_t>(generation));
  }

  std::optional<StopReason> CapReached() const {
    const StopConfig& s = config_.stop;
    if (s.max_generations > 0 && optimiser_->generation() >= s.max_generations) {
      return StopReason::kGenerationCap;
    }
    if (s.eval_budget > 0 && cached_.counts().simulations >= s.eval_budget) {
      return StopReason::kEvalBudget;
    }
    if (s.time_budget > 0 && Elapsed() >= s.time_budget) return StopReason::kTimeBudget;
    return std::nullopt;
  }

  // history row, files and progress after a generation
  void Record() {
    const Summary summary = optimiser_->Summarise();
    history_.push_back({optimiser_->generation(), cached_.counts(), summary});
    // rates over this process's part only: a resumed run's earlier sessions
    // ran on other machines or thread counts
    const double session = Elapsed() - elapsed_before_;
    const double rate =
        session > 0 ? static_cast<double>(cached_.counts().simulations - sims_at_start_) / session
                    : 0.0;
    timing_.push_back({optimiser_->generation(), Elapsed(), rate, cached_.workers()});
    // the history and checkpoint are rewritten whole: with a write interval
    // a kill loses at most that much work, and the resume repeats it exactly
    if (options_.write_interval_s <= 0 || Elapsed() - last_write_s_ >= options_.write_interval_s) {
      WriteFiles();
      WriteCheckpoint();
      last_write_s_ = Elapsed();
    }
    if (options_.progress) {
      Progress p;
      p.generation = optimiser_->generation();
      p.max_generations = config_.stop.max_generations;
      p.summary = summary;
      p.counts = cached_.counts();
      p.simulations_per_s = rate;
      p.elapsed_s = Elapsed();
      p.workers = cached_.workers();
      p.eta_s = Eta(session);
      options_.progress(p);
    }
  }

  // time left at this session's rate to the nearest cap; < 0 when unknown
  double Eta(double session) const {
    double eta = -1;
    const auto take = [&](double t) { eta = eta < 0 ? t : std::min(eta, t); };
    const StopConfig& s = config_.stop;
    const int gens = optimiser_->generation() - gens_at_start_;
    if (s.max_generations > 0 && gens > 0) {
      take(std::max(0, s.max_generations - optimiser_->generation()) * session / gens);
    }
    const auto sims = cached_.counts().simulations - sims_at_start_;
    if (s.eval_budget > 0 && sims > 0) {
      take(static_cast<double>(
               std::max<std::int64_t>(0, s.eval_budget - cached_.counts().simulations)) *
           session / static_cast<double>(sims));
    }
    if (s.time_budget > 0) take(std::max(0.0, s.time_budget - Elapsed()));
    return eta;
  }

  // the files derived from the state (the checkpoint holds all of it)
  void WriteFiles() {
    io::WriteFileAtomically(dir_ + "/history.csv", HistoryCsv(history_));
    io::WriteFileAtomically(dir_ + "/timing.csv", TimingCsv(timing_));
    io::WriteFileAtomically(dir_ + "/best.json",
                            BestJson(problem_, optimiser_->Best(), optimiser_->generation(),
                                     config_.duration, config_.firmware));
    const std::vector<Individual> front = optimiser_->Front();
    if (!front.empty()) {
      io::WriteFileAtomically(dir_ + "/front.json",
                              FrontJson(front, SecondObjectiveOf(config_), optimiser_->generation(),
                                        config_.sines_per_motor, config_.duration));
    }
  }

  void WriteCheckpoint() {
    Checkpoint c;
    c.engine = config_.engine;
    c.algorithm_state = optimiser_->Save();
    c.algorithm_state["algorithm"] = ToString(config_.algorithm);
    c.counts = cached_.counts();
    c.cache = cached_.cache().Entries(config_.engine, problem_.condition_id());
    c.history = history_;
    c.timing = timing_;
    c.elapsed_s = Elapsed();
    c.finished = finished_;
    c.verify_engine = verify_engine_;
    io::WriteFileAtomically(dir_ + "/checkpoint.json", CheckpointJson(c));
  }

  // The final best and population re-evaluated in the verify engine: one
  // batch through a plain evaluator (no cache, no counts: the run's numbers
  // stay as they are), so the values do not depend on the thread count.
  Verification Verify(const Individual& best, const std::vector<Individual>& population) {
    sim::EpisodeSettings settings = EpisodeSettingsOf(config_);
    settings.engine = *verify_engine_;
    const Problem verify(model_, config_.sines_per_motor, settings);
    // an MPI evaluator's workers hold a problem of the run's engine: the
    // verification runs here, on this process's threads
    std::unique_ptr<Evaluator> local;
    Evaluator* evaluator = owned_evaluator_.get();
    if (evaluator == nullptr) {
      local = MakeEvaluator(options_.threads);
      evaluator = local.get();
    }
    std::vector<Genome> genomes{best.genome};
    for (const Individual& x : population) genomes.push_back(x.genome);
    const std::vector<Evaluation> e = evaluator->Evaluate(verify, genomes);

    Verification v;
    v.run_engine = config_.engine;
    v.engine = *verify_engine_;
    v.best = {best.eval, e[0]};
    std::vector<Individual> in_verify = population;
    std::vector<double> run_fitness, verify_fitness, ratios;
    for (size_t i = 0; i < population.size(); ++i) {
      const FitnessPair pair{population[i].eval, e[i + 1]};
      v.members.push_back(pair);
      in_verify[i].eval = pair.verify;
      if (pair.run.healthy && pair.verify.healthy) {
        run_fitness.push_back(pair.run.fitness);
        verify_fitness.push_back(pair.verify.fitness);
        if (pair.run.fitness > 0) ratios.push_back(pair.verify.fitness / pair.run.fitness);
      }
    }
    VerifiedPopulation& p = v.population;
    const Summary run_summary = detail::Summarise(population);
    const Summary verify_summary = detail::Summarise(in_verify);
    p.count = static_cast<int>(population.size());
    p.run_healthy = p.count - run_summary.unhealthy;
    p.healthy = p.count - verify_summary.unhealthy;
    p.healthy_in_both = static_cast<int>(run_fitness.size());
    p.run_mean = run_summary.mean;
    p.run_median = run_summary.median;
    p.mean = verify_summary.mean;
    p.median = verify_summary.median;
    if (!ratios.empty()) {
      std::sort(ratios.begin(), ratios.end());
      const size_t n = ratios.size();
      p.median_ratio = n % 2 ? ratios[n / 2] : 0.5 * (ratios[n / 2 - 1] + ratios[n / 2]);
    }
    const double rho = Spearman(run_fitness, verify_fitness);
    if (std::isfinite(rho)) p.spearman = rho;

    // the fittest distinct genomes, by the run's fitness (ties: the earlier
    // member, so the choice is the population's order's)
    std::vector<size_t> order(population.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      return population[a].eval.fitness > population[b].eval.fitness;
    });
    std::unordered_set<std::string> seen;
    VerifiedFittest& f = v.fittest;
    double run_sum = 0, verify_sum = 0;
    for (const size_t i : order) {
      if (f.count == kVerifyFittest) break;
      if (!population[i].eval.healthy) continue;
      if (!seen.insert(GenomeKey(population[i].genome)).second) continue;
      ++f.count;
      run_sum += population[i].eval.fitness;
      if (e[i + 1].healthy) {
        ++f.healthy;
        verify_sum += e[i + 1].fitness;
      }
    }
    if (f.count > 0) {
      f.run_mean = run_sum / f.count;
      f.mean = verify_sum / f.count;
      if (f.run_mean > 0) f.ratio = f.mean / f.run_mean;
    }
    return v;
  }

  RunResult Result(StopReason reason) {
    RunResult r;
    r.reason = reason;
    r.engine = config_.engine;
    r.generations = optimiser_->generation();
    r.counts = cached_.counts();
    r.best = optimiser_->Best();
    r.elapsed_s = Elapsed();
    // an interrupted run's population is in its checkpoint; population.json
    // is the final one only
    if (reason != StopReason::kInterrupted) {
      const std::vector<Individual> population = optimiser_->Population();
      io::WriteFileAtomically(dir_ + "/population.json",
                              PopulationJson(population, config_.sines_per_motor, r.generations));
      if (config_.conditions) {
        r.held_out = robust::MeasureHeldOut(robot_, problem_.ControllerOf(r.best.genome),
                                            EpisodeSettingsOf(config_), *config_.conditions,
                                            options_.threads, dir_ + "/config.yaml");
      }
      if (verify_engine_) {
        r.verify = Verify(r.best, population);
        io::WriteFileAtomically(dir_ + "/verify.json", records::VerifyJson(*r.verify));
      }
    }
    io::WriteFileAtomically(dir_ + "/result.json", ResultJson(r, config_.algorithm, config_.engine));
    return r;
  }

  std::string dir_;
  model::RobotSpec robot_;
  EvolveConfig config_;
  RunOptions options_;
  std::shared_ptr<const model::Model> model_;
  Problem problem_;
  std::unique_ptr<Evaluator> owned_evaluator_;
  CachedEvaluator cached_;
  std::unique_ptr<Optimiser> optimiser_;
  std::vector<HistoryRow> history_;
  std::vector<TimingRow> timing_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  double elapsed_before_ = 0;     // s of wall time of the sessions before this one
  double last_write_s_ = -1e300;  // Elapsed() at the last write of the run directory
  std::int64_t sims_at_start_ = 0;
  int gens_at_start_ = 0;
  std::optional<StopReason> finished_;  // why it stopped, as the checkpoint records it
  std::optional<sim::EngineKind> verify_engine_;  // the engine of the final re-evaluation
  bool verify_engine_changed_ = false;            // this session's differs from the checkpoint's
};

// Refuses a verify engine this build lacks (before anything is written).
void CheckVerifyEngine(const RunOptions& options) {
  if (options.verify_engine && !sim::EngineBuilt(*options.verify_engine)) {
    throw InputError(std::string("--verify-engine: '") + sim::ToString(*options.verify_engine) +
                     "' is not in this build: " + sim::EngineHint(*options.verify_engine));
  }
}

// Refuses overrides that change what defines the run (messages as the
// evolve options name them).
void CheckOverrides(const std::string& dir, const EvolveConfig& stored, const ResumeOverrides& o) {
  if (o.robot_given || o.config_given) {
    throw InputError("--resume: the run's robot and config are in " + dir +
                     "; --robot and --config cannot be given with --resume");
  }
  if (o.sines_per_motor && *o.sines_per_motor != stored.sines_per_motor) {
    throw InputError("--sines: " + std::to_string(*o.sines_per_motor) +
                     " differs from the resumed run's " + "sines_per_motor " +
                     std::to_string(stored.sines_per_motor));
  }
  if (o.algorithm && *o.algorithm != stored.algorithm) {
    throw InputError(std::string("--algorithm: '") + ToString(*o.algorithm) +
                     "' differs from the resumed run's '" + ToString(stored.algorithm) + "'");
  }
  if (o.engine && *o.engine != stored.engine) {
    throw InputError(std::string("--engine: '") + sim::ToString(*o.engine) +
                     "' differs from the resumed run's '" + sim::ToString(stored.engine) +
                     "' (a run never mixes the fitness of two engines)");
  }
  if (o.seed && *o.seed != stored.seed) {
    throw InputError("--seed: differs from the resumed run's seed " + std::to_string(stored.seed));
  }
}

}  // namespace

RunResult StartRun(const model::RobotSpec& robot, const EvolveConfig& config,
                   const std::string& dir, const RunOptions& options) {
  Validate(config, "config");
  model::Validate(robot, "robot");
  CheckWithRobot(config, robot, "config");
  CheckVerifyEngine(options);
  CheckNewRunDirectory(dir);
  // The directory appears whole, with its robot and config, or not at all:
  // they are written into a sibling staging directory that is then renamed
  // into place (onto `dir` itself if it exists empty). A run killed at any
  // moment leaves either no run or one that --resume begins again.
  fs::path target = fs::path(dir).lexically_normal();
  if (!target.has_filename()) target = target.parent_path();
  const fs::path staging = target.string() + ".tmp." + std::to_string(::getpid());
  std::error_code ec;
  io::RemoveStagingDirectories(target);  // what a start killed before its rename left
  fs::create_directories(staging, ec);
  if (ec) throw io::WriteError(dir + ": --out: cannot create: " + ec.message());
  try {
    io::WriteFileAtomically(staging / "robot.yaml", model::ToYaml(robot));
    io::WriteFileAtomically(staging / "config.yaml", ToYaml(config));
    fs::rename(staging, target, ec);
    if (ec) throw io::WriteError(dir + ": --out: cannot create: " + ec.message());
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
  Run run(dir, robot, config, options);
  run.Begin();
  return run.Loop();
}

RunResult ResumeRun(const std::string& dir, const ResumeOverrides& overrides,
                    const RunOptions& options) {
  // killed before its first checkpoint: nothing of it was recorded, and it
  // begins again from its config and robot (the same run, bit for bit)
  const bool unrecorded = !fs::exists(dir + "/checkpoint.json") && fs::exists(dir + "/config.yaml");
  EvolveConfig config = unrecorded ? LoadEvolveConfig(dir + "/config.yaml") : LoadRunConfig(dir);
  CheckOverrides(dir, config, overrides);
  CheckVerifyEngine(options);
  const model::RobotSpec robot = model::LoadRobotSpec(dir + "/robot.yaml");
  const bool caps = overrides.max_generations || overrides.eval_budget || overrides.time_budget;
  if (caps) {
    if (overrides.max_generations) config.stop.max_generations = *overrides.max_generations;
    if (overrides.time_budget) config.stop.time_budget = *overrides.time_budget;
    if (overrides.eval_budget) config.stop.eval_budget = *overrides.eval_budget;
    Validate(config, "--resume");
  }
  Run run(dir, robot, config, options);
  if (unrecorded) {
    io::RemoveTemporaryFiles(dir);
    run.Begin();
    return run.Loop();
  }
  // the checkpoint is read and checked before anything in `dir` changes
  run.LoadCheckpoint();
  io::RemoveTemporaryFiles(dir);
  if (caps) io::WriteFileAtomically(dir + "/config.yaml", ToYaml(config));
  return run.Loop();
}

}  // namespace tetrabot::optimise
