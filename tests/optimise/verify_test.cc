// Tests the run loop's verify step (RunOptions::verify_engine): the final
// best and population re-evaluated in a second engine, written to
// result.json's verify block and verify.json, kept across resumes, and
// changing nothing of the run itself.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
#include "tetrabot/optimise/run.h"
#include "tetrabot/records/run.h"

namespace tetrabot::optimise {
namespace {

namespace fs = std::filesystem;

// the engine that is not the run's where this build has one (MuJoCo), else ODE
sim::EngineKind OtherEngine() {
  for (int k = 0; k < static_cast<int>(sim::kEngineNames.size()); ++k) {
    const auto e = static_cast<sim::EngineKind>(k);
    if (e != sim::EngineKind::kOde && sim::EngineBuilt(e)) return e;
  }
  return sim::EngineKind::kOde;
}

class VerifyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("tetrabot-verify-" + std::to_string(::getpid()) + "-" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  static EvolveConfig Small() {
    EvolveConfig c;
    c.sines_per_motor = 1;
    c.duration = 0.5;
    c.ga.population = 8;
    c.ga.survivors = 4;
    c.cache_capacity = 16;
    c.stop.max_generations = 3;
    return c;
  }
  static RunOptions Options(int threads, std::optional<sim::EngineKind> verify) {
    RunOptions o;
    o.threads = threads;
    o.verify_engine = verify;
    return o;
  }

  std::string Dir(const std::string& name) const { return (root_ / name).string(); }
  static std::string Read(const std::string& path) { return io::ReadTextFile(path); }
  // result.json's verify block as written
  static std::string VerifyBlock(const std::string& dir) {
    return nlohmann::json::parse(Read(dir + "/result.json")).at("verify").dump();
  }

  fs::path root_;
};

// Re-evaluating in the run's own engine is the same computation: every
// fitness comes back to the bit, and so the summaries agree exactly.
TEST_F(VerifyTest, VerifyingInTheRunsEngineGivesEveryFitnessExactly) {
  const RunResult r =
      StartRun(model::RobotSpec{}, Small(), Dir("a"), Options(2, sim::EngineKind::kOde));
  ASSERT_TRUE(r.verify.has_value());
  const Verification& v = *r.verify;
  EXPECT_EQ(v.engine, sim::EngineKind::kOde);
  EXPECT_EQ(v.best.verify.fitness, r.best.eval.fitness);
  EXPECT_EQ(v.best.verify.healthy, r.best.eval.healthy);
  ASSERT_EQ(v.members.size(), 8u);
  bool moved = false;
  for (const FitnessPair& p : v.members) {
    EXPECT_EQ(p.verify.fitness, p.run.fitness);
    EXPECT_EQ(p.verify.healthy, p.run.healthy);
    moved = moved || p.run.fitness > 0;
  }
  EXPECT_TRUE(moved) << "a population that never moves checks nothing";
  EXPECT_EQ(v.population.count, 8);
  EXPECT_EQ(v.population.mean, v.population.run_mean);
  EXPECT_EQ(v.population.median, v.population.run_median);
  ASSERT_TRUE(v.population.median_ratio.has_value());
  EXPECT_EQ(*v.population.median_ratio, 1.0);
  // the run's fitness of every member is population.json's
  const auto pop = nlohmann::json::parse(Read(Dir("a") + "/population.json")).at("population");
  for (size_t i = 0; i < v.members.size(); ++i) {
    EXPECT_EQ(pop[i].at("fitness").get<double>(), v.members[i].run.fitness) << i;
  }
  // the files read back as written
  const records::RunResultRecord rec = records::ReadRunResult(Dir("a") + "/result.json");
  ASSERT_TRUE(rec.verify.has_value());
  EXPECT_EQ(rec.verify->best.verify.fitness * 100.0, v.best.verify.fitness * 100.0);
  EXPECT_EQ(rec.verify->population.healthy_in_both, v.population.healthy_in_both);
  const Verification file = records::ReadVerify(Dir("a") + "/verify.json");
  ASSERT_EQ(file.members.size(), v.members.size());
  EXPECT_EQ(file.members[3].verify.healthy, v.members[3].verify.healthy);
  EXPECT_NEAR(file.members[3].verify.fitness, v.members[3].verify.fitness, 1e-15);
}

// The verify step changes nothing of the run: its history, best, population
// and result counts are those of the same run without it, and a run without
// a verify engine writes no verify block and no verify.json.
TEST_F(VerifyTest, VerifyingChangesNothingOfTheRun) {
  StartRun(model::RobotSpec{}, Small(), Dir("plain"), Options(2, std::nullopt));
  StartRun(model::RobotSpec{}, Small(), Dir("verified"), Options(2, OtherEngine()));
  for (const char* f : {"history.csv", "best.json", "population.json", "config.yaml"}) {
    EXPECT_EQ(Read(Dir("plain") + "/" + f), Read(Dir("verified") + "/" + f)) << f;
  }
  EXPECT_FALSE(fs::exists(Dir("plain") + "/verify.json"));
  EXPECT_EQ(Read(Dir("plain") + "/result.json").find("verify"), std::string::npos);
  EXPECT_EQ(Read(Dir("plain") + "/checkpoint.json").find("verify"), std::string::npos);
  const auto plain = nlohmann::json::parse(Read(Dir("plain") + "/result.json"));
  auto verified = nlohmann::json::parse(Read(Dir("verified") + "/result.json"));
  ASSERT_TRUE(verified.contains("verify"));
  verified.erase("verify");
  EXPECT_EQ(plain.at("counts"), verified.at("counts"));
  EXPECT_EQ(plain.at("best_fitness_cm"), verified.at("best_fitness_cm"));
}

// The verify block and verify.json are the same bytes for 1 and 2 threads.
TEST_F(VerifyTest, TheVerificationDoesNotDependOnTheThreadCount) {
  StartRun(model::RobotSpec{}, Small(), Dir("t1"), Options(1, OtherEngine()));
  StartRun(model::RobotSpec{}, Small(), Dir("t2"), Options(2, OtherEngine()));
  EXPECT_EQ(VerifyBlock(Dir("t1")), VerifyBlock(Dir("t2")));
  EXPECT_EQ(Read(Dir("t1") + "/verify.json"), Read(Dir("t2") + "/verify.json"));
}

#ifdef TETRABOT_HAVE_MUJOCO
// In MuJoCo the values are recorded, finite, and not ODE's (the engines
// differ), and the paired statistics are defined.
TEST_F(VerifyTest, MujocoValuesAreRecordedAndFinite) {
  const RunResult r =
      StartRun(model::RobotSpec{}, Small(), Dir("m"), Options(2, sim::EngineKind::kMujoco));
  ASSERT_TRUE(r.verify.has_value());
  const Verification& v = *r.verify;
  EXPECT_EQ(v.run_engine, sim::EngineKind::kOde);
  EXPECT_EQ(v.engine, sim::EngineKind::kMujoco);
  EXPECT_TRUE(std::isfinite(v.best.verify.fitness));
  EXPECT_TRUE(v.best.verify.healthy);
  EXPECT_NE(v.best.verify.fitness, v.best.run.fitness);
  EXPECT_EQ(v.population.healthy, 8);
  EXPECT_TRUE(std::isfinite(v.population.mean));
  EXPECT_TRUE(std::isfinite(v.population.median));
  ASSERT_TRUE(v.population.spearman.has_value());
  EXPECT_GE(*v.population.spearman, -1.0);
  EXPECT_LE(*v.population.spearman, 1.0);
  const std::string result = Read(Dir("m") + "/result.json");
  EXPECT_NE(result.find("\"engine\": \"mujoco\""), std::string::npos) << result;
}
#endif

// The verify engine is the run's: a resume without one keeps it (and the
// verification is the same), a resume with one verifies a finished run in it.
TEST_F(VerifyTest, AResumeKeepsTheVerifyEngineOrVerifiesAFinishedRunAfresh) {
  EvolveConfig first = Small();
  first.stop.max_generations = 2;
  StartRun(model::RobotSpec{}, first, Dir("parts"), Options(2, OtherEngine()));
  StartRun(model::RobotSpec{}, Small(), Dir("whole"), Options(2, OtherEngine()));
  ResumeOverrides more;
  more.max_generations = 3;
  const RunResult resumed = ResumeRun(Dir("parts"), more, Options(1, std::nullopt));
  ASSERT_TRUE(resumed.verify.has_value());
  EXPECT_EQ(resumed.verify->engine, OtherEngine());
  EXPECT_EQ(VerifyBlock(Dir("parts")), VerifyBlock(Dir("whole")));
  EXPECT_EQ(Read(Dir("parts") + "/verify.json"), Read(Dir("whole") + "/verify.json"));

  // a finished run without one, verified after the fact
  StartRun(model::RobotSpec{}, Small(), Dir("late"), Options(2, std::nullopt));
  const std::string history = Read(Dir("late") + "/history.csv");
  ASSERT_FALSE(fs::exists(Dir("late") + "/verify.json"));
  const RunResult late = ResumeRun(Dir("late"), {}, Options(2, OtherEngine()));
  ASSERT_TRUE(late.verify.has_value());
  EXPECT_EQ(VerifyBlock(Dir("late")), VerifyBlock(Dir("whole")));
  EXPECT_EQ(Read(Dir("late") + "/history.csv"), history);
  EXPECT_NE(Read(Dir("late") + "/checkpoint.json").find("\"verify_engine\""), std::string::npos);
}

}  // namespace
}  // namespace tetrabot::optimise
