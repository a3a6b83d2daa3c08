// tetrabot export: a controller as firmware (firmware/export.h): C99 for the
// robot's microcontroller, an Arduino sketch for Dynamixel servos, or the set
// points as CSV. Every input is checked before anything is written.
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/firmware/export.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
#include "tetrabot/io/number.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/sim/episode_inputs.h"

namespace tetrabot::cli {
namespace {

namespace fs = std::filesystem;

struct ExportCliOptions {
  std::string controller;
  std::string target;
  std::string out;
  double rate = firmware::kDefaultRate;  // Hz
  std::optional<double> duration;        // s, csv only
  std::string robot = "default";
  std::optional<std::string> engine;  // else the controller file's, else ODE
  std::string permute;
  std::optional<std::string> sketch;  // arduino-dynamixel only
};

// Refuses (io::InputError naming the path) unless every file in `names`
// can be written under `out` (OutDirectory's): each folder between a
// directory or absent, and no file's name taken by a directory. Checked
// before anything is simulated.
void CheckOutputs(const fs::path& out, const std::vector<std::string>& names) {
  // there, a dangling symbolic link too (which fs::exists follows to nothing)
  auto present = [](const fs::path& p) { return fs::exists(fs::symlink_status(p)); };
  for (const std::string& name : names) {
    const fs::path file = out / name;
    for (fs::path dir = file.parent_path(); dir != out; dir = dir.parent_path()) {
      if (present(dir) && !fs::is_directory(dir)) {
        throw io::InputError("--out: " + dir.string() +
                             " exists and is not a directory, so it cannot hold " + file.string());
      }
    }
    if (fs::is_directory(file)) {
      throw io::InputError("--out: " + file.string() +
                           " is a directory, so the file cannot be written");
    }
  }
}

// Refuses `option` unless the target is `only` (`why`: what the others lack).
void OnlyFor(firmware::Target target, firmware::Target only, const std::string& option,
             const std::string& why) {
  if (target != only) {
    throw io::InputError(option + ": only for --target " + firmware::kTargetNames(only) + " (" +
                         why + ")");
  }
}

int Run(const ExportCliOptions& o) {
  // ---- every input checked before anything is simulated or written
  const model::RobotSpec spec = model::ResolveRobotSpec(o.robot);
  control::Controller controller = control::ResolveController(o.controller);
  if (!o.permute.empty())
    controller.permutation = control::ParsePermutation(o.permute, "--permute");
  const std::optional<firmware::Target> target = firmware::kTargetNames.Parse(o.target);
  if (!target) {
    throw io::InputError("--target: '" + o.target + "' is not a target, allowed " +
                         firmware::kTargetNames.List());
  }
  firmware::ExportOptions options;
  options.target = *target;
  firmware::CheckRate(o.rate, controller);
  options.rate = o.rate;
  if (o.duration) {
    OnlyFor(*target, firmware::Target::kCsv, "--duration",
            "the C runs for as long as the robot does");
    firmware::CheckCsvDuration(*o.duration);
    options.duration = *o.duration;
  }
  if (o.sketch) {
    OnlyFor(*target, firmware::Target::kArduinoDynamixel, "--sketch",
            "the c and csv targets write no sketch");
    firmware::CheckSketchName(*o.sketch);
    options.name = *o.sketch;
  }
  const sim::EngineChoice engine = sim::ChooseEngine(o.engine, o.controller);
  options.engine = engine.engine;
  // a best.json's firmware (goal positions, latency) for the expected
  // distance at the rate; the rate is the export's
  options.link = sim::ChooseLink({}, o.controller);
  if (*target != firmware::Target::kCsv) {
    // the expected distance's episode: the paper's, at the spec's step
    sim::EpisodeSettings settings;
    settings.engine = engine.engine;
    sim::CheckEpisodeInputs(spec, controller, settings, {.controller = o.controller});
  }
  const fs::path out = OutDirectory(o.out);
  CheckOutputs(out, firmware::FileNames(options));

  const model::Model model = model::Compile(spec, o.robot);
  const firmware::Files files = firmware::Export(model, controller, options);

  fs::create_directory(out);
  for (const auto& [name, bytes] : files) {
    const fs::path file = out / name;
    if (file.parent_path() != out) fs::create_directories(file.parent_path());
    io::WriteFileAtomically(file, bytes);
  }
  std::printf("export      %s on %s, target %s, %s Hz", o.controller.c_str(), o.robot.c_str(),
              firmware::kTargetNames(*target), io::Shortest(o.rate).c_str());
  if (*target == firmware::Target::kCsv) {
    std::printf(", %s s", io::Shortest(options.duration).c_str());
  } else {
    std::printf(", expected distance from %s", engine.name.c_str());
  }
  std::printf("\n");
  for (const auto& [name, bytes] : files) {
    std::printf("wrote       %s (%zu bytes)\n", (out / name).string().c_str(), bytes.size());
  }
  return kExitOk;
}

}  // namespace

void AddExport(CLI::App& app, Action& action) {
  auto opts = std::make_shared<ExportCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "export",
      "write a controller as C99 firmware, an Arduino sketch for Dynamixel servos or CSV");
  sub->add_option("controller", opts->controller,
                  "controller JSON file or a built-in name (demo, evolved-n2, ...)")
      ->required();
  sub->add_option("--target", opts->target,
                  std::string("what to write: ") + firmware::kTargetNames.List())
      ->required();
  sub->add_option("--out", opts->out,
                  "output directory (made if its parent exists; files of the same names are "
                  "replaced)")
      ->required();
  sub->add_option("--rate", opts->rate, "update rate, Hz, (0, 1000]")->capture_default_str();
  sub->add_option("--duration", opts->duration,
                  "csv: seconds of set points (default: the paper's episode, 7.5 s)");
  sub->add_option("--robot", opts->robot,
                  "robot spec: a YAML file or a built-in name (default, paper-literal-servo)")
      ->capture_default_str();
  sub->add_option("--engine", opts->engine,
                  std::string("engine of the expected distance: ") + sim::kEngineNames.List() +
                      "; default: the controller file's (an evolve run's best.json), else ode");
  sub->add_option("--permute", opts->permute,
                  "motor i is driven by controller channel P[i], e.g. 0,2,3,1");
  sub->add_option("--sketch", opts->sketch,
                  "arduino-dynamixel only: the sketch's name (its folder and .ino; default " +
                      firmware::ExportOptions{}.name + ")");
  sub->callback([opts, &action] { action = [opts] { return Run(*opts); }; });
}

}  // namespace tetrabot::cli
