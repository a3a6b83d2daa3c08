// One episode (simulate) and a batch of genomes' fitness (evaluate_batch):
// the inputs read and checked as `tetrabot simulate` reads and checks them,
// the episodes run by the library with the GIL released.
#include <pybind11/stl.h>

#include <memory>
#include <optional>

#include "bindings.h"
#include "results.h"
#include "tetrabot/formats/trajectory.h"
#include "tetrabot/io/error.h"
#include "tetrabot/model/paper.h"
#include "tetrabot/optimise/evaluator.h"
#include "tetrabot/optimise/problem.h"
#include "tetrabot/records/episode.h"
#include "tetrabot/sim/episode.h"
#include "tetrabot/sim/episode_inputs.h"

namespace tetrabot::python {
namespace {

// the names simulate's and evaluate_batch's arguments have in messages
sim::EpisodeInputNames Names(const std::string& controller) {
  return {.duration = "duration", .dt = "dt", .controller = controller};
}
const sim::ServoLinkNames kLinkNames{.update_rate = "update_rate",
                                     .position_steps = "position_resolution",
                                     .position_range = "position_range",
                                     .latency = "latency_ms"};

// the samples as one array a channel: N values, or N x width
Record TrajectoryOf(const std::vector<sim::Sample>& samples) {
  Record out;
  const auto n = static_cast<py::ssize_t>(samples.size());
  for (const formats::Channel& c : formats::TrajectoryChannels()) {
    py::array_t<double> a = c.width == 1 ? py::array_t<double>(n)
                                         : py::array_t<double>({n, py::ssize_t{c.width}});
    double* data = a.mutable_data();
    for (py::ssize_t i = 0; i < n; ++i) c.get(samples[i], data + i * c.width);
    const py::str name(c.name);
    out.values[name] = a;
    out.units[name] = c.unit;
    out.meanings[name] = c.meaning;
  }
  return out;
}

SimulationResult Simulate(py::handle controller_in, py::handle robot, std::optional<std::string> engine,
                          double duration, std::optional<double> dt,
                          std::optional<std::vector<int>> permutation, bool trajectory, int stride,
                          const sim::ServoLinkOptions& link) {
  // ---- every input checked before simulating anything, as the CLI does
  const model::RobotSpec spec = SpecOf(robot);
  std::string source;
  control::Controller controller = ControllerOf(controller_in, "controller", source);
  if (permutation) {
    std::string text;
    for (const int p : *permutation) text += (text.empty() ? "" : ",") + std::to_string(p);
    controller.permutation = control::ParsePermutation(text, "permutation");
  }
  sim::EpisodeSettings settings;
  settings.duration = duration;
  settings.dt = dt;
  sim::CheckEpisodeInputs(spec, controller, settings, Names(source));
  if (stride < 1) throw io::InputError("stride: must be >= 1");
  // (a controller file may name its engine; a dict, a genome or a Controller does not)
  const std::string file = IsPath(controller_in) ? source : std::string();
  const sim::EngineChoice chosen = sim::ChooseEngine(engine, file, "engine");
  settings.engine = chosen.engine;
  // firmware in the loop: the arguments, else a controller file's episode.link
  settings.link = sim::ChooseLink(link, file, kLinkNames);
  settings.record_stride = trajectory ? stride : 0;
  const std::string spec_source = SpecSource(robot);

  SimulationResult out;
  std::vector<sim::Sample> samples;
  sim::EpisodeResult r;
  {
    py::gil_scoped_release release;
    const model::Model model = model::Compile(spec, spec_source);
    r = sim::RunEpisode(model, controller, settings, trajectory ? &samples : nullptr);
  }
  static_cast<Record&>(out) = RecordOf(r, records::EpisodeFields());
  out.engine = chosen.name;
  out.controller = controller;
  if (trajectory) out.trajectory = py::cast(TrajectoryOf(samples));
  return out;
}

py::array_t<double> EvaluateBatch(py::handle genomes_in, py::handle robot, const std::string& engine,
                                  double duration, std::optional<double> dt, int threads,
                                  const sim::ServoLinkOptions& link) {
  const model::RobotSpec spec = SpecOf(robot);
  const std::vector<std::vector<double>> genomes = RowsOf(genomes_in, "genomes");
  sim::EpisodeSettings settings;
  settings.engine = sim::ParseEngine(engine, "engine");
  settings.duration = duration;
  settings.dt = dt;
  settings.link = sim::MakeServoLink(link, kLinkNames);
  // each genome as simulate would take it, named by its row
  int sines = 0;
  for (size_t i = 0; i < genomes.size(); ++i) {
    const std::string row = "genomes[" + std::to_string(i) + "]";
    const control::Controller c = control::ControllerOfGenome(genomes[i], row);
    sim::CheckEpisodeInputs(spec, c, settings, Names(row));
    sines = c.sines_per_motor;
  }
  const std::string spec_source = SpecSource(robot);

  std::vector<optimise::Evaluation> e;
  if (!genomes.empty()) {
    py::gil_scoped_release release;
    auto model = std::make_shared<const model::Model>(model::Compile(spec, spec_source));
    const optimise::Problem problem(model, sines, settings);
    optimise::ThreadEvaluator evaluator(threads);
    e = evaluator.Evaluate(problem, genomes);
  }
  py::array_t<double> fitness(static_cast<py::ssize_t>(e.size()));
  for (size_t i = 0; i < e.size(); ++i) fitness.mutable_data()[i] = e[i].fitness;
  return fitness;
}

}  // namespace

void AddEpisodes(py::module_& m) {
  m.attr("UNHEALTHY_FITNESS") = optimise::kUnhealthyFitness;
  m.def(
      "simulate",
      [](py::handle controller, py::handle robot, std::optional<std::string> engine,
         double duration, std::optional<double> dt, std::optional<std::vector<int>> permutation,
         bool trajectory, int stride, std::optional<double> update_rate,
         std::optional<int> position_resolution, std::optional<double> position_range,
         std::optional<double> latency_ms) {
        return Simulate(controller, robot, engine, duration, dt, permutation, trajectory, stride,
                        {update_rate, position_resolution, position_range, latency_ms});
      },
      py::arg("controller"), py::arg("robot") = "default", py::arg("engine") = py::none(),
      py::arg("duration") = paper::kEpisodeDurationS, py::arg("dt") = py::none(),
      py::arg("permutation") = py::none(), py::arg("trajectory") = false, py::arg("stride") = 1,
      py::arg("update_rate") = py::none(), py::arg("position_resolution") = py::none(),
      py::arg("position_range") = py::none(), py::arg("latency_ms") = py::none(),
        "One episode from rest, as `tetrabot simulate`: the controller (a Controller, a dict, a "
        "JSON file, a built-in name or a genome array) on the robot (a RobotSpec, a dict, a YAML "
        "file or a built-in name) in `engine` (ode, mujoco, native; default: a controller file's "
        "episode.engine, else ode) for `duration` s at step `dt` (default: the spec's). "
        "`permutation`: motor i driven by channel permutation[i]. With trajectory=True every "
        "stride-th step is recorded. `update_rate` (Hz), `position_resolution` (goals over "
        "`position_range` degrees, default 300) and `latency_ms` command the servos as firmware "
        "does (simulate --update-rate ...; default: a controller file's episode.link, else a set "
        "point every step). Returns a SimulationResult; raises ValueError with the CLI's message "
        "for bad input. Runs without the GIL.");
  m.def(
      "evaluate_batch",
      [](py::handle genomes, py::handle robot, const std::string& engine, double duration,
         std::optional<double> dt, int threads, std::optional<double> update_rate,
         std::optional<int> position_resolution, std::optional<double> position_range,
         std::optional<double> latency_ms) {
        return EvaluateBatch(genomes, robot, engine, duration, dt, threads,
                             {update_rate, position_resolution, position_range, latency_ms});
      },
      py::arg("genomes"), py::arg("robot") = "default", py::arg("engine") = "ode",
      py::arg("duration") = paper::kEpisodeDurationS, py::arg("dt") = py::none(),
      py::arg("threads") = 0, py::arg("update_rate") = py::none(),
      py::arg("position_resolution") = py::none(), py::arg("position_range") = py::none(),
      py::arg("latency_ms") = py::none(),
        "The fitness (m: the distance of one episode from rest, UNHEALTHY_FITNESS for an episode "
        "that blew up) of each row of a 2-D array of genomes (16 n columns), as evolve scores "
        "them: the robot settled once, the episodes on the library's thread pool (`threads`, "
        "0: every core) without the GIL, through the firmware link `update_rate`, "
        "`position_resolution`, `position_range` and `latency_ms` give (as simulate). "
        "Bit-identical to `tetrabot simulate` of each genome, whatever the thread count.");
}

}  // namespace tetrabot::python
