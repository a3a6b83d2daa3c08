// Tests src/control/controller.cc and controller_io.cc.
#include <gtest/gtest.h>

#include <cmath>

#include "tetrabot/control/controller_io.h"
#include "../input_error.h"
#include "tetrabot/io/error.h"

namespace tetrabot::control {
namespace {

using tetrabot::testing::ErrorOf;

Controller Sample(int n) {
  Controller c = ZeroController(n);
  for (size_t i = 0; i < c.genome.size(); ++i) c.genome[i] = 0.1 * static_cast<double>(i) + 0.05;
  return c;
}

TEST(Controller, GenomeLengthIsEquationSix) {
  for (int n : {1, 2, 4, 8}) EXPECT_EQ(GenomeLength(n), 4 * 4 * n);
  EXPECT_EQ(GeneIndex(2, 0, 0, kOffset), 0);
  EXPECT_EQ(GeneIndex(2, 0, 1, kOffset), 4);
  EXPECT_EQ(GeneIndex(2, 1, 0, kPhase), 11);
  EXPECT_EQ(GeneIndex(2, 3, 1, kPhase), 31);
}

TEST(Controller, SetPointIsEquationFive) {
  const int n = 2;
  const Controller c = Sample(n);
  for (int motor = 0; motor < 4; ++motor) {
    for (double t : {0.0, 0.37, 2.5, 7.5}) {
      double expected = 0;
      for (int i = 0; i < n; ++i) {
        const double a = c.genome[GeneIndex(n, motor, i, kOffset)];
        const double b = c.genome[GeneIndex(n, motor, i, kAmplitude)];
        const double w = c.genome[GeneIndex(n, motor, i, kFrequency)];
        const double d = c.genome[GeneIndex(n, motor, i, kPhase)];
        expected += a + b * std::sin(w * t + d);
      }
      EXPECT_DOUBLE_EQ(c.SetPoint(motor, t), expected);
    }
  }
}

TEST(Controller, PermutationReassignsChannels) {
  Controller c = Sample(2);
  Controller p = c;
  p.permutation = {0, 2, 3, 1};
  for (double t : {0.0, 1.3}) {
    EXPECT_EQ(p.SetPoint(0, t), c.SetPoint(0, t));
    EXPECT_EQ(p.SetPoint(1, t), c.SetPoint(2, t));
    EXPECT_EQ(p.SetPoint(2, t), c.SetPoint(3, t));
    EXPECT_EQ(p.SetPoint(3, t), c.SetPoint(1, t));
  }
  EXPECT_EQ(ParsePermutation("0,2,3,1", "--permute"), (Permutation{0, 2, 3, 1}));
  EXPECT_NE(ErrorOf([] { ParsePermutation("0,0,1,2", "--permute"); }).find("--permute"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ParsePermutation("0,1,2", "--permute"); }).find("4 motors"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ParsePermutation("0,1,2,x", "--permute"); }), "");
}

TEST(Controller, BoundsFollowTheGenomeSpec) {
  model::GenomeSpec s;
  const GenomeBounds b = Bounds(s, 2);
  ASSERT_EQ(b.lower.size(), 32u);
  EXPECT_EQ(b.lower[GeneIndex(2, 3, 1, kFrequency)], s.frequency_min);
  EXPECT_EQ(b.upper[GeneIndex(2, 1, 0, kAmplitude)], s.amplitude_max);
  EXPECT_EQ(b.upper[GeneIndex(2, 0, 1, kPhase)], s.phase_max);
}

// A bare genome (the Python module's arrays): n from its length, checked as a file's genome
TEST(Controller, ControllerOfGenomeTakesTheSinesFromTheLength) {
  const Controller c = ControllerOfGenome(Sample(3).genome, "genomes[0]");
  EXPECT_EQ(c.sines_per_motor, 3);
  EXPECT_EQ(c.genome, Sample(3).genome);
  EXPECT_EQ(c.permutation, kIdentityPermutation);
  EXPECT_EQ(ErrorOf([] { ControllerOfGenome(std::vector<double>(17, 0.0), "genomes[2]"); }),
            "genomes[2]: length 17, expected a positive multiple of 16 (4 params x 4 motors x n "
            "sines)");
  EXPECT_NE(ErrorOf([] { ControllerOfGenome({}, "g"); }), "");
  std::vector<double> fast(16, 0.0);
  fast[kFrequency] = -1.0;
  EXPECT_EQ(ErrorOf([&] { ControllerOfGenome(fast, "g"); }),
            "g: field 'genome[2]' (frequency): must be >= 0 rad/s");
}

TEST(ControllerJson, RoundTripIsExact) {
  Controller c = Sample(3);
  c.genome[5] = 0.1 + 0.2;
  c.permutation = {0, 3, 1, 2};
  const Controller back = ParseController(ToJson(c), "c.json");
  EXPECT_EQ(back.sines_per_motor, 3);
  EXPECT_EQ(back.genome, c.genome);
  EXPECT_EQ(back.permutation, c.permutation);
}

TEST(ControllerJson, RawGenomeForm) {
  const Controller c = ParseController(
      R"({"format":"tetrabot-controller","version":1,"type":"sine-sum","sines_per_motor":1,
          "genome":[0,1,2,3, 4,5,6,7, 8,9,10,11, 12,13,14,15]})",
      "g.json");
  EXPECT_EQ(c.genome[GeneIndex(1, 2, 0, kFrequency)], 10.0);
}

TEST(ControllerJson, BuiltinDemoLoads) {
  const Controller c = ResolveController("demo");
  EXPECT_EQ(static_cast<int>(c.genome.size()), GenomeLength(c.sines_per_motor));
}

TEST(ControllerJson, BadInputNamesFileAndField) {
  const std::string head = R"({"format":"tetrabot-controller","version":1,"type":"sine-sum",)";
  struct Case {
    std::string json, expect;
  };
  const Case cases[] = {
      {head + R"("sines_per_motor":1,"genome":[1,2,3]})", "field 'genome': length 3, expected 16"},
      {head + R"("genome":[]})", "field 'sines_per_motor' is missing"},
      {head + R"("sines_per_motor":"two","genome":[]})", "field 'sines_per_motor': expected an integer"},
      {head + R"("sines_per_motor":1,"genome":[0,1,"x",3,0,1,2,3,0,1,2,3,0,1,2,3]})",
       "field 'genome[2]': expected a number in rad/s"},
      {head + R"("sines_per_motor":1,"genome":[0,1,-2,3,0,1,2,3,0,1,2,3,0,1,2,3]})",
       "field 'genome[2]' (frequency): must be >= 0"},
      {head + R"("sines_per_motor":1,"terms":[[{"offset":0,"amplitude":1,"frequency":2}],[],[],[]]})",
       "field 'terms[0][0].phase' is missing"},
      {R"({"format":"tetrabot-controller","version":2})", "field 'version'"},
      {R"({"format":"tetrabot-controller", "version":)", "malformed JSON"},
  };
  for (const Case& c : cases) {
    const std::string e = ErrorOf([&] { ParseController(c.json, "ctrl.json"); });
    EXPECT_EQ(e.rfind("ctrl.json: ", 0), 0u) << e;
    EXPECT_NE(e.find(c.expect), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
}

// Wrong files that were read as if right (issue 19): each is refused with one
// line naming the file, the field and what is allowed.
TEST(ControllerJson, StrictRefusalsNameFileFieldAndRange) {
  const std::string head = R"({"format":"tetrabot-controller","version":1,"type":"sine-sum",)";
  const std::string genome = R"("genome":[0,1,2,3,0,1,2,3,0,1,2,3,0,1,2,3])";
  const std::string term = R"({"offset":0,"amplitude":1,"frequency":2,"phase":0)";
  struct Case {
    std::string json, expect;
  };
  const Case cases[] = {
      // a number beyond a double: it used to end the program (uncaught out_of_range)
      {head + R"("sines_per_motor":1,"genome":[0,1e400,2,3,0,1,2,3,0,1,2,3,0,1,2,3]})",
       "malformed JSON: a number beyond the range of a double"},
      // a misspelt field was skipped
      {head + R"("sines_per_motor":1,"permutaton":[3,2,1,0],)" + genome + "}",
       "field 'permutaton': unknown field, allowed"},
      {head + R"("sines_per_motor":1,"terms":[[)" + term + R"(,"amplitud":5}],[)" + term +
           "}],[" + term + "}],[" + term + "}]]}",
       "field 'terms[0][0].amplitud': unknown field, allowed amplitude, frequency, offset, phase"},
      // units other than those read: the numbers would be misread
      {head + R"("sines_per_motor":1,"units":{"offset":"rad","amplitude":"rad","frequency":"Hz","phase":"rad"},)" +
           genome + "}",
       "field 'units': must be"},
      // a version that is 1 only in 32 bits
      {R"({"format":"tetrabot-controller","version":4294967297,"type":"sine-sum","sines_per_motor":1,)" +
           genome + "}",
       "field 'version': this program reads version 1"},
  };
  for (const Case& c : cases) {
    const std::string e = ErrorOf([&] { ParseController(c.json, "ctrl.json"); });
    EXPECT_EQ(e.rfind("ctrl.json: ", 0), 0u) << e;
    EXPECT_NE(e.find(c.expect), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  // the notes evolve writes into best.json (and the built-ins' source) are no mistake
  EXPECT_NO_THROW(ParseController(head + R"("sines_per_motor":1,"fitness_cm":2.5,"healthy":true,)"
                                         R"("generation":3,"episode":{"engine":"ode"},"source":"x",)" +
                                      genome + "}",
                                  "best.json"));
  EXPECT_EQ(ErrorOf([&] { ParseController(ToJson(ZeroController(2)), "c.json"); }), "");
}

}  // namespace
}  // namespace tetrabot::control
