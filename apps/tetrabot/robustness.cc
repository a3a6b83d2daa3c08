// tetrabot robustness: how a gait fares on robots and starts other than the
// nominal one (robust/robustness.h): its distance over held-out conditions,
// each parameter alone over its range, phase and start-time jitter, and each
// engine. Prints a short table and writes DIR/robustness.json and three
// figures.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/records/robustness.h"
#include "tetrabot/report/robustness_figures.h"
#include "tetrabot/robust/robustness.h"
#include "tetrabot/sim/episode_inputs.h"

namespace tetrabot::cli {
namespace {

namespace fs = std::filesystem;

struct RobustnessCliOptions {
  std::string controller;
  std::string robot = "default";
  std::optional<std::string> engine;  // else the controller file's, else ODE
  std::string conditions;             // a conditions file; empty: the defaults
  std::optional<int> samples;         // held-out conditions, else the conditions'
  int threads = 0;
  std::string out;  // empty: robustness-<controller label>
};

// a built-in name as it is, a file by its stem ("runs/a/best.json": best)
std::string Label(const std::string& name_or_path) {
  if (!fs::is_regular_file(name_or_path)) return name_or_path;
  std::string stem = fs::path(name_or_path).stem().string();
  const std::string suffix = ".controller";
  if (stem.size() > suffix.size() && stem.ends_with(suffix)) stem.resize(stem.size() - suffix.size());
  return stem;
}

double Cm(double m) { return m * 100.0; }

using report::BySwing;
using report::HeldOutSvg;
using report::JitterSvg;
using report::TornadoSvg;

void Print(const robust::RobustnessReport& r, const records::RobustnessSetup& s,
           const std::string& out) {
  const robust::HeldOutFigures& h = r.held_out;
  std::printf("robustness  %s on %s, engine %s\n", s.controller.c_str(), s.robot.c_str(),
              sim::ToString(r.engine));
  std::printf("nominal     %.2f cm\n", Cm(h.nominal_m));
  std::printf("held out    %d conditions (seed %lld): q10 %.2f, q25 %.2f, median %.2f, q75 %.2f, "
              "q90 %.2f cm; keeps half %.0f %%",
              static_cast<int>(h.distances.size()), s.conditions.held_out_seed,
              Cm(h.distance.q10), Cm(h.distance.q25), Cm(h.distance.median), Cm(h.distance.q75),
              Cm(h.distance.q90), 100.0 * h.keeps_half);
  if (h.distance.unhealthy > 0) std::printf(", %d unhealthy", h.distance.unhealthy);
  std::printf("\nsweeps      each parameter alone (%d values over its range), by swing:\n",
              s.sweep_points);
  std::printf("  %-22s %10s %10s %10s\n", "parameter", "low cm", "high cm", "swing cm");
  for (const robust::Sweep* w : BySwing(r)) {
    std::printf("  %-22s %10.2f %10.2f %10.2f\n", w->parameter.c_str(), Cm(w->low_m),
                Cm(w->high_m), Cm(w->high_m - w->low_m));
  }
  std::printf("jitter      phases +-%g rad: spread %.1f %% of nominal (%.2f to %.2f cm)\n",
              s.phase_jitter, 100.0 * r.jitter.phase_spread, Cm(r.jitter.phase.min),
              Cm(r.jitter.phase.max));
  std::printf("            start +-%g ms: spread %.1f %% of nominal (%.2f to %.2f cm)\n",
              s.time_jitter * 1e3, 100.0 * r.jitter.start_time_spread,
              Cm(r.jitter.start_time.min), Cm(r.jitter.start_time.max));
  std::printf("engines    ");
  for (const robust::EngineDistance& e : r.engines) {
    if (e.healthy) {
      std::printf(" %s %.2f cm", sim::ToString(e.engine), Cm(e.distance_m));
    } else {
      std::printf(" %s UNHEALTHY", sim::ToString(e.engine));
    }
  }
  std::printf("\nwrote       %s/robustness.json, held-out.svg, tornado.svg, jitter.svg\n",
              out.c_str());
}

int Run(const RobustnessCliOptions& o) {
  // ---- every input checked before anything is simulated or written
  const model::RobotSpec robot = model::ResolveRobotSpec(o.robot);
  const control::Controller controller = control::ResolveController(o.controller);
  const sim::EngineChoice engine = sim::ChooseEngine(o.engine, o.controller);
  robust::ConditionsSpec spec =
      o.conditions.empty() ? robust::DefaultConditions() : robust::ReadConditionsFile(o.conditions);
  const std::string source = o.conditions.empty() ? "default conditions" : o.conditions;
  if (o.samples) {
    if (*o.samples < 1 || *o.samples > 1000000) {
      throw io::InputError("--samples: " + std::to_string(*o.samples) +
                           " is out of range, allowed [1, 1000000] held-out conditions");
    }
    spec.held_out_samples = *o.samples;
  }
  if (o.threads < 0) throw io::InputError("--threads: must be >= 0 (0: every core)");
  const std::string out = o.out.empty() ? "robustness-" + Label(o.controller) : o.out;
  if (fs::exists(out) && !(fs::is_directory(out) && fs::is_empty(out))) {
    throw io::InputError("--out: " + out + " exists and is not an empty directory");
  }

  sim::EpisodeSettings settings;
  settings.engine = engine.engine;
  robust::RobustnessOptions options;
  options.threads = o.threads;
  const robust::RobustnessReport r =
      robust::MeasureRobustness(robot, controller, settings, spec, options, source);

  records::RobustnessSetup setup;
  setup.controller = o.controller;
  setup.robot = o.robot;
  setup.conditions = spec;
  setup.sweep_points = options.sweep_points;
  setup.jitter_samples = options.jitter_samples;
  setup.phase_jitter = options.phase_jitter;
  setup.time_jitter = options.time_jitter;
  setup.jitter_seed = options.jitter_seed;

  fs::create_directories(out);
  io::WriteFileAtomically(fs::path(out) / "robustness.json", records::RobustnessJson(r, setup));
  io::WriteFileAtomically(fs::path(out) / "held-out.svg", HeldOutSvg(r));
  io::WriteFileAtomically(fs::path(out) / "tornado.svg", TornadoSvg(r));
  io::WriteFileAtomically(fs::path(out) / "jitter.svg", JitterSvg(r));
  Print(r, setup, out);
  return kExitOk;
}

}  // namespace

void AddRobustness(CLI::App& app, Action& action) {
  auto opts = std::make_shared<RobustnessCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "robustness",
      "measure a gait over held-out conditions, each parameter alone, jitter and each engine");
  sub->add_option("controller", opts->controller,
                  "controller JSON file or a built-in name (demo, evolved-n2, ...)")
      ->required();
  sub->add_option("--robot", opts->robot,
                  "robot spec: a YAML file or a built-in name (default, paper-literal-servo)")
      ->capture_default_str();
  sub->add_option("--engine", opts->engine,
                  std::string("physics engine: ") + sim::kEngineNames.List() +
                      "; default: the controller file's (an evolve run's best.json), else ode");
  sub->add_option("--conditions", opts->conditions,
                  "conditions file (format: tetrabot-conditions, version: 1, conditions: {...}); "
                  "default: the README's default conditions");
  sub->add_option("--samples", opts->samples, "held-out conditions (default: the conditions')");
  sub->add_option("--threads", opts->threads, "worker threads, 0 = every core")
      ->capture_default_str();
  sub->add_option("--out", opts->out,
                  "output directory, new or empty (default: robustness-<controller>)");
  sub->callback([opts, &action] { action = [opts] { return Run(*opts); }; });
}

}  // namespace tetrabot::cli
