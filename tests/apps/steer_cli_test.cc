// End-to-end tests of `tetrabot steer`: bad waypoints files and options are
// refused in one line with nothing written; a short mission to a near
// waypoint writes its four files and reaches it. The native engine (its
// generic loop) keeps them fast.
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
