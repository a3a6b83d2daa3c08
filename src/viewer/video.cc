#include "tetrabot/viewer/video.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string_view>
#include <utility>

#include "tetrabot/formats/replay.h"
#include "tetrabot/io/error.h"
#include "tetrabot/viewer/viewer.h"

namespace tetrabot::viewer {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

// Watchdogs against a hung browser (never used to time frames): the page's
// load and the viewer's start, and any one DevTools answer.
constexpr int kLoadTimeoutMs = 120'000;
constexpr int kAnswerTimeoutMs = 60'000;
constexpr int kCloseTimeoutMs = 5'000;

// The flags of the browser tests (web/tools/browser.mjs), less what a pipe
// and an exact viewport need.
const std::vector<std::string> kChromiumFlags = {
    "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    // WebGL without a GPU: SwiftShader through ANGLE
    "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
    // a page chromium thinks is in the background gets no frames
    "--disable-background-timer-throttling", "--disable-renderer-backgrounding",
    "--disable-backgrounding-occluded-windows", "--hide-scrollbars", "--mute-audio",
    "--remote-debugging-pipe"};

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool IsExecutableFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && access(p.c_str(), X_OK) == 0;
}

// The first of `names` found as an executable in a directory of $PATH.
fs::path FindOnPath(const std::vector<std::string>& names) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return {};
  for (const std::string& name : names) {
    std::string_view rest(path);
    while (true) {
      const size_t colon = rest.find(':');
      const std::string dir(rest.substr(0, colon));
      const fs::path candidate = fs::path(dir.empty() ? "." : dir) / name;
      if (IsExecutableFile(candidate)) return candidate;
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  }
  return {};
}

std::string Errno(const std::string& what) { return what + ": " + std::strerror(errno); }

// The last `lines` non-empty lines of a (log) file, joined by " | ".
std::string Tail(const fs::path& file, size_t lines) {
  std::ifstream in(file);
  std::vector<std::string> all;
  for (std::string line; std::getline(in, line);) {
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
    if (!line.empty()) all.push_back(line);
  }
  std::string out;
  for (size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i) {
    out += (out.empty() ? "" : " | ") + all[i];
  }
  return out.empty() ? "(nothing on its stderr)" : out;
}

std::string DescribeStatus(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "was killed by signal " + std::to_string(WTERMSIG(status));
  return "stopped";
}

// A directory under the system's temporary directory, removed with all it holds.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "tetrabot-video-XXXXXX").string();
    if (mkdtemp(tmpl.data()) == nullptr)
      throw VideoError(Errno("cannot make a temporary directory"));
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// SIGPIPE ignored while alive (a write to a dead browser or encoder is then
// EPIPE, reported, not the end of the process), the previous action restored.
class IgnoreSigpipe {
 public:
  IgnoreSigpipe() {
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    sigaction(SIGPIPE, &ignore, &previous_);
  }
  ~IgnoreSigpipe() { sigaction(SIGPIPE, &previous_, nullptr); }
  IgnoreSigpipe(const IgnoreSigpipe&) = delete;
  IgnoreSigpipe& operator=(const IgnoreSigpipe&) = delete;

 private:
  struct sigaction previous_ {};
};

class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() { Close(); }
  Fd(Fd&& o) noexcept : fd_(std::exchange(o.fd_, -1)) {}
  Fd& operator=(Fd&& o) noexcept {
    if (this != &o) {
      Close();
      fd_ = std::exchange(o.fd_, -1);
    }
    return *this;
  }
  int get() const { return fd_; }
  void Close() {
    if (fd_ >= 0) close(fd_);
    fd_ = -1;
  }

 private:
  int fd_ = -1;
};

std::pair<Fd, Fd> Pipe() {
  int p[2];
  if (pipe2(p, O_CLOEXEC) != 0) throw VideoError(Errno("pipe"));
  return {Fd(p[0]), Fd(p[1])};
}

// A child process in its own process group, killed (the whole group) and
// reaped when this goes unless it was waited for.
class Child {
 public:
  // Starts `exe` with `args`; `fds` maps the child's descriptors (0, 1, 2,
  // 3, ...) to ours. An exec that fails is reported here (VideoError).
  Child(const std::string& what, const fs::path& exe, const std::vector<std::string>& args,
        const std::vector<std::pair<int, int>>& fds)
      : what_(what) {
    std::vector<std::string> argv_s{exe.string()};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    auto [err_read, err_write] = Pipe();  // the exec's errno, if it fails
    const pid_t pid = fork();
    if (pid < 0) throw VideoError(Errno("cannot start " + what + ": fork"));
    if (pid == 0) {
      // only async-signal-safe calls from here on
      setpgid(0, 0);
      signal(SIGPIPE, SIG_DFL);  // SIG_IGN would survive the exec
      // first out of the way of the targets, then onto them (dup2 clears FD_CLOEXEC)
      std::array<int, 8> moved{};
      for (size_t i = 0; i < fds.size() && i < moved.size(); ++i) {
        moved[i] = fcntl(fds[i].second, F_DUPFD_CLOEXEC, 16);
        if (moved[i] < 0) _exit(127);
      }
      for (size_t i = 0; i < fds.size() && i < moved.size(); ++i) {
        if (dup2(moved[i], fds[i].first) < 0) _exit(127);
      }
      execv(argv[0], argv.data());
      const int e = errno;
      [[maybe_unused]] const ssize_t n = write(err_write.get(), &e, sizeof e);
      _exit(127);
    }
    pid_ = pid;
    setpgid(pid, pid);  // also here, so that a kill of the group cannot race the child's
    err_write.Close();
    int e = 0;
    ssize_t n;
    do n = read(err_read.get(), &e, sizeof e);
    while (n < 0 && errno == EINTR);
    if (n == static_cast<ssize_t>(sizeof e)) {
      Wait();
      errno = e;
      throw VideoError(Errno("cannot start " + what + " (" + exe.string() + ")"));
    }
  }
  ~Child() {
    if (pid_ > 0) {
      kill(-pid_, SIGKILL);  // its group: chromium's zygote and renderers too
      kill(pid_, SIGKILL);
      Wait();
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  const std::string& what() const { return what_; }

  // The exit status (waitpid's), waiting for it; once. With `interrupted`:
  // asked every 20 ms while the child runs (polled, so that a signal that
  // comes just before a blocking wait is not lost), and when it answers
  // true throws VideoInterrupted instead, the child still running (the
  // destructor kills it).
  int Wait(const std::function<bool()>& interrupted = {}) {
    int status = 0;
    while (pid_ > 0) {
      if (!interrupted) {
        if (waitpid(pid_, &status, 0) >= 0 || errno != EINTR) break;
        continue;
      }
      if (interrupted()) throw VideoInterrupted();
      const pid_t r = waitpid(pid_, &status, WNOHANG);
      if (r == pid_ || (r < 0 && errno != EINTR)) break;
      if (r == 0) {
        const timespec pause{0, 20'000'000};
        nanosleep(&pause, nullptr);  // an EINTR ends it early: asked again at once
      }
    }
    pid_ = -1;
    return status;
  }

  // The status if it has exited, without waiting.
  std::optional<int> Exited() {
    if (pid_ <= 0) return std::nullopt;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return status;
    }
    return std::nullopt;
  }

  // Waits up to `ms` for it to exit, then kills its group; either way
  // nothing of its group outlives it (a renderer that has not exited yet).
  void WaitOrKill(int ms) {
    const pid_t group = pid_;
    for (int waited = 0; pid_ > 0 && waited < ms; waited += 20) {
      if (Exited()) break;
      usleep(20'000);
    }
    if (group > 0) kill(-group, SIGKILL);
    if (pid_ > 0) Wait();
  }

 private:
  std::string what_;
  pid_t pid_ = -1;
};

// base64 digit values, -1 for anything else
constexpr std::array<signed char, 256> kBase64 = [] {
  std::array<signed char, 256> t{};
  t.fill(-1);
  for (int i = 0; i < 26; ++i) {
    t['A' + i] = static_cast<signed char>(i);
    t['a' + i] = static_cast<signed char>(26 + i);
  }
  for (int i = 0; i < 10; ++i) t['0' + i] = static_cast<signed char>(52 + i);
  t['+'] = 62;
  t['/'] = 63;
  return t;
}();

std::string DecodeBase64(std::string_view in) {
  std::string out;
  out.reserve(in.size() / 4 * 3);
  unsigned bits = 0;
  int count = 0;
  for (const char c : in) {
    const int v = kBase64[static_cast<unsigned char>(c)];
    if (v < 0) continue;  // '=' padding (and whitespace)
    bits = (bits << 6) | static_cast<unsigned>(v);
    count += 6;
    if (count >= 8) {
      count -= 8;
      out.push_back(static_cast<char>((bits >> count) & 0xff));
    }
  }
  return out;
}

// A browser on a DevTools pipe: one command at a time, its answer waited for.
class DevTools {
 public:
  DevTools(Child& chromium, const fs::path& log, Fd to, Fd from, std::function<bool()> interrupted)
      : chromium_(chromium),
        log_(log),
        to_(std::move(to)),
        from_(std::move(from)),
        interrupted_(std::move(interrupted)) {}

  // Sends `method` and returns its result; throws VideoError for an error
  // answer, a browser that exits or a renderer that crashes.
  Json Send(const std::string& method, Json params = Json::object(),
            int timeout_ms = kAnswerTimeoutMs) {
    Json message = {{"id", ++last_id_}, {"method", method}, {"params", std::move(params)}};
    if (!session_.empty()) message["sessionId"] = session_;
    std::string text = message.dump();
    text.push_back('\0');
    for (size_t at = 0; at < text.size();) {
      const ssize_t n = write(to_.get(), text.data() + at, text.size() - at);
      if (n < 0 && errno == EINTR) {
        if (interrupted_ && interrupted_()) throw VideoInterrupted();
        continue;
      }
      if (n < 0) Died("its pipe closed (" + std::string(std::strerror(errno)) + ")");
      at += static_cast<size_t>(n);
    }
    while (true) {
      Json answer = Next(timeout_ms, method);
      if (answer.contains("method")) {
        const std::string event = answer["method"].get<std::string>();
        if (event == "Inspector.targetCrashed") Died("its page crashed");
        if (event == "Page.loadEventFired") loaded_ = true;
        continue;
      }
      if (answer.value("id", -1) != last_id_) continue;
      if (answer.contains("error")) {
        throw VideoError("chromium refused " + method + ": " +
                         answer["error"].value("message", answer["error"].dump()));
      }
      return answer.contains("result") ? std::move(answer["result"]) : Json::object();
    }
  }

  // Waits for the page's load event (after Page.enable and Page.navigate).
  void WaitForLoad() {
    while (!loaded_) {
      const Json event = Next(kLoadTimeoutMs, "the page's load");
      const std::string method = event.value("method", "");
      if (method == "Inspector.targetCrashed") Died("its page crashed");
      if (method == "Page.loadEventFired") loaded_ = true;
    }
  }

  // The value of a JavaScript expression (awaited if a promise); throws
  // VideoError if it throws.
  Json Evaluate(const std::string& expression, int timeout_ms = kAnswerTimeoutMs) {
    Json r = Send("Runtime.evaluate",
                  {{"expression", expression}, {"returnByValue", true}, {"awaitPromise", true}},
                  timeout_ms);
    if (r.contains("exceptionDetails")) {
      const Json& d = r["exceptionDetails"];
      std::string text = d.value("text", "an exception");
      if (d.contains("exception")) text += " " + d["exception"].value("description", "");
      throw VideoError("the page failed: " + expression.substr(0, 60) + ": " + text);
    }
    return r.contains("result") && r["result"].contains("value") ? r["result"]["value"] : Json();
  }

  void SetSession(std::string s) { session_ = std::move(s); }

  // Forgets load events seen so far (before a Page.navigate).
  void ExpectLoad() { loaded_ = false; }

  // A screenshot (Page.captureScreenshot with `params`), decoded.
  std::string Screenshot(Json params) {
    big_data_.clear();
    const Json r = Send("Page.captureScreenshot", std::move(params));
    return DecodeBase64(r.contains("data")
                            ? std::string_view(r["data"].get_ref<const std::string&>())
                            : std::string_view(big_data_));
  }

  // Asks the browser to close (no answer is waited for).
  void Close() {
    session_.clear();
    const std::string text =
        Json{{"id", ++last_id_}, {"method", "Browser.close"}, {"params", Json::object()}}.dump() +
        '\0';
    [[maybe_unused]] const ssize_t n = write(to_.get(), text.data(), text.size());
    to_.Close();
  }

 private:
  [[noreturn]] void Died(const std::string& why) {
    chromium_.WaitOrKill(1000);
    throw VideoError("chromium failed: " + why + "; its stderr: " + Tail(log_, 3));
  }

  // The next message from the browser.
  Json Next(int timeout_ms, const std::string& waiting_for) {
    while (true) {
      const size_t end = buffer_.find('\0', scanned_);
      if (end != std::string::npos) {
        std::string_view text = std::string_view(buffer_).substr(0, end);
        // a screenshot's megabytes of base64 are taken out as they are, not
        // parsed as a JSON string (it has no escapes); the rest is parsed
        std::string rest;
        const size_t data = text.size() > (1u << 16) ? text.find("\"data\":\"") : std::string::npos;
        if (data != std::string::npos) {
          const size_t from = data + 8;
          const size_t to = text.find('"', from);
          if (to != std::string_view::npos) {
            big_data_.assign(text.substr(from, to - from));
            std::string_view before = text.substr(0, data);
            std::string_view after = text.substr(to + 1);
            if (!after.empty() && after.front() == ',') {
              after.remove_prefix(1);
            } else if (!before.empty() && before.back() == ',') {
              before.remove_suffix(1);
            }
            rest.assign(before).append(after);
            text = rest;
          }
        }
        Json j = Json::parse(text, nullptr, false);
        buffer_.erase(0, end + 1);
        scanned_ = 0;
        if (j.is_discarded()) Died("it sent a message that is not JSON");
        return j;
      }
      scanned_ = buffer_.size();
      pollfd p{from_.get(), POLLIN, 0};
      const int ready = poll(&p, 1, timeout_ms);
      if (ready < 0 && errno == EINTR) {
        if (interrupted_ && interrupted_()) throw VideoInterrupted();
        continue;
      }
      if (ready == 0) {
        Died("no answer in " + std::to_string(timeout_ms / 1000) + " s while waiting for " +
             waiting_for);
      }
      const size_t had = buffer_.size();
      buffer_.resize(had + (1u << 20));
      const ssize_t n = read(from_.get(), buffer_.data() + had, 1u << 20);
      buffer_.resize(had + static_cast<size_t>(std::max<ssize_t>(n, 0)));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        Died("it ended while waiting for " + waiting_for);
      }
    }
  }

  Child& chromium_;
  fs::path log_;
  Fd to_, from_;
  std::string buffer_;
  size_t scanned_ = 0;
  int last_id_ = 0;
  std::string session_;
  bool loaded_ = false;
  std::string big_data_;  // the "data" of the last large message
  std::function<bool()> interrupted_;
};

// The size of a PNG from its header (0 x 0 if it is not one).
std::pair<int, int> PngSize(std::string_view png) {
  if (png.size() < 24 || png.substr(1, 3) != "PNG") return {0, 0};
  auto be32 = [&](size_t at) {
    return static_cast<int>((static_cast<unsigned char>(png[at]) << 24) |
                            (static_cast<unsigned char>(png[at + 1]) << 16) |
                            (static_cast<unsigned char>(png[at + 2]) << 8) |
                            static_cast<unsigned char>(png[at + 3]));
  };
  return {be32(16), be32(20)};
}

std::string Number(double x) {
  char s[40];
  std::snprintf(s, sizeof s, "%.17g", x);
  return s;
}

// The file:// URL of an absolute path, every byte but the unreserved ones
// (RFC 3986: letters, digits, - . _ ~) and '/' percent-encoded: a '#', '?',
// '%' or space in $TMPDIR is then part of the path, not a fragment or query.
std::string FileUrl(const fs::path& absolute) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string url = "file://";
  for (const char ch : absolute.string()) {
    const auto c = static_cast<unsigned char>(ch);
    const bool unreserved = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') ||
                            (c >= '0' && c <= '9') || c == '-' || c == '.' || c == '_' ||
                            c == '~' || c == '/';
    if (unreserved) {
      url += ch;
    } else {
      url += '%';
      url += kHex[c >> 4];
      url += kHex[c & 0xf];
    }
  }
  return url;
}

std::vector<std::string> FfmpegArgs(VideoFormat format, int fps, const fs::path& out) {
  std::vector<std::string> a = {
      "-hide_banner",      "-loglevel", "error", "-f", "image2pipe", "-framerate",
      std::to_string(fps), "-c:v",      "png",   "-i", "-"};
  if (format == VideoFormat::kMp4) {
    a.insert(a.end(),
             {"-c:v", "libx264", "-preset", "veryfast", "-crf", "20", "-pix_fmt", "yuv420p", "-r",
              std::to_string(fps), "-movflags", "+faststart", "-f", "mp4"});
  } else {
    // one palette for the whole video (from every frame), dithered
    a.insert(a.end(), {"-filter_complex",
                       "[0:v]split[a][b];[a]palettegen=stats_mode=full[p];[b][p]paletteuse="
                       "dither=bayer:bayer_scale=4",
                       "-loop", "0", "-f", "gif"});
  }
  a.insert(a.end(), {"-y", out.string()});
  return a;
}

}  // namespace

VideoFormat VideoFormatOf(const fs::path& out) {
  const std::string ext = Lower(out.extension().string());
  if (ext == ".mp4") return VideoFormat::kMp4;
  if (ext == ".gif") return VideoFormat::kGif;
  throw io::InputError("--video " + out.string() +
                       ": the video's name must end in .mp4 or .gif (the format)");
}

void CheckVideoOptions(const VideoOptions& o) {
  VideoFormatOf(o.out);
  if (o.fps < 1 || o.fps > 120) {
    throw io::InputError("--fps: " + std::to_string(o.fps) + " is outside [1, 120]");
  }
  const std::string size = std::to_string(o.width) + "x" + std::to_string(o.height);
  if (o.width < 64 || o.width > 3840 || o.height < 64 || o.height > 2160) {
    throw io::InputError("--size " + size +
                         ": the width must be in [64, 3840] and the height in "
                         "[64, 2160]");
  }
  if (o.width % 2 != 0 || o.height % 2 != 0) {
    throw io::InputError("--size " + size + ": the width and the height must be even (H.264)");
  }
  const fs::path dir = o.out.has_parent_path() ? o.out.parent_path() : fs::path(".");
  if (!fs::is_directory(dir)) {
    throw io::InputError(o.out.string() + ": cannot write: directory " + dir.string() +
                         " does not exist");
  }
  std::error_code ec;
  if (fs::is_directory(o.out, ec)) {
    throw io::InputError(o.out.string() + ": cannot write: it is a directory");
  }
  if (!o.chromium.empty() && !IsExecutableFile(o.chromium)) {
    throw io::InputError("--chromium " + o.chromium.string() + ": no such executable file");
  }
  if (!o.ffmpeg.empty() && !IsExecutableFile(o.ffmpeg)) {
    throw io::InputError("--ffmpeg " + o.ffmpeg.string() + ": no such executable file");
  }
}

int VideoFrameCount(double duration_s, int fps) {
  return static_cast<int>(std::floor(std::max(0.0, duration_s) * fps + 1e-9 * fps)) + 1;
}

VideoResult RenderVideo(const std::vector<std::string>& replay_json_texts, const std::string& title,
                        const VideoOptions& o) {
  // ---- every check before anything starts
  CheckVideoOptions(o);
  if (replay_json_texts.empty()) throw io::InputError("RenderVideo: no replays");
  VideoResult result;
  for (size_t i = 0; i < replay_json_texts.size(); ++i) {
    const formats::Replay r =
        formats::ParseReplay(replay_json_texts[i], "replay " + std::to_string(i + 1));
    if (!r.frames.empty()) result.duration_s = std::max(result.duration_s, r.frames.back().t);
  }
  const fs::path chromium =
      o.chromium.empty() ? FindOnPath({"chromium", "chromium-browser"}) : o.chromium;
  if (chromium.empty()) {
    throw VideoError(
        "the video needs chromium, and there is none on PATH: install Debian's "
        "package chromium (scripts/setup does)");
  }
  const fs::path ffmpeg = o.ffmpeg.empty() ? FindOnPath({"ffmpeg"}) : o.ffmpeg;
  if (ffmpeg.empty()) {
    throw VideoError(
        "the video needs ffmpeg, and there is none on PATH: install Debian's "
        "package ffmpeg (scripts/setup does)");
  }
  const VideoFormat format = VideoFormatOf(o.out);
  result.frames = VideoFrameCount(result.duration_s, o.fps);

  const IgnoreSigpipe no_sigpipe;
  const TempDir tmp;
  {
    std::ofstream page(tmp.path() / "page.html", std::ios::binary);
    page << PageHtml(replay_json_texts, title);
    if (!page.flush()) throw VideoError("cannot write the page into " + tmp.path().string());
  }
  // the encoder writes NAME.tmp.PID beside the video, renamed when whole
  const fs::path partial = o.out.string() + ".tmp." + std::to_string(getpid());
  struct RemovePartial {
    const fs::path& p;
    bool keep = false;
    ~RemovePartial() {
      std::error_code ec;
      if (!keep) fs::remove(p, ec);
    }
  } remove_partial{partial};

  const Fd null(open("/dev/null", O_RDWR | O_CLOEXEC));
  const fs::path ffmpeg_log = tmp.path() / "ffmpeg.log";
  const fs::path chromium_log = tmp.path() / "chromium.log";
  const Fd ffmpeg_err(open(ffmpeg_log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600));
  const Fd chromium_err(open(chromium_log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600));
  if (null.get() < 0 || ffmpeg_err.get() < 0 || chromium_err.get() < 0) {
    throw VideoError(Errno("cannot open the logs in " + tmp.path().string()));
  }

  auto [frames_in, frames_out] = Pipe();
  Child encoder("ffmpeg", ffmpeg, FfmpegArgs(format, o.fps, partial),
                {{0, frames_in.get()}, {1, null.get()}, {2, ffmpeg_err.get()}});
  frames_in.Close();
  const auto encoder_failed = [&](const std::string& what) {
    frames_out.Close();
    const int status = encoder.Wait();
    return VideoError("ffmpeg " + what + " (it " + DescribeStatus(status) +
                      "): " + Tail(ffmpeg_log, 4));
  };

  auto [commands_in, commands_out] = Pipe();  // its fd 3
  auto [answers_in, answers_out] = Pipe();    // its fd 4
  std::vector<std::string> flags = kChromiumFlags;
  flags.push_back("--user-data-dir=" + (tmp.path() / "profile").string());
  // (the viewport is set exactly below; a window under about 320x180 never
  // delivered a screenshot, so the window is at least 640x480)
  flags.push_back("--window-size=" + std::to_string(std::max(o.width, 640)) + "," +
                  std::to_string(std::max(o.height, 480)));
  flags.push_back("about:blank");
  Child browser("chromium", chromium, flags,
                {{0, null.get()},
                 {1, null.get()},
                 {2, chromium_err.get()},
                 {3, commands_in.get()},
                 {4, answers_out.get()}});
  commands_in.Close();
  answers_out.Close();
  DevTools dt(browser, chromium_log, std::move(commands_out), std::move(answers_in), o.interrupted);

  // ---- the page, in video mode, at exactly the video's size
  std::string target;
  // (held: a range-for over a member of the temporary answer would outlive it)
  const Json targets = dt.Send("Target.getTargets", Json::object(), kLoadTimeoutMs);
  for (const Json& t : targets.value("targetInfos", Json::array())) {
    if (t.value("type", "") == "page") {
      target = t.value("targetId", "");
      break;
    }
  }
  if (target.empty()) {
    target = dt.Send("Target.createTarget", {{"url", "about:blank"}})["targetId"];
  }
  dt.SetSession(
      dt.Send("Target.attachToTarget", {{"targetId", target}, {"flatten", true}})["sessionId"]);
  dt.Send("Emulation.setDeviceMetricsOverride",
          {{"width", o.width}, {"height", o.height}, {"deviceScaleFactor", 1}, {"mobile", false}});
  dt.Send("Page.enable");
  const std::string url = FileUrl(fs::absolute(tmp.path() / "page.html")) + "?video";
  dt.ExpectLoad();
  const Json nav = dt.Send("Page.navigate", {{"url", url}}, kLoadTimeoutMs);
  if (nav.contains("errorText")) {
    throw VideoError("chromium could not open the page: " + nav["errorText"].get<std::string>());
  }
  dt.WaitForLoad();
  const Json state = dt.Evaluate(
      "new Promise((done) => { const f = () => { const v = window.tetrabotViewer;"
      " if (v && (v.ready || v.error)) done({ready: !!v.ready, error: v.error || null,"
      " video: !!v.video}); else setTimeout(f, 10); }; f(); })",
      kLoadTimeoutMs);
  if (!state.value("ready", false)) {
    const Json& e = state["error"];
    throw VideoError("the viewer could not start: " +
                     (e.is_string() ? e.get<std::string>() : std::string("no reason")));
  }
  if (!state.value("video", false)) throw VideoError("the page did not start in video mode");

  // ---- frame k at t = k / fps, captured and handed to the encoder
  const auto stop_if_interrupted = [&] {
    if (o.interrupted && o.interrupted()) throw VideoInterrupted();
  };
  for (int k = 0; k < result.frames; ++k) {
    stop_if_interrupted();
    dt.Evaluate("window.tetrabotViewer.seekTime(" + Number(static_cast<double>(k) / o.fps) + ")");
    const std::string png = dt.Screenshot({{"format", "png"},
                                           {"optimizeForSpeed", true},
                                           {"fromSurface", true},
                                           {"captureBeyondViewport", false}});
    const auto [w, h] = PngSize(png);
    if (w != o.width || h != o.height) {
      throw VideoError("chromium captured frame " + std::to_string(k) + " at " + std::to_string(w) +
                       "x" + std::to_string(h) + ", not " + std::to_string(o.width) + "x" +
                       std::to_string(o.height));
    }
    for (size_t at = 0; at < png.size();) {
      const ssize_t n = write(frames_out.get(), png.data() + at, png.size() - at);
      if (n < 0 && errno == EINTR) {
        stop_if_interrupted();
        continue;
      }
      if (n < 0) throw encoder_failed("stopped reading frames");
      at += static_cast<size_t>(n);
    }
    if (o.progress) o.progress(k + 1, result.frames);
  }
  dt.Close();

  // ---- the encoder finishes (a GIF's palette pass takes a while: a signal
  // ends the wait); the file is synced and renamed into place unless a
  // signal came before the rename
  frames_out.Close();
  const int status = encoder.Wait(o.interrupted);
  stop_if_interrupted();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw VideoError("ffmpeg failed (it " + DescribeStatus(status) + "): " + Tail(ffmpeg_log, 4));
  }
  browser.WaitOrKill(kCloseTimeoutMs);
  {
    const Fd f(open(partial.c_str(), O_RDONLY | O_CLOEXEC));
    if (f.get() < 0 || fsync(f.get()) != 0) {
      throw io::WriteError(Errno(o.out.string() + ": cannot write"));
    }
  }
  stop_if_interrupted();
  if (std::rename(partial.c_str(), o.out.c_str()) != 0) {
    throw io::WriteError(Errno(o.out.string() + ": cannot write"));
  }
  remove_partial.keep = true;
  return result;
}

}  // namespace tetrabot::viewer
