// Tests src/analysis/rolling.cc: the simplified tipping model of III.D.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "../input_error.h"
#include "tetrabot/analysis/rolling.h"

namespace tetrabot::analysis {
namespace {

TEST(Rolling, GeometryOfARegularTetrahedron) {
  const model::Model m = model::Compile(model::RobotSpec{});
  const RollingModel rm(m);
  // edge to centroid a / (2 sqrt 2); the centroid 35.26 deg above the ground seen from the edge
  EXPECT_NEAR(rm.pivot_to_centroid(), 0.480 / (2 * std::sqrt(2.0)), 1e-12);
  EXPECT_NEAR(rm.beta(), std::asin(1 / std::sqrt(3.0)), 1e-12);
  EXPECT_NEAR(rm.tip_angle() * 180 / std::numbers::pi, 54.7356, 1e-4);
}

TEST(Rolling, RestIsAnEquilibrium) {
  const model::Model m = model::Compile(model::RobotSpec{});
  const RollingModel rm(m);
  const Eigen::Vector3d a = rm.Acceleration(rm.Rest());
  EXPECT_LT(a.norm(), 1e-9);
  EXPECT_FALSE(Tips(rm, 0.0, 0.0, RollingOptions{}));
}

TEST(Rolling, IntegratorConservesEnergyWithoutDamping) {
  model::RobotSpec spec;
  spec.spring.damping = 0.0;
  const model::Model m = model::Compile(spec);
  const RollingModel rm(m, /*ground=*/false);  // free to swing about the edge both ways
  RollingState s = rm.Rest();
  s.q[0] = 0.4;
  s.qd[1] = 1.0;
  const double e0 = rm.Energy(s);
  double worst = 0;
  for (int k = 0; k < 10000; ++k) {  // 2 s at 0.2 ms
    rm.Step(s, 2e-4);
    worst = std::max(worst, std::abs(rm.Energy(s) - e0));
  }
  EXPECT_GT(std::abs(s.q[0] - 0.4), 0.1);  // it did swing
  EXPECT_LT(worst, 1e-5 * std::abs(e0));   // RK4: error O(dt^4)
  // halving the step cuts the error by about 16
  RollingState h = rm.Rest();
  h.q[0] = 0.4;
  h.qd[1] = 1.0;
  double worst_half = 0;
  for (int k = 0; k < 20000; ++k) {
    rm.Step(h, 1e-4);
    worst_half = std::max(worst_half, std::abs(rm.Energy(h) - e0));
  }
  EXPECT_LT(worst_half, worst / 8);
}

TEST(Rolling, EnergyBoundsAreClosedForms) {
  const model::Model m = model::Compile(model::RobotSpec{});
  RollingOptions o;
  o.directions = 8;
  const RollingResult r = AnalyzeRolling(m, o);
  const double lift = 0.480 / (2 * std::sqrt(2.0)) * (1 - 1 / std::sqrt(3.0));
  EXPECT_NEAR(r.energy_bound_frame, std::sqrt(2 * 0.776 * 9.81 * lift / 1.392), 1e-9);
  EXPECT_GT(r.energy_bound_both, r.energy_bound_frame);
  // the dynamic threshold lies above the bound of the frame alone, and the step does not matter
  EXPECT_GT(r.min_threshold, r.energy_bound_frame);
  EXPECT_NEAR(r.min_threshold_half_dt, r.min_threshold, 2 * o.tolerance);
}

TEST(Rolling, ThresholdGrowsWithFrameMass) {
  RollingOptions o;
  o.directions = 8;
  o.tolerance = 5e-3;
  double last = 0;
  for (double mass : {0.4, 0.776, 1.2, 1.8}) {
    model::RobotSpec spec;
    spec.frame.mass = mass;
    const RollingResult r = AnalyzeRolling(model::Compile(spec), o);
    EXPECT_GT(r.min_threshold, last) << "frame mass " << mass;
    last = r.min_threshold;
  }
}

TEST(Rolling, LagrangeMultipliersGiveTheSameMotion) {
  // the frame as a free planar body held at the edge by multipliers, against
  // the reduced generalised coordinates: one system, two formulations
  const model::Model m = model::Compile(model::RobotSpec{});
  const RollingModel reduced(m, false);
  const ConstrainedRollingModel constrained(m);
  RollingState r = reduced.Rest();
  r.qd[1] = -2.0;
  r.qd[2] = 1.5;
  ConstrainedRollingModel::State c = constrained.From(r);
  double worst = 0;
  for (int k = 0; k < 5000; ++k) {
    reduced.Step(r, 1e-4);
    constrained.Step(c, 1e-4);
    worst = std::max(worst, (constrained.Reduced(c).q - r.q).norm());
  }
  EXPECT_GT(r.q[0], 0.5);  // it tipped a long way
  EXPECT_LT(worst, 1e-9);
}

TEST(Rolling, TheEdgeWouldHaveToPullAndGripBeyondTheContact) {
  const model::Model m = model::Compile(model::RobotSpec{});
  RollingOptions o;
  o.directions = 12;
  const RollingResult r = AnalyzeRolling(m, o);
  // at the threshold the fixed edge must pull the frame down at some moment
  // (the robot would lift off) and grip harder than mu = 5 allows: the
  // paper's "the friction to enforce the assumed constraint is not available"
  EXPECT_LT(r.edge.min_normal, 0.0);
  EXPECT_GT(r.edge.max_friction, m.spec.contact.mu);
}

TEST(Rolling, OdeCheckClassifiesWhatTheFrameDid) {
  const model::Model m = model::Compile(model::RobotSpec{});
  // a gentle push does nothing; the simplified model's horizontal threshold makes ODE move
  const RollingCheck calm = CheckRollingSimulated(m, 0.2, 0.0, 5.0);
  EXPECT_TRUE(calm.healthy);
  EXPECT_EQ(calm.outcome, "neither");
  EXPECT_LT(calm.max_tilt_deg, 5.0);
  const RollingCheck hard = CheckRollingSimulated(m, 3.5, 0.0, 5.0);
  EXPECT_TRUE(hard.healthy);
  EXPECT_NE(hard.outcome, "neither");
}

TEST(Rolling, CheckOptionsNamesTheOptionAndItsRange) {
  RollingOptions o;
  EXPECT_EQ(testing::ErrorOf([&] { CheckRollingOptions(o); }), "");
  o.directions = 3;
  EXPECT_EQ(testing::ErrorOf([&] { CheckRollingOptions(o); }),
            "--directions: 3 is out of range, allowed [4, 3600]");
  o.directions = 36;
  o.dt = 0.003;
  EXPECT_EQ(testing::ErrorOf([&] { CheckRollingOptions(o); }),
            "--dt: out of range, allowed (0, 0.002] s");
  o.dt = kMaxRollingDt;
  EXPECT_EQ(testing::ErrorOf([&] { CheckRollingOptions(o); }), "");
}

TEST(Rolling, ThresholdsAreCheckedAtTheBestAndTheHorizontalDirection) {
  const model::Model m = model::Compile(model::RobotSpec{});
  RollingResult r;
  r.psi_deg = {-20, 5, 30};
  r.threshold = {std::numeric_limits<double>::infinity(), 2.0, 1.5};
  r.min_psi_deg = 30;
  r.min_threshold = 1.5;
  const std::vector<RollingCheckAt> c = CheckThresholdsSimulated(m, r);
  // the most favourable first, then the one nearest psi = 0; each at the
  // spec's friction and at kHoldingMu
  ASSERT_EQ(c.size(), 4u);
  const double psi[4] = {30, 30, 5, 5};
  const double speed[4] = {1.5, 1.5, 2.0, 2.0};
  const double mu[4] = {m.spec.contact.mu, kHoldingMu, m.spec.contact.mu, kHoldingMu};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(c[i].psi_deg, psi[i]) << i;
    EXPECT_EQ(c[i].check.speed, speed[i]) << i;
    EXPECT_EQ(c[i].check.mu, mu[i]) << i;
    EXPECT_FALSE(c[i].check.outcome.empty()) << i;
  }
  // an infinite threshold is not simulated
  r.threshold[1] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(CheckThresholdsSimulated(m, r).size(), 2u);
}

}  // namespace
}  // namespace tetrabot::analysis
