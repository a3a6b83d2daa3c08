// End-to-end tests of `tetrabot experiment` and `tetrabot report`: the
// shipped experiment files at the tiny scale, bad experiment files, resume
// after an interruption, and the reports.
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "cli_fixture.h"

namespace {

using namespace tetrabot_cli_test;  // NOLINT(google-build-using-namespace)

std::string Experiments(const std::string& name) {
  return (fs::path(TETRABOT_SOURCE_DIR) / "experiments" / (name + ".yaml")).string();
}

// A small optimisers experiment: long enough to be interrupted between runs.
std::string SmallOptimisers() {
  return "format: tetrabot-experiment\nversion: 1\nname: opt\nkind: optimisers\n"
         "title: small\nrobot: default\nsettings:\n  sines: [1, 2]\n  seeds: [1, 2]\n"
         "  population: 8\n  survivors: 4\n  mutation_rate: 0.05\n  convergence_share: 0.95\n"
         "  max_generations: 6\n  patience: 5\n  duration: 1.0\n  cache: 16\n"
         "scales:\n  paper: {}\n  quick: {}\n";
}

// The deterministic files under `dir` (each experiment's result.json, each
// run's history.csv and best.json), by path relative to it. A run's own
// result.json holds its wall time and is left out.
std::map<std::string, std::string> Results(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    const std::string rel = fs::relative(e.path(), dir).string();
    const bool in_run = rel.find("/runs/") != std::string::npos;
    if ((name == "result.json" && !in_run) || name == "history.csv" || name == "best.json") {
      out[rel] = ReadFile(e.path());
    }
  }
  return out;
}

class ExperimentCliTest : public CliTest {
 protected:
  // `experiment FILE --out out --scale tiny` must fail with one line naming every string
  void ExpectRejected(const std::string& yaml, const std::vector<std::string>& must_name) {
    Write("bad.yaml", yaml);
    const auto before = Listing();
    const RunResult r = Run({"experiment", "bad.yaml", "--out", "out", "--scale", "quick"});
    EXPECT_EQ(r.exit_code, 2) << Describe(r);
    EXPECT_EQ(r.out, "");
    ExpectOneLine(r.err);
    for (const auto& s : must_name) {
      EXPECT_NE(r.err.find(s), std::string::npos) << "'" << s << "' not in: " << r.err;
    }
    EXPECT_EQ(Listing(), before) << "a rejected experiment wrote something";
  }
};

TEST_F(ExperimentCliTest, MalformedFilesAreRejectedWithTheKey) {
  const std::string good = SmallOptimisers();
  ExpectRejected(good + "colour: red\n", {"bad.yaml", "colour", "unknown key"});
  ExpectRejected(Replace(good, "kind: optimisers\n", ""), {"bad.yaml", "kind", "missing"});
  ExpectRejected(Replace(good, "kind: optimisers", "kind: dancing"),
                 {"bad.yaml", "kind", "dancing", "best-gait"});
  ExpectRejected(Replace(good, "population: 8", "population: many"),
                 {"bad.yaml", "settings.population", "many"});
  ExpectRejected(Replace(good, "population: 8", "population: 1"),
                 {"bad.yaml", "settings.population", "[2, 100000]"});
  ExpectRejected(Replace(good, "  quick: {}\n", "  quick: {popsize: 3}\n"),
                 {"bad.yaml", "scales.quick.popsize", "not a key of settings"});
  ExpectRejected(Replace(good, "  quick: {}\n", "  quick: {survivors: 0}\n"),
                 {"bad.yaml", "scales.quick.survivors", "out of range"});
  ExpectRejected(Replace(good, "  quick: {}\n", ""), {"bad.yaml", "scales.quick", "missing"});
  ExpectRejected(Replace(good, "version: 1", "version: 2"), {"bad.yaml", "version", "2"});
  ExpectRejected(Replace(good, "robot: default", "robot: nosuch.yaml"),
                 {"bad.yaml", "robot", "nosuch.yaml"});
  ExpectRejected(Replace(good, "name: opt", "name: Opt Imisers"), {"bad.yaml", "name"});
  ExpectRejected(Replace(good, "sines: [1, 2]", "sines: [1, {a: 2}]"),
                 {"bad.yaml", "settings.sines[1]"});
  ExpectRejected(good + "  [unclosed\n", {"bad.yaml", "malformed YAML"});
  const std::string best =
      "format: tetrabot-experiment\nversion: 1\nname: bg\nkind: best-gait\ntitle: t\n"
      "robot: default\nsettings:\n  controller: {best_of: opt}\n  duration: 7.5\n"
      "  power_duration: 20\nscales:\n  paper: {}\n  quick: {}\n";
  ExpectRejected(best, {"bad.yaml", "best_of 'opt'", "experiments/opt.yaml"});
  ExpectRejected(Replace(best, "{best_of: opt}", "{best_of: opt, sines: zero}"),
                 {"bad.yaml", "settings.controller.sines"});
  ExpectRejected(Replace(best, "{best_of: opt}", "nosuch-controller"),
                 {"bad.yaml", "settings.controller", "nosuch-controller"});
  // a setting the kind needs, missing
  ExpectRejected(Replace(good, "  patience: 5\n", ""), {"bad.yaml", "settings.patience"});
  // a scale the file does not define
  Write("good.yaml", good);
  const RunResult r = Run({"experiment", "good.yaml", "--out", "out", "--scale", "huge"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  ExpectOneLine(r.err);
  EXPECT_NE(r.err.find("huge"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("quick"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(ExperimentCliTest, AnEarlierRunIsNeitherOverwrittenNorResumedFromAnotherFile) {
  Write("opt.yaml", SmallOptimisers());
  RunResult r = Run({"experiment", "opt.yaml", "--out", "out", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  const auto results = Results(dir_ / "out");
  ASSERT_FALSE(results.empty());
  r = Run({"experiment", "opt.yaml", "--out", "out", "--quiet"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  ExpectOneLine(r.err);
  EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;
  Write("opt.yaml", Replace(SmallOptimisers(), "max_generations: 6", "max_generations: 7"));
  r = Run({"experiment", "opt.yaml", "--out", "out", "--quiet", "--resume"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  ExpectOneLine(r.err);
  EXPECT_NE(r.err.find("differs"), std::string::npos) << r.err;
  EXPECT_EQ(Results(dir_ / "out"), results);
}

// experiment --verify-engine: every optimisers run's verify block is in the
// experiment's result.json, with finite values, the report has the table, the
// verify engine is in provenance.json, and a resume with another (or none) is
// refused in one line with the experiment untouched.
TEST_F(ExperimentCliTest, VerifyEngineIsRecordedReportedAndKeptOnResume) {
#ifdef TETRABOT_HAVE_MUJOCO
  const std::string engine = "mujoco";
#else
  const std::string engine = "ode";
#endif
  RunResult r = Run({"experiment", Experiments("optimisers"), "--out", "out", "--scale", "tiny",
                     "--quiet", "--threads", "2", "--verify-engine", engine});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  const auto result = nlohmann::json::parse(ReadFile(dir_ / "out/optimisers/result.json"));
  const auto& runs = result.at("runs");
  ASSERT_FALSE(runs.empty());
  for (const auto& run : runs) {
    ASSERT_TRUE(run.contains("verify")) << run.dump(2);
    const auto& v = run.at("verify");
    EXPECT_EQ(v.at("engine"), engine);
    EXPECT_EQ(v.at("run_engine"), "ode");
    EXPECT_EQ(v.at("best").at("run_fitness_cm"), run.at("best_cm"));
    EXPECT_TRUE(v.at("best").at("fitness_cm").is_number()) << v.dump();
    EXPECT_TRUE(v.at("population").at("mean_fitness_cm").is_number()) << v.dump();
    if (engine == "ode") {
      EXPECT_EQ(v.at("best").at("fitness_cm"), run.at("best_cm"));
    }
  }
  const std::string provenance = ReadFile(dir_ / "out/optimisers/provenance.json");
  EXPECT_NE(provenance.find("\"verify_engine\": \"" + engine + "\""), std::string::npos)
      << provenance;
  r = Run({"report", "out"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  const std::string md = ReadFile(dir_ / "out/report.md");
  EXPECT_NE(md.find("### Verified in " + engine), std::string::npos) << md;
  EXPECT_NE(md.find("| ga-n2-s1 |"), std::string::npos);
  const auto results = Results(dir_ / "out");
  for (const std::vector<std::string>& other :
       {std::vector<std::string>{}, std::vector<std::string>{"--verify-engine", "ode"}}) {
    if (!other.empty() && engine == "ode") continue;
    std::vector<std::string> args{
        "experiment", Experiments("optimisers"), "--out", "out", "--scale", "tiny", "--quiet",
        "--resume"};
    args.insert(args.end(), other.begin(), other.end());
    r = Run(args);
    EXPECT_EQ(r.exit_code, 2) << Describe(r);
    ExpectOneLine(r.err);
    EXPECT_NE(r.err.find("--verify-engine: "), std::string::npos) << r.err;
  }
  EXPECT_EQ(Results(dir_ / "out"), results);
}

TEST_F(ExperimentCliTest, InterruptedExperimentsResumeToTheSameResult) {
  Write("opt.yaml", SmallOptimisers());
  const RunResult whole =
      Run({"experiment", "opt.yaml", "--out", "whole", "--quiet", "--threads", "2"});
  ASSERT_EQ(whole.exit_code, 0) << Describe(whole);
  const auto expected = Results(dir_ / "whole");
  ASSERT_EQ(expected.count("opt/result.json"), 1u);
  EXPECT_EQ(expected.size(), 1u + 8u * 2u);  // result.json + history.csv, best.json of 8 runs

  for (const int sig : {SIGINT, SIGKILL}) {
    const std::string out = sig == SIGINT ? "int" : "kill";
    const pid_t pid = Start({"experiment", "opt.yaml", "--out", out, "--quiet", "--threads", "1"});
    ASSERT_GE(pid, 0);
    // interrupt once the first run has finished (the runs go one at a time on 1 thread)
    const auto start = std::chrono::steady_clock::now();
    while (!fs::exists(dir_ / out / "opt/runs/ga-n2-s1/result.json")) {
      ASSERT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(60));
      usleep(500);
    }
    kill(pid, sig);
    int status = 0;
    waitpid(pid, &status, 0);
    if (sig == SIGINT) {
      ASSERT_TRUE(WIFEXITED(status)) << "SIGINT should stop it cleanly";
      ASSERT_EQ(WEXITSTATUS(status), 130) << "the experiment ended before it was interrupted";
    } else {
      ASSERT_TRUE(WIFSIGNALED(status)) << "the experiment ended before it was killed";
    }
    EXPECT_FALSE(fs::exists(dir_ / out / "opt/result.json"));
    const RunResult resumed =
        Run({"experiment", "opt.yaml", "--out", out, "--quiet", "--resume", "--threads", "2"});
    ASSERT_EQ(resumed.exit_code, 0) << Describe(resumed);
    EXPECT_EQ(Results(dir_ / out), expected) << "after " << out;

    // the record says what happened: two sessions, the first one's end and,
    // when it was interrupted cleanly, its time; the resume in the provenance
    const auto timing = nlohmann::json::parse(ReadFile(dir_ / out / "opt/timing.json"));
    const auto& sessions = timing.at("sessions");
    ASSERT_EQ(sessions.size(), 2u) << timing.dump(2);
    EXPECT_EQ(sessions[0].at("end"), sig == SIGINT ? "interrupted" : "killed");
    EXPECT_EQ(sessions[0].at("threads"), 1);
    EXPECT_EQ(sessions[0].contains("wall_s"), sig == SIGINT) << timing.dump(2);
    EXPECT_EQ(sessions[1].at("end"), "finished");
    EXPECT_EQ(sessions[1].at("threads"), 2);
    double total = sessions[1].at("wall_s").get<double>();
    if (sig == SIGINT) total += sessions[0].at("wall_s").get<double>();
    EXPECT_GT(sessions[1].at("wall_s").get<double>(), 0.0);
    EXPECT_DOUBLE_EQ(timing.at("wall_s").get<double>(), total);
    EXPECT_EQ(timing.at("complete"), sig == SIGINT);
    const auto prov = nlohmann::json::parse(ReadFile(dir_ / out / "opt/provenance.json"));
    ASSERT_EQ(prov.at("resumed").size(), 1u) << prov.dump(2);
    EXPECT_NE(prov.at("resumed")[0].at("command").get<std::string>().find("--resume"),
              std::string::npos);
  }
  // a note an operator adds to the record is printed; one that is not text is refused
  {
    auto prov = nlohmann::json::parse(ReadFile(dir_ / "int/opt/provenance.json"));
    prov["notes"] = {"moved here from /elsewhere"};
    Write("int/opt/provenance.json", prov.dump(2));
    prov["notes"] = {7};
    Write("kill/opt/provenance.json", prov.dump(2));
    const RunResult bad = Run({"report", "kill"});
    EXPECT_EQ(bad.exit_code, 2) << Describe(bad);
    ExpectOneLine(bad.err);
    EXPECT_NE(bad.err.find("kill/opt/provenance.json"), std::string::npos) << bad.err;
    EXPECT_FALSE(fs::exists(dir_ / "kill/report.md"));
    prov.erase("notes");
    Write("kill/opt/provenance.json", prov.dump(2));
  }
  // the report adds the sessions up, and says when the total is a lower bound
  for (const char* out : {"int", "kill"}) {
    const RunResult rep = Run({"report", out});
    ASSERT_EQ(rep.exit_code, 0) << Describe(rep);
    const std::string md = ReadFile(dir_ / out / "report.md");
    EXPECT_NE(md.find(" in 2 sessions: "), std::string::npos) << md;
    const bool killed = std::string(out) == "kill";
    EXPECT_EQ(md.find("Note on the record of opt: moved here from /elsewhere") != std::string::npos,
              !killed)
        << md;
    EXPECT_EQ(md.find("at least ") != std::string::npos, killed) << md;
    EXPECT_EQ(md.find("1 killed, time not known") != std::string::npos, killed) << md;
  }
  // a first run is not a resume, whatever the flag says
  const RunResult fresh = Run({"experiment", "opt.yaml", "--out", "fresh", "--quiet", "--resume"});
  ASSERT_EQ(fresh.exit_code, 0) << Describe(fresh);
  const auto prov = nlohmann::json::parse(ReadFile(dir_ / "fresh/opt/provenance.json"));
  EXPECT_FALSE(prov.contains("resumed")) << prov.dump(2);
  const auto timing = nlohmann::json::parse(ReadFile(dir_ / "fresh/opt/timing.json"));
  EXPECT_EQ(timing.at("sessions").size(), 1u);
  EXPECT_EQ(timing.at("complete"), true);
}

// Every shipped experiment at the tiny scale, then the report: every claim of
// the paper has its row, the figures exist, the page needs no network. The
// engines experiment needs every engine: it runs where MuJoCo is built.
#ifdef TETRABOT_HAVE_MUJOCO
constexpr bool kEngines = true;
#else
constexpr bool kEngines = false;
#endif
TEST_F(ExperimentCliTest, EveryShippedExperimentRunsAndTheReportHasEveryClaim) {
  std::vector<std::string> args{"experiment"};
  for (const char* n : {"surfaces", "best-gait", "prototype-gait", "robot", "optimisers"}) {
    args.push_back(Experiments(n));
  }
  if (kEngines) args.push_back(Experiments("engines"));
  std::vector<std::string> a1 = args;
  a1.insert(a1.end(), {"--out", "one", "--scale", "tiny", "--quiet", "--threads", "1"});
  RunResult r = Run(a1);
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  std::vector<std::string> a2 = args;
  a2.insert(a2.end(), {"--out", "two", "--scale", "tiny", "--quiet", "--threads", "2"});
  r = Run(a2);
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  // the results do not depend on the thread count
  const auto one = Results(dir_ / "one");
  EXPECT_EQ(one.size(), (kEngines ? 6u : 5u) + 6u * 2u);
  EXPECT_EQ(one, Results(dir_ / "two"));

  r = Run({"report", "one"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  const std::string md = ReadFile(dir_ / "one/report.md");
  const std::string html = ReadFile(dir_ / "one/report.html");
  for (const char* claim :
       {"56 cm, 4.48 m/min", "GA better in every case", "grows with n", "resonance present",
        "hopping and sliding", "up to 5 cm", "2.3 m/min", "slightly right", "120 deg apart",
        "moves on both", "1.4 m/s", "3.00 W", "0.77 W", "22 h"}) {
    EXPECT_NE(md.find(claim), std::string::npos)
        << "report.md lacks the claim row '" << claim << "'";
    EXPECT_NE(html.find(claim), std::string::npos) << "report.html lacks '" << claim << "'";
  }
  EXPECT_EQ(md.find("| not run"), std::string::npos) << "every experiment ran, yet:\n" << md;
  for (const char* section : {"## Paper versus this implementation", "`optimisers`", "`best-gait`",
                              "`prototype-gait`", "`surfaces`", "`robot`"}) {
    EXPECT_NE(md.find(section), std::string::npos) << section;
  }
  for (const char* fig : {"figures/optimisers-n2.svg", "figures/optimisers-n8.svg",
                          "figures/best-gait-path.svg", "figures/prototype-gait-paths.svg"}) {
    EXPECT_TRUE(fs::exists(dir_ / "one" / fig)) << fig;
    EXPECT_NE(md.find(fig), std::string::npos) << fig;
  }
  // self-contained: the figures are inlined, nothing is fetched
  size_t svgs = 0;
  for (size_t at = html.find("<svg"); at != std::string::npos; at = html.find("<svg", at + 1))
    ++svgs;
  // optimisers n = 2, 4, 8, best-gait path, prototype paths, and one per
  // engine against ODE (mujoco, native)
  EXPECT_EQ(svgs, kEngines ? 7u : 5u);
  if (kEngines) {
    EXPECT_NE(md.find("`engines`"), std::string::npos);
    EXPECT_TRUE(fs::exists(dir_ / "one/figures/engines-mujoco.svg"));
    EXPECT_TRUE(fs::exists(dir_ / "one/figures/engines-native.svg"));
    // the evolving engine reproduces every run's recorded fitness
    EXPECT_NE(md.find("gives every run's recorded fitness to the bit"), std::string::npos) << md;
    EXPECT_NE(md.find("Spearman rank correlation of distance"), std::string::npos);
    // gaits evolved in ODE are not taken as MuJoCo's: a best_of across
    // engines is refused (only the engines kind compares engines)
    const RunResult across = Run({"experiment", Experiments("best-gait"), "--out", "one", "--scale",
                                  "tiny", "--engine", "mujoco", "--quiet"});
    EXPECT_EQ(across.exit_code, 2) << Describe(across);
    EXPECT_NE(across.err.find("which ran in ode"), std::string::npos) << across.err;
  }
  for (const char* fetch : {"src=\"http", "href=\"http", "@import", "url(http"}) {
    EXPECT_EQ(html.find(fetch), std::string::npos) << fetch;
  }
  // the report of one experiment's directory alone says what did not run
  r = Run({"report", "one/robot"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  const std::string robot = ReadFile(dir_ / "one/robot/report.md");
  EXPECT_NE(robot.find("1.4 m/s"), std::string::npos);
  EXPECT_NE(robot.find("not run (experiments/optimisers.yaml)"), std::string::npos) << robot;
}

// The robust experiment at the tiny scale: both runs of its seed, their bests
// measured on the same held-out set, the same files for any thread count,
// and the report's section and claims row; without or with bad conditions
// it is refused before anything is written.
TEST_F(ExperimentCliTest, RobustExperimentComparesNominalAndRobustGaitsOnTheHeldOutSet) {
  for (const char* threads : {"1", "2"}) {
    const RunResult r =
        Run({"experiment", Experiments("robust"), "--out", std::string("t") + threads, "--scale",
             "tiny", "--engine", "native", "--quiet", "--threads", threads});
    ASSERT_EQ(r.exit_code, 0) << Describe(r);
  }
  EXPECT_EQ(Results(dir_ / "t1"), Results(dir_ / "t2"));
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir_ / "t1/robust/result.json"));
  ASSERT_EQ(j["runs"].size(), 2u);
  // the robust run spends the budget (the nominal GA may stop earlier, by
  // its own criterion)
  EXPECT_GE(j["runs"][0]["simulations"].get<long long>(), 120);
  for (const auto& run : j["runs"]) {
    EXPECT_GT(run["simulations"].get<long long>(), 0);
    const auto& held = run["robustness"]["held_out"];
    EXPECT_EQ(held["distances_cm"].size(), 4u);  // the same held-out set for both
  }
  EXPECT_TRUE(j["runs"][0]["robust"].get<bool>());
  EXPECT_FALSE(j["runs"][1]["robust"].get<bool>());
  RunResult r = Run({"report", "t1"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  const std::string md = ReadFile(dir_ / "t1/report.md");
  EXPECT_NE(md.find("keeps >= 50 % of its nominal speed on X % of held-out conditions"),
            std::string::npos);
  EXPECT_NE(md.find("figures/robust-held-out.svg"), std::string::npos);

  const std::string text = ReadFile(Experiments("robust"));
  const size_t from = text.find("conditions:\n"), to = text.find("settings:");
  ASSERT_NE(from, std::string::npos);
  ExpectRejected(text.substr(0, from) + text.substr(to), {"bad.yaml", "conditions: missing"});
  std::string bad = text;
  bad.replace(bad.find("quantile: 0.25"), 14, "quantile: 1.5");
  ExpectRejected(bad, {"bad.yaml", "conditions.quantile", "1.5", "(0, 1]"});
  bad = text;
  bad.replace(bad.find("seeds: [1, 2, 3]"), 16, "seeds: [1, 2, 2]");  // the quick scale's
  ExpectRejected(bad, {"bad.yaml", "settings.seeds", "distinct integers"});
  // only kind robust takes conditions
  ExpectRejected(SmallOptimisers() + "conditions:\n  samples: 2\n",
                 {"bad.yaml", "conditions: kind optimisers does not use them"});
}

// experiments/steering.yaml at the tiny scale: the nominal mission and one
// held-out mission, each waypoint's miss and time in result.json, the same
// file for any thread count, the report's section and claims row; bad
// settings are refused before anything is written.
TEST_F(ExperimentCliTest, SteeringExperimentRecordsEachMissionsMissesAndTimes) {
  for (const char* threads : {"1", "2"}) {
    const RunResult r =
        Run({"experiment", Experiments("steering"), "--out", std::string("t") + threads, "--scale",
             "tiny", "--quiet", "--threads", threads});
    ASSERT_EQ(r.exit_code, 0) << Describe(r);
  }
  EXPECT_EQ(Results(dir_ / "t1"), Results(dir_ / "t2"));
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir_ / "t1/steering/result.json"));
  EXPECT_EQ(j["kind"], "steering");
  EXPECT_EQ(j["settings"]["waypoints_x_m"].size(), 3u);
  EXPECT_EQ(j["settings"]["held_out_samples"], 1);
  EXPECT_EQ(j["settings"]["tolerance_m"], 0.15);
  EXPECT_EQ(j["settings"]["controller"]["label"], "symmetric");
  EXPECT_EQ(j["nominal"]["condition"], "nominal");
  EXPECT_TRUE(j["nominal"]["values"].empty());
  ASSERT_EQ(j["held_out"].size(), 1u);
  EXPECT_EQ(j["held_out"][0]["condition"], "held-out 1");
  EXPECT_EQ(j["held_out"][0]["values"].size(), 9u);  // one per varied parameter
  for (const nlohmann::json& m : {j["nominal"], j["held_out"][0]}) {
    ASSERT_EQ(m["waypoints"].size(), 3u);
    for (const auto& w : m["waypoints"]) {
      EXPECT_GE(w["miss_cm"].get<double>(), 0.0);
      EXPECT_LE(w["time_s"].get<double>(), m["duration_s"].get<double>());
      EXPECT_TRUE(w["reached"].is_boolean());
    }
    EXPECT_TRUE(m["healthy"].get<bool>());
    // 4 s of mission at the tiny scale: the time cap, with the waypoints left
    EXPECT_FALSE(m["complete"].get<bool>());
    EXPECT_NE(m["reason"].get<std::string>().find("time cap"), std::string::npos);
    EXPECT_GT(m["switches"].get<int>(), 0);
  }
  EXPECT_EQ(j["held_out_complete"], 0);
  RunResult r = Run({"report", "t1"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  const std::string md = ReadFile(dir_ / "t1/report.md");
  EXPECT_NE(md.find("`steering`"), std::string::npos);
  EXPECT_NE(md.find("every waypoint reached within 15 cm on the default robot"), std::string::npos);
  EXPECT_NE(md.find("not met"), std::string::npos) << md;
  EXPECT_NE(md.find("| held-out 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("0 of 1 reach every waypoint (scale tiny"), std::string::npos) << md;

  const std::string text = ReadFile(Experiments("steering"));
  std::string bad = text;
  bad.replace(bad.find("waypoints_y: [0, 1, 1]"), 22, "waypoints_y: [0, 1]");
  ExpectRejected(bad, {"bad.yaml", "settings.waypoints_x", "as many of each"});
  bad = text;
  bad.replace(bad.find("tolerance: 0.15"), 15, "tolerance: 0");
  ExpectRejected(bad, {"bad.yaml", "settings.tolerance", "out of range"});
  bad = text;
  bad.replace(bad.find("max_time: 400"), 13, "max_time: -1");  // the quick scale's
  ExpectRejected(bad, {"bad.yaml", "scales.quick.max_time", "out of range"});
  bad = text;
  bad.replace(bad.find("controller: symmetric"), 21, "controller: nosuch");
  ExpectRejected(bad, {"bad.yaml", "settings.controller", "nosuch"});
  const size_t from = text.find("conditions:"), to = text.find("settings:");
  ASSERT_NE(from, std::string::npos);
  ExpectRejected(text.substr(0, from) + text.substr(to), {"bad.yaml", "conditions: missing"});
  ExpectRejected(Replace(text, "  switch_cost: 0 ", "  switch_cost: 0\n  colour: 1 "),
                 {"bad.yaml", "settings.colour", "unknown key for kind steering"});
}

// The steering settings' ranges are tetrabot steer's (one table,
// steer/steer.h), each refused in one line naming the file and the key
// where it was given (a scale's override by its scale), never the CLI's flag.
TEST_F(ExperimentCliTest, SteeringSettingsOutOfRangeNameTheFileAndTheKeyWithSteersRanges) {
  const std::string text = ReadFile(Experiments("steering"));
  struct Case {
    const char* from;
    const char* to;
    const char* line;  // the whole message
  };
  const Case cases[] = {
      {"switch_cost: 0 ", "switch_cost: 5 ",
       "bad.yaml: settings.switch_cost: 5 is out of range, allowed [0, 1] m"},
      {"tolerance: 0.15", "tolerance: 0",
       "bad.yaml: settings.tolerance: 0 is out of range, allowed (0, 10] m"},
      {"max_segment: 2.5", "max_segment: 0.2",
       "bad.yaml: settings.max_segment: 0.2 is out of range, allowed [0.25, 60] s"},
      {"adapt: 0.5", "adapt: 1.5", "bad.yaml: settings.adapt: 1.5 is out of range, allowed [0, 1]"},
      {"measure: 7.5", "measure: 0.05",
       "bad.yaml: settings.measure: 0.05 is out of range, allowed [0.1, 600] s"},
      // the quick scale's max_time: steer's hour
      {"max_time: 400", "max_time: 36000",
       "bad.yaml: scales.quick.max_time: 36000 is out of range, allowed (0, 3600] s"},
  };
  for (const Case& c : cases) {
    ExpectRejected(Replace(text, c.from, c.to), {std::string(c.line) + "\n"});
  }
}

// experiments/optimisers-library.yaml at the tiny scale: every algorithm's
// runs at the same budget, each read at its last generation within it, the
// same files for any thread count, and the report's table, figures and
// claims rows (the paper's GA-against-hill-climber rows kept).
TEST_F(ExperimentCliTest, OptimisersLibraryComparesEveryAlgorithmAtEqualSimulations) {
  for (const char* threads : {"1", "2"}) {
    const RunResult r =
        Run({"experiment", Experiments("optimisers-library"), "--out", std::string("t") + threads,
             "--scale", "tiny", "--quiet", "--threads", threads});
    ASSERT_EQ(r.exit_code, 0) << Describe(r);
  }
  const auto one = Results(dir_ / "t1");
  // result.json, and history.csv and best.json of 6 algorithms x 2 sines x 3 seeds
  EXPECT_EQ(one.size(), 1u + 36u * 2u);
  EXPECT_EQ(one, Results(dir_ / "t2"));
  const fs::path exp = dir_ / "t1/optimisers-library";
  const nlohmann::json j = nlohmann::json::parse(ReadFile(exp / "result.json"));
  EXPECT_EQ(j["kind"], "optimisers-library");
  const long long budget = j["settings"]["budget"].get<long long>();
  EXPECT_EQ(budget, 40);
  ASSERT_EQ(j["runs"].size(), 36u);
  std::set<std::string> algorithms;
  for (const auto& run : j["runs"]) {
    const std::string id = run["id"].get<std::string>();
    algorithms.insert(run["algorithm"].get<std::string>());
    // each run spends the budget: its last generation may pass it
    EXPECT_EQ(run["reason"], "eval-budget") << id;
    EXPECT_GE(run["simulations"].get<long long>(), budget) << id;
    EXPECT_LE(run["budget_simulations"].get<long long>(), budget) << id;
    // read at its history's last row within the budget
    const std::string history = ReadFile(exp / "runs" / id / "history.csv");
    std::istringstream lines(history);
    std::string line;
    std::getline(lines, line);  // the header
    double best_cm = 0;
    long long at = 0;
    while (std::getline(lines, line)) {
      std::vector<std::string> cells;
      std::stringstream row(line);
      for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
      const long long sims = std::stoll(cells.at(2));  // generation, evaluations, simulations
      if (sims > budget) break;
      at = sims;
      best_cm = std::stod(cells.at(5));  // best_cm
    }
    EXPECT_EQ(run["budget_simulations"].get<long long>(), at) << id;
    EXPECT_DOUBLE_EQ(run["budget_best_cm"].get<double>(), best_cm) << id;
    EXPECT_TRUE(fs::exists(exp / run["best"].get<std::string>())) << id;
  }
  EXPECT_EQ(algorithms,
            (std::set<std::string>{"ga", "hillclimb", "cmaes", "xnes", "de", "pso_gen"}));
  ASSERT_EQ(j["summary"].size(), 2u);
  for (const auto& x : j["summary"]) {
    ASSERT_EQ(x["algorithms"].size(), 6u);
    for (const auto& a : x["algorithms"]) {
      EXPECT_EQ(a["budget_best_cm"]["n"], 3);
      EXPECT_EQ(a.contains("against_ga"), a["algorithm"] != "ga");
      if (a.contains("against_ga")) {
        EXPECT_EQ(a["against_ga"]["method"], "exact");
      }
      EXPECT_FALSE(a["mean_curve"]["simulations"].empty());
    }
  }

  RunResult r = Run({"report", "t1"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  const std::string md = ReadFile(dir_ / "t1/report.md");
  for (const char* text :
       {"`optimisers-library`", "| sines | algorithm | best at the budget (cm) |",
        "U against the GA", "rank-biserial r", "### Every run", "(exact)",
        "The best optimiser at equal simulations, 2 sines (issue 16, not the paper)",
        "The best optimiser at equal simulations, 4 sines (issue 16, not the paper)",
        "expected: CMA-ES beats it", "(scale tiny, not the paper's)",
        // the paper's rows stay, not run here
        "GA better in every case", "not run (experiments/optimisers.yaml)"}) {
    EXPECT_NE(md.find(text), std::string::npos) << "report.md lacks '" << text << "'";
  }
  for (const char* fig :
       {"figures/optimisers-library-n2.svg", "figures/optimisers-library-n4.svg"}) {
    EXPECT_TRUE(fs::exists(dir_ / "t1" / fig)) << fig;
    EXPECT_NE(md.find(fig), std::string::npos) << fig;
    EXPECT_NE(ReadFile(dir_ / "t1" / fig).find("cmaes"), std::string::npos) << fig;
  }
}

TEST_F(ExperimentCliTest, OptimisersLibraryRefusesUnknownAlgorithmsAndBadBudgets) {
  const std::string good = ReadFile(Experiments("optimisers-library"));
  const std::string list = "algorithms: [ga, hillclimb, cmaes, xnes, de, pso_gen]";
  ASSERT_NE(good.find(list), std::string::npos);
  // an unknown name: the file, the line, the field and every allowed name
  ExpectRejected(Replace(good, list, "algorithms: [ga, hilclimb, cmaes]"),
                 {"bad.yaml:", "settings.algorithms[1]", "'hilclimb' is not allowed",
                  "allowed ga, hillclimb, cmaes, xnes, de, sade, pso_gen"});
  ExpectRejected(Replace(good, list, "algorithms: [ga, cmaes, cmaes]"),
                 {"bad.yaml", "settings.algorithms[2]", "'cmaes' is given twice"});
  ExpectRejected(Replace(good, list, "algorithms: [cmaes, de]"),
                 {"bad.yaml", "settings.algorithms", "must hold ga"});
  ExpectRejected(Replace(good, list, "algorithms: [ga, {cmaes: 1}]"),
                 {"bad.yaml", "settings.algorithms[1]", "expected a name"});
  ExpectRejected(Replace(good, "    budget: 500\n", "    budget: 500.5\n"),
                 {"bad.yaml", "settings.budget", "an integer"});
  ExpectRejected(Replace(good, "    budget: 500\n", "    budget: 0\n"),
                 {"bad.yaml", "scales.quick.budget", "out of range"});
  ExpectRejected(Replace(good, "seeds: [1, 2, 3, 4, 5]", "seeds: [1, 2, 2]"),
                 {"bad.yaml", "settings.seeds", "distinct integers"});
  // a rule of an algorithm's own config, named as the config names it
  ExpectRejected(Replace(good, "    ga.survivors: 16\n", "    ga.survivors: 40\n"),
                 {"bad.yaml", "ga.survivors"});
  ExpectRejected(Replace(good, "  ga.survivors: 50\n", "  ga.survivors: 50\n  patience: 3\n"),
                 {"bad.yaml", "settings.patience", "unknown key for kind optimisers-library"});
}

// An optimisers-library experiment killed after its first run finished
// resumes to the same files; the runs finished before the kill are not run
// again.
TEST_F(ExperimentCliTest, AnInterruptedOptimisersLibraryResumesItsFinishedRunsAsFinished) {
  Write("lib.yaml",
        "format: tetrabot-experiment\nversion: 1\nname: lib\nkind: optimisers-library\n"
        "title: small\nrobot: default\nsettings:\n  algorithms: [ga, cmaes, hillclimb]\n"
        "  sines: [1]\n  seeds: [1, 2]\n  budget: 60\n  duration: 1.0\n"
        "  ga.population: 6\n  ga.survivors: 4\n  cache: 16\n"
        "scales:\n  paper: {}\n  quick: {}\n");
  RunResult r = Run({"experiment", "lib.yaml", "--out", "whole", "--quiet", "--threads", "2"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  const auto expected = Results(dir_ / "whole");
  EXPECT_EQ(expected.size(), 1u + 6u * 2u);
  const pid_t pid = Start({"experiment", "lib.yaml", "--out", "kill", "--quiet", "--threads", "1"});
  ASSERT_GE(pid, 0);
  const fs::path first = dir_ / "kill/lib/runs/ga-n1-s1/result.json";
  const auto start = std::chrono::steady_clock::now();
  while (!fs::exists(first)) {
    ASSERT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(60));
    usleep(500);
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the experiment ended before it was killed";
  EXPECT_FALSE(fs::exists(dir_ / "kill/lib/result.json"));
  const auto finished_at = fs::last_write_time(first);
  const std::string history = ReadFile(dir_ / "kill/lib/runs/ga-n1-s1/history.csv");
  r = Run({"experiment", "lib.yaml", "--out", "kill", "--quiet", "--resume", "--threads", "2"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_EQ(Results(dir_ / "kill"), expected);
  EXPECT_EQ(fs::last_write_time(first), finished_at) << "a finished run was run again";
  EXPECT_EQ(ReadFile(dir_ / "kill/lib/runs/ga-n1-s1/history.csv"), history);
}

TEST_F(ExperimentCliTest, ReportOfAnEvolveRunHasItsFiguresAndTheReplay) {
  Write("evolve.yaml",
        "format: tetrabot-evolve\nversion: 1\nextends: default\nsines_per_motor: 1\n"
        "duration: 2.0\nga:\n  population: 8\n  survivors: 4\nstop:\n  max_generations: 3\n");
  RunResult r = Run({"evolve", "--config", "evolve.yaml", "--out", "run", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  r = Run({"report", "run"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  for (const char* f : {"report.md", "report.html", "figures/fitness.svg",
                        "figures/convergence.svg", "figures/motors.svg", "figures/path.svg"}) {
    EXPECT_TRUE(fs::exists(dir_ / "run" / f)) << f;
  }
  const std::string md = ReadFile(dir_ / "run/report.md");
  const std::string best = ReadFile(dir_ / "run/best.json");
  // the gait section's distance is the best controller's fitness, to 2 decimals
  char cm[32];
  std::snprintf(cm, sizeof cm, "%.2f cm in 2.0 s", JsonNumber(best, "fitness_cm"));
  EXPECT_NE(md.find(cm), std::string::npos) << cm << " not in\n" << md;
  const std::string html = ReadFile(dir_ / "run/report.html");
  EXPECT_NE(html.find("id=\"replay\""), std::string::npos);
  EXPECT_NE(html.find("tetrabot-replay"), std::string::npos) << "no replay data in the page";
  // not a run and not experiments: one line, exit 2, nothing written
  fs::create_directories(dir_ / "empty");
  r = Run({"report", "empty"});
  EXPECT_EQ(r.exit_code, 2) << Describe(r);
  ExpectOneLine(r.err);
  EXPECT_TRUE(fs::is_empty(dir_ / "empty"));
}

}  // namespace
