// Videos of replays: the viewer's page (viewer::PageHtml, in video mode)
// rendered offscreen by headless Chromium, frame by frame at the replay's own
// times (frame k shows t = k / fps, never the wall clock), and encoded by
// ffmpeg into an MP4 (H.264) or an animated GIF.
//
// Chromium is driven over the DevTools protocol on a pipe
// (--remote-debugging-pipe: commands on its fd 3, answers on its fd 4), with
// WebGL through SwiftShader, so no GPU, display or network is needed. Part of
// tetrabot_viewer; prints nothing (progress through a callback).
#pragma once

#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace tetrabot::viewer {

enum class VideoFormat { kMp4, kGif };

struct VideoOptions {
  std::filesystem::path out;  // .mp4 or .gif (the format follows the extension)
  int fps = 30;               // frames per second of replay time, [1, 120]
  int width = 1280;           // px, even, [64, 3840]
  int height = 720;           // px, even, [64, 2160]
  // the browser; empty: chromium or chromium-browser found on PATH
  std::filesystem::path chromium;
  // the encoder; empty: ffmpeg found on PATH
  std::filesystem::path ffmpeg;
  // called after each frame is captured: (frames done, frames in all)
  std::function<void(int, int)> progress;
  // asked before each frame, after a signal ends a wait for the browser or
  // the encoder (EINTR: a handler installed without SA_RESTART) and before
  // the rename: true stops the video (VideoInterrupted; nothing written), as
  // a signal handler asks
  std::function<bool()> interrupted;
};

// A program the video needs (chromium, ffmpeg) is not installed, or it failed:
// Chromium died or refused a command, the page could not start the viewer,
// ffmpeg exited with an error (what() holds the tail of its stderr). Bad
// input is io::InputError, never this.
class VideoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// options.interrupted answered true: the video was abandoned, cleaned up.
class VideoInterrupted : public VideoError {
 public:
  VideoInterrupted() : VideoError("interrupted: no video written") {}
};

// The format that `out`'s extension names (case-insensitive .mp4 or .gif);
// throws io::InputError for any other.
VideoFormat VideoFormatOf(const std::filesystem::path& out);

// Checks the options without starting anything: the extension, fps and size
// ranges, the output's directory exists, an explicit chromium or ffmpeg path
// is an executable file. Throws io::InputError naming the option and its
// range.
void CheckVideoOptions(const VideoOptions& options);

// The frames of a video of `duration_s` seconds: k = 0 .. floor(duration_s *
// fps) (times within 1e-9 s of a frame time count as reaching it), so the
// last frame is at or just before the end and the video lasts frames / fps.
int VideoFrameCount(double duration_s, int fps);

struct VideoResult {
  int frames = 0;           // frames encoded
  double duration_s = 0.0;  // of the replays shown (the longest one)
};

// Renders the replays (their JSON texts, as PageHtml takes them; several:
// side by side as the page's compare) into options.out. Checks the options
// and the replays first (io::InputError, nothing started, nothing written);
// throws VideoError if chromium or ffmpeg is missing (the message names the
// Debian package and scripts/setup) or fails. The file appears whole, renamed
// from a temporary file beside it ("NAME.tmp.PID"), or not at all; the
// browser, the encoder and the temporary directory (profile, page) are gone
// when this returns or throws. SIGPIPE is ignored while it runs.
VideoResult RenderVideo(const std::vector<std::string>& replay_json_texts, const std::string& title,
                        const VideoOptions& options);

}  // namespace tetrabot::viewer
