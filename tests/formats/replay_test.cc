// Tests the replay format (sim/replay.h): frames picked at k / fps from the
// episode's samples, the JSON round-trip within the quantum of each number,
// and the reader's refusals (other format, unknown major, bad fields).
#include "tetrabot/formats/replay.h"

#include <gtest/gtest.h>

#include <functional>
#include <nlohmann/json.hpp>

#include "../input_error.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/model/spec_io.h"

namespace tetrabot::formats {
namespace {

using sim::EpisodeResult;
using sim::EpisodeSettings;
using sim::RunEpisode;
using testing::ErrorOf;

struct Episode {
  model::Model model = model::Compile(model::RobotSpec{});
  std::vector<Sample> samples;
  EpisodeResult result;
};

const Episode& DemoEpisode() {
  static const Episode e = [] {
    Episode e;
    const control::Controller c = control::ResolveController("demo");
    EpisodeSettings s;
    s.duration = 1.0;
    s.record_stride = 1;
    e.result = RunEpisode(e.model, c, s, &e.samples);
    return e;
  }();
  return e;
}

ReplayOptions Options(double fps = 60.0) {
  ReplayOptions o;
  o.fps = fps;
  o.title = "demo on default </script><!-- \"quoted\"";
  o.robot = "default";
  o.controller = "demo";
  return o;
}

TEST(Replay, FramesAreTheSamplesNearestToKOverFps) {
  const Episode& e = DemoEpisode();
  ASSERT_TRUE(e.result.healthy());
  const Replay r = MakeReplay(e.model, e.samples, e.result, Options(60.0));
  ASSERT_EQ(r.frames.size(), 61u);  // 0, 1/60, ..., 1 s
  for (size_t k = 0; k < r.frames.size(); ++k) {
    EXPECT_NEAR(r.frames[k].t, k / 60.0, 0.5e-3 + 1e-12) << "frame " << k;
  }
  // the last frame is the episode's final state
  EXPECT_DOUBLE_EQ(r.frames.back().t, 1.0);
  EXPECT_TRUE(r.frames.back().frame_position.isApprox(e.result.frame_final.position, 1e-12));
}

TEST(Replay, TheFinalStateIsTheLastFrameEvenOffTheFrameClock) {
  Episode e;
  EpisodeSettings s;
  s.duration = 0.105;  // 6.3 frames at 60 fps
  s.record_stride = 1;
  e.result = RunEpisode(e.model, control::ResolveController("demo"), s, &e.samples);
  const Replay r = MakeReplay(e.model, e.samples, e.result, Options(60.0));
  ASSERT_EQ(r.frames.size(), 8u);  // 0 .. 6/60 and 0.105
  EXPECT_NEAR(r.frames.back().t, 0.105, 1e-12);
}

TEST(Replay, SpringEndsAreWhereTheEpisodeAttachesThem) {
  const Episode& e = DemoEpisode();
  const Replay r = MakeReplay(e.model, e.samples, e.result, Options());
  const ReplayFrame& f = r.frames[30];
  const Sample& s = e.samples[500];
  ASSERT_NEAR(s.t, f.t, 1e-12);
  for (int i = 0; i < model::kMotors; ++i) {
    // the spring's length as the episode measured it
    EXPECT_NEAR((f.spring_vertex[i] - f.spring_mount[i]).norm(), s.spring_length[i], 1e-9);
    // the frame end is the vertex centre
    const Vec3 v = s.frame.position + s.frame.orientation * e.model.vertices[i];
    EXPECT_TRUE(f.spring_vertex[i].isApprox(v, 1e-12));
  }
  // at rest on three vertices: the base vertices reach the ground, the top does not
  const ReplayFrame& first = r.frames[0];
  EXPECT_EQ(first.vertex_contacts, 0b1110);
}

TEST(Replay, RoundTripKeepsEveryNumberWithinItsQuantum) {
  const Episode& e = DemoEpisode();
  const Replay a = MakeReplay(e.model, e.samples, e.result, Options());
  const std::string text = ToJson(a);
  const Replay b = ParseReplay(text, "demo.replay.json");
  EXPECT_EQ(b.version, (std::array<int, 2>{kReplayMajor, kReplayMinor}));
  EXPECT_EQ(b.title, a.title);
  EXPECT_EQ(b.controller, "demo");
  EXPECT_EQ(b.status, "ok");
  EXPECT_DOUBLE_EQ(b.distance_m, e.result.distance_m);
  EXPECT_DOUBLE_EQ(b.airborne_fraction, e.result.airborne_fraction);
  EXPECT_EQ(b.geometry.vertices[2], e.model.vertices[2]);
  EXPECT_EQ(b.geometry.edges, e.model.edges);
  EXPECT_EQ(b.geometry.mounts[3].w, e.model.mounts[3].w);
  ASSERT_EQ(b.frames.size(), a.frames.size());
  const ReplayScale& q = a.scale;
  for (size_t k = 0; k < a.frames.size(); ++k) {
    const ReplayFrame& x = a.frames[k];
    const ReplayFrame& y = b.frames[k];
    EXPECT_NEAR(y.t, x.t, q.time / 2 + 1e-12);
    EXPECT_LE((y.frame_position - x.frame_position).cwiseAbs().maxCoeff(), q.position / 2 + 1e-12);
    EXPECT_LE((y.sphere_position - x.sphere_position).cwiseAbs().maxCoeff(),
              q.position / 2 + 1e-12);
    EXPECT_LT(y.frame_orientation.angularDistance(x.frame_orientation), 4 * q.orientation);
    EXPECT_LT(y.sphere_orientation.angularDistance(x.sphere_orientation), 4 * q.orientation);
    for (int i = 0; i < model::kMotors; ++i) {
      EXPECT_LE((y.spring_mount[i] - x.spring_mount[i]).cwiseAbs().maxCoeff(),
                q.position / 2 + 1e-12);
      EXPECT_NEAR(y.spring_force[i], x.spring_force[i], q.force / 2 + 1e-12);
      EXPECT_NEAR(y.motor_angle[i], x.motor_angle[i], q.angle / 2 + 1e-12);
      EXPECT_NEAR(y.motor_setpoint[i], x.motor_setpoint[i], q.angle / 2 + 1e-12);
    }
    EXPECT_EQ(y.frame_contacts, x.frame_contacts);
    EXPECT_EQ(y.sphere_contacts, x.sphere_contacts);
    EXPECT_EQ(y.vertex_contacts, x.vertex_contacts);
  }
  // written again, it is the same text
  EXPECT_EQ(ToJson(b), text);
}

TEST(Replay, SixtySecondsAtSixtyFramesStayFarUnderFiveMegabytes) {
  // the size per frame of the demo's second of motion, times 3600 frames
  const Episode& e = DemoEpisode();
  const std::string text = ReplayJson(e.model, e.samples, e.result, Options());
  const double per_frame = double(text.size()) / 61.0;
  EXPECT_LT(per_frame * 3600.0, 2.5e6) << per_frame << " bytes per frame";
}

TEST(Replay, TheTitleIsEscapedAsJson) {
  const Episode& e = DemoEpisode();
  const std::string text = ReplayJson(e.model, e.samples, e.result, Options());
  EXPECT_EQ(nlohmann::json::parse(text)["title"], Options().title);
}

std::string Edited(const std::function<void(nlohmann::json&)>& edit) {
  const Episode& e = DemoEpisode();
  nlohmann::json j = nlohmann::json::parse(ReplayJson(e.model, e.samples, e.result, Options()));
  edit(j);
  return j.dump();
}

TEST(Replay, ReaderRefusesAnUnknownMajorVersion) {
  const std::string newer = Edited([](nlohmann::json& j) { j["version"] = {2, 0}; });
  const std::string err = ErrorOf([&] { ParseReplay(newer, "new.replay.json"); });
  EXPECT_NE(err.find("new.replay.json"), std::string::npos) << err;
  EXPECT_NE(err.find("version 2.0"), std::string::npos) << err;
  EXPECT_NE(err.find("1.x"), std::string::npos) << err;
  // a newer minor version only adds fields: read, the unknown field ignored
  const std::string minor = Edited([](nlohmann::json& j) {
    j["version"] = {1, 7};
    j["frames"]["future_column"] = {1, 2, 3};
  });
  EXPECT_EQ(ParseReplay(minor, "minor.replay.json").version, (std::array<int, 2>{1, 7}));
}

TEST(Replay, ReaderNamesTheFileAndTheField) {
  EXPECT_NE(
      ErrorOf([] { ParseReplay("{not json", "x.json"); }).find("x.json: not a tetrabot replay"),
      std::string::npos);
  EXPECT_NE(ErrorOf([] {
              ParseReplay(R"({"format": "tetrabot-controller"})", "c.json");
            }).find("not a tetrabot replay"),
            std::string::npos);
  const struct {
    std::function<void(nlohmann::json&)> edit;
    std::string expect;
  } cases[] = {
      {[](nlohmann::json& j) { j.erase("fps"); }, "r.json: fps: missing"},
      {[](nlohmann::json& j) { j["fps"] = -1; }, "r.json: fps: must be in (0, 1000], is -1"},
      {[](nlohmann::json& j) { j["version"] = "1.0"; }, "r.json: version: must be [major, minor]"},
      {[](nlohmann::json& j) { j["geometry"]["mounts"].erase(1); }, "geometry.mounts: must be 4"},
      {[](nlohmann::json& j) {
         j["geometry"]["edges"][2] = {0, 9};
       },
       "geometry.edges"},
      {[](nlohmann::json& j) { j["frames"]["motor_angle"].erase(0); },
       "r.json: frames.motor_angle: has 243 numbers, expected 244"},
      {[](nlohmann::json& j) { j["frames"]["t"][5] = 0.5; },
       "frames.t: must be an array of integers"},
      {[](nlohmann::json& j) { j["frames"]["t"][5] = 0; }, "frames.t: must increase"},
      {[](nlohmann::json& j) { j["frames"]["count"] = 0; },
       "frames.count: must be an integer in [1, 100000000], is 0"},
      {[](nlohmann::json& j) { j["summary"].erase("speed"); }, "summary.speed: missing"},
  };
  for (const auto& c : cases) {
    const std::string err = ErrorOf([&] { ParseReplay(Edited(c.edit), "r.json"); });
    EXPECT_NE(err.find(c.expect), std::string::npos) << "expected '" << c.expect << "' in: " << err;
  }
}

// Wrong files that were read as if right, or ended the program (issue 19):
// each is refused with one line naming the file, the field and the range.
TEST(Replay, ReaderRefusesWhatNoEpisodeWrites) {
  const struct {
    std::function<void(nlohmann::json&)> edit;
    std::string expect;
  } cases[] = {
      {[](nlohmann::json& j) { j["title_typo"] = "x"; },
       "r.json: title_typo: unknown field, allowed format, version, title"},
      {[](nlohmann::json& j) { j["summary"]["distanse"] = 1; }, "r.json: summary.distanse: unknown field"},
      {[](nlohmann::json& j) { j["geometry"]["mounts"][2]["radious"] = 1; },
       "r.json: geometry.mounts[2].radious: unknown field"},
      {[](nlohmann::json& j) { j["fps"] = 1e6; }, "r.json: fps: must be in (0, 1000], is 1e+06"},
      {[](nlohmann::json& j) { j["duration"] = -1; }, "r.json: duration: must be in [0, 1e+06], is -1"},
      {[](nlohmann::json& j) { j["summary"]["airborne_fraction"] = 7; },
       "r.json: summary.airborne_fraction: must be in [0, 1], is 7"},
      {[](nlohmann::json& j) { j["summary"]["distance"] = -0.5; },
       "r.json: summary.distance: must be in [0, 1e+09], is -0.5"},
      {[](nlohmann::json& j) { j["version"] = {1, -1}; },
       "r.json: version: the minor version must be in [0, 1000000], is -1"},
      {[](nlohmann::json& j) { j["version"] = {4294967297LL, 1}; },
       "r.json: version: replay version 4294967297.1 is not supported"},
      {[](nlohmann::json& j) { j["geometry"]["edges"][0] = {1, 1}; },
       "r.json: geometry.edges: edge 0 joins vertex 1 to itself"},
      {[](nlohmann::json& j) { j["geometry"]["vertices"][0] = {1e12, 0, 0}; },
       "r.json: geometry.vertices: must be within ±100"},
      {[](nlohmann::json& j) { j["scale"]["position"] = 1e300; },
       "r.json: scale.position: must be in (0, 1]"},
      {[](nlohmann::json& j) { j["frames"]["frame_position"][0] = 1000000000000000LL; },
       "r.json: frames.frame_position: value 0 is 1e+11 m, allowed within ±1e+06"},
      {[](nlohmann::json& j) {
         for (auto& q : j["frames"]["frame_orientation"]) q = 3 * q.get<long long>();
       },
       "r.json: frames.frame_orientation: frame 0 is not a unit quaternion (norm 3"},
      {[](nlohmann::json& j) {
         for (auto& t : j["frames"]["t"]) t = 100 * t.get<long long>();
       },
       "s is outside the episode, allowed [0, duration 1 s]"},
      {[](nlohmann::json& j) { j["frames"]["vertex_contacts"][0] = 16; },
       "r.json: frames.vertex_contacts: frame 0: 16, allowed [0, 15]"},
      {[](nlohmann::json& j) { j["frames"]["frame_contacts"][3] = -3; },
       "r.json: frames.frame_contacts: frame 3: -3, allowed [0, 1000]"},
  };
  for (const auto& c : cases) {
    const std::string err = ErrorOf([&] { ParseReplay(Edited(c.edit), "r.json"); });
    EXPECT_NE(err.find(c.expect), std::string::npos) << "expected '" << c.expect << "' in: " << err;
    EXPECT_EQ(err.find('\n'), std::string::npos) << err;
  }
  // a number beyond a double ended the program (an uncaught out_of_range)
  std::string text = Edited([](nlohmann::json& j) { j["dt"] = 12345; });
  text.replace(text.find("12345"), 5, "1e400");
  EXPECT_EQ(ErrorOf([&] { ParseReplay(text, "r.json"); }),
            "r.json: malformed JSON: a number beyond the range of a double "
            "([json.exception.out_of_range.406] number overflow parsing '1e400')");
  // a 1.0 file has no engine field
  const std::string v10 = Edited([](nlohmann::json& j) { j["version"] = {1, 0}; });
  EXPECT_NE(ErrorOf([&] { ParseReplay(v10, "old.json"); }).find("old.json: engine: unknown field"),
            std::string::npos);
}

TEST(Replay, MakeReplayRejectsWhatTheCallerShouldHaveChecked) {
  const Episode& e = DemoEpisode();
  EXPECT_THROW(MakeReplay(e.model, {}, e.result, Options()), std::invalid_argument);
  EXPECT_THROW(MakeReplay(e.model, e.samples, e.result, Options(0.0)), std::invalid_argument);
}

}  // namespace
}  // namespace tetrabot::formats
