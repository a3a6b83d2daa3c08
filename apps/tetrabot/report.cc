// tetrabot report: report.md and a self-contained report.html of an
// experiment directory or of one evolve run (see tetrabot/report/report.h).
#include <cstdio>

#include "commands.h"
#include "tetrabot/report/report.h"

namespace tetrabot::cli {

void AddReport(CLI::App& app, Action& action) {
  auto dir = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand(
      "report", "write report.md and report.html of an experiment directory or an evolve run");
  sub->add_option("dir", *dir, "the --out of tetrabot experiment, or an evolve run directory")
      ->required();
  sub->callback([dir, &action] {
    action = [dir] {
      const report::Written w = report::WriteReport(*dir);
      std::printf("report of %s %s:\n", w.kind.c_str(), dir->c_str());
      for (const auto& f : w.files) std::printf("  %s\n", f.c_str());
      return kExitOk;
    };
  });
}

}  // namespace tetrabot::cli
