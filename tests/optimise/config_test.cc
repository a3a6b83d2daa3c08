// Tests src/optimise/config.cc and the names and registry it reads: the
// names files use, each algorithm's rules only when it runs, and version-1
// configs read as they always were.
#include <gtest/gtest.h>

#include <string>

#include "tetrabot/io/error.h"
#include "tetrabot/optimise/algorithm.h"
#include "tetrabot/optimise/config.h"
#include "tetrabot/optimise/run.h"

namespace tetrabot::optimise {
namespace {

// The message of the io::InputError that `f` throws, or "" (a failure).
template <class F>
std::string InputErrorOf(F f) {
  try {
    f();
  } catch (const io::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no io::InputError";
  return "";
}

TEST(OptimiserNames, AreTheSpellingsOfTheFilesAndRoundTrip) {
  EXPECT_STREQ(ToString(Algorithm::kGa), "ga");
  EXPECT_STREQ(ToString(Algorithm::kHillClimb), "hillclimb");
  EXPECT_STREQ(ToString(Mutation::kUniform), "uniform");
  EXPECT_STREQ(ToString(Mutation::kGaussian), "gaussian");
  EXPECT_STREQ(ToString(AtLocalMaximum::kStop), "stop");
  EXPECT_STREQ(ToString(AtLocalMaximum::kContinue), "continue");
  const char* reasons[] = {"converged",   "no-disparate-parents", "local-maximum", "generation-cap",
                           "eval-budget", "time-budget",          "interrupted"};
  ASSERT_EQ(kStopReasonNames.size(), std::size(reasons));
  for (size_t i = 0; i < std::size(reasons); ++i) {
    const auto r = static_cast<StopReason>(i);
    EXPECT_STREQ(ToString(r), reasons[i]);
    EXPECT_EQ(kStopReasonNames.Parse(reasons[i]), r);
    EXPECT_EQ(IsOptimiserStop(r), i < 3) << reasons[i];
  }
  EXPECT_EQ(kAlgorithmNames.Parse("annealing"), std::nullopt);
  EXPECT_EQ(kAlgorithmNames.List(), "ga, hillclimb, cmaes, xnes, de, sade, pso_gen, nsga2");
  EXPECT_STREQ(ToString(static_cast<Algorithm>(kAlgorithmNames.size())), "?");
  EXPECT_EQ(ParseAlgorithm("hillclimb", "x"), Algorithm::kHillClimb);
  EXPECT_EQ(InputErrorOf([] { ParseAlgorithm("annealing", "cfg.yaml: field 'algorithm'"); }),
            "cfg.yaml: field 'algorithm': 'annealing' is not allowed, allowed ga, hillclimb, "
            "cmaes, xnes, de, sade, pso_gen, nsga2");
}

TEST(OptimiserRegistry, EveryAlgorithmHasAnOptimiserAndASection) {
  const Problem p(model::GenomeSpec{}, 1, [](const Genome&) { return Evaluation{1.0, true}; });
  const std::string yaml = ToYaml(EvolveConfig{});
  for (size_t i = 0; i < kAlgorithmNames.size(); ++i) {
    EvolveConfig c;
    c.algorithm = static_cast<Algorithm>(i);
    EXPECT_NO_THROW(Validate(c, "c")) << kAlgorithmNames.names[i];
    EXPECT_NE(MakeOptimiser(c, p), nullptr) << kAlgorithmNames.names[i];
  }
  EXPECT_NE(yaml.find("\nga:\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("\nhillclimb:\n"), std::string::npos) << yaml;
  EvolveConfig bad;
  bad.algorithm = static_cast<Algorithm>(kAlgorithmNames.size());
  EXPECT_THROW(MakeOptimiser(bad, p), std::invalid_argument);
  EXPECT_NE(InputErrorOf([&] { Validate(bad, "c"); }).find("field 'algorithm'"), std::string::npos);
}

TEST(EvolveConfigRules, TheGaRulesHoldOnlyWhenTheGaRuns) {
  EvolveConfig c;
  c.ga.survivors = 49;    // odd
  c.ga.population = 120;  // > 2 * survivors
  c.cache_capacity = 10;  // < population
  EXPECT_NE(InputErrorOf([&] { Validate(c, "evolve.yaml"); }).find("'ga.survivors'"),
            std::string::npos);
  c.algorithm = Algorithm::kHillClimb;
  EXPECT_NO_THROW(Validate(c, "evolve.yaml"));
  // ranges still hold in every section
  c.ga.mutation_rate = 1.5;
  EXPECT_EQ(InputErrorOf([&] { Validate(c, "evolve.yaml"); }),
            "evolve.yaml: field 'ga.mutation_rate': 1.5 is out of range, allowed [0, 1] 1");
  c.ga.mutation_rate = 0.05;
  c.hillclimb.mutation_rate = -0.5;
  EXPECT_NE(InputErrorOf([&] { Validate(c, "evolve.yaml"); }).find("'hillclimb.mutation_rate'"),
            std::string::npos);
  // the cache rule is the GA's: a whole generation fits
  EvolveConfig ga;
  ga.cache_capacity = 99;
  EXPECT_NE(InputErrorOf([&] { Validate(ga, "e"); }).find("'cache_capacity'"), std::string::npos);
  ga.cache_capacity = 0;
  EXPECT_NO_THROW(Validate(ga, "e"));
}

TEST(EvolveConfigYaml, TheHillClimberHasItsOwnMutationSettings) {
  EvolveConfig c;
  c.hillclimb.mutation = Mutation::kGaussian;
  c.hillclimb.mutation_rate = 0.25;
  c.hillclimb.gaussian_sigma = 0.5;
  const std::string yaml = ToYaml(c);
  EXPECT_NE(yaml.find("version: 6\n"), std::string::npos);
  EXPECT_NE(yaml.find("  mutation: gaussian "), std::string::npos) << yaml;
  const EvolveConfig back = ParseEvolveConfig(yaml, "c.yaml");
  EXPECT_EQ(back.hillclimb.mutation, Mutation::kGaussian);
  EXPECT_EQ(back.hillclimb.mutation_rate, 0.25);
  EXPECT_EQ(back.hillclimb.gaussian_sigma, 0.5);
  EXPECT_EQ(back.ga.mutation, Mutation::kUniform);
  EXPECT_EQ(back.ga.mutation_rate, 0.05);
  EXPECT_EQ(ToYaml(back), yaml);
}

// The config as version 3 wrote it: no sections of pagmo2's algorithms
// nor the firmware section (each a blank line, its comment, its name and
// its fields).
std::string Version3(const EvolveConfig& c) {
  std::string yaml = ToYaml(c);
  yaml.replace(yaml.find("version: 6"), 10, "version: 3");
  const size_t symmetric = yaml.find("\nsymmetric: ");
  yaml.erase(symmetric, yaml.find('\n', symmetric + 1) - symmetric);
  for (const char* section : {"\ncmaes:\n", "\nxnes:\n", "\nde:\n", "\nsade:\n", "\npso_gen:\n",
                              "\nnsga2:\n", "\nfirmware:\n"}) {
    const size_t name = yaml.find(section);
    const size_t from = yaml.rfind("\n\n", name);
    const size_t to = yaml.find("\n\n", name);
    yaml.erase(from, to - from);
  }
  return yaml;
}

// The config as version 2 wrote it: no engine.
std::string Version2(const EvolveConfig& c) {
  std::string yaml = Version3(c);
  yaml.replace(yaml.find("version: 3"), 10, "version: 2");
  const size_t at = yaml.find("\nengine:") + 1;
  yaml.erase(at, yaml.find('\n', at) + 1 - at);
  return yaml;
}

// The default config as version 1 wrote it: no engine, no mutation fields in
// hillclimb.
std::string Version1(const EvolveConfig& c) {
  std::string yaml = Version2(c);
  yaml.replace(yaml.find("version: 2"), 10, "version: 1");
  for (const char* key : {"  mutation_rate:", "  mutation:", "  gaussian_sigma:"}) {
    const size_t hc = yaml.find("\nhillclimb:\n");
    const size_t at = yaml.find(key, hc);
    yaml.erase(at, yaml.find('\n', at) + 1 - at);
  }
  return yaml;
}

TEST(EvolveConfigYaml, AVersion1HillClimberMutatesWithTheGaSettings) {
  EvolveConfig c;
  c.algorithm = Algorithm::kHillClimb;
  c.ga.mutation = Mutation::kGaussian;
  c.ga.mutation_rate = 0.2;
  c.ga.gaussian_sigma = 0.3;
  // a complete file (every field given, no extends)
  const EvolveConfig whole = ParseEvolveConfig(Version1(c), "v1.yaml");
  EXPECT_EQ(whole.hillclimb.mutation, Mutation::kGaussian);
  EXPECT_EQ(whole.hillclimb.mutation_rate, 0.2);
  EXPECT_EQ(whole.hillclimb.gaussian_sigma, 0.3);
  // a file extending the default
  const EvolveConfig part = ParseEvolveConfig(
      "format: tetrabot-evolve\nversion: 1\nextends: default\nga:\n  mutation_rate: 0.125\n",
      "v1.yaml");
  EXPECT_EQ(part.hillclimb.mutation_rate, 0.125);
  EXPECT_EQ(part.hillclimb.mutation, Mutation::kUniform);
  EXPECT_EQ(part.hillclimb.gaussian_sigma, 0.1);
  // version 1 has no such field
  EXPECT_NE(InputErrorOf([] {
              ParseEvolveConfig(
                  "format: tetrabot-evolve\nversion: 1\nextends: default\n"
                  "hillclimb:\n  mutation_rate: 0.1\n",
                  "v1.yaml");
            }).find("v1.yaml:5: unknown field 'hillclimb.mutation_rate'"),
            std::string::npos);
  // a version this program does not read
  EXPECT_NE(InputErrorOf([] {
              ParseEvolveConfig("format: tetrabot-evolve\nversion: 7\nextends: default\n",
                                "v.yaml");
            }).find("field 'version'"),
            std::string::npos);
}

TEST(EvolveConfigYaml, AVersion3FileTakesTheDefaultsOfPagmosSections) {
  EvolveConfig c;
  c.algorithm = Algorithm::kHillClimb;
  c.ga.population = 40;
  // a complete version-3 file: the same run, its pagmo sections the defaults
  EXPECT_EQ(ToYaml(ParseEvolveConfig(Version3(c), "v3.yaml")), ToYaml(c));
}

// Version 6's firmware section: it round-trips, becomes the episodes'
// servo link, and a version-5 file (which had none) is the perfect link.
TEST(EvolveConfigYaml, TheFirmwareSectionIsTheEpisodesServoLink) {
  EvolveConfig c;
  c.firmware.update_rate_hz = 50;
  c.firmware.position_steps = 1024;
  c.firmware.latency_ms = 12.5;
  const EvolveConfig back = ParseEvolveConfig(ToYaml(c), "fw.yaml");
  EXPECT_EQ(ToYaml(back), ToYaml(c));
  const control::ServoLink link = EpisodeSettingsOf(back).link;
  EXPECT_EQ(link.update_rate_hz, 50);
  EXPECT_EQ(link.position_steps, 1024);
  EXPECT_EQ(link.position_range_deg, 300);
  EXPECT_DOUBLE_EQ(link.latency_s, 0.0125);
  EXPECT_FALSE(EpisodeSettingsOf(EvolveConfig{}).link.active());
  std::string v5 = ToYaml(EvolveConfig{});
  v5.replace(v5.find("version: 6"), 10, "version: 5");
  v5.erase(v5.rfind("\n\n", v5.find("\nfirmware:\n")));
  v5 += "\n";
  const size_t symmetric = v5.find("\nsymmetric: ");  // version 6's other field
  v5.erase(symmetric, v5.find('\n', symmetric + 1) - symmetric);
  EXPECT_EQ(ToYaml(ParseEvolveConfig(v5, "v5.yaml")), ToYaml(EvolveConfig{}));
  c.firmware.position_steps = 1;
  EXPECT_THROW(Validate(c, "x"), io::InputError);
}

TEST(EvolveConfigYaml, TheEngineIsAFieldAndVersion2FilesAreOdes) {
  EvolveConfig c;
  EXPECT_EQ(c.engine, sim::EngineKind::kOde);  // the paper's engine by default
  const std::string yaml = ToYaml(c);
  EXPECT_NE(yaml.find("\nengine: ode "), std::string::npos) << yaml;
  // a complete version-2 file (no engine) reads as ODE's
  EXPECT_EQ(ParseEvolveConfig(Version2(c), "v2.yaml").engine, sim::EngineKind::kOde);
  // version 2 has no such field
  EXPECT_NE(InputErrorOf([] {
              ParseEvolveConfig("format: tetrabot-evolve\nversion: 2\nextends: default\n"
                                "engine: ode\n",
                                "v2.yaml");
            }).find("v2.yaml:4: unknown field 'engine' (new in version 3"),
            std::string::npos);
  // an unknown engine is refused naming the field and the engines
  const std::string bad = InputErrorOf([] {
    ParseEvolveConfig("format: tetrabot-evolve\nversion: 3\nextends: default\nengine: bullet\n",
                      "e.yaml");
  });
  EXPECT_NE(bad.find("e.yaml"), std::string::npos) << bad;
  EXPECT_NE(bad.find("'engine'"), std::string::npos) << bad;
  EXPECT_NE(bad.find("ode, mujoco, native"), std::string::npos) << bad;
  if (sim::EngineBuilt(sim::EngineKind::kMujoco)) {
    EXPECT_EQ(ParseEvolveConfig("format: tetrabot-evolve\nversion: 3\nextends: default\n"
                                "engine: mujoco\n",
                                "e.yaml")
                  .engine,
              sim::EngineKind::kMujoco);
  } else {
    // a build without MuJoCo says how to get it
    EXPECT_NE(InputErrorOf([] {
                ParseEvolveConfig("format: tetrabot-evolve\nversion: 3\nextends: default\n"
                                  "engine: mujoco\n",
                                  "e.yaml");
              }).find("libmujoco-dev"),
              std::string::npos);
  }
}

TEST(EvolveConfigYaml, SymmetricIsAFieldAndVersion5FilesAreNotSymmetric) {
  EvolveConfig c;
  EXPECT_FALSE(c.symmetric);
  c.symmetric = true;
  const std::string yaml = ToYaml(c);
  EXPECT_NE(yaml.find("\nsymmetric: true "), std::string::npos) << yaml;
  EXPECT_TRUE(ParseEvolveConfig(yaml, "s.yaml").symmetric);
  EXPECT_EQ(ToYaml(ParseEvolveConfig(yaml, "s.yaml")), yaml);
  // a version-5 file drives every motor freely
  EXPECT_FALSE(
      ParseEvolveConfig("format: tetrabot-evolve\nversion: 5\nextends: default\n", "v5.yaml")
          .symmetric);
  EXPECT_NE(InputErrorOf([] {
              ParseEvolveConfig(
                  "format: tetrabot-evolve\nversion: 5\nextends: default\n"
                  "symmetric: true\n",
                  "v5.yaml");
            }).find("v5.yaml:4: unknown field 'symmetric' (new in version 6"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([] {
              ParseEvolveConfig(
                  "format: tetrabot-evolve\nversion: 6\nextends: default\n"
                  "symmetric: maybe\n",
                  "v6.yaml");
            }).find("allowed false, true"),
            std::string::npos);
  // pagmo's NSGA-II refuses zero-width bounds (a pagmo exception, exit 70, before this check)
  EXPECT_NE(InputErrorOf([] {
              ParseEvolveConfig(
                  "format: tetrabot-evolve\nversion: 6\nextends: default\n"
                  "algorithm: nsga2\nsymmetric: true\n",
                  "n.yaml");
            }).find("n.yaml: field 'symmetric': not with algorithm nsga2"),
            std::string::npos);
}

}  // namespace
}  // namespace tetrabot::optimise
