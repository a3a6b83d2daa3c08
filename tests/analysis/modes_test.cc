// Tests src/analysis/modes.cc and spectrum.cc: the three ways of getting the
// sphere's natural frequencies agree where they must.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../input_error.h"
#include "tetrabot/analysis/modes.h"
#include "tetrabot/analysis/spectrum.h"

namespace tetrabot::analysis {
namespace {

TEST(Spectrum, PeakOfASineIsItsFrequencyAndAmplitude) {
  const double dt = 0.001, f = 3.3, a = 0.002;
  std::vector<double> x;
  for (int k = 0; k < 20000; ++k)
    x.push_back(0.5 + a * std::sin(2 * std::numbers::pi * f * k * dt + 0.3));
  const Spectrum s = AmplitudeSpectrum(x, dt);
  EXPECT_NEAR(PeakFrequency(s, 0.5, 20), f, 1e-3);
  double peak = 0;
  for (double v : s.amplitude) peak = std::max(peak, v);
  EXPECT_NEAR(peak, a, 0.02 * a);  // the mean is removed, the window normalised
  // two sines: the larger one wins, a band picks the other
  for (int k = 0; k < 20000; ++k) x[k] += 0.5 * a * std::sin(2 * std::numbers::pi * 7.1 * k * dt);
  const Spectrum two = AmplitudeSpectrum(x, dt);
  EXPECT_NEAR(PeakFrequency(two, 0.5, 20), f, 1e-3);
  EXPECT_NEAR(PeakFrequency(two, 5, 20), 7.1, 1e-3);
}

TEST(Modes, EquationFourAsPrinted) {
  const model::Model m = model::Compile(model::RobotSpec{});
  ModesOptions o;
  o.simulate = false;
  const ModesResult r = AnalyzeModes(m, o);
  EXPECT_NEAR(r.eq4_sphere_hz, std::sqrt(4 * 360.0 / 1.392) / (2 * std::numbers::pi), 1e-12);
  EXPECT_NEAR(r.eq4_frame_hz, std::sqrt(4 * 360.0 / 0.776) / (2 * std::numbers::pi), 1e-12);
}

TEST(Modes, HessianMatchesTheSpringStiffness) {
  const model::Model m = model::Compile(model::RobotSpec{});
  const Eigen::MatrixXd h = PotentialHessian(m, m.equilibrium.sphere_offset, false, true);
  const model::Mat3 k = model::SpringStiffness(m, m.equilibrium.sphere_offset);
  EXPECT_LT((h.block<3, 3>(0, 0) - k).norm(), 1e-4 * k.norm());
  EXPECT_LT((h - h.transpose()).norm(), 1e-12);
}

TEST(Modes, LinearisedAgreesWithClosedForms) {
  const model::Model m = model::Compile(model::RobotSpec{});
  ModesOptions o;
  o.simulate = false;
  const ModesResult r = AnalyzeModes(m, o);
  ASSERT_EQ(r.fixed_frame.size(), 6u);
  ASSERT_EQ(r.free_bodies.size(), 6u);  // 12 coordinates less 6 rigid-body motions
  // frame fixed, with gravity: the vertical mode is that of the translational spring
  // stiffness alone (symmetry decouples it); the horizontal ones couple weakly with the
  // sphere's rocking, because the sag makes the base springs' tensions differ from the
  // top one's, which lowers them a little (measured 0.012 %)
  EXPECT_NEAR(r.fixed_frame[0].frequency_hz, m.equilibrium.frequencies_hz[0], 1e-6);
  for (int i = 1; i < 3; ++i) {
    EXPECT_LT(r.fixed_frame[i].frequency_hz, m.equilibrium.frequencies_hz[i]);
    EXPECT_NEAR(r.fixed_frame[i].frequency_hz, m.equilibrium.frequencies_hz[i],
                1e-3 * m.equilibrium.frequencies_hz[i]);
  }
  // free bodies, no gravity: relative translation sqrt(K / mu), mu the reduced mass
  const double expected = std::sqrt(m.free_stiffness / r.reduced_mass_kg) / (2 * std::numbers::pi);
  int found = 0;
  for (const Mode& mode : r.free_bodies) found += std::abs(mode.frequency_hz - expected) < 1e-4;
  EXPECT_EQ(found, 3);
}

TEST(Modes, SimulationMeasuresTheLinearisedFrequencies) {
  const model::Model m = model::Compile(model::RobotSpec{});
  const ModesResult r = AnalyzeModes(m);
  ASSERT_EQ(r.measured.size(), 4u);
  int fixed = 0;
  for (const MeasuredMode& mm : r.measured) {
    if (mm.scene != "frame fixed") continue;
    ++fixed;
    ASSERT_GT(mm.predicted_hz, 0.0);
    EXPECT_NEAR(mm.frequency_hz, mm.predicted_hz, 0.02 * mm.predicted_hz) << mm.excitation;
  }
  EXPECT_EQ(fixed, 3);
  // on the ground the frame moves too, on soft contacts: near, but not equal to, the fixed case
  const MeasuredMode& ground = r.measured.back();
  EXPECT_EQ(ground.scene, "on the ground");
  EXPECT_GT(ground.frequency_hz, 0.8 * r.fixed_frame[0].frequency_hz);
  EXPECT_LT(ground.frequency_hz, 1.2 * r.fixed_frame[0].frequency_hz);
}

TEST(Modes, PartsSayWhatMovesAndTheDescriptionIsTheirText) {
  ModesOptions o;
  o.simulate = false;
  const ModesResult r = AnalyzeModes(model::Compile(model::RobotSpec{}), o);
  ASSERT_EQ(r.fixed_frame.size(), 6u);
  // the lowest: the sphere bouncing vertically on its springs, alone
  const Mode& v = r.fixed_frame[0];
  ASSERT_EQ(v.parts.size(), 1u);
  EXPECT_EQ(v.parts[0].motion, Motion::kSphereTranslation);
  EXPECT_EQ(v.parts[0].axes, "z");
  EXPECT_NEAR(v.parts[0].share, 1.0, 1e-6);
  EXPECT_EQ(v.description, "sphere translation z 100%");
  for (const Mode& m : r.fixed_frame) {
    ASSERT_FALSE(m.parts.empty());
    for (size_t k = 1; k < m.parts.size(); ++k) EXPECT_GE(m.parts[k - 1].share, m.parts[k].share);
    for (const ModePart& p : m.parts) {
      EXPECT_NE(m.description.find(p.axes), std::string::npos) << m.description;
      // frame fixed: only the sphere moves
      EXPECT_TRUE(p.motion == Motion::kSphereTranslation || p.motion == Motion::kSphereRotation);
    }
  }
}

TEST(Modes, CheckOptionsNamesTheDurationAndItsRange) {
  ModesOptions o;
  EXPECT_EQ(testing::ErrorOf([&] { CheckModesOptions(o); }), "");
  o.duration = 1;
  EXPECT_EQ(testing::ErrorOf([&] { CheckModesOptions(o); }),
            "--duration: 1.000000 is out of range, allowed [2, 600] s");
  o.duration = kMaxModesDuration + 1;
  EXPECT_NE(testing::ErrorOf([&] { CheckModesOptions(o); }), "");
}

}  // namespace
}  // namespace tetrabot::analysis
