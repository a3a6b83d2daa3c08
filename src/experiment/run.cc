// Running experiment files into an output directory: checks, order,
// provenance, resume, and the one progress display.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>

#include "kinds.h"
#include "tetrabot/common/parallel.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/version.h"

namespace tetrabot::experiment {

namespace fs = std::filesystem;
using io::InputError;

// ---------------------------------------------------------------- progress

struct ProgressBoard::Impl {
  ExperimentProgressFn fn;
  std::mutex mutex;
  ExperimentProgress state;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
};

ProgressBoard::ProgressBoard(ExperimentProgressFn fn) : impl_(std::make_unique<Impl>()) {
  impl_->fn = std::move(fn);
}

ProgressBoard::~ProgressBoard() = default;

void ProgressBoard::Begin(const std::string& experiment, int units) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->state = ExperimentProgress{};
  impl_->state.experiment = experiment;
  impl_->state.total = units;
  impl_->start = std::chrono::steady_clock::now();
  Report(ExperimentProgress::Event::kBegin);
}

void ProgressBoard::Set(const std::string& unit, const std::string& state) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  bool found = false;
  for (auto& [u, s] : impl_->state.running) {
    if (u == unit) {
      s = state;
      found = true;
    }
  }
  if (!found) impl_->state.running.emplace_back(unit, state);
  Report(ExperimentProgress::Event::kUpdate);
}

void ProgressBoard::Done(const std::string& unit) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  std::erase_if(impl_->state.running, [&](const auto& p) { return p.first == unit; });
  ++impl_->state.done;
  Report(ExperimentProgress::Event::kDone);
}

void ProgressBoard::End() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  Report(ExperimentProgress::Event::kEnd);
}

// with the mutex held: one call of the callback at a time
void ProgressBoard::Report(ExperimentProgress::Event event) {
  if (!impl_->fn) return;
  impl_->state.event = event;
  impl_->state.elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - impl_->start).count();
  impl_->fn(impl_->state);
}

// ---------------------------------------------------------------- helpers

records::ControllerUsed ResolvedController::ToRecord() const {
  return {label, source, controller.sines_per_motor, Json::parse(control::ToJson(controller))};
}

FoundController BestOf(const std::string& out, const ControllerRef& ref,
                       const std::string& needed_by) {
  const std::string path = out + "/" + ref.best_of + "/result.json";
  if (!fs::exists(path)) {
    throw InputError(needed_by + ": best_of '" + ref.best_of + "' needs the finished experiment " +
                     ref.best_of + " in " + out + " (run experiments/" + ref.best_of +
                     ".yaml into the same --out first, or give both files)");
  }
  const records::ExperimentResult j = records::ParseExperimentResult(io::ReadTextFile(path), path);
  if (j.kind != Kind::kOptimisers) {
    throw InputError(needed_by + ": best_of '" + ref.best_of + "': not an optimisers experiment (" +
                     path + ")");
  }
  FoundController best;
  bool found = false;
  for (const records::OptimiserRun& r : j.optimisers->runs) {
    if (ref.sines > 0 && r.sines != ref.sines) continue;
    if (!found || r.best_cm > best.fitness_cm) {
      found = true;
      best.fitness_cm = r.best_cm;
      best.sines = r.sines;
      best.source = ref.best_of + "/" + r.best;
    }
  }
  if (!found) {
    throw InputError(needed_by + ": best_of '" + ref.best_of + "': no run with " +
                     std::to_string(ref.sines) + " sines in " + path);
  }
  best.json = io::ReadTextFile(out + "/" + best.source);
  return best;
}

ResolvedController ResolveRef(const Context& c, const ControllerRef& ref) {
  ResolvedController r;
  r.label = ref.Label();
  if (ref.best_of.empty()) {
    r.controller = control::ResolveController(ref.name);
    r.source = ref.name;
  } else {
    const FoundController f = BestOf(c.out, ref, c.experiment.file);
    r.controller = control::ParseController(f.json, c.out + "/" + f.source);
    r.source = f.source;
  }
  return r;
}

double EpisodeDuration(const Context& c, const std::string& key, double lo, double hi) {
  const double d = c.experiment.Number(key, lo, hi);
  model::CheckEpisodeSteps(d, c.model.spec.simulation.dt,
                           c.experiment.file + ": settings." + key);
  return d;
}

namespace {

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// empty but for the temporary files of a session killed while it wrote
// (removed when the experiment runs)
bool IsEmptyDir(const fs::path& p) {
  if (!fs::is_directory(p)) return false;
  for (const auto& e : fs::directory_iterator(p)) {
    if (e.path().filename().string().find(".tmp.") == std::string::npos) return false;
  }
  return true;
}

// timing.json keeps the wall time of every session that worked on an
// experiment: the first run and each resume. A session still "running" when
// the next one opens was killed (SIGKILL, a crash, a reboot): its time is not
// known, and the total is then a lower bound ("complete": false).
void WriteTiming(const fs::path& file, records::Timing& t) {
  t.Total();
  io::WriteFileAtomically(file.string(), records::ToJson(t));
}

records::Timing OpenSession(const fs::path& file, int threads) {
  records::Timing t;
  if (fs::exists(file)) t = records::ParseTiming(io::ReadTextFile(file.string()), file.string());
  for (records::Session& s : t.sessions) {
    if (s.end == "running") s.end = "killed";
  }
  t.sessions.push_back({UtcNow(), threads, "running", std::nullopt, std::nullopt});
  WriteTiming(file, t);
  return t;
}

void CloseSession(const fs::path& file, records::Timing& t, double wall_s, const char* end) {
  records::Session& s = t.sessions.back();
  s.wall_s = wall_s;
  s.end = end;
  s.ended_utc = UtcNow();
  WriteTiming(file, t);
}

// The kinds whose evolution runs --verify-engine verifies (robust measures
// its bests on the held-out set, in every engine, instead).
bool VerifiesRuns(Kind k) { return k == Kind::kOptimisers || k == Kind::kOptimisersLibrary; }

// Runs the experiment's kind into the kind's part of `r`.
void RunKind(Context& c, records::ExperimentResult& r) {
  switch (c.experiment.kind) {
    case Kind::kOptimisers:
      r.optimisers = RunOptimisers(c);
      return;
    case Kind::kBestGait:
      r.best_gait = RunBestGait(c);
      return;
    case Kind::kPrototypeGait:
      r.prototype_gait = RunPrototypeGait(c);
      return;
    case Kind::kSurfaces:
      r.surfaces = RunSurfaces(c);
      return;
    case Kind::kRobot:
      r.robot_result = RunRobot(c);
      return;
    case Kind::kEngines:
      r.engines = RunEngines(c);
      return;
    case Kind::kRobust:
      r.robust = RunRobust(c);
      return;
    case Kind::kOptimisersLibrary:
      r.optimisers_library = RunOptimisersLibrary(c);
      return;
    case Kind::kSteering:
      r.steering = RunSteering(c);
      return;
  }
}

}  // namespace

ExperimentsResult RunExperiments(const std::vector<std::string>& files, const std::string& out,
                                 const ExperimentOptions& options) {
  // ---- every check before anything is written
  if (files.empty()) throw InputError("experiment: no experiment file given");
  if (options.verify_engine && !sim::EngineBuilt(*options.verify_engine)) {
    throw InputError(std::string("--verify-engine: '") + sim::ToString(*options.verify_engine) +
                     "' is not in this build: " + sim::EngineHint(*options.verify_engine));
  }
  std::vector<Experiment> all;
  for (const std::string& f : files) {
    Experiment e = LoadExperiment(f, options.scale);
    for (const Experiment& other : all) {
      if (other.name == e.name) {
        throw InputError(f + ": name: '" + e.name + "' is also the name of " + other.file);
      }
    }
    all.push_back(std::move(e));
  }
  // dependency order: an experiment after those its controllers come from
  std::vector<Experiment> ordered;
  std::vector<bool> placed(all.size(), false);
  while (ordered.size() < all.size()) {
    bool progress = false;
    for (size_t i = 0; i < all.size(); ++i) {
      if (placed[i]) continue;
      bool ready = true;
      for (const std::string& d : all[i].depends) {
        for (size_t j = 0; j < all.size(); ++j) {
          if (all[j].name == d && !placed[j]) ready = false;
        }
      }
      if (ready) {
        ordered.push_back(all[i]);
        placed[i] = true;
        progress = true;
      }
    }
    if (!progress) throw InputError(files[0] + ": best_of: the experiments depend on each other");
  }
  for (const Experiment& e : ordered) {
    for (const std::string& d : e.depends) {
      const bool given = std::any_of(ordered.begin(), ordered.end(),
                                     [&](const Experiment& x) { return x.name == d; });
      if (!given && !fs::exists(out + "/" + d + "/result.json")) {
        throw InputError(e.file + ": best_of '" + d + "' needs the finished experiment " + d +
                         " in " + out + " (run experiments/" + d +
                         ".yaml into the same --out first, or give both files)");
      }
      // gaits evolved in one engine are not another engine's results: the
      // engines kind alone compares across engines, on purpose
      const fs::path dep_prov = fs::path(out) / d / "provenance.json";
      if (!given && e.kind != Kind::kEngines && fs::exists(dep_prov)) {
        const sim::EngineKind dep =
            records::ParseProvenance(io::ReadTextFile(dep_prov.string()), dep_prov.string())
                .engine;
        if (dep != options.engine) {
          throw InputError(std::string("--engine: ") + sim::ToString(options.engine) + ", but " +
                           e.file + " takes its controllers from " + d + " in " + out +
                           ", which ran in " + sim::ToString(dep) +
                           " (give the same --engine, or compare engines with "
                           "experiments/engines.yaml)");
        }
      }
    }
    const fs::path dir = fs::path(out) / e.name;
    if (fs::exists(dir) && !IsEmptyDir(dir)) {
      if (!options.resume) {
        throw InputError(dir.string() + ": not empty (holds an earlier run of " + e.name +
                         "; use --resume to continue it, or another --out)");
      }
      const fs::path stored = dir / "experiment.yaml";
      if (!fs::exists(stored) || io::ReadTextFile(stored.string()) != e.text) {
        throw InputError(e.file + ": differs from " + stored.string() + ", the file the run in " +
                         dir.string() + " began with");
      }
      // killed between its experiment.yaml and its provenance: not begun,
      // and nothing to check it against
      const fs::path prov_file = dir / "provenance.json";
      if (fs::exists(prov_file)) {
        const records::Provenance prov =
            records::ParseProvenance(io::ReadTextFile(prov_file.string()), prov_file.string());
        if (prov.scale != e.scale) {
          throw InputError("--scale: " + e.scale + " differs from the scale of the run in " +
                           dir.string() + " (" + prov.scale + ")");
        }
        if (prov.engine != options.engine) {
          throw InputError(std::string("--engine: ") + sim::ToString(options.engine) +
                           " differs from the engine of the run in " + dir.string() + " (" +
                           sim::ToString(prov.engine) + ")");
        }
        // its runs verified in one engine only: those finished earlier are not
        // verified again
        if (VerifiesRuns(e.kind) && prov.verify_engine != options.verify_engine) {
          const auto name = [](const std::optional<sim::EngineKind>& v) {
            return v ? std::string(sim::ToString(*v)) : std::string("none");
          };
          throw InputError("--verify-engine: " + name(options.verify_engine) +
                           " differs from the verify engine of the run in " + dir.string() + " (" +
                           name(prov.verify_engine) + ")");
        }
      }
    }
    // the kind's settings, read as the run will read them
    ProgressBoard quiet({});
    Context check{e,
                  dir.string(),
                  out,
                  1,
                  nullptr,
                  quiet,
                  model::Compile(model::ResolveRobotSpec(e.robot), e.file + ": robot " + e.robot)};
    check.engine = options.engine;
    check.check_only = true;
    records::ExperimentResult unused;
    RunKind(check, unused);
    e.CheckAllUsed();
  }
  if (fs::exists(out) && !fs::is_directory(out)) {
    throw InputError("--out: " + out + " is not a directory");
  }

  // ---- run
  const int threads = ResolveThreads(options.threads);
  ProgressBoard board(options.progress);
  ExperimentsResult result;
  for (const Experiment& e : ordered) {
    const fs::path dir = fs::path(out) / e.name;
    fs::create_directories(dir);
    io::RemoveTemporaryFiles(dir);  // of a session killed while it wrote
    const bool begun = fs::exists(dir / "provenance.json");  // by an earlier session
    if (!begun) {
      io::WriteFileAtomically((dir / "experiment.yaml").string(), e.text);
      const records::Provenance prov{
          .command = options.command,
          .file = e.file,
          .scale = e.scale,
          .tetrabot_version = Version(),
          .source_commit = SourceCommit(),
          .started_utc = UtcNow(),
          .engine = options.engine,
          .verify_engine = VerifiesRuns(e.kind) ? options.verify_engine : std::nullopt,
          .resumed = {},
          .notes = {}};
      io::WriteFileAtomically((dir / "provenance.json").string(), records::ToJson(prov));
    }
    if (fs::exists(dir / "result.json")) {
      result.done.push_back(e.name);
      continue;
    }
    if (begun) {
      // what continued it, and from which source (the runs resume bit for bit)
      const fs::path prov_file = dir / "provenance.json";
      records::Provenance prov =
          records::ParseProvenance(io::ReadTextFile(prov_file.string()), prov_file.string());
      prov.resumed.push_back({options.command + " --resume", SourceCommit(), UtcNow()});
      io::WriteFileAtomically(prov_file.string(), records::ToJson(prov));
    }
    const fs::path timing = dir / "timing.json";
    records::Timing sessions = OpenSession(timing, threads);
    const auto start = std::chrono::steady_clock::now();
    const auto elapsed = [&] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    Context c{e,
              dir.string(),
              out,
              threads,
              options.interrupt,
              board,
              model::Compile(model::ResolveRobotSpec(e.robot), e.robot)};
    c.engine = options.engine;
    c.verify_engine = options.verify_engine;
    c.run_evaluation = &options.run_evaluation;
    records::ExperimentResult res;
    try {
      RunKind(c, res);
    } catch (const Interrupted&) {
      board.End();
      CloseSession(timing, sessions, elapsed(), "interrupted");
      result.interrupted = true;
      return result;
    } catch (...) {
      board.End();
      // the session is recorded where it can be; the first failure is the
      // one reported (a full disk or a deleted directory fails this too)
      try {
        CloseSession(timing, sessions, elapsed(), "failed");
      } catch (const io::WriteError&) {
      }
      throw;
    }
    board.End();
    res.experiment = e.name;
    res.kind = e.kind;
    res.title = e.title;
    res.description = e.description;
    res.scale = e.scale;
    res.robot = e.robot;
    CloseSession(timing, sessions, elapsed(), "finished");
    io::WriteFileAtomically((dir / "result.json").string(), records::ToJson(res));
    result.done.push_back(e.name);
  }
  return result;
}

}  // namespace tetrabot::experiment
