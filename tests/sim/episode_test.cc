// Tests src/sim/episode.cc physics against values derived here: rest, sag,
// vibration frequency, time-step independence of the contact, health.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "tetrabot/control/controller_io.h"
#include "tetrabot/model/paper.h"
#include "tetrabot/sim/episode.h"
#include "tetrabot/sim/ode/contact.h"
#include "engines.h"

namespace tetrabot::sim {
namespace {

using testing::ZeroCrossingFrequency;

// The vertical sag of the sphere, solved here from the geometry alone: the top
// spring along z, three base springs whose directions from the centred sphere
// point 19.47 degrees below the horizontal (cos = -1/3 with z); the sphere sags
// by s, the mount points move with it.
double IndependentSag(const model::RobotSpec& spec) {
  const double d = spec.frame.side_length * std::sqrt(6.0) / 4.0;
  const double lc = d - spec.actuator.disk_offset - spec.actuator.disk_radius;
  const double k = spec.spring.stiffness, l0 = spec.spring.rest_length;
  const double w = spec.sphere.mass * spec.simulation.gravity;
  auto up_force = [&](double s) {
    const double top = k * (lc + s - l0);  // top spring, straight up
    // base spring: vector lc*u + s*z with u.z = -1/3
    const double lb = std::sqrt(lc * lc - 2.0 / 3.0 * lc * s + s * s);
    const double base_up = k * std::max(0.0, lb - l0) * (-lc / 3.0 + s) / lb;
    return top + 3.0 * base_up - w;
  };
  double lo = 0.0, hi = 0.1;  // up_force(lo) < 0 < up_force(hi)
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (up_force(mid) < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(Episode, RestingRobotStaysPutOnThreeVertices) {
  const model::Model m = model::Compile(model::RobotSpec{});
  EpisodeSettings s;  // 7.5 s, settled first
  s.record_stride = 10;
  std::vector<Sample> traj;
  const EpisodeResult r = RunEpisode(m, control::ZeroController(2), s, &traj);
  ASSERT_TRUE(r.healthy()) << r.reason;
  double worst = 0;
  for (const Sample& x : traj) {
    worst = std::max(worst, (x.frame.position - r.start_position).norm());
    EXPECT_EQ(x.frame_contacts, 3) << "at t = " << x.t;  // one contact per base vertex sphere
    EXPECT_EQ(x.sphere_contacts, 0) << "at t = " << x.t;
  }
  EXPECT_LT(worst, 0.001);  // 1 mm
  EXPECT_LT(r.distance_m, 0.001);
  EXPECT_EQ(r.airborne_fraction, 0.0);
}

TEST(Episode, SagMatchesTheStaticSolution) {
  // start with the sphere centred (no sag), frame held, heavy spring damping so that it
  // settles, and compare where it comes to rest with the statics solved independently
  model::RobotSpec spec;
  spec.spring.damping = 15.0;
  const model::Model m = model::Compile(spec);
  EpisodeSettings s;
  s.settle = false;
  s.frame_fixed = true;
  s.duration = 8.0;
  s.sphere_offset = -m.equilibrium.sphere_offset;  // back to the centroid
  const EpisodeResult r = RunEpisode(m, control::ZeroController(1), s);
  ASSERT_TRUE(r.healthy()) << r.reason;
  const double sag = r.frame_final.position.z() - r.sphere_final.position.z();
  const double expected = IndependentSag(spec);
  EXPECT_NEAR(sag, expected, 0.02 * expected);
  EXPECT_NEAR(m.equilibrium.sag, expected, 1e-9);  // the compiled model agrees exactly
  EXPECT_NEAR(r.sphere_final.linear_velocity.norm(), 0.0, 1e-4);  // it did come to rest
}

class FreeVibration : public ::testing::TestWithParam<EngineKind> {};

TEST_P(FreeVibration, MatchesLinearisedFourSpringModel) {
  // gravity and ground off, frame held: a small displacement of the sphere
  // oscillates at sqrt(K/m), K = k (4/3 + 8/3 (1 - L0/L)) (derived in the
  // README), within 2 % in every engine
  model::RobotSpec spec;
  spec.spring.damping = 0.0;
  const model::Model m = model::Compile(spec);
  const double k = spec.spring.stiffness, l0 = spec.spring.rest_length;
  const double len = m.centroid_to_vertex - spec.actuator.disk_offset - spec.actuator.disk_radius;
  const double stiffness = k * (4.0 / 3.0 + 8.0 / 3.0 * (1.0 - l0 / len));
  const double expected_hz = std::sqrt(stiffness / spec.sphere.mass) / (2 * std::numbers::pi);
  for (const model::Vec3& dir :
       {model::Vec3(1, 0, 0), model::Vec3(0, 0, 1), model::Vec3(0, 1, 0)}) {
    EpisodeSettings s;
    s.engine = GetParam();
    s.gravity = false;
    s.ground = false;
    s.frame_fixed = true;
    s.settle = false;
    s.duration = 3.0;
    s.sphere_offset = 0.001 * dir;
    s.record_stride = 1;
    std::vector<Sample> traj;
    const EpisodeResult r = RunEpisode(m, control::ZeroController(1), s, &traj);
    ASSERT_TRUE(r.healthy()) << r.reason;
    std::vector<double> t, x;
    for (const Sample& smp : traj) {
      t.push_back(smp.t);
      x.push_back(smp.sphere.position.dot(dir));
    }
    EXPECT_NEAR(ZeroCrossingFrequency(t, x), expected_hz, 0.02 * expected_hz) << dir.transpose();
  }
  // and the paper's equation (4) assumes 4k: a different, higher number
  EXPECT_GT(m.eq4_sphere_hz, 1.2 * expected_hz);
}

INSTANTIATE_TEST_SUITE_P(Engines, FreeVibration, ::testing::ValuesIn(testing::BuiltEngines()),
                         testing::EngineName());

TEST(OdeContact, SoftnessGivesTableOneAtOneMillisecondAndTheSameContactAtAnyStep) {
  const model::ContactSpec c;
  const ode::SoftContact at1ms = ode::ContactSoftness(c, 0.001);
  EXPECT_NEAR(at1ms.cfm, paper::kContactSoftCfm, 1e-12);  // Table I: 0.1
  EXPECT_NEAR(at1ms.erp, paper::kOdeDefaultErp, 1e-12);   // ODE's default ERP 0.2
  // at any dt the same stiffness and damping: kp = ERP/(CFM dt), kd = (1-ERP)/CFM
  for (double dt : {0.0005, 0.002, 0.01}) {
    const ode::SoftContact ec = ode::ContactSoftness(c, dt);
    EXPECT_NEAR(ec.erp / (ec.cfm * dt), c.stiffness, 1e-6);
    EXPECT_NEAR((1 - ec.erp) / ec.cfm, c.damping, 1e-9);
  }
}

TEST(OdeContact, FromOdeTermsIsTheInverse) {
  // Table I's CFM 0.1 with the default ERP 0.2 at 1 ms: the default spec's contact
  const ode::StiffnessDamping k =
      ode::ContactFromSoftness(paper::kOdeDefaultErp, paper::kContactSoftCfm, 0.001);
  const model::ContactSpec c;
  EXPECT_NEAR(k.stiffness, c.stiffness, 1e-9);
  EXPECT_NEAR(k.damping, c.damping, 1e-12);
  // and back, at another step and surface
  model::ContactSpec soft;
  const ode::StiffnessDamping s = ode::ContactFromSoftness(0.5, 0.02, 0.0005);
  soft.stiffness = s.stiffness;
  soft.damping = s.damping;
  const ode::SoftContact back = ode::ContactSoftness(soft, 0.0005);
  EXPECT_NEAR(back.erp, 0.5, 1e-12);
  EXPECT_NEAR(back.cfm, 0.02, 1e-12);
}

TEST(Episode, TimeStepBoundIsTheModelsOne) {
  const model::Model m = model::Compile(model::RobotSpec{});
  EpisodeSettings s;
  s.duration = 0.01;
  s.settle = false;
  s.dt = model::kMaxTimeStep;
  EXPECT_NO_THROW(RunEpisode(m, control::ZeroController(1), s));
  for (double dt : {0.0, -0.001, 1e-300, model::kMinTimeStep * (1 - 1e-12),
                    model::kMaxTimeStep * (1 + 1e-12), 0.05}) {
    s.dt = dt;
    try {
      RunEpisode(m, control::ZeroController(1), s);
      ADD_FAILURE() << "no exception at dt " << dt;
    } catch (const std::invalid_argument& e) {
      EXPECT_STREQ(e.what(),
                   "RunEpisode: dt must be in [1e-05, 0.02] s and duration in [0, 1e+07] steps");
    }
  }
}

TEST(Episode, ContactStiffnessDoesNotChangeWithTimeStep) {
  // ERP and CFM are derived from kp and kd for each dt, so the resting
  // compression of the soft contacts is the same at 1 ms and 0.25 ms
  const model::Model m = model::Compile(model::RobotSpec{});
  double heights[2];
  int i = 0;
  for (double dt : {0.001, 0.00025}) {
    EpisodeSettings s;
    s.dt = dt;
    s.duration = 0.5;
    s.sphere_offset = model::Vec3(0, 0, 0.01);  // a bump, then settle again
    s.settle = true;
    const EpisodeResult r = RunEpisode(m, control::ZeroController(1), s);
    ASSERT_TRUE(r.healthy()) << r.reason;
    heights[i++] = r.start_position.z();
  }
  EXPECT_NEAR(heights[0], heights[1], 1e-6);
  EXPECT_NEAR(heights[0], m.equilibrium.frame_height, 1e-6);
}

TEST(Episode, DemoControllerMovesTheRobot) {
  const model::Model m = model::Compile(model::RobotSpec{});
  const EpisodeResult r = RunEpisode(m, control::ResolveController("demo"), EpisodeSettings{});
  ASSERT_TRUE(r.healthy()) << r.reason;
  EXPECT_GT(r.distance_m, 0.05);  // > 5 cm in 7.5 s
  EXPECT_NEAR(r.speed_m_per_min, r.distance_m / 7.5 * 60.0, 1e-12);
  EXPECT_GT(r.airborne_fraction, 0.0);
  EXPECT_NEAR(r.airborne_fraction + r.frame_contact_fraction, 1.0, 1e-12);
}

TEST(Episode, BlowUpIsDetectedAndNeverScores) {
  // an absurdly stiff spring at the largest time step: explicit spring forces
  // diverge. Validate refuses such a spec (model::CheckTimeStep), so the
  // compiled model is edited past it: the health checks are the last line
  // of defence for whatever a check misses.
  model::Model m = model::Compile(model::RobotSpec{});
  m.spring_stiffness = 5e6;
  EpisodeSettings s;
  s.dt = 0.02;
  const EpisodeResult r = RunEpisode(m, control::ResolveController("demo"), s);
  EXPECT_FALSE(r.healthy());
  EXPECT_NE(r.status, Status::kOk);
  EXPECT_FALSE(r.reason.empty());
  EXPECT_EQ(r.distance_m, 0.0);
  EXPECT_EQ(r.speed_m_per_min, 0.0);
  EXPECT_TRUE(std::isfinite(r.failed_at_s));
}

TEST(Episode, PermutingBaseMotorsRotatesTheGait) {
  // With the top motor idle the robot is 3-fold symmetric about the vertical
  // axis (the top mount point stays on the axis), so cycling the base motors
  // (motor i driven by channel p[i]) gives the same motion turned by -120
  // degrees. The demo controller's own top motor swings its disk in the x-z
  // plane and breaks this symmetry; the README says what that means.
  const model::Model m = model::Compile(model::RobotSpec{});
  control::Controller c = control::ResolveController("demo");
  for (int i = 0; i < c.sines_per_motor; ++i) {
    c.genome[control::GeneIndex(c.sines_per_motor, 0, i, control::kOffset)] = 0.0;
    c.genome[control::GeneIndex(c.sines_per_motor, 0, i, control::kAmplitude)] = 0.0;
  }
  control::Controller p = c;
  p.permutation = {0, 2, 3, 1};
  EpisodeSettings s;
  s.duration = 1.0;
  s.record_stride = 10;
  std::vector<Sample> a, b;
  ASSERT_TRUE(RunEpisode(m, c, s, &a).healthy());
  ASSERT_TRUE(RunEpisode(m, p, s, &b).healthy());
  ASSERT_EQ(a.size(), b.size());
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(-2.0 * std::numbers::pi / 3.0, model::Vec3::UnitZ()).matrix();
  double worst = 0, moved = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    worst = std::max(worst, (b[k].sphere.position - turn * a[k].sphere.position).norm());
    moved = std::max(moved, (a[k].sphere.position - a[0].sphere.position).norm());
  }
  EXPECT_GT(moved, 0.01);  // the sphere swings by centimetres...
  // ...and the permuted motion is the turned one, to within 2 % over 1 s. Not
  // to rounding: ODE's friction pyramid (dContactApprox1) is aligned with the
  // world's x and y axes, and the friction forces of three sticking contacts are
  // statically indeterminate, so the solver's answer depends on the order of
  // the contacts; measured 0.7 % (0.3 mm of 43 mm).
  EXPECT_LT(worst, 0.02 * moved);
  // the mirror y -> -y maps vertex 2 to vertex 3: swapping their channels mirrors the gait
  control::Controller q = control::ResolveController("demo");
  control::Controller mirrored = q;
  mirrored.permutation = {0, 1, 3, 2};
  EpisodeSettings full;
  const EpisodeResult r1 = RunEpisode(m, q, full);
  const EpisodeResult r2 = RunEpisode(m, mirrored, full);
  EXPECT_NEAR(r2.distance_m, r1.distance_m, 1e-6);
  EXPECT_NEAR(r2.frame_final.position.y(), -r1.frame_final.position.y(), 1e-6);
}

TEST(Episode, SolverWarningsAreCountedNotPrinted) {
  // a hard sideways launch of the sphere: ODE's LCP solver meets one
  // degenerate pivot on its way ("LCP internal error", recovered); the
  // episode stays healthy and carries the count
  const model::Model m = model::Compile(model::RobotSpec{});
  EpisodeSettings s;
  s.duration = 1.5;
  s.sphere_velocity = model::Vec3(-2.263, 0, 0);
  ::testing::internal::CaptureStderr();
  const EpisodeResult r = RunEpisode(m, control::ZeroController(1), s);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_TRUE(r.healthy());
  EXPECT_EQ(r.solver_warnings, 1);
  // at rest nothing troubles the solver
  EXPECT_EQ(RunEpisode(m, control::ZeroController(1), EpisodeSettings{}).solver_warnings, 0);
}

TEST(Episode, StatusNames) {
  EXPECT_STREQ(ToString(Status::kOk), "ok");
  EXPECT_STREQ(ToString(Status::kNonFinite), "non-finite");
  EXPECT_STREQ(ToString(Status::kPenetration), "penetration");
}

}  // namespace
}  // namespace tetrabot::sim
