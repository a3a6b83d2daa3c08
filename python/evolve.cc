// evolve and resume: a run directory made and continued by the library's
// run loop (optimise/run.h) with the GIL released, a Python callback after
// every generation, and Ctrl-C handled as the CLI handles it: the run stops
// after the generation in hand, its directory written and resumable, and
// KeyboardInterrupt is raised once the run has returned.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <atomic>
#include <optional>

#include "bindings.h"
#include "results.h"
#include "tetrabot/io/files.h"
#include "tetrabot/optimise/config.h"
#include "tetrabot/optimise/run.h"
#include "tetrabot/records/run.h"

namespace tetrabot::python {
namespace {

// A generation's progress as the callback's dict (fitness in cm, as
// history.csv has it)
py::dict ProgressDict(const optimise::Progress& p) {
  py::dict d;
  d["generation"] = p.generation;
  d["max_generations"] = p.max_generations;
  d["evaluations"] = p.counts.evaluations;
  d["simulations"] = p.counts.simulations;
  d["cache_hits"] = p.counts.cache_hits;
  d["unhealthy"] = p.counts.unhealthy;
  d["best_cm"] = p.summary.best * 100.0;
  d["mean_cm"] = p.summary.mean * 100.0;
  d["median_cm"] = p.summary.median * 100.0;
  d["worst_cm"] = p.summary.worst * 100.0;
  d["converged_fraction"] = p.summary.converged ? py::object(py::float_(*p.summary.converged))
                                                : py::object(py::none());
  d["simulations_per_s"] = p.simulations_per_s;
  d["elapsed_s"] = p.elapsed_s;
  d["eta_s"] = p.eta_s >= 0 ? py::object(py::float_(p.eta_s)) : py::object(py::none());
  d["workers"] = p.workers;
  return d;
}

// The run's options for Python: the callback after every generation, and
// the interrupt the run loop checks between generations, set by Ctrl-C
// (Python's SIGINT handler, run by PyErr_CheckSignals) or by an exception
// the callback raised; that exception is kept to be raised after the run.
class Session {
 public:
  Session(py::object callback, int threads, const std::optional<std::string>& verify_engine)
      : callback_(std::move(callback)) {
    options_.threads = threads;
    if (verify_engine) options_.verify_engine = sim::ParseEngine(*verify_engine, "verify_engine");
    options_.interrupt = &interrupt_;
    options_.progress = [this](const optimise::Progress& p) { OnGeneration(p); };
  }
  const optimise::RunOptions& options() const { return options_; }

  // The result of the run in `dir` (its result.json) once it returned;
  // raises what stopped it (KeyboardInterrupt, the callback's exception).
  EvolveResult Finish(const optimise::RunResult& r, const std::string& dir) {
    if (error_) {
      const py::error_already_set e = *error_;
      error_.reset();
      throw e;
    }
    EvolveResult out;
    static_cast<Record&>(out) =
        RecordOf(records::ReadRunResult(dir + "/result.json"), records::RunResultFields());
    out.dir = dir;
    out.best_genome = ToArray(r.best.genome);
    return out;
  }

 private:
  // on the run's thread (this one, the GIL released) after every generation
  void OnGeneration(const optimise::Progress& p) {
    py::gil_scoped_acquire gil;
    if (error_) return;  // stopping already
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (!callback_.is_none()) callback_(ProgressDict(p));
    } catch (py::error_already_set& e) {
      error_ = std::move(e);
      interrupt_.store(true);
    }
  }

  py::object callback_;
  std::atomic<bool> interrupt_{false};
  std::optional<py::error_already_set> error_;
  optimise::RunOptions options_;
};

EvolveResult Evolve(const std::filesystem::path& out_path, py::handle robot_in, py::handle config_in,
                    py::object callback, int threads, std::optional<std::string> verify_engine) {
  const std::string out = out_path.string();
  const model::RobotSpec robot = SpecOf(robot_in);
  optimise::EvolveConfig config;
  std::string source = "config";
  if (py::isinstance<py::dict>(config_in)) {
    config = optimise::ParseEvolveConfig(ToJson(config_in, source).dump(), source);
  } else if (IsPath(config_in)) {
    source = PathOf(config_in);
    config = optimise::LoadEvolveConfig(source);
  } else if (!config_in.is_none()) {
    throw py::type_error("config: expected a dict, a YAML file or None (the paper's setting)");
  }
  optimise::Validate(config, source);
  optimise::CheckWithRobot(config, robot, source);
  Session session(std::move(callback), threads, verify_engine);
  optimise::RunResult r;
  {
    py::gil_scoped_release release;
    r = optimise::StartRun(robot, config, out, session.options());
  }
  return session.Finish(r, out);
}

EvolveResult Resume(const std::filesystem::path& dir_path, std::optional<int> max_generations,
                    std::optional<long> eval_budget, std::optional<double> time_budget,
                    py::object callback, int threads, std::optional<std::string> verify_engine) {
  const std::string dir = dir_path.string();
  optimise::ResumeOverrides overrides;
  overrides.max_generations = max_generations;
  overrides.eval_budget = eval_budget;
  overrides.time_budget = time_budget;
  Session session(std::move(callback), threads, verify_engine);
  optimise::RunResult r;
  {
    py::gil_scoped_release release;
    r = optimise::ResumeRun(dir, overrides, session.options());
  }
  return session.Finish(r, dir);
}

}  // namespace

void AddEvolve(py::module_& m) {
  m.def("evolve", &Evolve, py::arg("out"), py::arg("robot") = "default",
        py::arg("config") = py::none(), py::arg("callback") = py::none(), py::arg("threads") = 0,
        py::arg("verify_engine") = py::none(),
        "A new evolve run into the directory `out` (absent or empty), as `tetrabot evolve "
        "--out`: the robot (a RobotSpec, a dict, a YAML file or a built-in name), the config (a "
        "dict of an evolve file's fields, a YAML file, or None: the paper's GA), `threads` "
        "(0: every core). callback(progress) is called after every generation with a dict "
        "(generation, best_cm, mean_cm, evaluations, elapsed_s, ...); an exception it raises, "
        "or Ctrl-C, stops the run after the generation in hand (resumable) and is raised once "
        "the directory is written. Returns an EvolveResult; raises ValueError with the CLI's "
        "message for bad input. Runs without the GIL.");
  m.def("resume", &Resume, py::arg("dir"), py::arg("max_generations") = py::none(),
        py::arg("eval_budget") = py::none(), py::arg("time_budget") = py::none(),
        py::arg("callback") = py::none(), py::arg("threads") = 0,
        py::arg("verify_engine") = py::none(),
        "Continues the run in `dir` bit for bit from its checkpoint, as `tetrabot evolve "
        "--resume`; the caps given (generations, simulations, seconds of wall time; 0: none) "
        "replace the run's. callback and Ctrl-C as in evolve. Returns an EvolveResult.");
}

}  // namespace tetrabot::python
