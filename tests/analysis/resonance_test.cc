// Tests src/analysis/resonance.cc: the drive frequencies of a controller, the
// natural frequencies they are compared with, and the frequency sweep.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "../input_error.h"
#include "tetrabot/analysis/resonance.h"
#include "tetrabot/control/controller_io.h"

namespace tetrabot::analysis {
namespace {

const model::Model& DefaultModel() {
  static const model::Model m = model::Compile(model::RobotSpec{});
  return m;
}

// every motor at offset A, amplitude B, frequency f, phase 0
control::Controller SingleSine(double f, double amplitude, double offset) {
  control::Controller c = SweepController(f, amplitude, offset);
  for (int i = 0; i < model::kMotors; ++i)
    c.genome[control::GeneIndex(1, i, 0, control::kPhase)] = 0;
  return c;
}

TEST(Resonance, LargestTermSumsEqualFrequenciesAndFollowsThePermutation) {
  control::Controller c;
  c.sines_per_motor = 3;
  c.genome.assign(control::GenomeLength(3), 0.0);
  auto set = [&](int channel, int term, double a, double b, double w, double d) {
    double* g = c.genome.data() + control::GeneIndex(3, channel, term, 0);
    g[0] = a, g[1] = b, g[2] = w, g[3] = d;
  };
  // channel 0: two terms at 20 rad/s in quadrature (|0.6 + 0.8i| = 1) beat one of 0.9 at 10 rad/s;
  // a constant term (C = 0) of amplitude 5 is no drive
  set(0, 0, 0.1, 0.6, 20.0, 0.0);
  set(0, 1, 0.0, 0.9, 10.0, 1.0);
  set(0, 2, 0.0, 0.8, 20.0, std::numbers::pi / 2);
  set(1, 0, 0.0, 5.0, 0.0, 1.0);
  set(1, 1, 0.0, 0.3, 7.0, -1.0);
  TermDrive t = LargestTerm(c, 0);
  EXPECT_NEAR(t.frequency_hz, 20.0 / (2 * std::numbers::pi), 1e-12);
  EXPECT_NEAR(t.amplitude, 1.0, 1e-12);
  EXPECT_NEAR(t.phase, std::atan2(0.8, 0.6), 1e-12);
  EXPECT_EQ(t.terms, 2);
  t = LargestTerm(c, 1);
  EXPECT_NEAR(t.frequency_hz, 7.0 / (2 * std::numbers::pi), 1e-12);
  EXPECT_NEAR(t.phase, 2 * std::numbers::pi - 1.0, 1e-12);  // folded into [0, 2 pi)
  EXPECT_EQ(t.terms, 1);
  EXPECT_EQ(LargestTerm(c, 2).terms, 0);  // all zero: no drive
  EXPECT_EQ(LargestTerm(c, 2).frequency_hz, 0.0);
  // motor 3 driven by channel 0
  c.permutation = {1, 2, 3, 0};
  EXPECT_NEAR(LargestTerm(c, 3).frequency_hz, 20.0 / (2 * std::numbers::pi), 1e-12);
  EXPECT_NEAR(LargestTerm(c, 0).frequency_hz, 7.0 / (2 * std::numbers::pi), 1e-12);
}

TEST(Resonance, MatchNaturalPrefersTheFundamentalThenHalvesAndDoubles) {
  const std::vector<NaturalFrequency> n{{NaturalKind::kVertical, "vertical", "", 3.3},
                                        {NaturalKind::kTwist, "twist", "", 7.0}};
  NaturalMatch m = MatchNatural(3.1, n);
  EXPECT_EQ(m.index, 0);
  EXPECT_EQ(m.multiple, 1.0);
  EXPECT_NEAR(m.ratio, 3.1 / 3.3, 1e-12);
  m = MatchNatural(1.7, n);  // 1.7 / 3.3 = 0.52: half of the vertical
  EXPECT_EQ(m.index, 0);
  EXPECT_EQ(m.multiple, 0.5);
  EXPECT_NEAR(m.ratio, 1.7 / 1.65, 1e-12);
  m = MatchNatural(14.5, n);  // twice the twist
  EXPECT_EQ(m.index, 1);
  EXPECT_EQ(m.multiple, 2.0);
  // within kNearNaturalTolerance (5 %) of the twist: the fundamental, though
  // 6.75 is nearer 6.6 = 2 x 3.3 on a log scale
  m = MatchNatural(6.75, n);
  EXPECT_EQ(m.index, 1);
  EXPECT_EQ(m.multiple, 1.0);
  EXPECT_TRUE(IsNear(m));
  // 7 % below the twist is beyond the tolerance: the nearest multiple wins
  m = MatchNatural(6.5, n);
  EXPECT_EQ(m.index, 0);
  EXPECT_EQ(m.multiple, 2.0);
  EXPECT_TRUE(IsNear(m));  // 6.5 / 6.6: 1.5 % off
  EXPECT_EQ(MatchNatural(0.0, n).index, -1);
  EXPECT_EQ(MatchNatural(3.0, {}).index, -1);
}

TEST(Resonance, NearMeansWithinFivePercent) {
  EXPECT_EQ(kNearNaturalTolerance, 0.05);
  EXPECT_TRUE(IsNear({0, 1.0, 1.0499}));
  EXPECT_TRUE(IsNear({0, 0.5, 0.9501}));
  EXPECT_FALSE(IsNear({0, 1.0, 1.051}));
  EXPECT_FALSE(IsNear({0, 2.0, 0.94}));
  EXPECT_FALSE(IsNear({}));  // no match
  // at the edge MatchNatural still prefers the fundamental
  const std::vector<NaturalFrequency> n{{NaturalKind::kVertical, "vertical", "", 4.0}};
  EXPECT_EQ(MatchNatural(4.0 * 1.049, n).multiple, 1.0);
  EXPECT_EQ(MatchNatural(4.0 * 0.951, n).multiple, 1.0);
}

TEST(Resonance, ModeKindsFromTheModesPartsNotTheirText) {
  Mode m;
  m.parts = {{Motion::kSphereTranslation, "z", 1.0}};
  EXPECT_EQ(KindOf(m), NaturalKind::kVertical);
  m.parts = {{Motion::kSphereTranslation, "xy", 1.0}};
  EXPECT_EQ(KindOf(m), NaturalKind::kHorizontal);
  m.parts = {{Motion::kSphereRotation, "z", 1.0}};
  EXPECT_EQ(KindOf(m), NaturalKind::kTwist);
  m.parts = {{Motion::kSphereRotation, "x", 1.0}};
  EXPECT_EQ(KindOf(m), NaturalKind::kRocking);
  m.parts = {{Motion::kSphereTranslation, "x", 0.6}, {Motion::kSphereRotation, "y", 0.4}};
  EXPECT_EQ(KindOf(m), NaturalKind::kOther);
  m.parts = {{Motion::kFrameTranslation, "z", 1.0}};
  EXPECT_EQ(KindOf(m), NaturalKind::kOther);
  m.parts.clear();
  EXPECT_EQ(KindOf(m), NaturalKind::kOther);
  EXPECT_TRUE(IsRotation(NaturalKind::kTwist));
  EXPECT_TRUE(IsRotation(NaturalKind::kRocking));
  EXPECT_FALSE(IsRotation(NaturalKind::kVertical));
  EXPECT_FALSE(IsRotation(NaturalKind::kHorizontal));
  EXPECT_FALSE(IsRotation(NaturalKind::kVerticalOnGround));
  EXPECT_STREQ(ToString(NaturalKind::kVerticalOnGround), "vertical on the ground");
  // back from a label, as a reader of result.json has it
  for (NaturalKind k : {NaturalKind::kVertical, NaturalKind::kHorizontal, NaturalKind::kTwist,
                        NaturalKind::kRocking, NaturalKind::kVerticalOnGround}) {
    EXPECT_EQ(NaturalKindFromLabel(ToString(k)), k);
  }
  EXPECT_EQ(NaturalKindFromLabel("mode 5"), NaturalKind::kOther);
  EXPECT_FALSE(NaturalKindFromLabel("mode").has_value());
  EXPECT_FALSE(NaturalKindFromLabel("mode x").has_value());
  EXPECT_FALSE(NaturalKindFromLabel("Vertical").has_value());
  // the default robot's: labels are the kinds' names
  const std::vector<NaturalFrequency> nat = NaturalFrequencies(DefaultModel(), false);
  ASSERT_EQ(nat.size(), 4u);
  const NaturalKind kinds[4] = {NaturalKind::kVertical, NaturalKind::kHorizontal,
                                NaturalKind::kTwist, NaturalKind::kRocking};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(nat[i].kind, kinds[i]) << i;
    EXPECT_EQ(nat[i].label, ToString(kinds[i])) << i;
  }
}

TEST(Resonance, SweepMarkersHalveOnlyTheTranslationsInsideTheSweep) {
  const std::vector<NaturalFrequency> n{{NaturalKind::kVertical, "vertical", "", 3.0},
                                        {NaturalKind::kTwist, "twist", "", 7.0},
                                        {NaturalKind::kHorizontal, "horizontal", "", 9.0}};
  SweepOptions o;
  o.min_hz = 1.0;
  o.max_hz = 8.0;
  const std::vector<SweepMarker> k = SweepMarkers(n, o);
  // 3 and 1.5 (vertical), 7 but not 3.5 (twist: a rotation), 4.5 but not 9 (outside)
  ASSERT_EQ(k.size(), 4u);
  EXPECT_EQ(k[0].frequency_hz, 3.0);
  EXPECT_EQ(k[0].multiple, 1.0);
  EXPECT_EQ(k[1].frequency_hz, 1.5);
  EXPECT_EQ(k[1].multiple, 0.5);
  EXPECT_EQ(k[2].frequency_hz, 7.0);
  EXPECT_EQ(k[2].index, 1);
  EXPECT_EQ(k[3].frequency_hz, 4.5);
  EXPECT_EQ(k[3].index, 2);
  EXPECT_EQ(k[3].multiple, 0.5);
}

TEST(Resonance, PhaseRelativeToMotorZeroOnlyAtOneFrequency) {
  DriveResult d;
  for (auto& mr : d.motors) mr.term.frequency_hz = 3.0;
  d.motors[0].term.phase = 0.5;
  d.motors[1].term.phase = 0.5 + std::numbers::pi / 2;    // +90 deg
  d.motors[2].term.phase = 0.5 + 1.5 * std::numbers::pi;  // +270 deg, folded to -90
  d.motors[3].term.frequency_hz = 3.1;
  EXPECT_NEAR(*PhaseRelativeToMotor0Deg(d, 0), 0.0, 1e-12);
  EXPECT_NEAR(*PhaseRelativeToMotor0Deg(d, 1), 90.0, 1e-9);
  EXPECT_NEAR(*PhaseRelativeToMotor0Deg(d, 2), -90.0, 1e-9);
  EXPECT_FALSE(PhaseRelativeToMotor0Deg(d, 3).has_value());
  d.motors[0].term.frequency_hz = 0;  // a constant motor 0: no phase to compare with
  EXPECT_FALSE(PhaseRelativeToMotor0Deg(d, 1).has_value());
}

TEST(Resonance, BaseSpringTiltAndTheFirstOrderBound) {
  const model::Model& m = DefaultModel();
  const SagTilt t = BaseSpringTilt(m);
  double tilt = 0;
  for (int i = 1; i < model::kMotors; ++i) tilt = std::max(tilt, SpringTilt(m, i));
  EXPECT_EQ(t.tilt_rad, tilt);
  EXPECT_NEAR(t.tilt_rad * 180 / std::numbers::pi, 6.3, 0.05);  // what analyze resonance prints
  EXPECT_NEAR(t.first_order_below_rad, 0.38, 0.005);
  // the top spring is along its disk's u: no tilt
  EXPECT_NEAR(SpringTilt(m, 0), 0.0, 1e-9);
}

TEST(Resonance, CheckOptionsNamesTheOptionValueAndRange) {
  using testing::ErrorOf;
  ResonanceOptions o;
  EXPECT_EQ(ErrorOf([&] { CheckResonanceOptions(o); }), "");
  auto with = [&](auto change) {
    ResonanceOptions x;
    change(x);
    return ErrorOf([&] { CheckResonanceOptions(x); });
  };
  EXPECT_EQ(with([](ResonanceOptions& x) { x.drive.duration = 2; }),
            "--duration: 2 is out of range, allowed [3, 600] s");
  EXPECT_EQ(with([](ResonanceOptions& x) { x.sweep.threads = -1; }),
            "--threads: -1 is out of range, allowed [0, 1024] (0: every core)");
  EXPECT_EQ(with([](ResonanceOptions& x) { x.sweep.min_hz = 0; }),
            "--sweep-min: 0 is out of range, allowed (0, 50] Hz");
  EXPECT_EQ(with([](ResonanceOptions& x) { x.sweep.max_hz = 60; }),
            "--sweep-max: 60 is out of range, allowed (0, 50] Hz");
  EXPECT_EQ(with([](ResonanceOptions& x) {
              x.sweep.min_hz = 5;
              x.sweep.max_hz = 4;
            }),
            "--sweep-min: 5 Hz must be below --sweep-max 4 Hz");
  EXPECT_EQ(with([](ResonanceOptions& x) { x.sweep.step_hz = -1; }),
            "--sweep-step: -1 must be > 0 Hz");
  EXPECT_EQ(with([](ResonanceOptions& x) { x.sweep.step_hz = 0.0001; }),
            "--sweep-step: 0.0001 Hz gives 75001 frequencies, at most 2000");
  // without the sweep its settings are not looked at
  EXPECT_EQ(with([](ResonanceOptions& x) {
              x.run_sweep = false;
              x.sweep.min_hz = 0;
            }),
            "");
  const model::Model& m = DefaultModel();
  o.sweep.amplitude = 9;
  EXPECT_EQ(ErrorOf([&] { CheckSweepDrive(m, o); }),
            "--sweep-amplitude: 9 is out of range, allowed [0, 5.2] rad (the servo's travel)");
  o.sweep.amplitude = 1;
  o.sweep.offset = 9;
  EXPECT_EQ(ErrorOf([&] { CheckSweepDrive(m, o); }),
            "--sweep-offset: 9 is out of range, allowed [-2.6, 2.6] rad (the servo's range)");
  o.run_sweep = false;
  EXPECT_EQ(ErrorOf([&] { CheckSweepDrive(m, o); }), "");
}

TEST(Resonance, BandsAreRunsAboveHalfTheLargestStrongestFirst) {
  const std::vector<double> f{1, 2, 3, 4, 5, 6, 7, 8};
  const std::vector<double> v{0, 6, 4, 1, 8, 10, 9, 12};
  std::vector<bool> healthy(8, true);
  healthy[7] = false;  // an unhealthy point counts for nothing and ends a band
  const std::vector<SweepBand> b = Bands(f, v, healthy);
  ASSERT_EQ(b.size(), 2u);  // half of 10: 2 (6); 5..7 (8, 10, 9); 3 (4) is below
  EXPECT_EQ(b[0].from_hz, 5);
  EXPECT_EQ(b[0].to_hz, 7);
  EXPECT_EQ(b[0].peak_hz, 6);
  EXPECT_EQ(b[0].peak_value, 10);
  EXPECT_EQ(b[1].from_hz, 2);
  EXPECT_EQ(b[1].to_hz, 2);
  EXPECT_TRUE(Bands(f, std::vector<double>(8, 0.0), healthy).empty());
}

TEST(Resonance, SweepFrequenciesIncludeBothEnds) {
  SweepOptions o;
  const std::vector<double> f = SweepFrequencies(o);  // 0.5 .. 8 in 0.1
  ASSERT_EQ(f.size(), 76u);
  EXPECT_DOUBLE_EQ(f.front(), 0.5);
  EXPECT_NEAR(f.back(), 8.0, 1e-12);
  o.step_hz = 0;
  EXPECT_THROW(SweepFrequencies(o), std::invalid_argument);
  o.step_hz = 0.1;
  o.min_hz = 9;
  EXPECT_THROW(SweepFrequencies(o), std::invalid_argument);
}

TEST(Resonance, SpringDriveIsAboutLMinusRCosTheta) {
  const model::Model& m = DefaultModel();
  const double r = m.spec.actuator.disk_radius;
  for (int i = 0; i < model::kMotors; ++i) {
    EXPECT_NEAR(SpringDriveLength(m, i, 0.0), m.equilibrium.spring_length[i], 1e-9) << i;
  }
  // the top spring hangs along its disk's axis u (the sag is vertical): exactly
  // sqrt((D - r cos)^2 + (r sin)^2), D = L(0) + r, even in theta, about L - r cos theta
  const double d = SpringDriveLength(m, 0, 0.0) + r;
  EXPECT_NEAR(SpringTilt(m, 0), 0.0, 1e-9);
  for (double theta : {0.3, -0.3, 1.0, 2.0}) {
    EXPECT_NEAR(SpringDriveLength(m, 0, theta),
                std::hypot(d - r * std::cos(theta), r * std::sin(theta)), 1e-12)
        << theta;
  }
  // slope and curvature at 0: the base springs are tilted by the sag, so their length
  // changes at first order, r sin(tilt); the curvature is r (1 + r/L) (the sideways term)
  const double h = 1e-4;
  for (int i = 0; i < model::kMotors; ++i) {
    const double l0 = SpringDriveLength(m, i, 0), lp = SpringDriveLength(m, i, h),
                 lm = SpringDriveLength(m, i, -h);
    const double slope = (lp - lm) / (2 * h), curvature = (lp - 2 * l0 + lm) / (h * h);
    EXPECT_NEAR(std::abs(slope), r * std::sin(SpringTilt(m, i)), 1e-6 * r) << i;
    EXPECT_NEAR(curvature, r * (1 + r / l0), 0.02 * r) << i;
    if (i > 0) {
      // measured 6.3 degrees for the default robot (21 mm sag)
      EXPECT_GT(SpringTilt(m, i), 0.05) << i;
      EXPECT_LT(SpringTilt(m, i), 0.2) << i;
    }
  }
  // without gravity there is no sag and no tilt
  model::RobotSpec weightless;
  weightless.simulation.gravity = 0;
  const model::Model w = model::Compile(weightless);
  for (int i = 0; i < model::kMotors; ++i) EXPECT_NEAR(SpringTilt(w, i), 0.0, 1e-6) << i;
}

TEST(Resonance, SphereInFrameUsesTheFrameAxes) {
  sim::Sample s{};
  s.frame.position = model::Vec3(1, 2, 3);
  s.frame.orientation =
      Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, model::Vec3::UnitZ()));
  s.sphere.position = s.frame.position + model::Vec3(0, 0.01, -0.02);  // world +y
  const model::Vec3 d = SphereInFrame(s);
  EXPECT_NEAR(d.x(), 0.01, 1e-12);  // the frame's x axis points along world +y
  EXPECT_NEAR(d.y(), 0.0, 1e-12);
  EXPECT_NEAR(d.z(), -0.02, 1e-12);
}

TEST(Resonance, DominantPeakOfASine) {
  std::vector<double> x;
  const double dt = 0.005;
  for (int k = 0; k < 1100; ++k) x.push_back(0.01 * std::sin(2 * std::numbers::pi * 4.2 * k * dt));
  const Peak p = DominantPeak(AmplitudeSpectrum(x, dt), 0.2, 40);
  EXPECT_NEAR(p.frequency_hz, 4.2, 2e-3);
  EXPECT_NEAR(p.amplitude, 0.01, 2e-4);
  EXPECT_EQ(DominantPeak(Spectrum{}, 0.2, 40).frequency_hz, 0.0);
}

// A single sine at 3 Hz, inside the servo's speed bound (0.3 rad: 5.7 rad/s of 6.5).
TEST(Resonance, DriveFrequenciesOfASyntheticController) {
  DriveOptions fixed;
  fixed.frame_fixed = true;
  // without the sag (no gravity) a drive about offset 0 changes every spring's length at
  // twice the drive frequency: 2 J2(B) r (1 + r/L) = 0.78 mm at 6 Hz; about offset 1 rad
  // at the drive frequency, first order: r sin(A) B = 7.6 mm
  model::RobotSpec weightless;
  weightless.simulation.gravity = 0;
  const model::Model w = model::Compile(weightless);
  const DriveResult w0 = AnalyzeDrive(w, SingleSine(3.0, 0.3, 0.0), fixed);
  const DriveResult w1 = AnalyzeDrive(w, SingleSine(3.0, 0.3, 1.0), fixed);
  ASSERT_TRUE(w0.episode.healthy() && w1.episode.healthy());
  EXPECT_GT(w0.samples, 1000);  // 5.5 s at 200 Hz
  for (int i = 0; i < model::kMotors; ++i) {
    EXPECT_NEAR(w0.motors[i].term.frequency_hz, 3.0, 1e-12);
    EXPECT_NEAR(w0.motors[i].term.amplitude, 0.3, 1e-12);
    EXPECT_NEAR(w0.motors[i].angle.frequency_hz, 3.0, 0.01) << i;
    EXPECT_NEAR(w0.motors[i].angle.amplitude, 0.3, 0.02) << i;
    EXPECT_NEAR(w0.motors[i].spring_drive.frequency_hz, 6.0, 0.01) << i;
    EXPECT_NEAR(w0.motors[i].spring_drive.amplitude, 0.78e-3, 0.08e-3) << i;
    EXPECT_NEAR(w1.motors[i].angle.frequency_hz, 3.0, 0.01) << i;
    EXPECT_NEAR(w1.motors[i].spring_drive.frequency_hz, 3.0, 0.01) << i;
    EXPECT_NEAR(w1.motors[i].spring_drive.amplitude, 0.03 * std::sin(1.0) * 0.3, 0.8e-3) << i;
  }

  // the default robot on the ground: the top spring still at 6 Hz; the base springs, tilted
  // 6.3 deg by the sag, at 3 Hz: r sin(tilt) B = 0.99 mm beats 0.75 mm at 6 Hz below
  // B = 0.38 rad. The simulated lengths follow the sphere, which the mount points'
  // sideways motion r sin(theta) shakes at the drive frequency, near the 3.1-3.3 Hz
  // modes (measured 3.00 Hz, sphere 19-47 mm peak to peak).
  const model::Model& m = DefaultModel();
  const DriveResult zero = AnalyzeDrive(m, SingleSine(3.0, 0.3, 0.0));
  ASSERT_TRUE(zero.episode.healthy()) << zero.episode.reason;
  EXPECT_NEAR(zero.motors[0].spring_drive.frequency_hz, 6.0, 0.01);
  for (int i = 0; i < model::kMotors; ++i) {
    const MotorResonance& mr = zero.motors[i];
    EXPECT_NEAR(mr.angle.frequency_hz, 3.0, 0.01) << i;
    if (i > 0) {
      EXPECT_NEAR(mr.spring_drive.frequency_hz, 3.0, 0.01) << i;
      EXPECT_NEAR(mr.spring_drive.amplitude, 0.03 * std::sin(SpringTilt(m, i)) * 0.3, 0.1e-3) << i;
    }
    EXPECT_NEAR(mr.spring_length.frequency_hz, 3.0, 0.1) << i;
  }
  EXPECT_NEAR(zero.sphere.frequency_hz, 3.0, 0.1);
  // about a large offset everything is at the drive frequency
  const DriveResult large = AnalyzeDrive(m, SingleSine(3.0, 0.3, 1.0));
  ASSERT_TRUE(large.episode.healthy()) << large.episode.reason;
  for (int i = 0; i < model::kMotors; ++i) {
    const MotorResonance& mr = large.motors[i];
    EXPECT_NEAR(mr.angle.frequency_hz, 3.0, 0.01) << i;
    EXPECT_NEAR(mr.spring_drive.frequency_hz, 3.0, 0.01) << i;
    EXPECT_NEAR(mr.spring_length.frequency_hz, 3.0, 0.1) << i;
  }
  // beyond the servo's speed bound (1 rad at 3 Hz wants 18.8 rad/s) the angle is a
  // triangle of 6.5 / (4 * 3) = 0.54 rad at the same frequency, fundamental 8/pi^2 of that
  const DriveResult fast = AnalyzeDrive(m, SingleSine(3.0, 1.0, 1.0));
  for (const MotorResonance& mr : fast.motors) {
    EXPECT_NEAR(mr.term.amplitude, 1.0, 1e-12);
    EXPECT_NEAR(mr.angle.frequency_hz, 3.0, 0.01);
    EXPECT_LT(mr.angle.amplitude, 0.6);
    EXPECT_GT(mr.angle.amplitude, 0.35);
  }
}

TEST(Resonance, SweepIsDeterministicAndIndependentOfThreads) {
  SweepOptions o;
  o.min_hz = 1.7;
  o.max_hz = 3.4;
  o.step_hz = 0.85;  // 1.7, 2.55, 3.4
  o.duration = 4.0;
  o.threads = 1;
  const SweepResult one = SweepFrequency(DefaultModel(), o);
  o.threads = 2;
  const SweepResult two = SweepFrequency(DefaultModel(), o);
  const SweepResult again = SweepFrequency(DefaultModel(), o);
  ASSERT_EQ(one.points.size(), 3u);
  for (const SweepResult* r : {&two, &again}) {
    ASSERT_EQ(r->points.size(), one.points.size());
    for (size_t i = 0; i < one.points.size(); ++i) {
      const SweepPoint& a = one.points[i];
      const SweepPoint& b = r->points[i];
      EXPECT_EQ(a.frequency_hz, b.frequency_hz);
      EXPECT_EQ(a.healthy, b.healthy);
      EXPECT_EQ(a.distance_m, b.distance_m);  // bit-identical
      EXPECT_EQ(a.sphere_peak_to_peak_m, b.sphere_peak_to_peak_m);
      EXPECT_EQ(a.sphere_axis_peak_to_peak_m, b.sphere_axis_peak_to_peak_m);
      EXPECT_EQ(a.sphere_hz, b.sphere_hz);
      EXPECT_EQ(a.motor_peak_to_peak, b.motor_peak_to_peak);
    }
    EXPECT_EQ(r->distance_bands.size(), one.distance_bands.size());
  }
  // a sweep point is the episode of the sweep controller
  sim::EpisodeSettings s;
  s.duration = 4.0;
  const sim::EpisodeResult e = sim::RunEpisode(DefaultModel(), SweepController(2.55, 1.0, 0.8), s);
  EXPECT_EQ(one.points[1].distance_m, e.distance_m);
}

// The frequency response of the default sweep controller (offset 0.8, amplitude 1 rad,
// phases 0, 0, 120, 240 deg). Measured on a 0.25 Hz grid from 1 to 6 Hz: the sphere's
// peak-to-peak amplitude is ~30 mm off resonance and 100 mm at 3.25 Hz (the vertical
// 3.30 Hz and horizontal 3.61 Hz modes), with a second peak of 93 mm at 1.75 Hz, half of
// them: a 1 rad drive is cut by the servo's speed bound into a triangle, and the cos
// geometry adds its second harmonic, which drives the modes from half their frequency (the
// sphere then moves at 2f). Above 4 Hz the servo's amplitude falls as 1/f and the sphere
// barely moves (6 mm at 5 Hz). The distance is large only in these bands: 22 cm at 3.25 Hz,
// 11 cm at 1.75 Hz, under 1 cm elsewhere.
TEST(Resonance, SweepPeaksAtTheVerticalAndHorizontalModesOrHalfThem) {
  const model::Model& m = DefaultModel();
  const std::vector<NaturalFrequency> nat = NaturalFrequencies(m, false);
  ASSERT_EQ(nat.size(), 4u);  // vertical, horizontal, twist, rocking
  EXPECT_EQ(nat[0].label, "vertical");
  EXPECT_NEAR(nat[0].frequency_hz, 3.30, 0.01);
  EXPECT_EQ(nat[1].label, "horizontal");
  EXPECT_NEAR(nat[1].frequency_hz, 3.61, 0.01);
  SweepOptions o;
  o.min_hz = 1.0;
  o.max_hz = 6.0;
  o.step_hz = 0.25;
  o.threads = 2;
  const SweepResult r = SweepFrequency(m, o);
  ASSERT_EQ(r.points.size(), 21u);
  size_t top = 0, far = 0;
  for (size_t i = 0; i < r.points.size(); ++i) {
    ASSERT_TRUE(r.points[i].healthy) << r.points[i].frequency_hz;
    if (r.points[i].sphere_peak_to_peak_m > r.points[top].sphere_peak_to_peak_m) top = i;
    if (r.points[i].distance_m > r.points[far].distance_m) far = i;
  }
  // near (10 %) the vertical or horizontal mode, or half of either
  auto near_mode = [&](double f) {
    for (int k = 0; k < 2; ++k) {
      for (double mult : {1.0, 0.5}) {
        if (std::abs(f / (mult * nat[k].frequency_hz) - 1) <= 0.1) return true;
      }
    }
    return false;
  };
  const double f_top = r.points[top].frequency_hz;
  EXPECT_TRUE(near_mode(f_top)) << f_top;
  EXPECT_TRUE(near_mode(r.points[far].frequency_hz)) << r.points[far].frequency_hz;
  // a resonance, not a trend: off resonance (2.5 Hz, 5 Hz) a third of the peak or less
  auto at = [&](double f) { return r.points[static_cast<size_t>(std::lround((f - 1.0) / 0.25))]; };
  EXPECT_LT(at(2.5).sphere_peak_to_peak_m, r.points[top].sphere_peak_to_peak_m / 3);
  EXPECT_LT(at(5.0).sphere_peak_to_peak_m, r.points[top].sphere_peak_to_peak_m / 3);
  EXPECT_GT(r.points[far].distance_m, 0.10);
  EXPECT_LT(at(2.5).distance_m, 0.01);
  EXPECT_LT(at(5.0).distance_m, 0.01);
  // both bands of the amplitude: at the modes and at half of them
  bool fundamental = false, half = false;
  for (const SweepBand& b : r.amplitude_bands) {
    const NaturalMatch mt = MatchNatural(b.peak_hz, nat);
    ASSERT_GE(mt.index, 0);
    EXPECT_LE(mt.index, 1) << b.peak_hz;
    EXPECT_NEAR(mt.ratio, 1.0, 0.1) << b.peak_hz;
    fundamental |= mt.multiple == 1.0;
    half |= mt.multiple == 0.5;
  }
  EXPECT_TRUE(fundamental);
  EXPECT_TRUE(half);
  // at half the mode frequency the sphere answers at twice the drive
  EXPECT_NEAR(at(1.75).sphere_hz, 3.5, 0.1);
  EXPECT_NEAR(at(3.25).sphere_hz, 3.25, 0.1);
}

// End to end on the built-in demo controller (evolved on the default robot).
TEST(Resonance, DemoDrivesNearANaturalFrequency) {
  const model::Model& m = DefaultModel();
  ResonanceOptions o;
  o.sweep.min_hz = 3.0;
  o.sweep.max_hz = 3.5;
  o.sweep.step_hz = 0.25;
  o.sweep.threads = 2;
  const ResonanceResult r = AnalyzeResonance(m, control::ResolveController("demo"), o);
  ASSERT_EQ(r.natural.size(), 5u);  // four frame-fixed modes and the one on the ground
  EXPECT_EQ(r.natural.back().label, "vertical on the ground");
  for (const NaturalFrequency& n : r.natural) {
    EXPECT_TRUE(std::isfinite(n.frequency_hz) && n.frequency_hz > 0) << n.label;
  }
  ASSERT_TRUE(r.drive.episode.healthy()) << r.drive.episode.reason;
  EXPECT_GT(r.drive.episode.distance_m, 0.3);
  for (int i = 0; i < model::kMotors; ++i) {
    const MotorResonance& mr = r.drive.motors[i];
    for (double f : {mr.term.frequency_hz, mr.angle.frequency_hz, mr.spring_drive.frequency_hz,
                     mr.spring_length.frequency_hz}) {
      EXPECT_TRUE(std::isfinite(f) && f > 0.2 && f < 40) << "motor " << i << ": " << f;
    }
    // the paper's claim: near (kNearNaturalTolerance) a natural frequency, itself not a multiple
    const NaturalMatch mt = MatchNatural(mr.angle.frequency_hz, r.natural);
    EXPECT_EQ(mt.multiple, 1.0) << i;
    EXPECT_TRUE(IsNear(mt)) << i << ": " << mt.ratio;
    // the genes' frequency is what the servo runs at
    EXPECT_NEAR(mr.angle.frequency_hz, mr.term.frequency_hz, 0.02) << i;
  }
  EXPECT_TRUE(std::isfinite(r.drive.sphere.frequency_hz) && r.drive.sphere.frequency_hz > 0.2);
  for (const Peak& p : r.drive.sphere_axis) EXPECT_TRUE(std::isfinite(p.frequency_hz));
  EXPECT_EQ(r.sweep.points.size(), 3u);
  // the range of the drive frequencies
  EXPECT_GT(r.drive.drive_max_hz, 0.0);
  for (const MotorResonance& mr : r.drive.motors) {
    EXPECT_LE(r.drive.drive_min_hz, mr.angle.frequency_hz);
    EXPECT_GE(r.drive.drive_max_hz, mr.angle.frequency_hz);
  }
}

}  // namespace
}  // namespace tetrabot::analysis
