// End-to-end tests of `simulate --replay` and `tetrabot view`: the replay
// file, the self-contained page, and the bad-input contract (exit 2, one
// line, nothing written). The page in a real browser: tests/web.
#include "cli_fixture.h"

namespace tetrabot_cli_test {
namespace {

class ViewCliTest : public CliTest {
 protected:
  // simulate the demo for `seconds` with --replay `name`; expects success
  std::string Replay(const std::string& name, const std::string& seconds = "1",
                     std::vector<std::string> extra = {}) {
    std::vector<std::string> args{"simulate", "--controller", "demo", "--duration",
                                  seconds,    "--replay",     name,   "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult r = Run(args);
    EXPECT_EQ(r.exit_code, 0) << Describe(r);
    EXPECT_EQ(r.err, "");
    return r.out;
  }
};

TEST_F(ViewCliTest, SimulateWritesAVersionedReplay) {
  const std::string out = Replay("a.replay.json");
  EXPECT_EQ(JsonRaw(out, "replay"), "\"a.replay.json\"");
  EXPECT_EQ(JsonNumber(out, "replay_frames"), 61);  // 1 s at 60 frames/s, both ends
  const std::string text = ReadFile(dir_ / "a.replay.json");
  EXPECT_EQ(text.rfind(R"({"format":"tetrabot-replay","version":[1,1],)", 0), 0u)
      << text.substr(0, 80);
  EXPECT_NE(text.find(R"("controller":"demo")"), std::string::npos);
  EXPECT_NE(text.find(R"("engine":"ode")"), std::string::npos);  // the engine that simulated it
  EXPECT_NE(text.find(R"("frames":{"count":61,)"), std::string::npos);
  // the text output says where it went
  const RunResult r = Run({"simulate", "--controller", "demo", "--duration", "0.5", "--replay",
                           "b.replay.json", "--replay-fps", "30"});
  EXPECT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(r.out.find("replay      b.replay.json (16 frames"), std::string::npos) << r.out;
}

TEST_F(ViewCliTest, AReplayDoesNotChangeTheTrajectoryCsv) {
  const RunResult a = Run({"simulate", "--controller", "demo", "--duration", "0.5", "--trajectory",
                           "a.csv", "--trajectory-stride", "7"});
  ASSERT_EQ(a.exit_code, 0) << Describe(a);
  Replay("r.replay.json", "0.5", {"--trajectory", "b.csv", "--trajectory-stride", "7"});
  const std::string csv = ReadFile(dir_ / "a.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 72);  // header, steps 0, 7, ..., 497
  EXPECT_EQ(ReadFile(dir_ / "b.csv"), csv);
}

TEST_F(ViewCliTest, ViewWritesOneSelfContainedPage) {
  Replay("a.replay.json");
  const RunResult r = Run({"view", "a.replay.json", "-o", "a.html"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(r.out.find("wrote a.html"), std::string::npos) << r.out;
  const std::string page = ReadFile(dir_ / "a.html");
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(page.find("<title>Tetrabot: demo on default</title>"), std::string::npos);
  // the replay is inside, as JSON, and nothing is loaded from elsewhere
  EXPECT_NE(page.find(R"({"format":"tetrabot-replay","version":[1,1],)"), std::string::npos);
  EXPECT_EQ(page.find("<script src"), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  EXPECT_EQ(page.find("src=\"http"), std::string::npos);
  EXPECT_EQ(page.find("href=\"http"), std::string::npos);
  EXPECT_LT(page.size(), 3'000'000u);
  EXPECT_EQ(Listing(), (std::set<std::string>{"a.replay.json", "a.html"}));
}

TEST_F(ViewCliTest, CompareEmbedsEveryReplay) {
  Replay("a.replay.json");
  Replay("b.replay.json", "1", {"--permute", "0,2,3,1"});
  const RunResult r = Run({"view", "--compare", "a.replay.json", "b.replay.json", "-o", "c.html"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  const std::string page = ReadFile(dir_ / "c.html");
  size_t blocks = 0;
  for (size_t at = page.find("class=\"tetrabot-replay\""); at != std::string::npos;
       at = page.find("class=\"tetrabot-replay\"", at + 1)) {
    ++blocks;
  }
  EXPECT_EQ(blocks, 2u);
  EXPECT_NE(page.find("demo on default vs demo on default, motors 0,2,3,1"), std::string::npos);
}

TEST_F(ViewCliTest, BadInputWritesNothing) {
  Replay("a.replay.json");
  Write("demo.controller.json", DemoController());
  std::string newer = ReadFile(dir_ / "a.replay.json");
  newer.replace(newer.find("\"version\":[1,1]"), 15, "\"version\":[2,0]");
  Write("newer.replay.json", newer);
  Write("broken.replay.json", "{\"format\":\"tetrabot-replay\",\"version\":[1,0]");
  ExpectRefused({"view", "missing.replay.json", "-o", "x.html"}, {"missing.replay.json"});
  ExpectRefused({"view", "demo.controller.json", "-o", "x.html"},
                {"demo.controller.json", "not a tetrabot replay"});
  ExpectRefused({"view", "newer.replay.json", "-o", "x.html"},
                {"newer.replay.json", "version 2.0", "1.x"});
  ExpectRefused({"view", "broken.replay.json", "-o", "x.html"}, {"broken.replay.json"});
  ExpectRefused({"view", "a.replay.json", "-o", "no/such/dir/x.html"}, {"no/such/dir"});
  ExpectRefused({"view", "a.replay.json", "a.replay.json", "-o", "x.html"}, {"--compare"});
  ExpectRefused({"view", "--compare", "a.replay.json", "-o", "x.html"}, {"--compare"});
  ExpectRefused({"view", "--compare", "a.replay.json", "newer.replay.json", "-o", "x.html"},
                {"newer.replay.json"});
  ExpectRefused({"view", "a.replay.json"}, {"--out"});
}

// --video: every bad option refused (exit 2, one line) before Chromium
// starts; nothing written. The videos themselves: tests/web/video_test.mjs.
TEST_F(ViewCliTest, VideoBadInputWritesNothing) {
  Replay("a.replay.json");
  Write("demo.controller.json", DemoController());
  const std::vector<std::string> a{"view", "a.replay.json"};
  auto with = [&](std::vector<std::string> more) {
    std::vector<std::string> args = a;
    args.insert(args.end(), more.begin(), more.end());
    return args;
  };
  ExpectRefused(with({"--video", "x.avi"}), {"x.avi", ".mp4 or .gif"});
  ExpectRefused(with({"--video", "x"}), {".mp4 or .gif"});
  ExpectRefused(with({"--video", "no/such/dir/x.mp4"}), {"no/such/dir"});
  ExpectRefused(with({"--video", "x.mp4", "--fps", "0"}), {"--fps", "[1, 120]"});
  ExpectRefused(with({"--video", "x.mp4", "--fps", "121"}), {"--fps", "[1, 120]"});
  ExpectRefused(with({"--video", "x.mp4", "--fps", "2.5"}), {"--fps"});
  ExpectRefused(with({"--video", "x.gif", "--size", "1281x720"}), {"--size", "even"});
  ExpectRefused(with({"--video", "x.gif", "--size", "1280x721"}), {"--size", "even"});
  ExpectRefused(with({"--video", "x.mp4", "--size", "62x64"}), {"--size", "[64, 3840]"});
  ExpectRefused(with({"--video", "x.mp4", "--size", "3842x720"}), {"--size", "[64, 3840]"});
  ExpectRefused(with({"--video", "x.mp4", "--size", "1280x2162"}), {"--size", "[64, 2160]"});
  ExpectRefused(with({"--video", "x.mp4", "--size", "1280"}), {"--size", "WIDTHxHEIGHT"});
  ExpectRefused(with({"--video", "x.mp4", "--size", "99999999x720"}), {"--size", "WIDTHxHEIGHT"});
  ExpectRefused(with({"--video", "x.mp4", "--chromium", "no-such-chromium"}),
                {"--chromium", "no-such-chromium"});
  ExpectRefused(with({"--fps", "10", "-o", "x.html"}), {"--fps", "--video"});
  ExpectRefused(with({"--size", "640x360", "-o", "x.html"}), {"--size", "--video"});
  ExpectRefused({"view", "demo.controller.json", "--video", "x.mp4"},
                {"demo.controller.json", "not a tetrabot replay"});
  ExpectRefused({"view", "a.replay.json", "a.replay.json", "--video", "x.mp4"}, {"--compare"});
  // the page's name is checked with the video's, before the video is made
  fs::create_directory(dir_ / "pagedir");
  ExpectRefused(with({"--video", "x.mp4", "--out", "pagedir"}), {"--out pagedir", "a directory"});
  ExpectRefused(with({"--video", "same.mp4", "--out", "./same.mp4"}),
                {"--out ./same.mp4", "the same file as --video"});
  EXPECT_FALSE(fs::exists(dir_ / "x.mp4"));
  EXPECT_FALSE(fs::exists(dir_ / "same.mp4"));
}

// No chromium or ffmpeg to be found: one line naming what to install, exit
// 69 (EX_UNAVAILABLE), nothing written, before any browser starts.
TEST_F(ViewCliTest, VideoNamesAMissingChromiumOrFfmpeg) {
  Replay("a.replay.json");
  const fs::path empty = dir_ / "empty-bin";
  fs::create_directory(empty);
  const auto no_path = [empty] { setenv("PATH", empty.c_str(), 1); };
  const std::set<std::string> before = Listing();
  const RunResult r = Run({"view", "a.replay.json", "--video", "a.mp4"}, no_path);
  EXPECT_EQ(r.exit_code, 69) << Describe(r);
  ExpectOneLine(r.err);
  EXPECT_NE(r.err.find("chromium"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("scripts/setup"), std::string::npos) << r.err;
  // a chromium given, no ffmpeg on PATH (any executable will do: none starts)
  const RunResult f =
      Run({"view", "a.replay.json", "--video", "a.gif", "--chromium", "/bin/sh"}, no_path);
  EXPECT_EQ(f.exit_code, 69) << Describe(f);
  ExpectOneLine(f.err);
  EXPECT_NE(f.err.find("ffmpeg"), std::string::npos) << f.err;
  EXPECT_NE(f.err.find("scripts/setup"), std::string::npos) << f.err;
  EXPECT_EQ(Listing(), before);
}

// A "browser" that exits at once: one line saying chromium failed, exit 69,
// nothing written, no temporary file left (the encoder is stopped too).
TEST_F(ViewCliTest, VideoReportsABrowserThatDies) {
  Replay("a.replay.json");
  const std::set<std::string> before = Listing();
  const RunResult r =
      Run({"view", "a.replay.json", "--video", "a.mp4", "--chromium", "/bin/false"});
  EXPECT_EQ(r.exit_code, 69) << Describe(r);
  ExpectOneLine(r.err);
  EXPECT_NE(r.err.find("chromium failed"), std::string::npos) << r.err;
  EXPECT_EQ(Listing(), before);
}

// --out and --video together, the video failing: the page is written only
// after the video, so neither file is there (exit 69).
TEST_F(ViewCliTest, AFailedVideoLeavesNoPageEither) {
  Replay("a.replay.json");
  const std::set<std::string> before = Listing();
  const RunResult r = Run(
      {"view", "a.replay.json", "--out", "p.html", "--video", "v.mp4", "--chromium", "/bin/false"});
  EXPECT_EQ(r.exit_code, 69) << Describe(r);
  ExpectOneLine(r.err);
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(dir_ / "p.html"));
  EXPECT_FALSE(fs::exists(dir_ / "v.mp4"));
  EXPECT_EQ(Listing(), before);
}

// A stand-in for chromium on the DevTools pipe (bash: commands on fd 3,
// answers on fd 4, each JSON text ended by a NUL): a page target, the load
// event, a viewer that is ready in video mode, and as each screenshot the
// 24 bytes of a PNG's signature and header for 64x64 (all the CLI reads of
// it). Its arguments go into the file "args" beside it.
constexpr const char* kFakeChromium = R"(#!/bin/bash
printf '%s\n' "$@" > "$(dirname "$0")/args"
while IFS= read -r -d '' m <&3; do
  [[ $m =~ \"id\":([0-9]+),\"method\":\"([A-Za-z.]+)\" ]] || continue
  case ${BASH_REMATCH[2]} in
    Target.getTargets) r='{"targetInfos":[{"type":"page","targetId":"T"}]}' ;;
    Target.attachToTarget) r='{"sessionId":"S"}' ;;
    Page.navigate) printf '%s\0' '{"method":"Page.loadEventFired","params":{}}' >&4; r='{}' ;;
    Runtime.evaluate) r='{"result":{"value":{"ready":true,"video":true}}}' ;;
    Page.captureScreenshot) r='{"data":"iVBORw0KGgoAAAANSUhEUgAAAEAAAABA"}' ;;
    Browser.close) exit 0 ;;
    *) r='{}' ;;
  esac
  printf '%s\0' "{\"id\":${BASH_REMATCH[1]},\"result\":$r}" >&4
done
)";

// A stand-in for ffmpeg: takes every frame, writes its output (the last
// argument), then, as a GIF's palette pass does, takes its time; its pid
// goes into the file "final-pass" beside it once it is there.
constexpr const char* kSlowFfmpeg = R"(#!/bin/sh
for last; do :; done
cat > "$last"
echo $$ > "$(dirname "$0")/final-pass"
exec sleep 20
)";

// Ctrl-C while the CLI waits for the encoder's last pass (after every
// frame): exit 130 at once, one line, no video, no temporary file or
// directory, the encoder gone. (Under SA_RESTART the wait went on and the
// video was renamed into place, exit 0.) Both programs are stand-ins, so no
// browser is needed; the signal is sent once the encoder is in its last pass.
TEST_F(ViewCliTest, CtrlCInTheEncodersLastPassWritesNothing) {
  Replay("a.replay.json");
  const fs::path bin = dir_ / "bin";
  fs::create_directory(bin);
  Write("bin/chromium", kFakeChromium);
  Write("bin/ffmpeg", kSlowFfmpeg);
  fs::permissions(bin / "chromium", fs::perms::owner_all);
  fs::permissions(bin / "ffmpeg", fs::perms::owner_all);
  const std::set<std::string> before = Listing();
  const pid_t pid =
      Start({"view", "a.replay.json", "--video", "v.gif", "--fps", "2", "--size", "64x64",
             "--chromium", (bin / "chromium").string(), "--ffmpeg", (bin / "ffmpeg").string()},
            bin / "err");
  ASSERT_GT(pid, 0);
  // true once `done` is, polled for up to `ms`
  const auto waited = [](const auto& done, int ms) {
    for (int t = 0; t < ms; t += 20) {
      if (done()) return true;
      usleep(20'000);
    }
    return false;
  };
  int status = -1;
  const auto exited = [&] { return waitpid(pid, &status, WNOHANG) == pid; };
  const bool in_last_pass = waited([&] { return fs::exists(bin / "final-pass"); }, 30'000);
  usleep(100'000);  // the pid written, and the CLI long in its wait
  kill(pid, SIGINT);
  const bool stopped = waited(exited, 10'000);  // not the fake's 20 s
  if (!stopped) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
  }
  ASSERT_TRUE(in_last_pass) << ReadFile(bin / "err");
  ASSERT_TRUE(stopped) << "the interrupt went unnoticed";
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130) << ReadFile(bin / "err");
  EXPECT_EQ(ReadFile(bin / "err"), "tetrabot: interrupted: no video written\n");
  EXPECT_EQ(Listing(), before);  // no v.gif, no v.gif.tmp.PID
  // the encoder killed (and reaped) with it
  const pid_t encoder = std::stoi(ReadFile(bin / "final-pass"));
  EXPECT_TRUE(kill(encoder, 0) != 0 && errno == ESRCH) << "the encoder " << encoder << " lives";
  // the temporary directory (the browser's profile in it) removed
  std::string profile;
  for (const std::string& arg : Split(ReadFile(bin / "args"), '\n')) {
    if (arg.rfind("--user-data-dir=", 0) == 0) profile = arg.substr(16);
  }
  ASSERT_FALSE(profile.empty()) << ReadFile(bin / "args");
  EXPECT_FALSE(fs::exists(fs::path(profile).parent_path())) << profile;
}

TEST_F(ViewCliTest, SimulateRefusesABadReplayRequestBeforeSimulating) {
  ExpectRefused({"simulate", "--controller", "demo", "--replay", "no/dir/a.replay.json",
                 "--trajectory", "t.csv"},
                {"no/dir/a.replay.json", "does not exist"});
  ExpectRefused(
      {"simulate", "--controller", "demo", "--replay", "a.replay.json", "--replay-fps", "0"},
      {"--replay-fps", "(0, 1000]"});
  ExpectRefused(
      {"simulate", "--controller", "demo", "--replay", "a.replay.json", "--duration", "7200"},
      {"--replay", "3600"});
}

}  // namespace
}  // namespace tetrabot_cli_test
