// tetrabot view: one self-contained HTML page showing replays in 3D.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "tetrabot/formats/replay.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
#include "tetrabot/viewer/viewer.h"

namespace tetrabot::cli {
namespace {

struct ViewOptions {
  std::vector<std::string> replays;
  std::string out;
  std::string title;  // the page's title; from the replays when empty
  bool compare = false;
};

int Run(const ViewOptions& o) {
  // ---- check every input before writing anything
  if (o.replays.size() > 1 && !o.compare) {
    throw io::InputError("view: " + std::to_string(o.replays.size()) +
                         " replays given: add --compare to show them side by side");
  }
  if (o.compare && o.replays.size() < 2) {
    throw io::InputError("view: --compare needs at least two replays");
  }
  const std::filesystem::path out(o.out);
  const auto dir = out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(dir)) {
    throw io::InputError(o.out + ": cannot write: directory " + dir.string() + " does not exist");
  }
  std::vector<std::string> texts;
  std::string title = o.title;
  for (const std::string& file : o.replays) {
    texts.push_back(io::ReadTextFile(file));
    const formats::Replay r = formats::ParseReplay(texts.back(), file);  // throws on bad input
    if (o.title.empty()) {
      title += (title.empty() ? "" : " vs ") + (r.title.empty() ? file : r.title);
    }
  }
  io::WriteFileAtomically(o.out, viewer::PageHtml(texts, "Tetrabot: " + title));
  std::cout << "wrote " << o.out << " (open it in a browser; it needs no network)\n";
  return kExitOk;
}

}  // namespace

void AddView(CLI::App& app, Action& action) {
  auto opts = std::make_shared<ViewOptions>();
  CLI::App* sub = app.add_subcommand(
      "view", "write a self-contained HTML page showing replays (simulate --replay) in 3D");
  sub->add_option("replays", opts->replays, "replay files (JSON, from simulate --replay)")
      ->required();
  sub->add_option("-o,--out", opts->out, "the HTML file to write")->required();
  sub->add_option("--title", opts->title, "the page's title (default: the replays' titles)");
  sub->add_flag("--compare", opts->compare, "show several replays side by side on one ground");
  sub->callback([opts, &action] { action = [opts] { return Run(*opts); }; });
}

}  // namespace tetrabot::cli
