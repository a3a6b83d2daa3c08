// Tests src/optimise/pagmo/: pagmo2's algorithms through the registry. Each
// improves on a smooth problem with a known optimum, is deterministic for 1
// and 2 threads, resumes bit for bit, and runs on the real robot.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "../../src/optimise/pagmo/adapter.h"
#include "tests/input_error.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
#include "tetrabot/optimise/algorithm.h"
#include "tetrabot/optimise/config.h"
#include "tetrabot/optimise/run.h"
#include "tetrabot/analysis/power.h"
#include "tetrabot/model/model.h"
#include "tetrabot/records/run.h"

namespace tetrabot::optimise {
namespace {

namespace fs = std::filesystem;

// the single-objective ones (NSGA-II has its own tests below)
constexpr Algorithm kPagmo[] = {Algorithm::kCmaes, Algorithm::kXnes, Algorithm::kDe,
                                Algorithm::kSade, Algorithm::kPsoGen};
constexpr Algorithm kPagmoRuns[] = {Algorithm::kCmaes, Algorithm::kXnes,   Algorithm::kDe,
                                    Algorithm::kSade,  Algorithm::kPsoGen, Algorithm::kNsga2};

std::string NameOf(const ::testing::TestParamInfo<Algorithm>& i) { return ToString(i.param); }

// sum of squared distances from the box's centre, each gene scaled by its
// range: 0 at the optimum, about L/12 for a uniform random genome
Problem Sphere(const model::GenomeSpec& spec, const Genome*& centre_out) {
  static Genome centre;
  const control::GenomeBounds b = control::Bounds(spec, 1);
  centre.assign(b.lower.size(), 0);
  for (size_t i = 0; i < centre.size(); ++i) centre[i] = 0.5 * (b.lower[i] + b.upper[i]);
  centre_out = &centre;
  return Problem(spec, 1, [b](const Genome& g) {
    double s = 0;
    for (size_t i = 0; i < g.size(); ++i) {
      const double u = (g[i] - centre[i]) / (b.upper[i] - b.lower[i]);
      s += u * u;
    }
    return Evaluation{-s, true};
  });
}

class PagmoAlgorithm : public ::testing::TestWithParam<Algorithm> {};

TEST_P(PagmoAlgorithm, ImprovesOnASmoothProblemWithAKnownOptimum) {
  const model::GenomeSpec spec;
  const Genome* centre = nullptr;
  const Problem p = Sphere(spec, centre);
  EvolveConfig c;
  c.algorithm = GetParam();
  c.sines_per_motor = 1;
  c.seed = 11;
  Validate(c, "test");
  SerialEvaluator serial;
  CachedEvaluator ev(serial, 0);
  auto opt = MakeOptimiser(c, p);
  opt->Initialise(ev);
  const double initial = opt->Best().eval.fitness;
  ASSERT_LT(initial, -0.1);  // 16 genes drawn uniformly are far from the centre
  while (ev.counts().evaluations < 6000 && !opt->Finished()) opt->Step(ev);
  // at least 20 times closer (in squared scaled distance) than the best of
  // the initial population, and every gene within 15 % of its range of the optimum
  EXPECT_GT(opt->Best().eval.fitness, initial / 20) << "from " << initial;
  const control::GenomeBounds b = control::Bounds(spec, 1);
  for (size_t i = 0; i < centre->size(); ++i) {
    EXPECT_NEAR(opt->Best().genome[i], (*centre)[i], 0.15 * (b.upper[i] - b.lower[i])) << i;
  }
  // history's summary: best is the best so far; no convergence measure
  const Summary s = opt->Summarise();
  EXPECT_EQ(s.best, opt->Best().eval.fitness);
  EXPECT_LE(s.worst, s.mean);
  EXPECT_FALSE(s.converged.has_value());
}

// On a flat problem (every genome 1 cm) pagmo's own exit tests fire: CMA-ES
// before sampling (generation 0), xNES after scoring its samples and DE and
// SADE after their first generation; PSO has none and runs to its cap.
TEST_P(PagmoAlgorithm, StopsByItsOwnCriterionOnAFlatProblem) {
  const Problem p(model::GenomeSpec{}, 1, [](const Genome&) { return Evaluation{0.01, true}; });
  EvolveConfig c;
  c.algorithm = GetParam();
  c.sines_per_motor = 1;
  Validate(c, "test");
  SerialEvaluator serial;
  CachedEvaluator ev(serial, 0);
  auto opt = MakeOptimiser(c, p);
  opt->Initialise(ev);
  for (int g = 0; g < 5 && !opt->Finished(); ++g) opt->Step(ev);
  if (GetParam() == Algorithm::kPsoGen) {
    EXPECT_FALSE(opt->Finished().has_value());
    EXPECT_EQ(opt->generation(), 5);
    return;
  }
  ASSERT_EQ(opt->Finished(), StopReason::kConverged);
  EXPECT_EQ(opt->generation(), GetParam() == Algorithm::kCmaes ? 0 : 1);
  // a converged optimiser does nothing more
  const auto evaluations = ev.counts().evaluations;
  opt->Step(ev);
  EXPECT_EQ(ev.counts().evaluations, evaluations);
}

class PagmoRun : public ::testing::TestWithParam<Algorithm> {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("tetrabot-pagmo-" + std::to_string(::getpid()) + "-" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // the real robot at tiny scale: 0.3 s episodes, one sine per motor
  EvolveConfig Tiny(int generations) const {
    EvolveConfig c;
    c.algorithm = GetParam();
    c.sines_per_motor = 1;
    c.seed = 5;
    c.duration = 0.3;
    c.cmaes.population = c.xnes.population = 6;
    c.de.population = c.pso_gen.population = 6;
    c.sade.population = 7;
    c.nsga2.population = 8;
    c.pso_gen.neighb_param = 4;
    c.cache_capacity = 32;
    c.stop.max_generations = generations;
    return c;
  }
  std::string Dir(const std::string& name) const {
    return (root_ / (name + "-" + ToString(GetParam()))).string();
  }
  static std::string Read(const std::string& path) { return io::ReadTextFile(path); }

  fs::path root_;
};

TEST_P(PagmoRun, DeterministicForOneAndTwoThreadsAndResumesBitForBit) {
  RunOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const RunResult a = StartRun(model::RobotSpec{}, Tiny(4), Dir("t1"), one);
  StartRun(model::RobotSpec{}, Tiny(4), Dir("t2"), two);
  EXPECT_EQ(a.generations, 4);
  EXPECT_GT(a.best.eval.fitness, 0);
  EXPECT_TRUE(a.best.eval.healthy);
  // stopped after 2 generations, resumed with another thread count to 4
  StartRun(model::RobotSpec{}, Tiny(2), Dir("parts"), two);
  ResumeOverrides more;
  more.max_generations = 4;
  ResumeRun(Dir("parts"), more, one);
  std::vector<std::string> files{"history.csv", "best.json", "population.json",
                                 "checkpoint.json"};
  if (GetParam() == Algorithm::kNsga2) files.push_back("front.json");
  for (const std::string& f : files) {
    const std::string t1 = Read(Dir("t1") + "/" + f);
    if (f == "checkpoint.json") {
      // a checkpoint holds wall times; its algorithm state must be equal
      const auto j1 = nlohmann::json::parse(t1);
      const auto j2 = nlohmann::json::parse(Read(Dir("t2") + "/" + f));
      const auto jp = nlohmann::json::parse(Read(Dir("parts") + "/" + f));
      // (but pagmo's serialised CMA-ES holds a vector it never sets, whose
      // bits are whatever memory held: the blob is compared where it is whole)
      auto state = [](nlohmann::json j) {
        j = j.at("algorithm_state");
        if (j.at("algorithm") == "cmaes") j.erase("pagmo");
        return j;
      };
      EXPECT_EQ(state(j1), state(j2));
      EXPECT_EQ(state(j1), state(jp));
      EXPECT_EQ(j1.at("counts"), jp.at("counts"));
      continue;
    }
    EXPECT_EQ(t1, Read(Dir("t2") + "/" + f)) << f;
    EXPECT_EQ(t1, Read(Dir("parts") + "/" + f)) << f;
  }
  // history.csv: every deterministic column, and no convergence measure
  const std::vector<HistoryCsvRow> h = ReadHistoryCsv(Dir("t1") + "/history.csv");
  ASSERT_EQ(h.size(), 5u);
  for (const HistoryCsvRow& r : h) EXPECT_FALSE(r.converged.has_value());
  for (size_t g = 1; g < h.size(); ++g) {
    EXPECT_GE(h[g].best_cm, h[g - 1].best_cm);  // best so far
    EXPECT_GT(h[g].counts.evaluations, h[g - 1].counts.evaluations);
  }
  // a resume with another algorithm is refused, the run untouched
  const std::string checkpoint = Read(Dir("parts") + "/checkpoint.json");
  ResumeOverrides other;
  other.algorithm = Algorithm::kGa;
  other.max_generations = 6;
  EXPECT_EQ(testing::ErrorOf([&] { ResumeRun(Dir("parts"), other, one); }),
            std::string("--algorithm: 'ga' differs from the resumed run's '") +
                         ToString(GetParam()) + "'");
  EXPECT_EQ(Read(Dir("parts") + "/checkpoint.json"), checkpoint);
}

INSTANTIATE_TEST_SUITE_P(Pagmo, PagmoAlgorithm, ::testing::ValuesIn(kPagmo), NameOf);
INSTANTIATE_TEST_SUITE_P(Pagmo, PagmoRun, ::testing::ValuesIn(kPagmoRuns), NameOf);

// NSGA-II on a problem whose front is known: distance u0 (the first gene
// scaled to [0, 1]) against the power u0^2 + g, g the squared distance of
// the other scaled genes from their middle: the front is g = 0, power =
// distance^2.
TEST(PagmoNsga2, FindsAKnownFrontWithoutDuplicates) {
  const model::GenomeSpec spec;
  const control::GenomeBounds b = control::Bounds(spec, 1);
  auto scaled = [b](const Genome& g, size_t i) {
    return (g[i] - b.lower[i]) / (b.upper[i] - b.lower[i]);
  };
  const Problem p(spec, 1, [scaled](const Genome& g) {
    const double u0 = scaled(g, 0);
    double gap = 0;
    for (size_t i = 1; i < g.size(); ++i) gap += (scaled(g, i) - 0.5) * (scaled(g, i) - 0.5);
    return Evaluation{u0, true, u0 * u0 + gap};
  });
  EvolveConfig c;
  c.algorithm = Algorithm::kNsga2;
  c.sines_per_motor = 1;
  c.seed = 3;
  Validate(c, "test");
  SerialEvaluator serial;
  CachedEvaluator ev(serial, 0);
  auto opt = MakeOptimiser(c, p);
  opt->Initialise(ev);
  for (int g = 0; g < 250; ++g) opt->Step(ev);
  const std::vector<Individual> front = opt->Front();
  ASSERT_GE(front.size(), 8u);
  for (size_t i = 0; i < front.size(); ++i) {
    const Individual& x = front[i];
    ASSERT_TRUE(x.eval.second.has_value());
    // on the known front to within 0.02 of power, fastest first, no two alike
    EXPECT_NEAR(*x.eval.second, x.eval.fitness * x.eval.fitness, 0.02) << i;
    if (i > 0) {
      EXPECT_GE(front[i - 1].eval.fitness, x.eval.fitness);
      EXPECT_NE(front[i - 1].genome, x.genome);
      // non-dominated: the slower one draws less power
      EXPECT_LT(*x.eval.second, *front[i - 1].eval.second);
    }
  }
  // and it spans most of the front
  EXPECT_GT(front.front().eval.fitness - front.back().eval.fitness, 0.6);
}

// The power objective is the power analysis's mean electrical power of the
// same episode (analysis/power.h integrates the same samples).
TEST(PagmoNsga2, ThePowerObjectiveIsThePowerAnalysisOfTheEpisode) {
  EvolveConfig c;
  c.algorithm = Algorithm::kNsga2;
  c.sines_per_motor = 1;
  c.duration = 1.0;
  const auto model = std::make_shared<const model::Model>(model::Compile(model::RobotSpec{}));
  Problem p(model, 1, EpisodeSettingsOf(c));
  p.SetSecondObjective(SecondObjectiveOf(c));
  Genome g(p.dimension());
  const control::GenomeBounds& b = p.bounds();
  for (size_t i = 0; i < g.size(); ++i) g[i] = b.lower[i] + 0.3 * (b.upper[i] - b.lower[i]);
  const Evaluation e = p.Evaluate(g);
  ASSERT_TRUE(e.healthy);
  ASSERT_TRUE(e.second.has_value());
  analysis::PowerOptions o;
  o.duration = 1.0;
  const analysis::PowerResult r = analysis::AnalyzePower(*model, p.ControllerOf(g), o);
  EXPECT_NEAR(*e.second, r.mean_power_w, 1e-9 * r.mean_power_w);
  EXPECT_GT(*e.second, model->spec.power.standing_power);
  // the distance is the plain problem's, bit for bit
  EvolveConfig d = c;
  d.algorithm = Algorithm::kGa;
  Problem same(model, 1, EpisodeSettingsOf(d));
  EXPECT_EQ(same.Evaluate(g).fitness, e.fitness);
  EXPECT_FALSE(same.Evaluate(g).second.has_value());
}

// The robustness front: the nominal distance against the conditions'
// aggregate, on the real robot at tiny scale.
TEST(PagmoNsga2, TheRobustnessFrontHoldsTheNominalDistanceAndTheAggregate) {
  const auto root = fs::temp_directory_path() / ("tetrabot-nsga2-" + std::to_string(::getpid()));
  fs::remove_all(root);
  const EvolveConfig c = ParseEvolveConfig(
      "format: tetrabot-evolve\nversion: 5\nextends: default\nalgorithm: nsga2\n"
      "sines_per_motor: 1\nduration: 0.5\ncache_capacity: 32\nnsga2:\n  population: 8\n"
      "  objective: robustness\nstop:\n  max_generations: 2\nconditions:\n  samples: 3\n"
      "  aggregate: worst\n  held_out_samples: 2\n  vary:\n    contact.mu: {share: 0.5}\n",
      "robust.yaml");
  RunOptions o;
  o.threads = 2;
  StartRun(model::RobotSpec{}, c, (root / "run").string(), o);
  const records::FrontRecord f = records::ReadFront((root / "run/front.json").string());
  EXPECT_EQ(f.objective, SecondObjective::kRobustness);
  EXPECT_EQ(f.generation, 2);
  ASSERT_FALSE(f.members.empty());
  for (const records::FrontMember& m : f.members) {
    ASSERT_TRUE(m.robustness_cm.has_value());
    EXPECT_FALSE(m.power_w.has_value());
    // the worst of three conditions: one episode, the nominal distance another
    EXPECT_GE(m.distance_cm, 0);
    EXPECT_GE(*m.robustness_cm, 0);
  }
  fs::remove_all(root);
}

TEST(PagmoNsga2, ItsFieldsAndRulesNameTheFieldAndTheRange) {
  const std::string base = "format: tetrabot-evolve\nversion: 5\nextends: default\nalgorithm: nsga2\n";
  EXPECT_EQ(testing::ErrorOf([&] { ParseEvolveConfig(base + "nsga2:\n  population: 30\n", "e.yaml"); }),
            "e.yaml: field 'nsga2.population': 30 is out of range, allowed a multiple of 4 >= 8 "
            "(pagmo's nsga2)");
  EXPECT_EQ(testing::ErrorOf([&] { ParseEvolveConfig(base + "nsga2:\n  objective: none\n", "e.yaml"); }),
            "e.yaml: field 'nsga2.objective': 'none' is not allowed, allowed power, robustness (a "
            "front needs two objectives)");
  EXPECT_EQ(
      testing::ErrorOf([&] { ParseEvolveConfig(base + "nsga2:\n  objective: robustness\n", "e.yaml"); }),
      "e.yaml: field 'nsga2.objective': robustness needs a conditions section (the K randomised "
      "conditions its aggregate is over)");
  EXPECT_EQ(testing::ErrorOf([&] { ParseEvolveConfig(base + "nsga2:\n  objective: speed\n", "e.yaml"); }),
            "e.yaml:6: field 'nsga2.objective': 'speed' is not allowed, allowed none, power, "
            "robustness");
}

TEST(PagmoRepair, WrapsPhasesIntoTheirPeriodAndClampsTheRest) {
  const control::GenomeBounds b = control::Bounds(model::GenomeSpec{}, 1);
  std::vector<double> x(b.lower.size());
  for (size_t i = 0; i < x.size(); ++i) x[i] = b.upper[i] + 1.0;  // every gene above its bounds
  x[3] = -0.5;                                                    // a phase below 0
  const Genome g = pagmo_adapter::Repair(x, b);
  constexpr double kTwoPi = 2 * 3.14159265358979323846;
  for (size_t i = 0; i < g.size(); ++i) {
    if (i % 4 == 3) {
      const double want = i == 3 ? kTwoPi - 0.5 : 1.0;  // 2 pi + 1 wraps to 1
      EXPECT_NEAR(g[i], want, 1e-12) << i;
    } else {
      EXPECT_EQ(g[i], b.upper[i]) << i;
    }
  }
  // a phase range narrower than a period is clamped, not wrapped
  control::GenomeBounds narrow = b;
  narrow.upper[3] = 1.0;
  std::vector<double> y(b.lower);
  y[3] = 2.0;
  EXPECT_EQ(pagmo_adapter::Repair(y, narrow)[3], 1.0);
}

TEST(PagmoConfig, FieldsOutOfRangeNameTheFieldAndTheRange) {
  const std::string base = "format: tetrabot-evolve\nversion: 4\nextends: default\n";
  EXPECT_EQ(testing::ErrorOf([&] { ParseEvolveConfig(base + "algorithm: cmaes\ncmaes:\n  cc: 2\n", "e.yaml"); }),
            "e.yaml: field 'cmaes.cc': 2 is out of range, allowed [-1, 1] 1");
  EXPECT_EQ(testing::ErrorOf([&] { ParseEvolveConfig(base + "algorithm: cmaes\ncmaes:\n  cc: -0.5\n", "e.yaml"); }),
            "e.yaml: field 'cmaes.cc': -0.5 is out of range, allowed -1 (pagmo's default) or [0, 1] "
      "(pagmo 2.18's rule)");
  EXPECT_EQ(testing::ErrorOf([&] { ParseEvolveConfig(base + "algorithm: cmaes\ncmaes:\n  population: 4\n", "e.yaml"); }),
            "e.yaml: field 'cmaes.population': 4 is out of range, allowed 0 (automatic) or >= 5 "
      "(pagmo's cmaes needs 5 individuals)");
  EXPECT_EQ(testing::ErrorOf([&] { ParseEvolveConfig(base + "algorithm: sade\nsade:\n  population: 6\n", "e.yaml"); }),
            "e.yaml: field 'sade.population': 6 is out of range, allowed [7, 1e+06] 1");
  EXPECT_EQ(testing::ErrorOf([&] { ParseEvolveConfig(base + "algorithm: pso_gen\npso_gen:\n  neighb_param: 20\n", "e.yaml"); }),
            "e.yaml: field 'pso_gen.neighb_param': 20 is out of range, allowed [2, 19] (fewer than "
      "pso_gen.population; lbest needs a neighbour each side)");
  EXPECT_EQ(testing::ErrorOf([&] {
              ParseEvolveConfig(base + "algorithm: pso_gen\npso_gen:\n  neighb_param: 1\n", "e.yaml");
            }),
            "e.yaml: field 'pso_gen.neighb_param': 1 is out of range, allowed [2, 19] (fewer than "
            "pso_gen.population; lbest needs a neighbour each side)");
  EXPECT_EQ(testing::ErrorOf([&] {
              ParseEvolveConfig(base + "algorithm: cmaes\ncmaes:\n  c1: 0.6\n  cmu: 0.5\n", "e.yaml");
            }),
            "e.yaml: field 'cmaes.cmu': c1 + cmu = 1.1 is out of range, allowed <= 1 (the old "
            "covariance's weight 1 - c1 - cmu must not be negative)");
  EXPECT_EQ(testing::ErrorOf([&] { ParseEvolveConfig(base + "algorithm: bfgs\n", "e.yaml"); }),
            "e.yaml:4: field 'algorithm': 'bfgs' is not allowed, allowed ga, hillclimb, "
                     "cmaes, xnes, de, sade, pso_gen, nsga2");
  // a version-3 file reads with the new sections' defaults, and may not give them
  const EvolveConfig v3 = ParseEvolveConfig(
      "format: tetrabot-evolve\nversion: 3\nextends: default\nalgorithm: ga\n", "v3.yaml");
  EXPECT_EQ(v3.cmaes.sigma0, 0.5);
  EXPECT_EQ(v3.de.population, 20);
  EXPECT_EQ(testing::ErrorOf([&] { ParseEvolveConfig("format: tetrabot-evolve\nversion: 3\nextends: default\ncmaes:\n  "
                        "sigma0: 0.3\n",
                        "v3.yaml"); }),
            "v3.yaml:4: unknown field 'cmaes' (new in version 4: give version: 4)");
  // a version-4 file reads with NSGA-II's defaults, and may not give them
  EXPECT_EQ(ParseEvolveConfig("format: tetrabot-evolve\nversion: 4\nextends: default\n", "v4.yaml")
                .nsga2.population,
            32);
  EXPECT_EQ(testing::ErrorOf([&] {
              ParseEvolveConfig(
                  "format: tetrabot-evolve\nversion: 4\nextends: default\nnsga2:\n  m: 0.1\n",
                  "v4.yaml");
            }),
            "v4.yaml:4: unknown field 'nsga2' (new in version 5: give version: 5)");
  // the written config round-trips
  EvolveConfig c;
  c.algorithm = Algorithm::kXnes;
  c.xnes.sigma0 = 0.25;
  c.cmaes.force_bounds = true;
  EXPECT_EQ(ToYaml(ParseEvolveConfig(ToYaml(c), "c.yaml")), ToYaml(c));
}

}  // namespace
}  // namespace tetrabot::optimise
