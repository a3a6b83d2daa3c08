#include "run_files.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "state_json.h"
#include "tetrabot/records/run.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/json.h"
#include "tetrabot/io/files.h"
#include "tetrabot/io/hash.h"
#include "tetrabot/io/number.h"

namespace tetrabot::optimise {
namespace {

namespace fs = std::filesystem;
using io::InputError;
using io::Shortest;
using nlohmann::json;

constexpr const char* kCheckpointFormat = "tetrabot-checkpoint";
// 2: the engine (version 1 is read as ODE's); 3: the checksum (versions 1
// and 2 are read without one)
constexpr int kCheckpointVersion = 3;
constexpr const char* kChecksumPrefix = "fnv1a64:";

// "fnv1a64:" and 16 hex digits of FNV-1a over the checkpoint's compact JSON
// without its "checksum" key (keys sorted, doubles shortest round-trip: the
// text a parse and dump of the file gives back)
std::string ChecksumOf(const json& without_checksum) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx",
                static_cast<unsigned long long>(io::Fnv1a64Of(without_checksum.dump())));
  return kChecksumPrefix + std::string(hex);
}

// Refuses a checkpoint whose content is not what its checksum says: a
// changed fitness, a cut population, an edited RNG state (versions 1 and 2
// had no checksum and are read as they were)
void CheckChecksum(json j, int version, const std::string& path) {
  if (version < 3) return;
  if (!j.contains("checksum") || !j.at("checksum").is_string()) {
    throw InputError(path + ": field 'checksum': missing (a version " + std::to_string(version) +
                     " checkpoint has one); the checkpoint was altered or corrupted");
  }
  const std::string stored = j.at("checksum").get<std::string>();
  j.erase("checksum");
  if (stored != ChecksumOf(j)) {
    throw InputError(path + ": field 'checksum': the content does not match its checksum " +
                     stored + "; the checkpoint was altered or corrupted (nothing was changed)");
  }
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
          {"worst", s.worst}, {"converged", s.converged ? json(*s.converged) : json(nullptr)}, {"unhealthy", s.unhealthy}};
}

Summary SummaryFromJson(const json& j) {
  Summary s;
  s.best = j.at("best").get<double>();
  s.mean = j.at("mean").get<double>();
  s.median = j.at("median").get<double>();
  s.worst = j.at("worst").get<double>();
  const json& converged = j.at("converged");
  s.converged = converged.is_null() ? std::nullopt : std::optional(converged.get<double>());
  s.unhealthy = j.at("unhealthy").get<int>();
  return s;
}

}  // namespace

// ---- history.csv, timing.csv

std::string HistoryCsv(const std::vector<HistoryRow>& rows) {
  std::string out =
      "generation,evaluations,simulations,cache_hits,unhealthy,best_cm,mean_cm,median_cm,"
      "worst_cm,converged_fraction\n";
  for (const HistoryRow& r : rows) {
    out += std::to_string(r.generation) + "," + std::to_string(r.counts.evaluations) + "," +
           std::to_string(r.counts.simulations) + "," + std::to_string(r.counts.cache_hits) + "," +
           std::to_string(r.counts.unhealthy) + "," + Shortest(r.summary.best * 100.0) + "," +
           Shortest(r.summary.mean * 100.0) + "," + Shortest(r.summary.median * 100.0) + "," +
           Shortest(r.summary.worst * 100.0) + "," +
           (r.summary.converged ? Shortest(*r.summary.converged) : "") + "\n";
  }
  return out;
}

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
    if (!line.empty() && line.back() == ',') f.emplace_back();  // an empty last cell
    HistoryCsvRow r;
    try {
      if (f.size() != 10) throw std::invalid_argument("columns");
      r.generation = std::stoi(f[0]);
      r.counts = {std::stoll(f[1]), std::stoll(f[2]), std::stoll(f[3]), std::stoll(f[4])};
      r.best_cm = std::stod(f[5]);
      r.mean_cm = std::stod(f[6]);
      r.median_cm = std::stod(f[7]);
      r.worst_cm = std::stod(f[8]);
      if (!f[9].empty()) r.converged = std::stod(f[9]);
    } catch (const std::exception&) {
      throw InputError(path + ": malformed row " + std::to_string(rows.size() + 1) + ": " + line);
    }
    rows.push_back(r);
  }
  if (rows.empty()) throw InputError(path + ": no generations");
  return rows;
}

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

// ---- best.json, population.json, result.json

std::string BestJson(const Problem& problem, const Individual& best, int generation,
                     double duration, const FirmwareConfig& firmware) {
  json j = json::parse(control::ToJson(problem.ControllerOf(best.genome)));
  j["fitness_cm"] = best.eval.fitness * 100.0;
  j["healthy"] = best.eval.healthy;
  j["generation"] = generation;
  j["episode"] = {
      {"duration_s", duration}, {"engine", sim::ToString(problem.engine())}, {"robot", "robot.yaml"}};
  // firmware in the loop: simulate replays through the same link (the
  // section's values as given: latency_ms in ms, not converted twice)
  if (LinkOf(firmware).active()) {
    j["episode"]["link"] = {{"update_rate_hz", firmware.update_rate_hz},
                            {"position_steps", firmware.position_steps},
                            {"position_range_deg", firmware.position_range_deg},
                            {"latency_ms", firmware.latency_ms}};
  }
  return j.dump(2) + "\n";
}

std::string PopulationJson(const std::vector<Individual>& population, int sines_per_motor,
                           int generation) {
  json pop = json::array();
  for (const Individual& x : population) pop.push_back(detail::ToJson(x));
  return json({{"format", "tetrabot-population"},
               {"version", 1},
               {"sines_per_motor", sines_per_motor},
               {"generation", generation},
               {"population", pop}})
             .dump(1) +
         "\n";
}

std::string FrontJson(const std::vector<Individual>& front, SecondObjective objective,
                      int generation, int sines_per_motor, double duration) {
  records::FrontRecord r{.objective = objective,
                         .generation = generation,
                         .sines_per_motor = sines_per_motor,
                         .duration_s = duration};
  for (const Individual& x : front) {
    records::FrontMember m{.distance_cm = x.eval.fitness * 100.0, .genome = x.genome};
    if (objective == SecondObjective::kPower) m.power_w = x.eval.second;
    if (objective == SecondObjective::kRobustness && x.eval.second) {
      m.robustness_cm = *x.eval.second * 100.0;
    }
    r.members.push_back(std::move(m));
  }
  return records::FrontJson(r);
}

std::string ResultJson(const RunResult& r, Algorithm algorithm, sim::EngineKind engine) {
  const records::RunResultRecord rec{.reason = r.reason,
                                     .finished = r.reason != StopReason::kInterrupted,
                                     .algorithm = algorithm,
                                     .engine = engine,
                                     .generations = r.generations,
                                     .counts = r.counts,
                                     .best_fitness_cm = r.best.eval.fitness * 100.0,
                                     .elapsed_s = r.elapsed_s,
                                     .verify = r.verify,
                                     .held_out = r.held_out};
  json res = io::Write(rec, records::RunResultFields());
  res["format"] = "tetrabot-result";
  res["version"] = records::kRunResultVersion;
  return res.dump(2) + "\n";
}

// ---- checkpoint.json

std::string CheckpointJson(const Checkpoint& c) {
  json cache = json::array();
  for (const auto& [g, e] : c.cache) {
    cache.push_back(detail::ToJson(Individual{g, e}));
  }
  json history = json::array();
  for (const HistoryRow& r : c.history) {
    history.push_back({{"generation", r.generation},
                       {"counts", CountsJson(r.counts)},
                       {"summary", SummaryJson(r.summary)}});
  }
  json timing = json::array();
  for (const TimingRow& r : c.timing) {
    timing.push_back({{"generation", r.generation},
                      {"wall_s", r.elapsed_s},
                      {"simulations_per_s", r.simulations_per_s},
                      {"workers", r.workers}});
  }
  // an object's keys are written sorted (nlohmann::json), whatever the order here
  json j = {{"format", kCheckpointFormat},
            {"version", kCheckpointVersion},
            {"engine", sim::ToString(c.engine)},
            {"algorithm_state", c.algorithm_state},
            {"counts", CountsJson(c.counts)},
            {"cache", cache},
            {"history", history},
            {"timing", timing},
            {"elapsed_s", c.elapsed_s},
            {"finished", c.finished ? ToString(*c.finished) : ""}};
  // no new version: a file without it reads as before, and the checkpoint of
  // a run without a verify engine is byte for byte what it was
  if (c.verify_engine) j["verify_engine"] = sim::ToString(*c.verify_engine);
  j["checksum"] = ChecksumOf(j);
  return j.dump();
}

Checkpoint ReadCheckpoint(const std::string& path) {
  return ParseCheckpoint(io::ReadTextFile(path), path);
}

namespace {

// A checkpoint holds no number of magnitude 2^31 or more, integer or float
// (genes, fitness and times are far smaller), except its counts of
// simulations, which may grow to 2^53 (a double's exact integers): a float
// beyond what an integer field holds would make its conversion undefined
// behaviour (found by the fuzzer), and one rule for integers and floats keeps
// what is read equal to what is written (a gene of 2^34 read as an integer
// is written as a float).
void RefuseHugeNumbers(const json& j, const std::string& path, const std::string& where,
                       double limit, const char* allowed) {
  if (j.is_number()) {
    const double x = j.get<double>();
    if (!(std::fabs(x) < limit)) {
      throw InputError(path + ": field '" + where + "': " + io::Shortest(x) +
                       " is out of range, allowed " + allowed);
    }
  } else if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      const bool counts = it.key() == "counts";
      RefuseHugeNumbers(it.value(), path, where.empty() ? it.key() : where + "." + it.key(),
                        counts ? 9007199254740992.0 : limit,
                        counts ? "(-9007199254740992, 9007199254740992)" : allowed);
    }
  } else if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i) {
      RefuseHugeNumbers(j[i], path, where + "[" + std::to_string(i) + "]", limit, allowed);
    }
  }
}

}  // namespace

Checkpoint ParseCheckpoint(const std::string& text, const std::string& path) {
  json j;
  try {
    j = io::ParseJson(text, path);
  } catch (const json::parse_error& e) {
    throw InputError(path + ": malformed checkpoint: " + std::string(e.what()));
  }
  RefuseHugeNumbers(j, path, "", 2147483648.0, "(-2147483648, 2147483648)");
  Checkpoint c;
  try {
    const int version = j.at("version").get<int>();
    if (j.at("format").get<std::string>() != kCheckpointFormat || version < 1 ||
        version > kCheckpointVersion) {
      throw InputError(path + ": field 'version': this program reads " + kCheckpointFormat +
                       " versions 1 to " + std::to_string(kCheckpointVersion));
    }
    CheckChecksum(j, version, path);
    // version 1 had no engine: its runs are ODE's
    if (version == 1) {
      c.engine = sim::EngineKind::kOde;
    } else {
      const std::string engine = j.at("engine").get<std::string>();
      const auto e = sim::kEngineNames.Parse(engine);
      if (!e) {
        throw InputError(path + ": field 'engine': '" + engine + "' is not allowed, allowed " +
                         sim::kEngineNames.List());
      }
      c.engine = *e;
    }
    if (j.contains("verify_engine")) {
      const std::string engine = j.at("verify_engine").get<std::string>();
      c.verify_engine = sim::kEngineNames.Parse(engine);
      if (!c.verify_engine) {
        throw InputError(path + ": field 'verify_engine': '" + engine +
                         "' is not allowed, allowed " + sim::kEngineNames.List());
      }
    }
    c.algorithm_state = j.at("algorithm_state");
    c.counts = CountsFromJson(j.at("counts"));
    for (const auto& e : j.at("cache")) {
      Individual x = detail::IndividualFromJson(e);
      c.cache.emplace_back(std::move(x.genome), x.eval);
    }
    for (const auto& r : j.at("history")) {
      c.history.push_back({r.at("generation").get<int>(), CountsFromJson(r.at("counts")),
                           SummaryFromJson(r.at("summary"))});
    }
    for (const auto& r : j.at("timing")) {
      c.timing.push_back({r.at("generation").get<int>(), r.at("wall_s").get<double>(),
                          r.at("simulations_per_s").get<double>(), r.at("workers").get<int>()});
    }
    c.elapsed_s = j.at("elapsed_s").get<double>();
    const std::string finished = j.at("finished").get<std::string>();
    if (!finished.empty()) {
      c.finished = kStopReasonNames.Parse(finished);
      if (!c.finished || *c.finished == StopReason::kInterrupted) {
        throw InputError(path + ": malformed checkpoint: field 'finished': '" + finished +
                         "' is not a reason a run stops for");
      }
    }
  } catch (const json::exception& e) {
    throw InputError(path + ": malformed checkpoint: " + std::string(e.what()));
  }
  return c;
}

// ---- the directory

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

EvolveConfig LoadRunConfig(const std::string& dir) {
  if (!fs::exists(dir + "/checkpoint.json")) {
    throw InputError(dir + ": --resume: not a run directory (no checkpoint.json)");
  }
  return LoadEvolveConfig(dir + "/config.yaml");
}

}  // namespace tetrabot::optimise
