#include "tetrabot/optimise/run.h"

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "state_json.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
#include "tetrabot/io/number.h"
#include "tetrabot/model/model.h"
#include "tetrabot/model/spec_io.h"

namespace tetrabot::optimise {
namespace {

namespace fs = std::filesystem;
using io::InputError;
using nlohmann::json;

constexpr const char* kCheckpointFormat = "tetrabot-checkpoint";
constexpr int kCheckpointVersion = 1;

// One row of history.csv: deterministic numbers only.
struct HistoryRow {
  int generation;
  EvaluationCounts counts;
  Summary summary;
};

// One row of timing.csv.
struct TimingRow {
  int generation;
  double elapsed_s;
  double simulations_per_s;
  int workers;
};

using io::Shortest;

std::string HistoryCsv(const std::vector<HistoryRow>& rows) {
  std::string out =
      "generation,evaluations,simulations,cache_hits,unhealthy,best_cm,mean_cm,median_cm,"
      "worst_cm,converged_fraction\n";
  for (const HistoryRow& r : rows) {
    out += std::to_string(r.generation) + "," + std::to_string(r.counts.evaluations) + "," +
           std::to_string(r.counts.simulations) + "," + std::to_string(r.counts.cache_hits) + "," +
           std::to_string(r.counts.unhealthy) + "," + Shortest(r.summary.best * 100.0) + "," +
           Shortest(r.summary.mean * 100.0) + "," + Shortest(r.summary.median * 100.0) + "," +
           Shortest(r.summary.worst * 100.0) + "," + Shortest(r.summary.converged) + "\n";
  }
  return out;
}

}  // namespace

std::vector<HistoryCsvRow> ReadHistoryCsv(const std::string& path) {
  std::vector<HistoryCsvRow> rows;
  std::istringstream in(io::ReadTextFile(path));
  std::string line;
  std::getline(in, line);  // the header
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) f.push_back(cell);
    HistoryCsvRow r;
    try {
      if (f.size() != 10) throw std::invalid_argument("columns");
      r.generation = std::stoi(f[0]);
      r.counts = {std::stoll(f[1]), std::stoll(f[2]), std::stoll(f[3]), std::stoll(f[4])};
      r.best_cm = std::stod(f[5]);
      r.mean_cm = std::stod(f[6]);
      r.median_cm = std::stod(f[7]);
      r.worst_cm = std::stod(f[8]);
      r.converged = std::stod(f[9]);
    } catch (const std::exception&) {
      throw InputError(path + ": malformed row " + std::to_string(rows.size() + 1) + ": " + line);
    }
    rows.push_back(r);
  }
  if (rows.empty()) throw InputError(path + ": no generations");
  return rows;
}

namespace {

std::string TimingCsv(const std::vector<TimingRow>& rows) {
  std::string out = "generation,wall_s,simulations_per_s,workers\n";
  char line[128];
  for (const TimingRow& r : rows) {
    std::snprintf(line, sizeof line, "%d,%.3f,%.2f,%d\n", r.generation, r.elapsed_s,
                  r.simulations_per_s, r.workers);
    out += line;
  }
  return out;
}

json CountsJson(const EvaluationCounts& c) {
  return {{"evaluations", c.evaluations},
          {"simulations", c.simulations},
          {"cache_hits", c.cache_hits},
          {"unhealthy", c.unhealthy}};
}

EvaluationCounts CountsFromJson(const json& j) {
  EvaluationCounts c;
  c.evaluations = j.at("evaluations").get<std::int64_t>();
  c.simulations = j.at("simulations").get<std::int64_t>();
  c.cache_hits = j.at("cache_hits").get<std::int64_t>();
  c.unhealthy = j.at("unhealthy").get<std::int64_t>();
  return c;
}

json SummaryJson(const Summary& s) {
  return {{"best", s.best},   {"mean", s.mean},           {"median", s.median},
          {"worst", s.worst}, {"converged", s.converged}, {"unhealthy", s.unhealthy}};
}

Summary SummaryFromJson(const json& j) {
  Summary s;
  s.best = j.at("best").get<double>();
  s.mean = j.at("mean").get<double>();
  s.median = j.at("median").get<double>();
  s.worst = j.at("worst").get<double>();
  s.converged = j.at("converged").get<double>();
  s.unhealthy = j.at("unhealthy").get<int>();
  return s;
}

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
        problem_(model_, config.sines_per_motor, config.duration),
        owned_evaluator_(options.evaluator ? nullptr : MakeEvaluator(options.threads)),
        cached_(options.evaluator ? *options.evaluator : *owned_evaluator_, config.cache_capacity),
        optimiser_(MakeOptimiser(config, problem_)) {
    if (options.on_start) options.on_start(robot, config);
  }

  void Begin() {
    io::WriteFileAtomically(dir_ + "/config.yaml", ToYaml(config_));
    io::WriteFileAtomically(dir_ + "/robot.yaml", model::ToYaml(robot_));
    optimiser_->Initialise(cached_);
    Record();
  }

  void LoadCheckpoint() {
    const std::string path = dir_ + "/checkpoint.json";
    json j;
    try {
      j = json::parse(io::ReadTextFile(path));
    } catch (const json::parse_error& e) {
      throw InputError(path + ": malformed checkpoint: " + std::string(e.what()));
    }
    try {
      if (j.at("format").get<std::string>() != kCheckpointFormat ||
          j.at("version").get<int>() != kCheckpointVersion) {
        throw InputError(path + ": field 'version': this program reads " + kCheckpointFormat +
                         " version " + std::to_string(kCheckpointVersion));
      }
      if (j.at("algorithm_state").at("algorithm").get<std::string>() != config_.algorithm) {
        throw InputError(path + ": field 'algorithm': the checkpoint is not of '" +
                         config_.algorithm + "'");
      }
      optimiser_->Load(j.at("algorithm_state"));
      cached_.counts() = CountsFromJson(j.at("counts"));
      for (const auto& e : j.at("cache")) {
        cached_.cache().Insert(e.at("genome").get<Genome>(),
                               {e.at("fitness").get<double>(), e.at("healthy").get<bool>()});
      }
      for (const auto& r : j.at("history")) {
        history_.push_back({r.at("generation").get<int>(), CountsFromJson(r.at("counts")),
                            SummaryFromJson(r.at("summary"))});
      }
      for (const auto& r : j.at("timing")) {
        timing_.push_back({r.at("generation").get<int>(), r.at("wall_s").get<double>(),
                           r.at("simulations_per_s").get<double>(), r.at("workers").get<int>()});
      }
      elapsed_before_ = j.at("elapsed_s").get<double>();
      finished_ = j.at("finished").get<std::string>();
    } catch (const json::exception& e) {
      throw InputError(path + ": malformed checkpoint: " + std::string(e.what()));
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
    if (finished_ == "converged" || finished_ == "no-disparate-parents" ||
        finished_ == "local-maximum") {
      return Result(finished_);
    }
    std::string reason;
    for (;;) {
      reason = optimiser_->Finished();
      if (!reason.empty()) break;
      reason = CapReached();
      if (!reason.empty()) break;
      if (options_.interrupt != nullptr && options_.interrupt->load()) {
        reason = "interrupted";
        break;
      }
      const int before = optimiser_->generation();
      optimiser_->Step(cached_);
      if (optimiser_->generation() != before) Record();  // else it found it had finished
    }
    finished_ = reason == "interrupted" ? "" : reason;
    WriteFiles();
    WriteCheckpoint();
    return Result(reason);
  }

 private:
  double Elapsed() const {
    return elapsed_before_ +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

  std::string CapReached() const {
    const StopConfig& s = config_.stop;
    if (s.max_generations > 0 && optimiser_->generation() >= s.max_generations) {
      return "generation-cap";
    }
    if (s.eval_budget > 0 && cached_.counts().simulations >= s.eval_budget) return "eval-budget";
    if (s.time_budget > 0 && Elapsed() >= s.time_budget) return "time-budget";
    return "";
  }

  // history row, files and progress after a generation
  void Record() {
    const Summary summary = optimiser_->Summarise();
    history_.push_back({optimiser_->generation(), cached_.counts(), summary});
    const double session = Elapsed() - elapsed_before_;
    const double rate =
        session > 0 ? static_cast<double>(cached_.counts().simulations - sims_at_start_) / session
                    : 0.0;
    timing_.push_back({optimiser_->generation(), Elapsed(), rate, cached_.workers()});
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

  void WriteFiles() {
    io::WriteFileAtomically(dir_ + "/history.csv", HistoryCsv(history_));
    io::WriteFileAtomically(dir_ + "/timing.csv", TimingCsv(timing_));
    io::WriteFileAtomically(dir_ + "/best.json", BestJson());
  }

  std::string BestJson() const {
    const Individual& best = optimiser_->Best();
    json j = json::parse(control::ToJson(problem_.ControllerOf(best.genome)));
    j["fitness_cm"] = best.eval.fitness * 100.0;
    j["healthy"] = best.eval.healthy;
    j["generation"] = optimiser_->generation();
    j["episode"] = {{"duration_s", config_.duration}, {"robot", "robot.yaml"}};
    return j.dump(2) + "\n";
  }

  void WriteCheckpoint() {
    json cache = json::array();
    for (const auto& [g, e] : cached_.cache().Entries()) {
      cache.push_back({{"genome", g}, {"fitness", e.fitness}, {"healthy", e.healthy}});
    }
    json history = json::array();
    for (const HistoryRow& r : history_) {
      history.push_back({{"generation", r.generation},
                         {"counts", CountsJson(r.counts)},
                         {"summary", SummaryJson(r.summary)}});
    }
    json timing = json::array();
    for (const TimingRow& r : timing_) {
      timing.push_back({{"generation", r.generation},
                        {"wall_s", r.elapsed_s},
                        {"simulations_per_s", r.simulations_per_s},
                        {"workers", r.workers}});
    }
    json j = {{"format", kCheckpointFormat},
              {"version", kCheckpointVersion},
              {"algorithm_state", optimiser_->Save()},
              {"counts", CountsJson(cached_.counts())},
              {"cache", cache},
              {"history", history},
              {"timing", timing},
              {"elapsed_s", Elapsed()},
              {"finished", finished_}};
    io::WriteFileAtomically(dir_ + "/checkpoint.json", j.dump());
  }

  RunResult Result(const std::string& reason) {
    RunResult r;
    r.reason = reason;
    r.generations = optimiser_->generation();
    r.counts = cached_.counts();
    r.best = optimiser_->Best();
    r.elapsed_s = Elapsed();
    if (reason != "interrupted") {
      json pop = json::array();
      for (const Individual& x : optimiser_->Population()) pop.push_back(detail::ToJson(x));
      io::WriteFileAtomically(dir_ + "/population.json",
                              json({{"format", "tetrabot-population"},
                                    {"version", 1},
                                    {"sines_per_motor", config_.sines_per_motor},
                                    {"generation", r.generations},
                                    {"population", pop}})
                                      .dump(1) +
                                  "\n");
    }
    json res = {{"format", "tetrabot-result"},
                {"version", 1},
                {"reason", reason},
                {"finished", reason != "interrupted"},
                {"algorithm", config_.algorithm},
                {"generations", r.generations},
                {"counts", CountsJson(r.counts)},
                {"best_fitness_cm", r.best.eval.fitness * 100.0},
                {"elapsed_s", r.elapsed_s}};
    io::WriteFileAtomically(dir_ + "/result.json", res.dump(2) + "\n");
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
  double elapsed_before_ = 0;
  double last_write_s_ = -1e300;  // Elapsed() at the last write of the run directory
  std::int64_t sims_at_start_ = 0;
  int gens_at_start_ = 0;
  std::string finished_;
};

}  // namespace

void CheckNewRunDirectory(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return;
  if (!fs::is_directory(dir, ec)) {
    throw InputError(dir + ": --out: exists and is not a directory");
  }
  if (!fs::is_empty(dir, ec)) {
    throw InputError(dir +
                     ": --out: the run directory exists and is not empty; continue it "
                     "with --resume " +
                     dir + " or choose another --out");
  }
}

RunResult StartRun(const model::RobotSpec& robot, const EvolveConfig& config,
                   const std::string& dir, const RunOptions& options) {
  Validate(config, "config");
  model::Validate(robot, "robot");
  CheckNewRunDirectory(dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": --out: cannot create: " + ec.message());
  Run run(dir, robot, config, options);
  run.Begin();
  return run.Loop();
}

EvolveConfig LoadRunConfig(const std::string& dir) {
  if (!fs::exists(dir + "/checkpoint.json")) {
    throw InputError(dir + ": --resume: not a run directory (no checkpoint.json)");
  }
  return LoadEvolveConfig(dir + "/config.yaml");
}

RunResult ResumeRun(const std::string& dir, const std::optional<StopConfig>& stop,
                    const RunOptions& options) {
  EvolveConfig config = LoadRunConfig(dir);
  const model::RobotSpec robot = model::LoadRobotSpec(dir + "/robot.yaml");
  if (stop) {
    config.stop = *stop;
    Validate(config, "--resume");
  }
  // a run killed during an atomic write leaves its temporary file behind
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().find(".tmp.") != std::string::npos) fs::remove(e.path());
  }
  Run run(dir, robot, config, options);
  run.LoadCheckpoint();
  if (stop) io::WriteFileAtomically(dir + "/config.yaml", ToYaml(config));
  return run.Loop();
}

}  // namespace tetrabot::optimise
