// Shared by the `tetrabot analyze` subcommands (one file each): the common
// options and the --out directory, written atomically, nothing outside it.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>

#include "commands.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
#include "tetrabot/sim/engine.h"

namespace tetrabot::cli {

struct Common {
  std::string robot = "default";
  std::string engine = sim::ToString(sim::EngineKind::kOde);
  bool json = false;
  std::string out;
};

inline void AddCommon(CLI::App* sub, Common& c) {
  sub->add_option("--robot", c.robot, "robot spec file or built-in name")->capture_default_str();
  sub->add_option(
         "--engine", c.engine,
         std::string("physics engine: ") + sim::kEngineNames.List() + " (ode: the paper's)")
      ->capture_default_str();
  sub->add_flag("--json", c.json, "print the result as JSON");
  sub->add_option("--out", c.out, "write the figure (SVG) and data (CSV) into this directory");
}

// the output directory, created if needed; every file in it written atomically
inline void WriteOut(const std::string& dir, const std::string& name, const std::string& text) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw io::InputError(dir + ": --out: cannot create: " + ec.message());
  io::WriteFileAtomically(std::filesystem::path(dir) / name, text);
}

// the engine --engine names (io::InputError for one unknown or not built)
inline sim::EngineKind EngineOf(const Common& c) { return sim::ParseEngine(c.engine, "--engine"); }

inline void CheckOut(const std::string& dir) {
  std::error_code ec;
  if (!dir.empty() && std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec)) {
    throw io::InputError(dir + ": --out: exists and is not a directory");
  }
}

// Subcommands of `analyze` in their own files.
void AddAnalyzeRolling(CLI::App* analyze, Action& action);
void AddAnalyzeResonance(CLI::App* analyze, Action& action);
void AddAnalyzePower(CLI::App* analyze, Action& action);
void AddAnalyzeEngines(CLI::App* analyze, Action& action);
void AddAnalyzeFirmware(CLI::App* analyze, Action& action);

}  // namespace tetrabot::cli
