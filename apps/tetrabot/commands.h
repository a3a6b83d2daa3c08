// Subcommands of the tetrabot CLI: each file adds one to the app. Bad input
// is thrown as io::InputError and becomes exit code 2 in main.cc; a file that
// cannot be written is io::WriteError, exit code 4.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <string>

#include "tetrabot/io/error.h"
#include "tetrabot/sim/episode_inputs.h"

namespace tetrabot::cli {

// Exit codes
inline constexpr int kExitOk = 0;
inline constexpr int kExitUnhealthy = 3;  // the simulation blew up (reported, not hidden)
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitWriteFailed = 4;        // a full disk, a read-only or deleted directory
inline constexpr int kExitMissionIncomplete = 5;  // steer: a waypoint not reached in time
// a program it needs (view --video: chromium, ffmpeg) is missing or failed (EX_UNAVAILABLE)
inline constexpr int kExitUnavailable = 69;
inline constexpr int kExitInterrupted = 130;   // Ctrl-C or SIGTERM (128 + SIGINT)
inline constexpr int kExitInternalError = 70;  // a bug: an error no check caught (EX_SOFTWARE)

// What --mpi answers in a build without MPI (evolve, experiment).
inline constexpr const char* kNoMpiInThisBuild =
    "--mpi: this tetrabot was built without MPI (install libopenmpi-dev and configure with "
    "-DTETRABOT_MPI=ON)";

// The directory an --out DIR names, less trailing separators ("o3/" is o3;
// "/" stays "/"). Refused (io::InputError, naming --out as given) unless it
// is a directory or can be made in one that exists: checked before anything
// is simulated. A dangling symbolic link is there, and not a directory.
inline std::filesystem::path OutDirectory(const std::string& out) {
  namespace fs = std::filesystem;
  if (out.empty()) throw io::InputError("--out: an empty directory name");
  std::string name = out;
  while (name.size() > 1 && name.back() == '/') name.pop_back();
  const fs::path dir(name);
  if (fs::exists(fs::symlink_status(dir))) {
    if (!fs::is_directory(dir))
      throw io::InputError("--out: " + out + " exists and is not a directory");
  } else {
    const fs::path parent = dir.has_parent_path() ? dir.parent_path() : fs::path(".");
    if (!fs::is_directory(parent)) {
      throw io::InputError("--out: cannot create " + out + ": directory " + parent.string() +
                           " does not exist");
    }
  }
  return dir;
}

// The firmware link's options (firmware in the loop), shared by simulate,
// evolve and steer: their values, unchecked, in `link` (sim::MakeServoLink
// checks). Beside a controller file with a link (best.json's episode.link)
// each replaces that field alone (sim::ChooseLink), so the defaults below
// are the file's where it has one (evolve's: its config's firmware section).
inline void AddLinkOptions(CLI::App* sub, sim::ServoLinkOptions& link) {
  sub->add_option("--update-rate", link.update_rate_hz,
                  "firmware in the loop: goals sent to the servos per second, (0, 1000] Hz "
                  "(default: the best.json's or config's, else a set point every step)");
  sub->add_option("--position-resolution", link.position_steps,
                  "firmware in the loop: goal positions over --position-range (1024 for the "
                  "paper's DX-117; default: the best.json's or config's, else continuous)");
  sub->add_option("--position-range", link.position_range_deg,
                  "the span of --position-resolution, degrees (default: the best.json's or "
                  "config's, else 300, the "
                  "DX-117's)");
  sub->add_option(
      "--latency", link.latency_ms,
      "firmware in the loop: delay from sampling a goal to its effect, ms (default: the "
      "best.json's or config's, else 0)");
}

// A subcommand registers its action here; main runs the one that was chosen.
using Action = std::function<int()>;

void AddSimulate(CLI::App& app, Action& action);
void AddRobot(CLI::App& app, Action& action);
void AddEvolve(CLI::App& app, Action& action);
void AddAnalyze(CLI::App& app, Action& action);
void AddView(CLI::App& app, Action& action);
void AddExperiment(CLI::App& app, Action& action);
void AddReport(CLI::App& app, Action& action);
void AddRobustness(CLI::App& app, Action& action);
void AddExport(CLI::App& app, Action& action);
void AddSteer(CLI::App& app, Action& action);

}  // namespace tetrabot::cli
