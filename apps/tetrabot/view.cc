// tetrabot view: one self-contained HTML page showing replays in 3D, or a
// video of them (the same page rendered by headless Chromium, frame by frame).
#include <signal.h>

#include <array>
#include <atomic>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include "commands.h"
#include "tetrabot/formats/replay.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
#include "tetrabot/viewer/video.h"
#include "tetrabot/viewer/viewer.h"

namespace tetrabot::cli {
namespace {

std::atomic<bool> g_video_interrupt{false};

// Ctrl-C or SIGTERM while a video renders: it stops at the next frame, or
// in the wait for the encoder, and cleans up (browser, encoder, temporary
// files). Later signals change nothing: ending the process then would leave
// the encoder's partial file and the browser's profile behind (SIGKILL still
// ends it).
extern "C" void OnVideoSignal(int) { g_video_interrupt.store(true); }

// OnVideoSignal for SIGINT and SIGTERM while alive, the previous actions
// restored after. Without SA_RESTART (std::signal sets it on glibc), so that
// a signal ends a blocking wait (the encoder's last pass, a write to it) with
// EINTR and the render notices at once.
class VideoSignals {
 public:
  VideoSignals() {
    struct sigaction on {};
    on.sa_handler = OnVideoSignal;
    sigemptyset(&on.sa_mask);
    on.sa_flags = 0;
    for (size_t i = 0; i < kSignals.size(); ++i) sigaction(kSignals[i], &on, &previous_[i]);
  }
  ~VideoSignals() {
    for (size_t i = 0; i < kSignals.size(); ++i) sigaction(kSignals[i], &previous_[i], nullptr);
  }
  VideoSignals(const VideoSignals&) = delete;
  VideoSignals& operator=(const VideoSignals&) = delete;

 private:
  static constexpr std::array<int, 2> kSignals{SIGINT, SIGTERM};
  std::array<struct sigaction, 2> previous_{};
};

// Whether two names, existing or not, name one file.
bool SameFile(const std::filesystem::path& a, const std::filesystem::path& b) {
  namespace fs = std::filesystem;
  return fs::weakly_canonical(fs::absolute(a)) == fs::weakly_canonical(fs::absolute(b));
}

struct ViewOptions {
  std::vector<std::string> replays;
  std::string out;
  std::string title;  // the page's title; from the replays when empty
  bool compare = false;
  std::string video;              // .mp4 or .gif; none when empty
  int fps = 30;                   // of the video
  std::string size = "1280x720";  // of the video, WIDTHxHEIGHT
  std::string chromium;           // the browser; found on PATH when empty
  std::string ffmpeg;             // the encoder; found on PATH when empty
};

// "WIDTHxHEIGHT" as numbers (the ranges are the library's to check).
std::pair<int, int> ParseSize(const std::string& size) {
  static const std::regex form("([0-9]{1,5})x([0-9]{1,5})");
  std::smatch m;
  if (!std::regex_match(size, m, form)) {
    throw io::InputError("--size " + size + ": must be WIDTHxHEIGHT in pixels, such as 1280x720");
  }
  return {std::stoi(m[1].str()), std::stoi(m[2].str())};
}

int Run(const ViewOptions& o) {
  // ---- check every input before writing anything
  if (o.replays.size() > 1 && !o.compare) {
    throw io::InputError("view: " + std::to_string(o.replays.size()) +
                         " replays given: add --compare to show them side by side");
  }
  if (o.compare && o.replays.size() < 2) {
    throw io::InputError("view: --compare needs at least two replays");
  }
  if (o.out.empty() && o.video.empty()) {
    throw io::InputError("view: give --out PAGE.html, --video VIDEO.mp4|.gif or both");
  }
  if (!o.out.empty()) {
    const std::filesystem::path out(o.out);
    const auto dir = out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
    if (!std::filesystem::is_directory(dir)) {
      throw io::InputError(o.out + ": cannot write: directory " + dir.string() + " does not exist");
    }
    if (std::filesystem::is_directory(out)) {
      throw io::InputError("--out " + o.out + ": is a directory, give the page's file name");
    }
    if (!o.video.empty() && SameFile(out, o.video)) {
      throw io::InputError("--out " + o.out + ": the same file as --video, give each its own");
    }
  }
  viewer::VideoOptions video;
  if (!o.video.empty()) {
    video.out = o.video;
    video.fps = o.fps;
    std::tie(video.width, video.height) = ParseSize(o.size);
    video.chromium = o.chromium;
    video.ffmpeg = o.ffmpeg;
    viewer::CheckVideoOptions(video);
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
  title = "Tetrabot: " + title;
  // the video first, the page only once it is whole: a video that fails or
  // is interrupted leaves neither (the handlers stay on through the page, so
  // a signal after the video's rename skips the page and exits 130, and one
  // during the page's atomic write lets it finish)
  std::optional<VideoSignals> signals;
  if (!o.video.empty()) {
    // a line at every tenth of the frames
    video.progress = [](int done, int total) {
      if (done == total || done % std::max(1, total / 10) == 0) {
        std::cout << "video: " << done << "/" << total << " frames\n" << std::flush;
      }
    };
    video.interrupted = [] { return g_video_interrupt.load(); };
    signals.emplace();
    try {
      const viewer::VideoResult r = viewer::RenderVideo(texts, title, video);
      std::cout << "wrote " << o.video << " (" << r.frames << " frames at " << o.fps
                << " frames/s, " << video.width << "x" << video.height << ")\n";
    } catch (const viewer::VideoInterrupted& e) {
      std::cerr << "tetrabot: " << e.what() << "\n";
      return kExitInterrupted;
    } catch (const viewer::VideoError& e) {
      std::cerr << "tetrabot: error: " << e.what() << "\n";
      return kExitUnavailable;
    }
  }
  if (!o.out.empty()) {
    if (signals && g_video_interrupt.load()) {
      std::cerr << "tetrabot: interrupted after the video was written: " << o.out
                << " not written\n";
      return kExitInterrupted;
    }
    io::WriteFileAtomically(o.out, viewer::PageHtml(texts, title));
    std::cout << "wrote " << o.out << " (open it in a browser; it needs no network)\n";
  }
  return kExitOk;
}

}  // namespace

void AddView(CLI::App& app, Action& action) {
  auto opts = std::make_shared<ViewOptions>();
  CLI::App* sub = app.add_subcommand(
      "view",
      "write a self-contained HTML page or a video (MP4, GIF) showing replays (simulate "
      "--replay) in 3D");
  sub->add_option("replays", opts->replays, "replay files (JSON, from simulate --replay)")
      ->required();
  sub->add_option("-o,--out", opts->out, "the HTML file to write");
  sub->add_option("--title", opts->title, "the page's title (default: the replays' titles)");
  sub->add_flag("--compare", opts->compare, "show several replays side by side on one ground");
  CLI::Option* video = sub->add_option(
      "--video", opts->video,
      "a video to write (.mp4: H.264, .gif), rendered by headless Chromium at the replay's own "
      "times and encoded by ffmpeg");
  sub->add_option("--fps", opts->fps, "the video's frames per second of replay time, 1 to 120")
      ->capture_default_str()
      ->needs(video);
  sub->add_option("--size", opts->size,
                  "the video's WIDTHxHEIGHT in pixels, even, 64 to 3840 x 64 to 2160")
      ->capture_default_str()
      ->needs(video);
  sub->add_option("--chromium", opts->chromium,
                  "the browser that renders the video (default: chromium on PATH)")
      ->needs(video);
  sub->add_option("--ffmpeg", opts->ffmpeg, "the encoder of the video (default: ffmpeg on PATH)")
      ->needs(video);
  sub->callback([opts, &action] { action = [opts] { return Run(*opts); }; });
}

}  // namespace tetrabot::cli
