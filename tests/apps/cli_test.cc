// End-to-end tests of the tetrabot CLI: the real binary (TETRABOT_CLI) is run
// in a fresh temporary directory per test, and its exit code, stdout, stderr
// and the files it leaves behind are checked.
//
// Bad input must give exit code 2, exactly one line on stderr naming the file,
// the field and (where one applies) the allowed range, and must leave no
// output file and no temporary file behind.
#include <nlohmann/json.hpp>

#include "cli_fixture.h"

namespace {

using namespace tetrabot_cli_test;  // NOLINT(google-build-using-namespace)

// ---------------------------------------------------------------- bad input

TEST_F(CliTest, RobotMissingField) {
  BadRobot("missing-field.robot.yaml", WithoutField(DefaultSpec(), "frame.mass"),
           {"'frame.mass'", "missing"});
}

TEST_F(CliTest, RobotWrongType) {
  BadRobot("wrong-type.robot.yaml", WithField(DefaultSpec(), "frame.mass", "heavy"),
           {"'frame.mass'", "heavy"});
}

TEST_F(CliTest, RobotNegativeMass) {
  BadRobot("negative-mass.robot.yaml", WithField(DefaultSpec(), "frame.mass", "-0.5"),
           {"'frame.mass'", "-0.5", "[0.01, 100] kg"});
}

TEST_F(CliTest, RobotZeroSpringConstant) {
  BadRobot("zero-spring.robot.yaml", WithField(DefaultSpec(), "spring.stiffness", "0"),
           {"'spring.stiffness'", "[3.6, 36000] N/m"});
}

TEST_F(CliTest, RobotNegativeSpringConstant) {
  BadRobot("negative-spring.robot.yaml", WithField(DefaultSpec(), "spring.stiffness", "-360"),
           {"'spring.stiffness'", "-360", "[3.6, 36000] N/m"});
}

TEST_F(CliTest, RobotZeroTimeStep) {
  BadRobot("dt-zero.robot.yaml", WithField(DefaultSpec(), "simulation.dt", "0"),
           {"'simulation.dt'", "[1e-05, 0.02] s"});
}

TEST_F(CliTest, RobotTimeStepTooLarge) {
  BadRobot("dt-large.robot.yaml", WithField(DefaultSpec(), "simulation.dt", "0.05"),
           {"'simulation.dt'", "0.05", "[1e-05, 0.02] s"});
}

TEST_F(CliTest, RobotMalformedYaml) {
  // an unbalanced flow sequence
  BadRobot("malformed.robot.yaml", WithField(DefaultSpec(), "sphere.mass", "[1.392, 2"),
           {"malformed YAML"});
}

TEST_F(CliTest, RobotUnknownField) {
  BadRobot("typo.robot.yaml", WithKeyRenamed(DefaultSpec(), "spring.stiffness", "stifness"),
           {"'spring.stifness'", "unknown field"});
}

TEST_F(CliTest, ControllerGenomeWrongLength) {
  std::string genome;
  for (int i = 0; i < 31; ++i) genome += (i ? ", " : "") + std::string("0.5");
  BadController("short-genome.controller.json",
                "{\"format\": \"tetrabot-controller\", \"version\": 1, \"type\": \"sine-sum\",\n"
                " \"sines_per_motor\": 2,\n \"genome\": [" +
                    genome + "]}\n",
                {"'genome'", "31", "32"});
}

TEST_F(CliTest, ControllerMissingField) {
  const std::string json = Replace(DemoController(), "\"sines_per_motor\": 2,", "");
  BadController("no-sines.controller.json", json, {"'sines_per_motor'", "missing"});
}

TEST_F(CliTest, ControllerWrongType) {
  const std::string json =
      Replace(DemoController(), "\"frequency\": 19.76160713290436", "\"frequency\": \"fast\"");
  BadController("string-frequency.controller.json", json,
                {"'terms[0][0].frequency'", "expected a number"});
}

TEST_F(CliTest, ControllerMalformedJson) {
  const std::string demo = DemoController();
  BadController("truncated.controller.json", demo.substr(0, demo.size() / 2), {"malformed JSON"});
}

TEST_F(CliTest, DtZeroOnCommandLine) {
  ExpectBadInput({"simulate", "--controller", "demo", "--dt", "0"}, {"--dt", "[1e-05, 0.02] s"});
}

TEST_F(CliTest, DtTooLargeOnCommandLine) {
  ExpectBadInput({"simulate", "--controller", "demo", "--dt", "0.03"},
                 {"--dt", "0.03", "[1e-05, 0.02] s"});
}

TEST_F(CliTest, PermuteNotAPermutation) {
  ExpectBadInput({"simulate", "--controller", "demo", "--permute", "0,0,1,2"},
                 {"--permute", "permutation"});
}

// Issue 19's silent acceptances, each now one line and exit 2: a step too
// small to mean anything (it gave a "healthy" episode of 0 steps and 0.00 cm
// with exit 0), a positive-only field at 1e-300, a step the contact cannot
// take, and episodes of less than one or more than ten million steps.
TEST_F(CliTest, MeaninglessTimeStepsAndExtremeValuesAreRefused) {
  BadRobot("tiny-dt.yaml", WithField(DefaultSpec(), "simulation.dt", "1e-300"),
           {"'simulation.dt'", "allowed [1e-05"});
  BadRobot("light.yaml", WithField(DefaultSpec(), "sphere.mass", "1e-300"),
           {"'sphere.mass'", "allowed [0.01"});
  BadRobot("hard-floor.yaml", WithField(DefaultSpec(), "contact.stiffness", "1e8"),
           {"'simulation.dt'", "too long for the contact", "allowed [1e-05"});
  ExpectBadInput({"simulate", "--controller", "demo", "--dt", "0.01"},
                 {"--dt", "too long for the contact", "allowed [1e-05, 0.00663"});
  ExpectBadInput({"simulate", "--controller", "demo", "--duration", "1e-4"},
                 {"--duration", "0.1 steps", "allowed [1, 1e+07] steps"});
  ExpectBadInput({"simulate", "--controller", "demo", "--duration", "20000"},
                 {"--duration", "allowed [1, 1e+07] steps"});
  // a hand-written controller faster than the step resolves (8 steps a
  // period): pi/4/0.001 = 785 rad/s
  std::string fast = SourceFile("scenarios/demo.controller.json");
  const std::string f0 = "\"frequency\": 19.76160713290436";
  ASSERT_NE(fast.find(f0), std::string::npos);
  fast.replace(fast.find(f0), f0.size(), "\"frequency\": 3000");
  BadController("fast.controller.json", fast,
                {"'terms[0][0].frequency'", "3000 rad/s", "allowed [0, 785.3981633974482] rad/s"});
}

TEST_F(CliTest, NonexistentControllerFile) {
  ExpectBadInput({"simulate", "--controller", "no-such.controller.json"},
                 {"no-such.controller.json"});
}

TEST_F(CliTest, TrajectoryInNonexistentDirectory) {
  const RunResult r =
      Run({"simulate", "--controller", "demo", "--trajectory", "no-such-dir/out.csv"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_EQ(r.out, "") << Describe(r);
  ExpectOneLine(r.err);
  EXPECT_NE(r.err.find("no-such-dir/out.csv"), std::string::npos) << r.err;
  EXPECT_TRUE(Listing().empty()) << "the CLI created files or directories";
}

// ---------------------------------------------------------------- good paths

TEST_F(CliTest, DefaultSpecRoundTrips) {
  Write("default.robot.yaml", DefaultSpec());
  const RunResult builtin = Run({"robot", "show", "--json"});
  const RunResult loaded = Run({"robot", "show", "--robot", "default.robot.yaml", "--json"});
  ASSERT_EQ(builtin.exit_code, 0) << Describe(builtin);
  ASSERT_EQ(loaded.exit_code, 0) << Describe(loaded);
  EXPECT_EQ(loaded.err, "");
  EXPECT_FALSE(builtin.out.empty());
  EXPECT_EQ(loaded.out, builtin.out);
}

TEST_F(CliTest, ExtendsDefaultChangesOnlyWhatItGives) {
  Write("stiffer.robot.yaml",
        "format: tetrabot-robot\nversion: 1\nextends: default\nspring:\n  stiffness: 500\n");
  const RunResult builtin = Run({"robot", "show", "--json"});
  const RunResult r = Run({"robot", "show", "--robot", "stiffer.robot.yaml", "--json"});
  ASSERT_EQ(builtin.exit_code, 0) << Describe(builtin);
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_EQ(r.err, "");
  EXPECT_DOUBLE_EQ(JsonNumber(builtin.out, "stiffness_N_per_m"), 360.0);
  EXPECT_DOUBLE_EQ(JsonNumber(r.out, "stiffness_N_per_m"), 500.0);
  // everything else comes from the default
  EXPECT_EQ(JsonRaw(r.out, "name"), JsonRaw(builtin.out, "name"));
  EXPECT_EQ(JsonNumber(r.out, "mass_kg"), JsonNumber(builtin.out, "mass_kg"));
  EXPECT_EQ(JsonNumber(r.out, "rest_length_m"), JsonNumber(builtin.out, "rest_length_m"));
  EXPECT_EQ(JsonNumber(r.out, "dt_s"), JsonNumber(builtin.out, "dt_s"));
}

TEST_F(CliTest, SimulateDemoIsHealthyAndMoves) {
  const std::string json = SimulateJson({});
  EXPECT_EQ(JsonRaw(json, "healthy"), "true") << json;
  EXPECT_GT(JsonNumber(json, "distance_cm"), 0.0) << json;
  EXPECT_TRUE(Listing().empty());
}

// --engine: the JSON names it; an unknown engine is one line listing the
// engines (exit 2), and nothing is written. With MuJoCo built, its episode is
// bit-identical in two processes and is not ODE's.
TEST_F(CliTest, SimulateChoosesTheEngine) {
  const std::string ode = SimulateJson({"--engine", "ode"});
  EXPECT_EQ(JsonRaw(ode, "engine"), "\"ode\"") << ode;
  EXPECT_EQ(SimulateJson({}), ode) << "ODE is the default";
  RunResult r = Run({"simulate", "--controller", "demo", "--engine", "bullet", "--replay",
                     "a.replay.json"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  ExpectOneLine(r.err);
  EXPECT_NE(r.err.find("--engine: 'bullet' is not allowed, allowed ode, mujoco, native"), std::string::npos)
      << r.err;
  EXPECT_TRUE(Listing().empty());
#ifdef TETRABOT_HAVE_MUJOCO
  const std::string mujoco = SimulateJson({"--engine", "mujoco"});
  EXPECT_EQ(JsonRaw(mujoco, "engine"), "\"mujoco\"") << mujoco;
  EXPECT_EQ(JsonRaw(mujoco, "healthy"), "true") << mujoco;
  EXPECT_GT(JsonNumber(mujoco, "distance_cm"), 10.0) << mujoco;
  EXPECT_NE(JsonNumber(mujoco, "distance_cm"), JsonNumber(ode, "distance_cm"));
  EXPECT_EQ(SimulateJson({"--engine", "mujoco"}), mujoco) << "another process, the same bits";
#else
  r = Run({"simulate", "--controller", "demo", "--engine", "mujoco"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  ExpectOneLine(r.err);
  EXPECT_NE(r.err.find("libmujoco-dev"), std::string::npos) << r.err;
#endif
}

// A key written twice is refused in every kind of file the tool reads, in
// one line naming the file, the key and where it is (exit 2); the reader
// never keeps one of the two values silently.
TEST_F(CliTest, ADuplicatedKeyIsRefusedInEveryFile) {
  struct Case {
    std::string file, text;
    std::vector<std::string> args;
    std::string must;
  };
  std::string controller = DemoController();
  controller.replace(controller.find("\"format\""), 0, "\"version\": 1, ");
  const std::vector<Case> cases{
      {"r.yaml", "extends: default\nspring:\n  stiffness: 360\n  stiffness: 36\n",
       {"simulate", "--robot", "r.yaml", "--controller", "demo"},
       "r.yaml:4: key 'stiffness' appears twice (in 'spring')"},
      {"e.yaml", "format: tetrabot-evolve\nversion: 3\nextends: default\nseed: 1\nseed: 2\n",
       {"evolve", "--config", "e.yaml", "--out", "run", "--quiet"},
       "e.yaml:5: key 'seed' appears twice"},
      {"x.yaml",
       "format: tetrabot-experiment\nversion: 1\nname: x\nname: y\nkind: robot\n",
       {"experiment", "x.yaml", "--out", "out", "--quiet"},
       "x.yaml:4: key 'name' appears twice"},
      {"c.json", controller,
       {"simulate", "--controller", "c.json"},
       "c.json: key 'version' appears twice"},
  };
  for (const Case& c : cases) {
    Write(c.file, c.text);
    const RunResult r = Run(c.args);
    EXPECT_EQ(r.exit_code, 2) << Describe(r);
    ExpectOneLine(r.err);
    EXPECT_NE(r.err.find(c.must), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "run")) << c.file;
    EXPECT_FALSE(fs::exists(dir_ / "out")) << c.file;
  }
  // files the tool wrote, then edited: a replay, a checkpoint, a result record
  const auto twice = [&](const std::string& file, const std::string& key) {
    std::string text = ReadFile(dir_ / file);
    const size_t at = text.find('{') + 1;
    const size_t value = text.find("\"" + key + "\"");
    const size_t end = text.find_first_of(",}", text.find(':', value));
    text.insert(at, text.substr(value, end - value) + ",");
    Write(file, text);
  };
  RunResult r = Run({"simulate", "--controller", "demo", "--duration", "0.5", "--replay", "a.json"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  twice("a.json", "title");
  r = Run({"view", "a.json", "-o", "page.html"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("a.json: key 'title' appears twice"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "page.html"));
  Write("small.yaml",
        "format: tetrabot-evolve\nversion: 3\nextends: default\nsines_per_motor: 1\n"
        "duration: 1.0\nga:\n  population: 8\n  survivors: 4\ncache_capacity: 16\n"
        "stop:\n  max_generations: 1\n");
  r = Run({"evolve", "--config", "small.yaml", "--out", "ok", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  twice("ok/checkpoint.json", "elapsed_s");
  r = Run({"evolve", "--resume", "ok", "--max-generations", "2", "--quiet"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("checkpoint.json: key 'elapsed_s' appears twice"), std::string::npos)
      << r.err;
  twice("ok/result.json", "generations");
  r = Run({"report", "ok"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("result.json: key 'generations' appears twice"), std::string::npos)
      << r.err;
}

TEST_F(CliTest, PaperLiteralServoDoesNotMove) {
  // the paper's literal 1.130 rad/s servo cannot excite the resonance
  const std::string json = SimulateJson({"--robot", "paper-literal-servo"});
  EXPECT_EQ(JsonRaw(json, "healthy"), "true") << json;
  EXPECT_LT(JsonNumber(json, "distance_cm"), 1.0) << json;
}

TEST_F(CliTest, TrajectoryCsv) {
  const RunResult r = Run({"simulate", "--controller", "demo", "--trajectory", "out.csv"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(Listing(), std::set<std::string>{"out.csv"}) << "stray files";
  const auto lines = Split(ReadFile(dir_ / "out.csv"), '\n');
  ASSERT_FALSE(lines.empty());
  const auto header = Split(lines[0], ',');
  std::vector<std::string> want{"t"};
  for (const char* c : {"x", "y", "z", "qw", "qx", "qy", "qz"})
    want.push_back(std::string("frame_") + c);
  for (const char* c : {"x", "y", "z", "qw", "qx", "qy", "qz"})
    want.push_back(std::string("sphere_") + c);
  for (const char* c : {"angle", "setpoint"}) {
    for (int i = 0; i < 4; ++i) want.push_back("motor" + std::to_string(i) + "_" + c);
  }
  for (const char* c : {"length", "force"}) {
    for (int i = 0; i < 4; ++i) want.push_back("spring" + std::to_string(i) + "_" + c);
  }
  want.push_back("frame_contacts");
  EXPECT_EQ(header.front(), "t");
  for (const auto& col : want) {
    EXPECT_NE(std::find(header.begin(), header.end(), col), header.end())
        << "no column " << col << " in header: " << lines[0];
  }
  // 7.5 s at 1 ms: t = 0, 0.001, ..., 7.5
  ASSERT_EQ(lines.size(), 1u + 7501u);
  for (size_t i = 1; i < lines.size(); ++i) {
    const auto cells = Split(lines[i], ',');
    ASSERT_EQ(cells.size(), header.size()) << "row " << i << ": " << lines[i];
    ASSERT_NEAR(std::strtod(cells[0].c_str(), nullptr), 0.001 * static_cast<double>(i - 1), 1e-9)
        << "row " << i;
  }
}

// Cycling the base motors rotates the gait by 120 degrees only where the
// robot is 3-fold symmetric; the top motor's disk swings in one vertical
// plane and breaks that symmetry (see tests/sim/episode_test.cc,
// PermutingBaseMotorsRotatesTheGait, and the README). The mirror symmetry
// below is exact.
TEST_F(CliTest, SwappingMotors2And3MirrorsGait) {
  // The model is symmetric under the mirror y -> -y (the x-z plane holds the
  // top vertex, base vertex 1 and the top motor's disk, and swaps base
  // vertices 2 and 3): swapping channels 2 and 3 mirrors the gait.
  for (const auto& [p, q] : std::vector<std::pair<std::string, std::string>>{
           {"0,1,2,3", "0,1,3,2"}, {"0,2,3,1", "0,2,1,3"}, {"0,3,1,2", "0,3,2,1"}}) {
    const std::string a = SimulateJson({"--permute", p});
    const std::string b = SimulateJson({"--permute", q});
    EXPECT_NEAR(JsonNumber(b, "distance_cm"), JsonNumber(a, "distance_cm"), 1e-6) << p << " " << q;
    EXPECT_NEAR(AngleGap(JsonNumber(b, "heading_deg"), -JsonNumber(a, "heading_deg")), 0.0, 1e-3)
        << p << " " << q;
    EXPECT_NEAR(JsonNumber(b, "yaw_deg"), -JsonNumber(a, "yaw_deg"), 1e-3) << p << " " << q;
  }
}

TEST_F(CliTest, TrajectoryIsDeterministicAcrossProcesses) {
  const RunResult a = Run({"simulate", "--controller", "demo", "--trajectory", "a.csv"});
  const RunResult b = Run({"simulate", "--controller", "demo", "--trajectory", "b.csv"});
  ASSERT_EQ(a.exit_code, 0) << Describe(a);
  ASSERT_EQ(b.exit_code, 0) << Describe(b);
  const std::string ta = ReadFile(dir_ / "a.csv");
  const std::string tb = ReadFile(dir_ / "b.csv");
  EXPECT_GT(ta.size(), 100000u);
  EXPECT_TRUE(ta == tb) << "a.csv and b.csv differ (" << ta.size() << " vs " << tb.size()
                        << " bytes)";
  EXPECT_EQ(Listing(), (std::set<std::string>{"a.csv", "b.csv"}));
}

}  // namespace

// ---------------------------------------------------------------- evolve

TEST_F(CliTest, EvolveRefusesANonEmptyRunDirectoryAndLeavesItAlone) {
  fs::create_directories(dir_ / "busy");
  Write("busy/notes.txt", "my notes");
  const RunResult r = Run({"evolve", "--out", "busy", "--quiet"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  ExpectOneLine(r.err);
  EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;
  EXPECT_EQ(ReadFile(dir_ / "busy/notes.txt"), "my notes");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "busy"), fs::directory_iterator()), 1);
}

TEST_F(CliTest, EvolveBadConfigNamesTheFieldAndWritesNothing) {
  struct Case {
    std::string yaml_tail;
    std::vector<std::string> args;
    std::string must;
  };
  const std::string head = "format: tetrabot-evolve\nversion: 1\nextends: default\n";
  const Case cases[] = {
      {"ga:\n  mutation_rate: 1.5\n",
       {},
       "'ga.mutation_rate': 1.5 is out of range, allowed [0, 1]"},
      {"ga:\n  population: 1\n", {}, "'ga.population'"},
      {"ga:\n  survivors: 49\n", {}, "'ga.survivors'"},
      {"algorithm: annealing\n",
       {},
       "'algorithm': 'annealing' is not allowed, allowed ga, hillclimb"},
      {"", {"--algorithm", "annealing"}, "'algorithm'"},
      {"ga:\n  mutatoin_rate: 0.1\n", {}, "unknown field 'ga.mutatoin_rate'"},
  };
  for (const Case& c : cases) {
    Write("evolve.yaml", head + c.yaml_tail);
    std::vector<std::string> args{"evolve", "--config", "evolve.yaml", "--out", "run", "--quiet"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const RunResult r = Run(args);
    EXPECT_EQ(r.exit_code, 2) << Describe(r);
    ExpectOneLine(r.err);
    EXPECT_NE(r.err.find(c.must), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "run")) << "a run directory was created for bad input";
  }
}

TEST_F(CliTest, EvolveResumeWithOtherSinesIsRefusedAndTheRunUntouched) {
  Write("evolve.yaml", SmallEvolveConfig(1));
  RunResult r = Run({"evolve", "--config", "evolve.yaml", "--out", "run", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  const std::string checkpoint = ReadFile(dir_ / "run/checkpoint.json");
  const std::string history = ReadFile(dir_ / "run/history.csv");
  r = Run({"evolve", "--resume", "run", "--sines", "3", "--quiet"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  ExpectOneLine(r.err);
  EXPECT_NE(r.err.find("--sines"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sines_per_motor 1"), std::string::npos) << r.err;
  EXPECT_EQ(ReadFile(dir_ / "run/checkpoint.json"), checkpoint);
  EXPECT_EQ(ReadFile(dir_ / "run/history.csv"), history);
}

// Fitness of two engines is never mixed in one run: a resume with another
// --engine, or a checkpoint whose engine is not the config's, is refused in
// one line (exit 2) and the run is untouched.
TEST_F(CliTest, EvolveResumeWithAnotherEngineIsRefusedAndTheRunUntouched) {
  Write("evolve.yaml", SmallEvolveConfig(1));
  RunResult r = Run({"evolve", "--config", "evolve.yaml", "--out", "run", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(r.out.find("engine      ode"), std::string::npos) << r.out;
  EXPECT_NE(ReadFile(dir_ / "run/checkpoint.json").find("\"engine\":\"ode\""), std::string::npos);
  const std::string checkpoint = ReadFile(dir_ / "run/checkpoint.json");
  const std::string history = ReadFile(dir_ / "run/history.csv");
  r = Run({"evolve", "--resume", "run", "--engine", "mujoco", "--quiet"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  ExpectOneLine(r.err);
  EXPECT_NE(r.err.find("--engine"), std::string::npos) << r.err;
  EXPECT_EQ(ReadFile(dir_ / "run/checkpoint.json"), checkpoint);
  EXPECT_EQ(ReadFile(dir_ / "run/history.csv"), history);
  // a checkpoint that says another engine than the run's config (sealed
  // again, so that its checksum does not refuse it first)
  auto other = nlohmann::json::parse(checkpoint);
  other["engine"] = "mujoco";
  Write("run/checkpoint.json", Resealed(other));
  r = Run({"evolve", "--resume", "run", "--quiet"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  ExpectOneLine(r.err);
  EXPECT_NE(r.err.find("checkpoint.json: field 'engine'"), std::string::npos) << r.err;
  EXPECT_EQ(ReadFile(dir_ / "run/history.csv"), history);
  // an unknown engine lists the engines
  r = Run({"evolve", "--engine", "bullet", "--out", "new", "--quiet"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  ExpectOneLine(r.err);
  EXPECT_NE(r.err.find("--engine: 'bullet' is not allowed, allowed ode, mujoco, native"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "new"));
}

// --verify-engine: an unknown name, for evolve and experiment, is one line
// naming the option and listing the engines (exit 2), and nothing is written.
TEST_F(CliTest, VerifyEngineUnknownNameIsRefusedInOneLine) {
  Write("evolve.yaml", SmallEvolveConfig(1));
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"evolve", "--config", "evolve.yaml", "--out", "run", "--quiet",
                                 "--verify-engine", "bullet"},
        std::vector<std::string>{
            "experiment", std::string(TETRABOT_SOURCE_DIR) + "/experiments/optimisers.yaml",
            "--out", "out", "--scale", "tiny", "--quiet", "--verify-engine", "bullet"}}) {
    const RunResult r = Run(args);
    EXPECT_EQ(r.exit_code, 2) << Describe(r);
    EXPECT_EQ(r.out, "") << Describe(r);
    ExpectOneLine(r.err);
    EXPECT_NE(r.err.find("--verify-engine: 'bullet' is not allowed, allowed ode"),
              std::string::npos)
        << r.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "run"));
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// evolve --verify-engine ode on an ODE run: result.json's verify block gives
// the best's fitness exactly as the run scored it, verify.json every member,
// the summary prints both, and the report shows both engines' values.
TEST_F(CliTest, EvolveVerifyEngineRecordsBothValuesAndTheReportShowsThem) {
  Write("evolve.yaml", SmallEvolveConfig(2));
  RunResult r = Run(
      {"evolve", "--config", "evolve.yaml", "--out", "run", "--quiet", "--verify-engine", "ode"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(r.out.find("verified    best"), std::string::npos) << r.out;
  const auto result = nlohmann::json::parse(ReadFile(dir_ / "run/result.json"));
  ASSERT_TRUE(result.contains("verify")) << result.dump(2);
  const auto& v = result.at("verify");
  EXPECT_EQ(v.at("engine"), "ode");
  EXPECT_EQ(v.at("best").at("fitness_cm"), result.at("best_fitness_cm"));
  EXPECT_EQ(v.at("best").at("run_fitness_cm"), result.at("best_fitness_cm"));
  EXPECT_EQ(v.at("population").at("count"), 8);
  const auto members = nlohmann::json::parse(ReadFile(dir_ / "run/verify.json")).at("members");
  ASSERT_EQ(members.size(), 8u);
  for (const auto& m : members) EXPECT_EQ(m.at("fitness_cm"), m.at("run_fitness_cm"));
  r = Run({"report", "run"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  const std::string md = ReadFile(dir_ / "run/report.md");
  EXPECT_NE(md.find("## Verified in ode"), std::string::npos) << md;
  EXPECT_NE(md.find("| quantity | in ode (the run) | in ode |"), std::string::npos) << md;
  // a resume keeps it: the checkpoint records it
  EXPECT_NE(ReadFile(dir_ / "run/checkpoint.json").find("\"verify_engine\":\"ode\""),
            std::string::npos);
  r = Run({"evolve", "--resume", "run", "--max-generations", "3", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(r.out.find("verified    best"), std::string::npos) << r.out;
}

// A MuJoCo run's best.json names its engine, and simulate replays it there
// to its recorded fitness exactly; --engine ode evaluates it in ODE instead.
#ifdef TETRABOT_HAVE_MUJOCO
TEST_F(CliTest, AMujocoRunsBestReplaysInMujocoToItsFitness) {
  Write("evolve.yaml", SmallEvolveConfig(2));
  RunResult r = Run({"evolve", "--config", "evolve.yaml", "--engine", "mujoco", "--out", "run",
                     "--quiet", "--threads", "2"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(r.out.find("engine      mujoco"), std::string::npos) << r.out;
  EXPECT_NE(ReadFile(dir_ / "run/config.yaml").find("\nengine: mujoco "), std::string::npos);
  EXPECT_NE(ReadFile(dir_ / "run/result.json").find("\"engine\": \"mujoco\""), std::string::npos);
  const std::string best = ReadFile(dir_ / "run/best.json");
  EXPECT_NE(best.find("\"engine\": \"mujoco\""), std::string::npos) << best;
  const double fitness_cm = JsonNumber(best, "fitness_cm");
  const auto simulate = [&](std::vector<std::string> extra) {
    std::vector<std::string> args{"simulate", "--controller", "run/best.json", "--duration", "2",
                                  "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult s = Run(args);
    EXPECT_EQ(s.exit_code, 0) << Describe(s);
    return s.out;
  };
  const std::string in_mujoco = simulate({});
  EXPECT_EQ(JsonRaw(in_mujoco, "engine"), "\"mujoco\"") << in_mujoco;
  EXPECT_EQ(JsonNumber(in_mujoco, "distance_cm"), fitness_cm);
  const std::string in_ode = simulate({"--engine", "ode"});
  EXPECT_EQ(JsonRaw(in_ode, "engine"), "\"ode\"");
  EXPECT_NE(JsonNumber(in_ode, "distance_cm"), fitness_cm);
  // and the run resumes in MuJoCo only
  r = Run({"evolve", "--resume", "run", "--engine", "ode", "--quiet"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_NE(r.err.find("--engine: 'ode' differs from the resumed run's 'mujoco'"),
            std::string::npos)
      << r.err;
}
#endif

namespace {

// Kills the process `pid` with SIGKILL once `file` has `lines` lines (within
// 60 s); fails if it could not be started, or ended before it was killed.
::testing::AssertionResult KilledOnceWritten(pid_t pid, const fs::path& file, int lines) {
  if (pid < 0) return ::testing::AssertionFailure() << "not started";
  const auto start = std::chrono::steady_clock::now();
  while (CountLines(ReadFile(file)) < lines) {
    if (std::chrono::steady_clock::now() - start > std::chrono::seconds(60)) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
      return ::testing::AssertionFailure() << file << " did not reach " << lines << " lines";
    }
    usleep(1000);
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFSIGNALED(status)) {
    return ::testing::AssertionFailure() << "the run ended before it could be killed";
  }
  return ::testing::AssertionSuccess();
}

}  // namespace

TEST_F(CliTest, EvolveKilledAtAnyMomentResumesToTheIdenticalResult) {
  Write("evolve.yaml", SmallEvolveConfig(16));
  RunResult whole =
      Run({"evolve", "--config", "evolve.yaml", "--out", "whole", "--quiet", "--threads", "2"});
  ASSERT_EQ(whole.exit_code, 0) << Describe(whole);
  EXPECT_NE(whole.out.find("stopped     generation-cap after 16 generations"), std::string::npos)
      << whole.out;

  // the same run, killed with SIGKILL once a few generations are written
  const pid_t pid =
      Start({"evolve", "--config", "evolve.yaml", "--out", "killed", "--quiet", "--threads", "2"});
  ASSERT_TRUE(KilledOnceWritten(pid, dir_ / "killed/history.csv", 4));  // header + 3 rows
  EXPECT_FALSE(fs::exists(dir_ / "killed/result.json"));
  const RunResult resumed = Run({"evolve", "--resume", "killed", "--quiet", "--threads", "1"});
  ASSERT_EQ(resumed.exit_code, 0) << Describe(resumed);
  for (const char* f :
       {"history.csv", "best.json", "population.json", "config.yaml", "robot.yaml"}) {
    EXPECT_EQ(ReadFile(dir_ / "killed" / f), ReadFile(dir_ / "whole" / f)) << f;
  }
  for (const auto& e : fs::directory_iterator(dir_ / "killed")) {
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  }
  // the best controller replays with simulate to the recorded distance
  const std::string best = ReadFile(dir_ / "whole/best.json");
  const RunResult replay = Run({"simulate", "--robot", "whole/robot.yaml", "--controller",
                                "whole/best.json", "--duration", "2", "--json"});
  ASSERT_EQ(replay.exit_code, 0) << Describe(replay);
  EXPECT_NEAR(JsonNumber(replay.out, "distance_cm"), JsonNumber(best, "fitness_cm"), 1e-9);
}

// pagmo2's algorithms, each killed with SIGKILL mid-run and resumed with
// another thread count: the files are those of the run that never stopped
// (pagmo's algorithm and population saved with Boost inside the checkpoint).
TEST_F(CliTest, PagmoAlgorithmsKilledMidRunResumeToTheIdenticalResult) {
  for (const std::string algorithm : {"cmaes", "xnes", "de", "sade", "pso_gen", "nsga2"}) {
    SCOPED_TRACE(algorithm);
    Write(algorithm + ".yaml",
          "format: tetrabot-evolve\nversion: 5\nextends: default\nalgorithm: " + algorithm +
              "\nsines_per_motor: 1\nduration: 2.0\ncache_capacity: 32\ncmaes:\n  population: "
              "8\nxnes:\n  population: 8\nde:\n  population: 8\nsade:\n  population: 8\n"
              "pso_gen:\n  population: 8\nnsga2:\n  population: 8\nstop:\n  max_generations: 10\n");
    const std::string whole = algorithm + "-whole", killed = algorithm + "-killed";
    const RunResult w = Run({"evolve", "--config", algorithm + ".yaml", "--out", whole, "--quiet",
                             "--threads", "2"});
    ASSERT_EQ(w.exit_code, 0) << Describe(w);
    const pid_t pid = Start({"evolve", "--config", algorithm + ".yaml", "--out", killed,
                             "--quiet", "--threads", "2"});
    ASSERT_TRUE(KilledOnceWritten(pid, dir_ / killed / "history.csv", 4));  // header + 3 rows
    const RunResult resumed = Run({"evolve", "--resume", killed, "--quiet", "--threads", "1"});
    ASSERT_EQ(resumed.exit_code, 0) << Describe(resumed);
    for (const char* f : {"history.csv", "best.json", "population.json", "config.yaml"}) {
      EXPECT_EQ(ReadFile(dir_ / killed / f), ReadFile(dir_ / whole / f)) << f;
    }
    if (algorithm == "nsga2") {
      EXPECT_EQ(ReadFile(dir_ / killed / "front.json"), ReadFile(dir_ / whole / "front.json"));
      // the report draws the front, lists its gaits and names the fastest within 3 W
      const RunResult report = Run({"report", whole});
      ASSERT_EQ(report.exit_code, 0) << Describe(report);
      const std::string md = ReadFile(dir_ / whole / "report.md");
      EXPECT_NE(md.find("## Pareto front: distance against power"), std::string::npos);
      EXPECT_NE(md.find("| gait | distance (cm) | speed (m/min) | power (W) |"), std::string::npos);
      EXPECT_TRUE(md.find("The fastest gait of the front at or below the prototype's 3.00 W") !=
                      std::string::npos ||
                  md.find("No gait of the front draws 3.00 W or less") != std::string::npos);
      EXPECT_TRUE(fs::exists(dir_ / whole / "figures/front.svg"));
    }
    EXPECT_EQ(CountLines(ReadFile(dir_ / whole / "history.csv")), 12);  // header + 0..10
  }
}

namespace {

// result.json without its wall-time line (elapsed_s differs between runs).
std::string WithoutElapsed(const std::string& json) {
  std::string out;
  for (const std::string& line : Split(json, '\n')) {
    if (line.find("\"elapsed_s\"") == std::string::npos) out += line + "\n";
  }
  return out;
}

}  // namespace

// The evolve main job (the default config) for seed 1, cut to one generation,
// against the files committed for it (tests/data/README.md): any change to
// the GA, the evaluator, the physics or the run directory's formats shows.
TEST_F(CliTest, EvolveMainJobSeed1IsByteIdenticalToItsCommittedFiles) {
  const RunResult r = Run({"evolve", "--seed", "1", "--max-generations", "1", "--threads", "2",
                           "--quiet", "--out", "run"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  for (const char* f : {"history.csv", "best.json", "population.json", "config.yaml"}) {
    EXPECT_EQ(ReadFile(dir_ / "run" / f), SourceFile(std::string("tests/data/evolve-seed1/") + f))
        << f;
  }
  EXPECT_EQ(WithoutElapsed(ReadFile(dir_ / "run/result.json")),
            SourceFile("tests/data/evolve-seed1/result.json"));
}

// A run directory of config version 1 (whose hill climber mutates with the
// ga section's settings) continues as the program that made it continued it.
TEST_F(CliTest, EvolveResumesAVersion1RunDirectoryBitForBit) {
  const fs::path data = fs::path(TETRABOT_SOURCE_DIR) / "tests/data/evolve-v1-resume";
  fs::copy(data / "before", dir_ / "run");
  ASSERT_NE(ReadFile(dir_ / "run/config.yaml").find("version: 1\n"), std::string::npos);
  const RunResult r =
      Run({"evolve", "--resume", "run", "--max-generations", "10", "--threads", "2", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(r.out.find("stopped     generation-cap after 10 generations"), std::string::npos)
      << r.out;
  for (const char* f : {"history.csv", "best.json", "population.json", "config.yaml"}) {
    EXPECT_EQ(ReadFile(dir_ / "run" / f), ReadFile(data / "after" / f)) << f;
  }
  EXPECT_EQ(WithoutElapsed(ReadFile(dir_ / "run/result.json")),
            ReadFile(data / "after/result.json"));
}

// ---------------------------------------------------------------- analyze power

TEST_F(CliTest, AnalyzePowerDemoJsonHasTheTableAndTheBattery) {
  const RunResult r = Run({"analyze", "power", "demo", "--json"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(Listing(), std::set<std::string>{}) << "nothing is written without --out";
  EXPECT_EQ(JsonRaw(r.out, "controller"), "\"demo\"");
  EXPECT_DOUBLE_EQ(JsonNumber(r.out, "duration_s"), 20.0);
  const double standing = JsonNumber(r.out, "standing_power_w");
  EXPECT_DOUBLE_EQ(standing, 0.77);
  const double mean = JsonNumber(r.out, "mean_power_w");  // the first row: demo
  EXPECT_TRUE(std::isfinite(mean));
  EXPECT_GT(mean, standing);
  const double cot = JsonNumber(r.out, "cost_of_transport");
  EXPECT_TRUE(std::isfinite(cot) && cot > 0) << cot;
  EXPECT_NEAR(JsonNumber(r.out, "battery_life_h"), 66.0 / mean, 1e-6 * 66.0 / mean);
  for (const char* key : {"motor_mean_power_w", "distance_m", "speed_m_per_min", "energy_j",
                          "motor_cost_of_transport", "table_iii"}) {
    EXPECT_NE(r.out.find(std::string("\"") + key + "\""), std::string::npos) << key;
  }
  // the "not moving" row, at exactly the standing power
  const auto rest = r.out.find("\"controller\": \"not moving\"");
  ASSERT_NE(rest, std::string::npos) << r.out;
  EXPECT_DOUBLE_EQ(JsonNumber(r.out.substr(rest), "mean_power_w"), 0.77);
  EXPECT_EQ(JsonRaw(r.out.substr(rest), "cost_of_transport"), "null");
  // the batteries: two 15 V, 2200 mAh packs, 66 W*h; 22 h at the paper's 3.00 W
  EXPECT_DOUBLE_EQ(JsonNumber(r.out, "energy_wh"), 66.0);
  EXPECT_NEAR(JsonNumber(r.out, "life_at_paper_average_h"), 22.0, 1e-9);
  EXPECT_DOUBLE_EQ(JsonNumber(r.out, "claimed_battery_life_h"), 22.0);
  EXPECT_DOUBLE_EQ(JsonNumber(r.out, "average_power_w"), 3.0);
}

TEST_F(CliTest, AnalyzePowerTableShowsThePapersTableIII) {
  const RunResult r = Run({"analyze", "power", "demo", "--duration", "2"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_EQ(r.err, "");
  for (const char* s : {"not moving", "Table III", "3.06", "2.86", "3.11", "0.77", "(W)", "(m/min)",
                        "(h)", "66.0 W*h", "22.0 h", "claims 22 h"}) {
    EXPECT_NE(r.out.find(s), std::string::npos) << "'" << s << "' missing in:\n" << r.out;
  }
}

TEST_F(CliTest, AnalyzePowerNonexistentControllerIsOneLineExitTwo) {
  const RunResult r = Run({"analyze", "power", "nonexistent.json"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_EQ(r.out, "");
  ExpectOneLine(r.err);
  EXPECT_NE(r.err.find("nonexistent.json"), std::string::npos) << r.err;
  EXPECT_EQ(Listing(), std::set<std::string>{});
}

TEST_F(CliTest, AnalyzePowerBadArgumentsAreOneLineExitTwo) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"analyze", "power", "demo", "--duration", "0"},
        std::vector<std::string>{"analyze", "power", "demo", "--duration", "-1"},
        std::vector<std::string>{"analyze", "power", "demo", "--duration", "1e9"},
        std::vector<std::string>{"analyze", "power"},
        std::vector<std::string>{"analyze", "power", "demo", "--robot", "nonexistent.yaml"}}) {
    const RunResult r = Run(args);
    EXPECT_EQ(r.exit_code, 2) << args.back() << "\n" << Describe(r);
    EXPECT_EQ(r.out, "");
    ExpectOneLine(r.err);
  }
  const RunResult r = Run({"analyze", "power", "demo", "--duration", "0", "--out", "figs"});
  EXPECT_NE(r.err.find("--duration"), std::string::npos) << r.err;
  EXPECT_EQ(Listing(), std::set<std::string>{}) << "bad input must write nothing";
}

TEST_F(CliTest, AnalyzePowerOutWritesCsvAndSvgOnlyInsideTheDirectory) {
  const RunResult r =
      Run({"analyze", "power", "demo", "--duration", "2", "--json", "--out", "figs/power"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_EQ(Listing(), std::set<std::string>{"figs"});
  std::set<std::string> written;
  for (const auto& e : fs::recursive_directory_iterator(dir_ / "figs")) {
    if (e.is_regular_file()) written.insert(fs::relative(e.path(), dir_).string());
  }
  EXPECT_EQ(written, (std::set<std::string>{"figs/power/power.csv", "figs/power/power.svg",
                                            "figs/power/power_series.csv"}));
  const std::string csv = ReadFile(dir_ / "figs/power/power.csv");
  EXPECT_EQ(csv.rfind("controller,sines_per_motor,healthy,mean_power_w,", 0), 0u) << csv;
  EXPECT_NE(csv.find("\ndemo,2,1,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nnot moving,0,1,0.770000,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\npaper gait 2,1,,2.860000"), std::string::npos) << csv;
  const std::string series = ReadFile(dir_ / "figs/power/power_series.csv");
  EXPECT_EQ(series.rfind("controller,t_s,power_w\n", 0), 0u);
  EXPECT_EQ(CountLines(series), 1 + 2 * 4);  // 0.5 s windows of 2 s, two rows
  const std::string svg = ReadFile(dir_ / "figs/power/power.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("not moving"), std::string::npos);
}

// ---------------------------------------------------------------- analyze engines

TEST_F(CliTest, AnalyzeEnginesJsonHasEveryPartWithUnits) {
  const RunResult r = Run({"analyze", "engines", "--random", "4", "--duration", "3", "--json"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(Listing(), std::set<std::string>{}) << "nothing is written without --out";
  for (const char* key :
       {"engines", "pairs", "duration_s", "statics", "sag_m", "model_sag_m", "sag_difference_m",
        "vertical_hz", "linearised_hz", "controllers", "distance_m", "heading_deg",
        "airborne_fraction", "max_hop_m", "random", "distances_m", "unhealthy"}) {
    EXPECT_NE(r.out.find(std::string("\"") + key + "\""), std::string::npos) << key;
  }
  EXPECT_EQ(JsonRaw(r.out, "controller"), "\"demo\"");  // always the first
  EXPECT_EQ(JsonNumber(r.out, "count"), 4);
  EXPECT_EQ(JsonNumber(r.out, "seed"), 1);
  EXPECT_DOUBLE_EQ(JsonNumber(r.out, "duration_s"), 3.0);
  const double sag = JsonNumber(r.out, "sag_m"), model_sag = JsonNumber(r.out, "model_sag_m");
  EXPECT_NEAR(sag, model_sag, 0.02 * model_sag);  // the first engine: ODE
  EXPECT_NEAR(JsonNumber(r.out, "vertical_hz"), JsonNumber(r.out, "linearised_hz"), 0.1);
}

TEST_F(CliTest, AnalyzeEnginesOdeAloneHasNoPairsAndTablesWithUnits) {
  const RunResult r = Run({"analyze", "engines", "--engines", "ode", "--random", "3", "--duration",
                           "2", "--controllers", "demo,demo"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  for (const char* s :
       {"static sag", "sag (mm)", "measured (Hz)", "linearised model (Hz)", "distance (m)",
        "heading (deg)", "airborne (%)", "highest hop (mm)", "3 random genomes", "no pairs"}) {
    EXPECT_NE(r.out.find(s), std::string::npos) << "'" << s << "' missing in:\n" << r.out;
  }
  const std::string demo = "demo (2 sines per motor)";
  const auto first = r.out.find(demo);
  ASSERT_NE(first, std::string::npos) << r.out;
  EXPECT_EQ(r.out.find(demo, first + 1), std::string::npos) << "demo is listed once";
}

TEST_F(CliTest, AnalyzeEnginesOutWritesCsvAndFiguresOnlyInsideTheDirectory) {
  const RunResult r = Run({"analyze", "engines", "--engines", "ode", "--random", "4", "--duration",
                           "2", "--json", "--out", "figs/engines"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_EQ(Listing(), std::set<std::string>{"figs"});
  std::set<std::string> written;
  for (const auto& e : fs::recursive_directory_iterator(dir_ / "figs")) {
    if (e.is_regular_file()) written.insert(fs::relative(e.path(), dir_).string());
  }
  EXPECT_EQ(written,
            (std::set<std::string>{"figs/engines/engines.csv", "figs/engines/controllers.svg"}));
  const std::string csv = ReadFile(dir_ / "figs/engines/engines.csv");
  EXPECT_EQ(csv.rfind("genome,ode_distance_m,gene0,", 0), 0u) << csv;
  EXPECT_EQ(CountLines(csv), 1 + 4);
  EXPECT_NE(csv.find("\n3,"), std::string::npos) << csv;
  const std::string svg = ReadFile(dir_ / "figs/engines/controllers.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("demo"), std::string::npos);
}

TEST_F(CliTest, AnalyzeEnginesBadArgumentsAreOneLineExitTwo) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"--random", "-1"}, "[0, 100000]"},
      {{"--random", "100001"}, "[0, 100000]"},
      {{"--duration", "0"}, "(0, 600] s"},
      {{"--duration", "601"}, "(0, 600] s"},
      {{"--engines", "bullet"}, "allowed ode, mujoco, native"},
      {{"--engines", "ode,ode"}, "--engines"},
      {{"--controllers", "nonexistent.json"}, "--controllers"},
      {{"--threads", "-1"}, "--threads"},
      {{"--seed", "-1"}, "[0, 9223372036854775807]"},
      {{"--sines", "0"}, "[1, 64]"},
      {{"--robot", "nonexistent.yaml"}, "nonexistent.yaml"},
  };
  for (const auto& [extra, expected] : cases) {
    std::vector<std::string> args{"analyze", "engines", "--out", "figs"};  // fails first
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult r = Run(args);
    EXPECT_EQ(r.exit_code, 2) << extra.front() << "\n" << Describe(r);
    EXPECT_EQ(r.out, "");
    ExpectOneLine(r.err);
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
    if (extra.front() != "--robot") {
      EXPECT_NE(r.err.find(extra.front()), std::string::npos) << r.err;
    }
    EXPECT_EQ(Listing(), std::set<std::string>{}) << "bad input must write nothing";
  }
}

// ---------------------------------------------------------------- analyze resonance

TEST_F(CliTest, AnalyzeResonanceDemoJson) {
  const RunResult r = Run({"analyze", "resonance", "demo", "--json", "--threads", "2"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("\"paper\": \"the fittest controller evolved actuates the motors close to a "
                       "natural frequency"),
            std::string::npos)
      << r.out.substr(0, 2000);
  EXPECT_NEAR(JsonNumber(r.out, "frequency_hz"), 3.30, 0.05);  // N1, the vertical mode
  EXPECT_GT(JsonNumber(r.out, "distance_cm"), 10.0);
  // the first motor's drive: the genes' frequency, then the simulated angle's
  const auto motors = r.out.substr(r.out.find("\"motors\""));
  const double term = JsonNumber(motors, "frequency_hz");
  EXPECT_TRUE(std::isfinite(term) && term > 0.2 && term < 40) << term;
  const double angle = JsonNumber(motors.substr(motors.find("\"angle\"")), "frequency_hz");
  EXPECT_NEAR(angle, term, 0.05);
  const auto sphere = r.out.substr(r.out.find("\"overall\""));
  const double f_sphere = JsonNumber(sphere, "frequency_hz");
  EXPECT_TRUE(std::isfinite(f_sphere) && f_sphere > 0.2) << f_sphere;
  EXPECT_NE(r.out.find("\"points\""), std::string::npos);
  EXPECT_TRUE(Listing().empty()) << "nothing is written without --out";
}

TEST_F(CliTest, AnalyzeResonanceNonexistentControllerIsOneLineExitTwo) {
  const RunResult r = Run({"analyze", "resonance", "no-such.controller.json", "--out", "figs"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  EXPECT_EQ(r.out, "");
  ExpectOneLine(r.err);
  EXPECT_NE(r.err.find("no-such.controller.json"), std::string::npos) << r.err;
  EXPECT_TRUE(Listing().empty());
}

TEST_F(CliTest, AnalyzeResonanceBadSweepBoundsNameTheOption) {
  struct Case {
    std::vector<std::string> args;
    std::string must;
  };
  const std::vector<Case> cases{
      {{"--sweep-min", "5", "--sweep-max", "5"}, "--sweep-min"},
      {{"--sweep-min", "6", "--sweep-max", "2"}, "--sweep-min"},
      {{"--sweep-step", "0"}, "--sweep-step"},
      {{"--sweep-step=-0.1"}, "--sweep-step"},
      {{"--sweep-step", "1e-6"}, "--sweep-step"},  // millions of frequencies
      {{"--sweep-min", "0"}, "--sweep-min"},
      {{"--sweep-max", "1000"}, "--sweep-max"},
      {{"--sweep-amplitude", "9"}, "--sweep-amplitude"},
      {{"--sweep-offset", "-4"}, "--sweep-offset"},
      {{"--duration", "1"}, "--duration"},
      {{"--threads", "-1"}, "--threads"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args{"analyze", "resonance", "demo", "--out", "figs"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const RunResult r = Run(args);
    EXPECT_EQ(r.exit_code, 2) << c.must << "\n" << Describe(r);
    EXPECT_EQ(r.out, "") << c.must;
    ExpectOneLine(r.err);
    EXPECT_NE(r.err.find(c.must), std::string::npos) << r.err;
  }
  EXPECT_TRUE(Listing().empty()) << "bad input must write nothing";
}

TEST_F(CliTest, AnalyzeResonanceOutWritesOnlyInsideTheDirectory) {
  const RunResult r = Run({"analyze", "resonance", "demo", "--out", "figs/res", "--sweep-min", "3",
                           "--sweep-max", "3.5", "--sweep-step", "0.25", "--threads", "2"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("the paper: the fittest controller evolved"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("spring length (simulated)"), std::string::npos) << r.out;
  EXPECT_EQ(Listing(), std::set<std::string>{"figs"});
  std::set<std::string> written;
  for (const auto& e : fs::recursive_directory_iterator(dir_ / "figs")) {
    if (e.is_regular_file()) written.insert(fs::relative(e.path(), dir_).string());
  }
  EXPECT_EQ(written,
            (std::set<std::string>{"figs/res/resonance.csv", "figs/res/resonance_spectra.csv",
                                   "figs/res/resonance_spectra.svg", "figs/res/resonance_sweep.csv",
                                   "figs/res/resonance_sweep.svg"}));
  const std::string sweep = ReadFile(dir_ / "figs/res/resonance_sweep.csv");
  EXPECT_EQ(sweep.rfind("frequency_hz,healthy,distance_cm,sphere_peak_to_peak_mm,", 0), 0u)
      << sweep;
  EXPECT_EQ(std::count(sweep.begin(), sweep.end(), '\n'), 1 + 3);  // 3, 3.25, 3.5 Hz
  const std::string summary = ReadFile(dir_ / "figs/res/resonance.csv");
  EXPECT_NE(summary.find("\nnatural,N1 vertical,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\nangle,motor0,"), std::string::npos) << summary;
  for (const char* svg : {"figs/res/resonance_sweep.svg", "figs/res/resonance_spectra.svg"}) {
    EXPECT_NE(ReadFile(dir_ / svg).find("<svg"), std::string::npos) << svg;
  }
}

// ---------------------------------------------------------------- analyze modes, directions,
// rolling

TEST_F(CliTest, AnalyzeModesWritesItsFilesOnlyIntoOut) {
  const RunResult r = Run({"analyze", "modes", "--duration", "5", "--out", "figs"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(r.out.find("equation (4)"), std::string::npos) << r.out;
  EXPECT_EQ(Listing(), std::set<std::string>{"figs"});
  std::set<std::string> files;
  for (const auto& e : fs::directory_iterator(dir_ / "figs"))
    files.insert(e.path().filename().string());
  EXPECT_EQ(files, (std::set<std::string>{"modes.csv", "modes.svg"}));
  EXPECT_EQ(ReadFile(dir_ / "figs/modes.svg").rfind("<svg", 0), 0u);
  const RunResult j = Run({"analyze", "modes", "--duration", "5", "--json"});
  ASSERT_EQ(j.exit_code, 0) << Describe(j);
  EXPECT_NEAR(JsonNumber(j.out, "sphere"), 5.119, 0.001);  // eq. (4)
}

TEST_F(CliTest, AnalyzeBadArgumentsGiveOneLineAndExitTwo) {
  Write("file.txt", "not a directory");
  const std::vector<std::vector<std::string>> cases{
      {"analyze", "modes", "--duration", "1"},
      {"analyze", "modes", "--out", "file.txt"},
      {"analyze", "directions", "nonexistent.json"},
      {"analyze", "directions", "demo", "--duration", "0"},
      {"analyze", "rolling", "--directions", "2"},
      {"analyze", "rolling", "--dt", "0.5"},
      {"analyze", "nothing"},
  };
  for (const auto& args : cases) {
    const std::set<std::string> before = Listing();
    const RunResult r = Run(args);
    EXPECT_EQ(r.exit_code, 2) << Describe(r);
    ExpectOneLine(r.err);
    EXPECT_EQ(Listing(), before);
  }
}

TEST_F(CliTest, AnalyzeDirectionsAndRollingEndToEnd) {
  RunResult r = Run({"analyze", "directions", "demo", "--duration", "2", "--json", "--out", "d"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_NE(r.out.find("\"gaps_deg\""), std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ / "d/directions.svg"));
  EXPECT_TRUE(fs::exists(dir_ / "d/directions.csv"));
  r = Run({"analyze", "rolling", "--directions", "8", "--json"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  const double v = JsonNumber(r.out, "min_threshold_m_per_s");
  EXPECT_GT(v, JsonNumber(r.out, "energy_bound_frame_m_per_s"));
  EXPECT_LT(v, 10.0);
  EXPECT_NE(r.out.find("\"ode_check\""), std::string::npos);
}

// ---------------------------------------------------------------- evolve --mpi

#ifdef TETRABOT_MPIEXEC

namespace {

// mpirun as root (CI) and with more ranks than cores
void AllowMpirunHere() {
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  setenv("OMPI_MCA_rmaps_base_oversubscribe", "yes", 1);
}

// runs `mpirun -np N tetrabot ARGS` in `cwd` through the shell, its output
// captured in files that are removed again
RunResult RunMpi(int ranks, const std::vector<std::string>& args, const fs::path& cwd) {
  AllowMpirunHere();
  std::string cmd = "cd '" + cwd.string() + "' && " + TETRABOT_MPIEXEC + " -np " +
                    std::to_string(ranks) + " " + TETRABOT_CLI;
  for (const auto& a : args) cmd += " '" + a + "'";
  const fs::path out_file = cwd / ".mpi-out", err_file = cwd / ".mpi-err";
  cmd += " >'" + out_file.string() + "' 2>'" + err_file.string() + "'";
  RunResult r;
  const int status = std::system(cmd.c_str());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = ReadFile(out_file);
  r.err = ReadFile(err_file);
  fs::remove(out_file);
  fs::remove(err_file);
  return r;
}

size_t Count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_F(CliTest, EvolveUnderMpiIsByteIdenticalAndResumesWithAnotherRankCount) {
  Write("evolve.yaml", SmallEvolveConfig(6));
  RunResult one = Run({"evolve", "--config", "evolve.yaml", "--out", "one", "--quiet"});
  ASSERT_EQ(one.exit_code, 0) << Describe(one);
  RunResult three = RunMpi(
      3,
      {"evolve", "--config", "evolve.yaml", "--out", "three", "--quiet", "--mpi", "--threads", "1"},
      dir_);
  ASSERT_EQ(three.exit_code, 0) << Describe(three);
  for (const char* f : {"history.csv", "best.json", "population.json"}) {
    EXPECT_EQ(ReadFile(dir_ / "three" / f), ReadFile(dir_ / "one" / f)) << f;
  }
  // only rank 0 writes: the run directory holds exactly the run's files
  std::set<std::string> files;
  for (const auto& e : fs::directory_iterator(dir_ / "three"))
    files.insert(e.path().filename().string());
  EXPECT_EQ(files,
            (std::set<std::string>{"best.json", "checkpoint.json", "config.yaml", "history.csv",
                                   "population.json", "result.json", "robot.yaml", "timing.csv"}));
  // half the run on 3 ranks, the rest on 2 ranks with 2 threads each
  Write("half.yaml", SmallEvolveConfig(3));
  RunResult a = RunMpi(
      3,
      {"evolve", "--config", "half.yaml", "--out", "parts", "--quiet", "--mpi", "--threads", "1"},
      dir_);
  ASSERT_EQ(a.exit_code, 0) << Describe(a);
  RunResult b = RunMpi(2,
                       {"evolve", "--resume", "parts", "--max-generations", "6", "--quiet", "--mpi",
                        "--threads", "2"},
                       dir_);
  ASSERT_EQ(b.exit_code, 0) << Describe(b);
  for (const char* f : {"history.csv", "best.json", "population.json"}) {
    EXPECT_EQ(ReadFile(dir_ / "parts" / f), ReadFile(dir_ / "one" / f)) << f;
  }
}

// Under randomised conditions each work item carries the generation's K
// conditions: 3 ranks give the bytes one process gives.
TEST_F(CliTest, EvolveUnderMpiWithConditionsIsByteIdentical) {
  Write("robust.yaml",
        "format: tetrabot-evolve\nversion: 3\nextends: default\nengine: native\n"
        "sines_per_motor: 1\nduration: 1.0\ncache_capacity: 16\nga:\n  population: 8\n"
        "  survivors: 4\nstop:\n  max_generations: 3\nconditions:\n  samples: 3\n"
        "  held_out_samples: 4\n  vary:\n    contact.mu: {share: 0.5}\n"
        "    start_yaw: {uniform: [-3, 3]}\n    latency: {uniform: [0, 0.02]}\n");
  RunResult one = Run({"evolve", "--config", "robust.yaml", "--out", "one", "--quiet"});
  ASSERT_EQ(one.exit_code, 0) << Describe(one);
  RunResult three = RunMpi(
      3,
      {"evolve", "--config", "robust.yaml", "--out", "three", "--quiet", "--mpi", "--threads", "1"},
      dir_);
  ASSERT_EQ(three.exit_code, 0) << Describe(three);
  for (const char* f : {"history.csv", "best.json", "population.json"}) {
    EXPECT_EQ(ReadFile(dir_ / "three" / f), ReadFile(dir_ / "one" / f)) << f;
  }
  EXPECT_NE(ReadFile(dir_ / "three" / "result.json").find("\"held_out\""), std::string::npos);
}

// NSGA-II's second objective crosses ranks with the distance: the power
// front and the robustness front (nominal episode beside the conditions)
// of 3 ranks are one process's.
TEST_F(CliTest, Nsga2FrontsUnderMpiAreByteIdentical) {
  Write("power.yaml",
        "format: tetrabot-evolve\nversion: 5\nextends: default\nalgorithm: nsga2\n"
        "sines_per_motor: 1\nduration: 0.5\ncache_capacity: 32\nnsga2:\n  population: 8\n"
        "stop:\n  max_generations: 2\n");
  Write("robust.yaml",
        "format: tetrabot-evolve\nversion: 5\nextends: default\nalgorithm: nsga2\n"
        "sines_per_motor: 1\nduration: 0.5\ncache_capacity: 32\nnsga2:\n  population: 8\n"
        "  objective: robustness\nstop:\n  max_generations: 2\nconditions:\n  samples: 2\n"
        "  held_out_samples: 2\n  vary:\n    contact.mu: {share: 0.5}\n");
  for (const std::string name : {"power", "robust"}) {
    SCOPED_TRACE(name);
    const RunResult one =
        Run({"evolve", "--config", name + ".yaml", "--out", name + "-one", "--quiet"});
    ASSERT_EQ(one.exit_code, 0) << Describe(one);
    const RunResult three = RunMpi(3,
                                   {"evolve", "--config", name + ".yaml", "--out", name + "-three",
                                    "--quiet", "--mpi", "--threads", "1"},
                                   dir_);
    ASSERT_EQ(three.exit_code, 0) << Describe(three);
    for (const char* f : {"history.csv", "best.json", "population.json", "front.json"}) {
      EXPECT_EQ(ReadFile(dir_ / (name + "-three") / f), ReadFile(dir_ / (name + "-one") / f))
          << f;
    }
  }
}

// `experiment --mpi`: the evolution runs one at a time, each over the ranks,
// give the files of one process (the workers serve run after run); bad
// input stops every rank with nothing written.
TEST_F(CliTest, ExperimentUnderMpiIsByteIdentical) {
  // the tiny scale at one number of sines and one seed: every algorithm once
  const std::string shipped =
      ReadFile(fs::path(TETRABOT_SOURCE_DIR) / "experiments" / "optimisers-library.yaml");
  Write("lib.yaml", Replace(Replace(shipped, "    sines: [2, 4]\n", "    sines: [2]\n"),
                            "    seeds: [1, 2, 3]\n", "    seeds: [1]\n"));
  const std::string file = "lib.yaml";
  RunResult one = Run({"experiment", file, "--out", "one", "--scale", "tiny", "--quiet"});
  ASSERT_EQ(one.exit_code, 0) << Describe(one);
  RunResult three = RunMpi(
      3, {"experiment", file, "--out", "three", "--scale", "tiny", "--quiet", "--mpi", "--threads",
          "1"},
      dir_);
  ASSERT_EQ(three.exit_code, 0) << Describe(three);
  const fs::path a = dir_ / "one/optimisers-library", b = dir_ / "three/optimisers-library";
  EXPECT_EQ(ReadFile(b / "result.json"), ReadFile(a / "result.json"));
  int runs = 0;
  for (const auto& e : fs::directory_iterator(a / "runs")) {
    const fs::path other = b / "runs" / e.path().filename();
    for (const char* f : {"history.csv", "best.json", "population.json"}) {
      EXPECT_EQ(ReadFile(other / f), ReadFile(e.path() / f)) << e.path().filename() << "/" << f;
    }
    ++runs;
  }
  EXPECT_EQ(runs, 6);
  Write("bad.yaml", Replace(shipped, "algorithms: [ga, hillclimb", "algorithms: [ga, hc"));
  const RunResult bad = RunMpi(
      3, {"experiment", "bad.yaml", "--out", "bad", "--scale", "tiny", "--quiet", "--mpi"}, dir_);
  EXPECT_EQ(bad.exit_code, 2) << Describe(bad);
  EXPECT_NE(bad.err.find("tetrabot: error: bad.yaml:"), std::string::npos) << bad.err;
  EXPECT_EQ(Count(bad.err, "tetrabot: error:"), 1u) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
}

TEST_F(CliTest, EvolveUnderMpiBadInputStopsEveryRank) {
  fs::create_directories(dir_ / "busy");
  Write("busy/keep.txt", "mine");
  const RunResult r = RunMpi(3, {"evolve", "--out", "busy", "--quiet", "--mpi"}, dir_);
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  // one message, from rank 0 (mpirun may add its own summary after it)
  EXPECT_NE(r.err.find("tetrabot: error: busy: --out"), std::string::npos) << r.err;
  EXPECT_EQ(Count(r.err, "tetrabot: error:"), 1u) << r.err;
  EXPECT_EQ(ReadFile(dir_ / "busy/keep.txt"), "mine");
}

#endif  // TETRABOT_MPIEXEC
