// Tests src/optimise/run.cc end to end on the real physics, kept small: the
// run directory's files, determinism across seeds and thread counts, resume.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tetrabot/control/controller.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
#include "tetrabot/model/model.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/optimise/run.h"

namespace tetrabot::optimise {
namespace {

namespace fs = std::filesystem;

class RunTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("tetrabot-run-" + std::to_string(::getpid()) + "-" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  static EvolveConfig Small(long long seed = 1) {
    EvolveConfig c;
    c.sines_per_motor = 1;
    c.seed = seed;
    c.duration = 0.5;
    c.ga.population = 8;
    c.ga.survivors = 4;
    c.cache_capacity = 16;
    c.stop.max_generations = 4;
    return c;
  }

  std::string Dir(const std::string& name) const { return (root_ / name).string(); }
  static std::string Read(const std::string& path) { return io::ReadTextFile(path); }

  fs::path root_;
};

TEST_F(RunTest, WritesEveryFileAndBestReplaysToItsFitness) {
  RunOptions o;
  o.threads = 2;
  const RunResult r = StartRun(model::RobotSpec{}, Small(), Dir("a"), o);
  EXPECT_EQ(r.reason, StopReason::kGenerationCap);
  EXPECT_EQ(r.generations, 4);
  for (const char* f : {"config.yaml", "robot.yaml", "history.csv", "timing.csv", "best.json",
                        "checkpoint.json", "population.json", "result.json"}) {
    EXPECT_TRUE(fs::exists(Dir("a") + "/" + f)) << f;
  }
  // history: a header and one row per generation 0..4
  std::istringstream history(Read(Dir("a") + "/history.csv"));
  std::string line;
  int rows = -1;
  while (std::getline(history, line)) ++rows;
  EXPECT_EQ(rows, 5);
  // best.json is a controller; replaying it on the run's robot gives the recorded fitness exactly
  const control::Controller best = control::LoadController(Dir("a") + "/best.json");
  const model::Model m = model::Compile(model::LoadRobotSpec(Dir("a") + "/robot.yaml"));
  sim::EpisodeSettings s;
  s.duration = 0.5;
  const sim::EpisodeResult replay = sim::RunEpisode(m, best, s);
  EXPECT_EQ(replay.distance_m, r.best.eval.fitness);
  const auto j = nlohmann::json::parse(Read(Dir("a") + "/best.json"));
  EXPECT_EQ(j.at("fitness_cm").get<double>(), r.best.eval.fitness * 100.0);
  // the run's config reads back as given
  EXPECT_EQ(ToYaml(LoadRunConfig(Dir("a"))), ToYaml(Small()));
}

TEST_F(RunTest, SameSeedSameFilesForAnyThreadCountDifferentSeedDiffers) {
  RunOptions one, two;
  one.threads = 1;
  two.threads = 2;
  StartRun(model::RobotSpec{}, Small(7), Dir("t1"), one);
  StartRun(model::RobotSpec{}, Small(7), Dir("t2"), two);
  StartRun(model::RobotSpec{}, Small(8), Dir("s8"), two);
  for (const char* f : {"history.csv", "best.json", "population.json"}) {
    EXPECT_EQ(Read(Dir("t1") + "/" + f), Read(Dir("t2") + "/" + f)) << f;
  }
  EXPECT_NE(Read(Dir("t1") + "/history.csv"), Read(Dir("s8") + "/history.csv"));
}

TEST_F(RunTest, ResumeContinuesToTheSameResult) {
  RunOptions o;
  o.threads = 2;
  StartRun(model::RobotSpec{}, Small(3), Dir("whole"), o);
  EvolveConfig first = Small(3);
  first.stop.max_generations = 2;
  StartRun(model::RobotSpec{}, first, Dir("parts"), o);
  ResumeOverrides more;
  more.max_generations = 4;
  RunOptions serial;
  serial.threads = 1;  // another thread count on resume changes nothing
  const RunResult r = ResumeRun(Dir("parts"), more, serial);
  EXPECT_EQ(r.generations, 4);
  for (const char* f : {"history.csv", "best.json", "population.json", "config.yaml"}) {
    EXPECT_EQ(Read(Dir("whole") + "/" + f), Read(Dir("parts") + "/" + f)) << f;
  }
}

TEST_F(RunTest, ResumeRefusesToChangeWhatDefinesTheRunAndLeavesItUntouched) {
  RunOptions o;
  o.threads = 1;
  EvolveConfig c = Small(3);
  c.stop.max_generations = 1;
  StartRun(model::RobotSpec{}, c, Dir("run"), o);
  const std::string checkpoint = Read(Dir("run") + "/checkpoint.json");
  const std::string history = Read(Dir("run") + "/history.csv");
  const std::string config = Read(Dir("run") + "/config.yaml");
  struct Case {
    void (*edit)(ResumeOverrides&);
    std::string message;
  };
  const Case cases[] = {
      {[](ResumeOverrides& r) { r.robot_given = true; },
       "--resume: the run's robot and config are in " + Dir("run") +
           "; --robot and --config cannot be given with --resume"},
      {[](ResumeOverrides& r) { r.config_given = true; },
       "--resume: the run's robot and config are in " + Dir("run") +
           "; --robot and --config cannot be given with --resume"},
      {[](ResumeOverrides& r) { r.sines_per_motor = 3; },
       "--sines: 3 differs from the resumed run's sines_per_motor 1"},
      {[](ResumeOverrides& r) { r.algorithm = Algorithm::kHillClimb; },
       "--algorithm: 'hillclimb' differs from the resumed run's 'ga'"},
      {[](ResumeOverrides& r) { r.seed = 4; }, "--seed: differs from the resumed run's seed 3"},
      {[](ResumeOverrides& r) { r.max_generations = -1; },
       "--resume: field 'stop.max_generations': -1 is out of range, allowed [0, 1e+09] 1"},
  };
  for (const Case& k : cases) {
    ResumeOverrides r;
    r.max_generations = 3;  // a cap may change, but not with the refused one
    k.edit(r);
    try {
      ResumeRun(Dir("run"), r, o);
      ADD_FAILURE() << "no error for " << k.message;
    } catch (const io::InputError& e) {
      EXPECT_EQ(std::string(e.what()), k.message);
    }
    EXPECT_EQ(Read(Dir("run") + "/checkpoint.json"), checkpoint);
    EXPECT_EQ(Read(Dir("run") + "/history.csv"), history);
    EXPECT_EQ(Read(Dir("run") + "/config.yaml"), config);
  }
  // what is the run's own may be given again
  ResumeOverrides same;
  same.sines_per_motor = 1;
  same.algorithm = Algorithm::kGa;
  same.seed = 3;
  same.max_generations = 2;
  EXPECT_EQ(ResumeRun(Dir("run"), same, o).generations, 2);
  EXPECT_EQ(LoadRunConfig(Dir("run")).stop.max_generations, 2);
}

TEST_F(RunTest, HillClimberMutatesWithItsOwnSettingsNotTheGas) {
  EvolveConfig c = Small();
  c.algorithm = Algorithm::kHillClimb;
  c.stop.max_generations = 8;
  RunOptions o;
  o.threads = 1;
  StartRun(model::RobotSpec{}, c, Dir("plain"), o);
  EvolveConfig ga_changed = c;
  ga_changed.ga.mutation = Mutation::kGaussian;
  ga_changed.ga.mutation_rate = 1.0;
  StartRun(model::RobotSpec{}, ga_changed, Dir("ga"), o);
  EvolveConfig own_changed = c;
  own_changed.hillclimb.mutation = Mutation::kGaussian;
  own_changed.hillclimb.mutation_rate = 1.0;
  StartRun(model::RobotSpec{}, own_changed, Dir("own"), o);
  EXPECT_EQ(Read(Dir("plain") + "/history.csv"), Read(Dir("ga") + "/history.csv"));
  EXPECT_NE(Read(Dir("plain") + "/history.csv"), Read(Dir("own") + "/history.csv"));
}

TEST_F(RunTest, HillClimberRunsToItsBudget) {
  EvolveConfig c = Small();
  c.algorithm = Algorithm::kHillClimb;
  c.stop.max_generations = 0;
  c.stop.eval_budget = 6;
  RunOptions o;
  const RunResult r = StartRun(model::RobotSpec{}, c, Dir("hc"), o);
  EXPECT_EQ(r.reason, StopReason::kEvalBudget);
  EXPECT_EQ(r.counts.simulations, 6);
  EXPECT_EQ(r.generations, 5);
}

TEST_F(RunTest, HillClimberContinuesPastItsLocalMaximumWhenAsked) {
  EvolveConfig c = Small();
  c.algorithm = Algorithm::kHillClimb;
  c.hillclimb.patience = 3;
  c.stop.max_generations = 0;
  c.stop.eval_budget = 40;
  RunOptions o;
  o.threads = 1;
  const RunResult stopped = StartRun(model::RobotSpec{}, c, Dir("stop"), o);
  ASSERT_EQ(stopped.reason, StopReason::kLocalMaximum);
  ASSERT_LT(stopped.counts.simulations, 40);
  c.hillclimb.at_local_maximum = AtLocalMaximum::kContinue;
  o.write_interval_s = 1e9;  // only the first and the final state are written
  const RunResult went_on = StartRun(model::RobotSpec{}, c, Dir("continue"), o);
  EXPECT_EQ(went_on.reason, StopReason::kEvalBudget);
  EXPECT_EQ(went_on.counts.simulations, 40);
  EXPECT_GE(went_on.best.eval.fitness, stopped.best.eval.fitness);
  // the same steps up to the local maximum, then more: its history begins with the other's
  const std::vector<HistoryCsvRow> a = ReadHistoryCsv(Dir("stop") + "/history.csv");
  const std::vector<HistoryCsvRow> b = ReadHistoryCsv(Dir("continue") + "/history.csv");
  ASSERT_GT(b.size(), a.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].best_cm, b[i].best_cm) << i;
    EXPECT_EQ(a[i].counts.simulations, b[i].counts.simulations) << i;
  }
  // the final write holds every step although the interval was never reached
  EXPECT_EQ(b.back().generation, went_on.generations);
}

TEST_F(RunTest, WriteIntervalChangesNoResult) {
  RunOptions every;
  every.threads = 1;
  RunOptions seldom = every;
  seldom.write_interval_s = 1e9;
  StartRun(model::RobotSpec{}, Small(5), Dir("every"), every);
  StartRun(model::RobotSpec{}, Small(5), Dir("seldom"), seldom);
  for (const char* f : {"history.csv", "best.json", "population.json"}) {
    EXPECT_EQ(Read(Dir("every") + "/" + f), Read(Dir("seldom") + "/" + f)) << f;
  }
}

TEST_F(RunTest, ExistingRunDirectoryIsRefusedAndUntouched) {
  fs::create_directories(Dir("busy"));
  { std::ofstream(Dir("busy") + "/keep.txt") << "mine"; }
  RunOptions o;
  try {
    StartRun(model::RobotSpec{}, Small(), Dir("busy"), o);
    FAIL() << "no error";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--resume"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Read(Dir("busy") + "/keep.txt"), "mine");
  EXPECT_EQ(std::distance(fs::directory_iterator(Dir("busy")), fs::directory_iterator()), 1);
}

TEST_F(RunTest, BadConfigValuesNameTheField) {
  struct Case {
    void (*edit)(EvolveConfig&);
    const char* field;
  };
  const Case cases[] = {
      {[](EvolveConfig& c) { c.ga.population = 1; }, "ga.population"},
      {[](EvolveConfig& c) { c.ga.survivors = 5; }, "ga.survivors"},
      {[](EvolveConfig& c) { c.ga.mutation_rate = 1.5; }, "ga.mutation_rate"},
      {[](EvolveConfig& c) { c.ga.mutation_rate = -0.1; }, "ga.mutation_rate"},
      {[](EvolveConfig& c) { c.algorithm = static_cast<Algorithm>(99); }, "algorithm"},
  };
  for (const Case& k : cases) {
    EvolveConfig c = Small();
    k.edit(c);
    try {
      Validate(c, "evolve.yaml");
      ADD_FAILURE() << "no error for " << k.field;
    } catch (const io::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("'") + k.field + "'"), std::string::npos)
          << e.what();
    }
  }
}

// evolve --symmetric: every single-objective optimiser keeps the top motor
// idle (motor 0's offsets A and amplitudes B exactly 0) in every genome it
// records, while it searches the other motors. The bounds hold them: the GA
// and the hill climber clamp to them, pagmo's algorithms are repaired to them.
class SymmetricRun : public RunTest, public ::testing::WithParamInterface<Algorithm> {};

TEST_P(SymmetricRun, EveryRecordedGenomeHoldsTheTopMotorIdle) {
  EvolveConfig c = Small(7);
  c.algorithm = GetParam();
  c.symmetric = true;
  c.sines_per_motor = 2;
  c.duration = 0.3;
  c.stop.max_generations = 3;
  c.cmaes.population = c.xnes.population = 6;
  c.de.population = c.pso_gen.population = 6;
  c.sade.population = 7;
  c.pso_gen.neighb_param = 4;
  RunOptions o;
  o.threads = 2;
  const RunResult r = StartRun(model::RobotSpec{}, c, Dir("s"), o);
  EXPECT_EQ(r.generations, 3);
  const int n = c.sines_per_motor;
  auto idle_and_searched = [n](const std::vector<double>& g, const std::string& what) {
    ASSERT_EQ(g.size(), static_cast<size_t>(16 * n)) << what;
    double others = 0;
    for (int term = 0; term < n; ++term) {
      EXPECT_EQ(g[control::GeneIndex(n, 0, term, control::kOffset)], 0.0)
          << what << " term " << term;
      EXPECT_EQ(g[control::GeneIndex(n, 0, term, control::kAmplitude)], 0.0)
          << what << " term " << term;
      for (int motor = 1; motor < 4; ++motor) {
        others += std::abs(g[control::GeneIndex(n, motor, term, control::kAmplitude)]);
      }
    }
    EXPECT_GT(others, 0.0) << what << ": the base motors are searched";
  };
  const control::Controller best = control::LoadController(Dir("s") + "/best.json");
  EXPECT_TRUE(control::TopMotorIdle(best));
  idle_and_searched(best.genome, "best.json");
  const auto pop = nlohmann::json::parse(Read(Dir("s") + "/population.json")).at("population");
  ASSERT_FALSE(pop.empty());
  for (size_t i = 0; i < pop.size(); ++i) {
    idle_and_searched(pop[i].at("genome").get<std::vector<double>>(),
                      "population.json member " + std::to_string(i));
  }
}

INSTANTIATE_TEST_SUITE_P(Optimisers, SymmetricRun,
                         ::testing::Values(Algorithm::kGa, Algorithm::kHillClimb, Algorithm::kCmaes,
                                           Algorithm::kXnes, Algorithm::kDe, Algorithm::kSade,
                                           Algorithm::kPsoGen),
                         [](const ::testing::TestParamInfo<Algorithm>& i) {
                           return std::string(ToString(i.param));
                         });

TEST(EvolveConfigYaml, RoundTripAndDurations) {
  EvolveConfig c;
  c.ga.mutation_rate = 0.07;
  c.stop.time_budget = 123.5;
  EXPECT_EQ(ToYaml(ParseEvolveConfig(ToYaml(c), "c.yaml")), ToYaml(c));
  EXPECT_EQ(ParseEvolveConfig("format: tetrabot-evolve\nversion: 1\nextends: default\nga:\n  "
                              "population: 40\n  survivors: 20\n",
                              "p.yaml")
                .ga.population,
            40);
  EXPECT_EQ(ParseDuration("90s", "--t"), 90.0);
  EXPECT_EQ(ParseDuration("10m", "--t"), 600.0);
  EXPECT_EQ(ParseDuration("1h30m", "--t"), 5400.0);
  EXPECT_EQ(ParseDuration("42", "--t"), 42.0);
  EXPECT_THROW(ParseDuration("10x", "--t"), io::InputError);
  EXPECT_THROW(ParseDuration("", "--t"), io::InputError);
  EXPECT_THROW(ParseDuration("1h30", "--t"), io::InputError);
}

}  // namespace
}  // namespace tetrabot::optimise
