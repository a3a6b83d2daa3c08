// Subcommands of the tetrabot CLI: each file adds one to the app. Bad input
// is thrown as io::InputError and becomes exit code 2 in main.cc; a file that
// cannot be written is io::WriteError, exit code 4.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace tetrabot::cli {

// Exit codes
inline constexpr int kExitOk = 0;
inline constexpr int kExitUnhealthy = 3;  // the simulation blew up (reported, not hidden)
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitWriteFailed = 4;  // a full disk, a read-only or deleted directory
inline constexpr int kExitInternalError = 70;  // a bug: an error no check caught (EX_SOFTWARE)

// What --mpi answers in a build without MPI (evolve, experiment).
inline constexpr const char* kNoMpiInThisBuild =
    "--mpi: this tetrabot was built without MPI (install libopenmpi-dev and configure with "
    "-DTETRABOT_MPI=ON)";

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

}  // namespace tetrabot::cli
