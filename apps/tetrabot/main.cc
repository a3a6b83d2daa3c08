// tetrabot: simulate, evolve and analyse resonance-driven locomotion.
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "tetrabot/io/error.h"

int main(int argc, char** argv) {
  CLI::App app{"tetrabot: resonance-based locomotion of a tetrahedral robot (Neubert et al.)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "tetrabot 0.1.0");
  tetrabot::cli::Action action;
  tetrabot::cli::AddSimulate(app, action);
  tetrabot::cli::AddRobot(app, action);
  tetrabot::cli::AddEvolve(app, action);
  tetrabot::cli::AddAnalyze(app, action);
  tetrabot::cli::AddView(app, action);
  tetrabot::cli::AddExperiment(app, action);
  tetrabot::cli::AddReport(app, action);
  tetrabot::cli::AddRobustness(app, action);
  tetrabot::cli::AddExport(app, action);
  tetrabot::cli::AddSteer(app, action);
  // a write past a file size limit (ulimit -f) fails with EFBIG and is
  // reported, instead of the signal ending the process mid-run
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "tetrabot: error: " << e.what() << " (see --help)\n";
    return tetrabot::cli::kExitBadInput;
  }
  try {
    return action ? action() : tetrabot::cli::kExitOk;
  } catch (const tetrabot::io::InputError& e) {
    std::cerr << "tetrabot: error: " << e.what() << "\n";
    return tetrabot::cli::kExitBadInput;
  } catch (const tetrabot::io::WriteError& e) {
    std::cerr << "tetrabot: error: " << e.what() << "\n";
    return tetrabot::cli::kExitWriteFailed;
  } catch (const std::filesystem::filesystem_error& e) {
    // a directory that could not be made or listed (read-only, deleted)
    std::cerr << "tetrabot: error: " << e.path1().string() << ": " << e.code().message() << "\n";
    return tetrabot::cli::kExitWriteFailed;
  } catch (const std::exception& e) {
    // a check this program lacks: one line, never an abort
    std::cerr << "tetrabot: internal error: " << e.what() << "\n";
    return tetrabot::cli::kExitInternalError;
  }
}
