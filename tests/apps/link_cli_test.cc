// End-to-end tests of firmware in the loop through the CLI: simulate's
// --update-rate, --position-resolution, --position-range and --latency;
// evolve's firmware section (and its flags, which --resume refuses); a
// version-5 config, which had none; analyze firmware.
#include "cli_fixture.h"

namespace tetrabot_cli_test {
namespace {

TEST_F(CliTest, SimulateThroughTheFirmwareLinkSaysSoAndGoesElsewhere) {
  const RunResult perfect = Run({"simulate", "--controller", "evolved-n2", "--json"});
  ASSERT_EQ(perfect.exit_code, 0) << Describe(perfect);
  const RunResult linked = Run({"simulate", "--controller", "evolved-n2", "--json", "--update-rate",
                                "30", "--position-resolution", "1024", "--latency", "10"});
  ASSERT_EQ(linked.exit_code, 0) << Describe(linked);
  const nlohmann::json j = nlohmann::json::parse(linked.out);
  EXPECT_EQ(j["link"]["update_rate_hz"], 30.0);
  EXPECT_EQ(j["link"]["position_steps"], 1024);
  EXPECT_EQ(j["link"]["position_range_deg"], 300.0);
  EXPECT_DOUBLE_EQ(j["link"]["latency_ms"].get<double>(), 10.0);
  EXPECT_FALSE(nlohmann::json::parse(perfect.out).contains("link"));
  EXPECT_NE(JsonNumber(perfect.out, "distance_cm"), JsonNumber(linked.out, "distance_cm"));
  const RunResult text = Run({"simulate", "--controller", "demo", "--duration", "1",
                              "--update-rate", "50", "--position-resolution", "1024"});
  ASSERT_EQ(text.exit_code, 0) << Describe(text);
  EXPECT_NE(text.out.find("link        goals at 50 Hz, 1024 steps over 300 deg\n"),
            std::string::npos)
      << text.out;
}

TEST_F(CliTest, SimulateRefusesALinkOutOfRange) {
  ExpectBadInput({"simulate", "--controller", "demo", "--update-rate", "0"},
                 {"--update-rate", "(0, 1000] Hz"});
  ExpectBadInput({"simulate", "--controller", "demo", "--update-rate", "1001"},
                 {"--update-rate", "1001", "(0, 1000] Hz"});
  ExpectBadInput({"simulate", "--controller", "demo", "--update-rate", "-3"}, {"--update-rate"});
  ExpectBadInput({"simulate", "--controller", "demo", "--position-resolution", "1"},
                 {"--position-resolution", "[2, 1048576]"});
  ExpectBadInput({"simulate", "--controller", "demo", "--position-range", "400"},
                 {"--position-range", "(0, 360] degrees"});
  ExpectBadInput({"simulate", "--controller", "demo", "--latency", "1500"},
                 {"--latency", "[0, 1000] ms"});
}

TEST_F(CliTest, EvolveRecordsItsFirmwareAndResumeKeepsIt) {
  Write("small.yaml", SmallEvolveConfig(1));
  const RunResult r =
      Run({"evolve", "--config", "small.yaml", "--out", "run", "--quiet", "--threads", "1",
           "--update-rate", "50", "--position-resolution", "1024", "--latency", "20"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  const std::string config = ReadFile(dir_ / "run" / "config.yaml");
  EXPECT_NE(config.find("version: 6\n"), std::string::npos);
  EXPECT_NE(config.find("firmware:\n  update_rate_hz: 50"), std::string::npos) << config;
  EXPECT_NE(config.find("  position_steps: 1024"), std::string::npos) << config;
  EXPECT_NE(config.find("  latency_ms: 20"), std::string::npos) << config;
  // best.json records the link, and simulate replays through it: the
  // run's best fitness again (without the link, another distance)
  const nlohmann::json best = nlohmann::json::parse(ReadFile(dir_ / "run" / "best.json"));
  EXPECT_EQ(best["episode"]["link"]["update_rate_hz"], 50.0);
  const RunResult again = Run({"simulate", "--robot", "run/robot.yaml", "--controller",
                               "run/best.json", "--duration", "2", "--json"});
  ASSERT_EQ(again.exit_code, 0) << Describe(again);
  const double fitness_cm = best["fitness_cm"].get<double>();
  EXPECT_GT(fitness_cm, 0.0);
  EXPECT_NEAR(JsonNumber(again.out, "distance_cm"), fitness_cm, 1e-12 * fitness_cm);
  const RunResult other =
      Run({"simulate", "--robot", "run/robot.yaml", "--controller", "run/best.json", "--duration",
           "2", "--json", "--update-rate", "1000"});
  ASSERT_EQ(other.exit_code, 0) << Describe(other);
  // an option replaces its field of the run's link alone: the run's goal
  // positions and latency stay
  EXPECT_EQ(nlohmann::json::parse(other.out)["link"]["update_rate_hz"], 1000.0);
  EXPECT_EQ(nlohmann::json::parse(other.out)["link"]["position_steps"], 1024);
  EXPECT_EQ(nlohmann::json::parse(other.out)["link"]["latency_ms"], 20.0);
  EXPECT_NE(JsonNumber(other.out, "distance_cm"), fitness_cm);
  const std::string before = ReadFile(dir_ / "run" / "history.csv");
  ExpectRefused({"evolve", "--resume", "run", "--update-rate", "30"},
                {"--update-rate", "cannot change on --resume"});
  EXPECT_EQ(ReadFile(dir_ / "run" / "history.csv"), before);
}

TEST_F(CliTest, AVersion5ConfigReadsAsThePerfectLink) {
  std::string v5 = SmallEvolveConfig(1);
  v5.replace(v5.find("version: 1"), 10, "version: 5");
  Write("v5.yaml", v5);
  const RunResult r = Run({"evolve", "--config", "v5.yaml", "--out", "run", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(ReadFile(dir_ / "run" / "config.yaml").find("firmware:\n  update_rate_hz: 0"),
            std::string::npos);
  Write("v5-firmware.yaml", v5 + "firmware:\n  update_rate_hz: 50\n");
  ExpectRefused({"evolve", "--config", "v5-firmware.yaml", "--out", "run2"},
                {"v5-firmware.yaml", "'firmware'", "new in version 6"});
  EXPECT_FALSE(fs::exists(dir_ / "run2"));
  std::string v6 = v5;
  v6.replace(v6.find("version: 5"), 10, "version: 6");
  Write("steps1.yaml", v6 + "firmware:\n  position_steps: 1\n");
  ExpectRefused({"evolve", "--config", "steps1.yaml", "--out", "run3"},
                {"steps1.yaml", "firmware.position_steps", "0 (continuous) or [2, 1048576]"});
}

TEST_F(CliTest, AnalyzeFirmwareComparesEachRateWithThePerfectLink) {
  const RunResult r = Run({"analyze", "firmware", "demo", "--duration", "1.5",
                           "--rates", "30,100", "--json", "--out", "fw"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["links"].size(), 5u);  // perfect; 30 Hz, 30 Hz x 1024; 100 Hz, 100 Hz x 1024
  EXPECT_EQ(j["links"][0]["update_rate_hz"], 0.0);
  EXPECT_EQ(j["links"][0]["change"], 0.0);
  EXPECT_EQ(j["links"][0]["max_goal_error_rad"], 0.0);
  EXPECT_EQ(j["links"][1]["update_rate_hz"], 30.0);
  EXPECT_EQ(j["links"][2]["position_steps"], 1024);
  // a slower loop holds each goal longer: its largest error is larger
  EXPECT_GT(j["links"][1]["max_goal_error_rad"].get<double>(),
            j["links"][3]["max_goal_error_rad"].get<double>());
  EXPECT_EQ(CountLines(ReadFile(dir_ / "fw" / "firmware.csv")), 6);
  ExpectRefused({"analyze", "firmware", "demo", "--rates", "30,0"},
                {"--rates", "(0, 1000] Hz"});
}

}  // namespace
}  // namespace tetrabot_cli_test
