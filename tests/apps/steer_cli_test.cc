// End-to-end tests of `tetrabot steer`: bad waypoints files and options are
// refused in one line with nothing written; a short mission to a near
// waypoint writes its four files and reaches it; --out DIR/ is DIR; a
// mission with no healthy gait reports the gaits' status and no NaN. The
// native engine (its generic loop) keeps them fast.
#include <algorithm>
#include <nlohmann/json.hpp>

#include "cli_fixture.h"

namespace tetrabot_cli_test {
namespace {

class SteerCliTest : public CliTest {
 protected:
  static std::vector<std::string> Args(const std::string& waypoints, const std::string& out) {
    return {"steer",       "--controller", "symmetric", "--engine", "native",
            "--waypoints", waypoints,      "--out",     out};
  }
};

TEST_F(SteerCliTest, BadWaypointsAndOptionsAreRefusedWithNothingWritten) {
  Write("three.yaml", "- [1, 0]\n- [1, 2, 3]\n");
  ExpectRefused(Args("three.yaml", "out"), {"three.yaml", "waypoint 2", "[x, y]"});
  Write("nan.json", "[[0, 1], [.nan, 0]]");
  ExpectRefused(Args("nan.json", "out"), {"nan.json", "waypoint 2", "x = .nan", "[-100, 100] m"});
  Write("empty.yaml", "[]\n");
  ExpectRefused(Args("empty.yaml", "out"), {"empty.yaml", "0 waypoints", "1 to 100"});
  Write("map.yaml", "waypoints: [[1, 0]]\n");
  ExpectRefused(Args("map.yaml", "out"), {"map.yaml", "expected a list"});
  ExpectRefused(Args("absent.yaml", "out"), {"absent.yaml"});
  Write("ok.yaml", "- [0.1, 0]\n");
  std::vector<std::string> tol = Args("ok.yaml", "out");
  tol.insert(tol.end(), {"--tolerance", "0"});
  ExpectRefused(tol, {"--tolerance", "(0, 10] m"});
  std::vector<std::string> engine = Args("ok.yaml", "out");
  engine[4] = "bullet";
  ExpectRefused(engine, {"--engine", "bullet"});
  std::vector<std::string> held = Args("ok.yaml", "out");
  held.insert(held.end(), {"--held-out", "-1"});
  ExpectRefused(held, {"--held-out", "[0, 1000]"});
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// Each option's range is steer's one table, in one line naming the flag
// (the experiment file's kind steering names its key instead: the
// experiment CLI test): --max-time at most an hour (the replay holds the
// whole mission, as simulate --replay's does) and 1e7 steps, one limit in
// one message; --conditions without --held-out would be ignored.
TEST_F(SteerCliTest, OptionsOutOfRangeAreOneLineWithTheOneAllowedRange) {
  Write("ok.yaml", "- [0.1, 0]\n");
  const auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = Args("ok.yaml", "out");
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  ExpectRefused(with({"--switch-cost", "5"}),
                {"--switch-cost: 5 is out of range, allowed [0, 1] m"});
  ExpectRefused(with({"--max-time", "36000"}),
                {"--max-time: 36000 is out of range, allowed (0, 3600] s"});
  ExpectRefused(with({"--max-time", "3600.5"}), {"--max-time", "(0, 3600] s"});
  // a robot of a finer step: 1e7 steps are 100 s
  Write("fine.yaml",
        "format: tetrabot-robot\nversion: 1\nextends: default\nsimulation:\n  dt: 1e-5\n");
  ExpectRefused(with({"--robot", "fine.yaml", "--max-time", "600"}),
                {"--max-time: 600 is out of range, allowed (0, 100] s (1e+07 steps of 1e-05 s)"});
  ExpectRefused(with({"--max-segment", "0.2"}),
                {"--max-segment: 0.2 is out of range, allowed [0.25, 60] s"});
  ExpectRefused(with({"--adapt", "2"}), {"--adapt: 2 is out of range, allowed [0, 1]"});
  Write("c.yaml", "samples: 1\n");
  ExpectRefused(with({"--conditions", "c.yaml"}), {"--conditions", "c.yaml", "--held-out"});
  ExpectRefused(with({"--conditions", "c.yaml", "--held-out", "0"}),
                {"--conditions", "--held-out"});
  ExpectRefused(Args("ok.yaml", "nosuch/out/"),
                {"--out: cannot create nosuch/out/: directory nosuch does not exist"});
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// --out with a trailing separator is the directory itself ("st2/" is st2 in
// the working directory, whose parent exists), created and written.
TEST_F(SteerCliTest, ATrailingSlashOnOutNamesTheDirectory) {
  Write("ok.yaml", "- [1, 0]\n");
  std::vector<std::string> args = Args("ok.yaml", "st2/");
  args.insert(args.end(), {"--max-time", "0.5"});
  const RunResult r = Run(args);
  ASSERT_EQ(r.exit_code, 5) << Describe(r);  // the time cap, the waypoint left
  for (const char* f : {"path.svg", "switches.csv", "replay.json", "result.json"}) {
    EXPECT_TRUE(fs::is_regular_file(dir_ / "st2" / f)) << f;
  }
  EXPECT_NE(r.out.find("files       st2/{path.svg,"), std::string::npos) << r.out;
  // and twice over, into an existing directory
  args[args.size() - 3] = "st2//";
  EXPECT_EQ(Run(args).exit_code, 5);
}

// A robot whose contacts may press in only just past twice the static
// compression (the least its spec allows): every gait's measurement fails on
// contact depth, so no mission runs. The status is the gaits' own
// ("penetration", not "non-finite"), exit 3, and nothing recorded is NaN or
// null: each waypoint's miss is its distance from the start.
TEST_F(SteerCliTest, AMissionWithNoHealthyGaitReportsTheGaitsStatusAndNoNaN) {
  Write("shallow.yaml",
        "format: tetrabot-robot\nversion: 1\nextends: default\nhealth:\n  max_penetration: "
        "0.0071\n");
  Write("two.yaml", "- [1, 0]\n- [0, -2]\n");
  std::vector<std::string> args = Args("two.yaml", "out");
  args.insert(args.end(), {"--robot", "shallow.yaml"});
  const RunResult r = Run(args);
  ASSERT_EQ(r.exit_code, 3) << Describe(r);
  EXPECT_NE(r.out.find("FAILED: no gait was healthy when measured (penetration: contact depth"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("miss 100.0 cm"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("miss 200.0 cm"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir_ / "out/result.json"));
  EXPECT_EQ(j["status"], "penetration");
  EXPECT_EQ(j["complete"], false);
  ASSERT_EQ(j["waypoints"].size(), 2u);
  EXPECT_NEAR(j["waypoints"][0]["miss_m"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(j["waypoints"][1]["miss_m"].get<double>(), 2.0, 1e-12);
  for (const auto& g : j["gaits"]) EXPECT_EQ(g["healthy"], false);
  EXPECT_EQ(ReadFile(dir_ / "out/result.json").find("null"), std::string::npos);
  const std::string csv = ReadFile(dir_ / "out/switches.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1) << csv;  // the header alone
  EXPECT_FALSE(fs::exists(dir_ / "out/replay.json"));             // no mission: no path
}

// A waypoint 8 cm along the identity gait's measured heading (result.json's
// gaits[0]), so that a short mission reaches it, then one back at the start.
TEST_F(SteerCliTest, AShortMissionReachesANearWaypointAndWritesItsFiles) {
  Write("near.yaml", "- [0.05, 0]\n");
  const RunResult probe = Run(Args("near.yaml", "probe"));
  ASSERT_TRUE(probe.exit_code == 0 || probe.exit_code == 5) << Describe(probe);
  const std::string first = ReadFile(dir_ / "probe/result.json");
  const double heading = JsonNumber(first, "heading_deg") * M_PI / 180;  // gaits[0]'s
  char text[96];
  std::snprintf(text, sizeof text, "- [%.4f, %.4f]\n- [0, 0]\n", 0.08 * std::cos(heading),
                0.08 * std::sin(heading));
  Write("two.yaml", text);
  std::vector<std::string> args = Args("two.yaml", "run");
  args.insert(args.end(), {"--tolerance", "0.03", "--max-time", "60"});
  const RunResult r = Run(args);
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(r.out.find("every waypoint reached"), std::string::npos) << r.out;
  for (const char* f : {"path.svg", "switches.csv", "replay.json", "result.json"}) {
    EXPECT_TRUE(fs::exists(dir_ / "run" / f)) << f;
  }
  const std::string result = ReadFile(dir_ / "run/result.json");
  EXPECT_EQ(JsonRaw(result, "format"), "\"tetrabot-steer\"");
  EXPECT_EQ(JsonRaw(result, "complete"), "true");
  EXPECT_LE(JsonNumber(result, "miss_m"), 0.03);  // the first waypoint's
  EXPECT_NE(ReadFile(dir_ / "run/path.svg").find("<svg"), std::string::npos);
  const std::string csv = ReadFile(dir_ / "run/switches.csv");
  EXPECT_EQ(csv.rfind("t_s,gait,permutation,waypoint,", 0), 0u) << csv;
  // the replay opens in the viewer
  const RunResult v = Run({"view", "run/replay.json", "-o", "page.html"});
  EXPECT_EQ(v.exit_code, 0) << Describe(v);
  // the same inputs give the same bytes
  std::vector<std::string> again = Args("two.yaml", "again");
  // (and the mission on 2 held-out conditions besides, in result.json)
  again.insert(again.end(), {"--tolerance", "0.03", "--max-time", "60", "--held-out", "2"});
  const RunResult a = Run(again);
  ASSERT_TRUE(a.exit_code == 0) << Describe(a);
  for (const char* f : {"switches.csv", "replay.json", "path.svg"}) {
    EXPECT_EQ(ReadFile(dir_ / "again" / f), ReadFile(dir_ / "run" / f)) << f;
  }
  EXPECT_NE(a.out.find("held-out    2 conditions (seed 2011)"), std::string::npos) << a.out;
  const std::string held = ReadFile(dir_ / "again/result.json");
  EXPECT_EQ(JsonNumber(held, "held_out_seed"), 2011);
  EXPECT_NE(held.find("\"parameters\""), std::string::npos);
}

}  // namespace
}  // namespace tetrabot_cli_test
