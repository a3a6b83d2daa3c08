#include "tetrabot/report/report.h"

#include <filesystem>

#include "report_parts.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"

namespace tetrabot::report {

namespace fs = std::filesystem;

Written WriteReport(const std::string& dir) {
  if (!fs::is_directory(dir)) throw io::InputError(dir + ": not a directory");
  Written w;
  Document doc("");
  if (IsRunDirectory(dir)) {
    w.kind = "evolve run";
    doc = RunReport(dir);
  } else {
    const Results results = LoadResults(dir);
    if (results.empty()) {
      throw io::InputError(dir +
                           ": neither an evolve run (config.yaml, robot.yaml, history.csv, "
                           "best.json) nor experiments (*/result.json of tetrabot experiment)");
    }
    w.kind = "experiments";
    doc = ExperimentReport(dir, results);
  }
  // figures first, then the pages that show them
  for (const Document::File& f : doc.files()) {
    const fs::path p = fs::path(dir) / f.name;
    fs::create_directories(p.parent_path());
    io::WriteFileAtomically(p.string(), f.text);
    w.files.push_back(p.string());
  }
  io::WriteFileAtomically(dir + "/report.md", doc.Markdown());
  w.files.push_back(dir + "/report.md");
  io::WriteFileAtomically(dir + "/report.html", doc.Html());
  w.files.push_back(dir + "/report.html");
  return w;
}

}  // namespace tetrabot::report
