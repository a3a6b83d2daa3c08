// Tests the MuJoCo engine (src/sim/mujoco/) against values derived here and
// against the ODE engine: rest and sag, free vibration, free fall, spring-only
// motion, the angular-velocity convention, determinism, contacts and health.
// Without MuJoCo in the build, that asking for it says how to get it.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "tetrabot/control/controller_io.h"
#include "tetrabot/formats/trajectory.h"
#include "tetrabot/sim/episode.h"
#include "tetrabot/sim/mujoco/contact.h"

namespace tetrabot::sim {
namespace {

#ifndef TETRABOT_HAVE_MUJOCO

TEST(Mujoco, UnavailableSaysHowToGetIt) {
  const model::Model m = model::Compile(model::RobotSpec{});
  EXPECT_FALSE(EngineBuilt(EngineKind::kMujoco));
  try {
    MakeEngine(EngineKind::kMujoco, m, Scene{});
    FAIL() << "no EngineUnavailable";
  } catch (const EngineUnavailable& e) {
    EXPECT_NE(std::string(e.what()).find("libmujoco-dev"), std::string::npos) << e.what();
  }
}

#else

EpisodeSettings With(EngineKind e) {
  EpisodeSettings s;
  s.engine = e;
  return s;
}

TEST(Mujoco, IsBuilt) {
  EXPECT_TRUE(EngineBuilt(EngineKind::kMujoco));
  const model::Model m = model::Compile(model::RobotSpec{});
  const auto engine = MakeEngine(EngineKind::kMujoco, m, Scene{});
  EXPECT_EQ(engine->kind(), EngineKind::kMujoco);
  // a new world: both bodies at the origin, at rest
  const auto w = engine->MakeWorld();
  for (Body b : {Body::kFrame, Body::kSphere}) {
    const BodyState s = w->GetState(b);
    EXPECT_EQ(s.position, Vec3::Zero());
    EXPECT_EQ(s.linear_velocity, Vec3::Zero());
    EXPECT_EQ(s.angular_velocity, Vec3::Zero());
    EXPECT_EQ(s.orientation.coeffs(), Eigen::Quaterniond::Identity().coeffs());
  }
}

TEST(MujocoContact, MappingGivesOdesSpringDamperPerUnitEffectiveMass) {
  const model::ContactSpec c;  // 2000 N/m, 8 N*s/m
  const double inverse_mass = 1.0 / 0.776;
  const mujoco::SoftContact s = mujoco::ContactFor(c, inverse_mass, 0.001);
  EXPECT_NEAR(s.stiffness, 2000.0 / 0.776, 1e-9);
  EXPECT_NEAR(s.damping, 8.0 / 0.776, 1e-12);
  // d = dt b_s: the friction rows' b_s/d removes a slip in one step
  EXPECT_NEAR(s.damping / s.impedance, 1.0 / 0.001, 1e-9);
  EXPECT_LT(s.impedance, 0.02);  // the normal force's rigid residual share
  // clamped at both ends
  EXPECT_EQ(mujoco::ContactFor(c, 1e-9, 0.001).impedance, mujoco::kMinImpedance);
  EXPECT_EQ(mujoco::ContactFor(c, 1e3, 0.02).impedance, mujoco::kMaxImpedance);
  // the friction leak (1 - d)/(d impratio) at the smallest d is kFrictionLeak
  const double d = 0.006;
  EXPECT_NEAR((1 - d) / (d * mujoco::FrictionImpRatio(d)), mujoco::kFrictionLeak, 1e-15);
}

TEST(MujocoContact, DefaultRobotsPairs) {
  // the default robot at 1 ms: d = dt kd A~ per pair, the friction leak at the smallest
  const model::Model m = model::Compile(model::RobotSpec{});
  const mujoco::Contacts c = mujoco::ContactsFor(m, 0.001);
  const double af = 1 / m.frame_mass, as = 1 / m.sphere_mass;
  EXPECT_NEAR(c.frame_ground.impedance, 0.001 * 8 * af, 1e-15);
  EXPECT_NEAR(c.sphere_ground.impedance, 0.001 * 8 * as, 1e-15);
  EXPECT_NEAR(c.sphere_frame.impedance, 0.001 * 8 * (af + as), 1e-15);
  EXPECT_NEAR(c.sphere_frame.stiffness, 2000 * (af + as), 1e-9);
  const double d = c.sphere_ground.impedance;
  EXPECT_NEAR((1 - d) / (d * c.impratio), mujoco::kFrictionLeak, 1e-15);
  std::printf(
      "MuJoCo contact at 1 ms: frame-ground solref (%.6g, %.6g) d %.4g; sphere-ground "
      "(%.6g, %.6g) d %.4g; sphere-frame (%.6g, %.6g) d %.4g; impratio %.4g\n",
      -c.frame_ground.stiffness, -c.frame_ground.damping, c.frame_ground.impedance,
      -c.sphere_ground.stiffness, -c.sphere_ground.damping, c.sphere_ground.impedance,
      -c.sphere_frame.stiffness, -c.sphere_frame.damping, c.sphere_frame.impedance, c.impratio);
  // the frame held: its A~ is 0, the sphere-frame pair the sphere's alone
  const mujoco::Contacts held = mujoco::ContactsFor(m, 0.001, true);
  EXPECT_EQ(held.sphere_frame.impedance, held.sphere_ground.impedance);
}

// ---- rest: the sphere's sag in the frame, both engines and the statics
TEST(Mujoco, SagAgreesWithOdeAndTheStaticSolution) {
  // as Episode.SagMatchesTheStaticSolution: the sphere started centred, the
  // frame held, heavy spring damping so that it comes to rest
  model::RobotSpec spec;
  spec.spring.damping = 15.0;
  const model::Model m = model::Compile(spec);
  double sag[2];
  for (EngineKind e : {EngineKind::kOde, EngineKind::kMujoco}) {
    EpisodeSettings s = With(e);
    s.settle = false;
    s.frame_fixed = true;
    s.duration = 8.0;
    s.sphere_offset = -m.equilibrium.sphere_offset;
    const EpisodeResult r = RunEpisode(m, control::ZeroController(1), s);
    ASSERT_TRUE(r.healthy()) << r.reason;
    sag[static_cast<int>(e)] = r.frame_final.position.z() - r.sphere_final.position.z();
    EXPECT_NEAR(r.sphere_final.linear_velocity.norm(), 0.0, 1e-4) << ToString(e);
  }
  std::printf("sag: ODE %.6f m, MuJoCo %.6f m, statics %.6f m\n", sag[0], sag[1],
              m.equilibrium.sag);
  EXPECT_NEAR(sag[1], sag[0], 0.0005);
  EXPECT_NEAR(sag[1], m.equilibrium.sag, 0.0005);
}

TEST(Mujoco, SettledRobotRestsOnThreeVerticesWithTheSagOfOde) {
  // the default settled start, free frame on the ground: three vertex contacts,
  // the sphere's sag within 0.5 mm of ODE's and of the statics, the frame's
  // height within the contact's compression of the static one
  const model::Model m = model::Compile(model::RobotSpec{});
  double sag[2];
  for (EngineKind e : {EngineKind::kOde, EngineKind::kMujoco}) {
    EpisodeSettings s = With(e);
    s.duration = 2.0;
    s.record_stride = 100;
    std::vector<Sample> traj;
    const EpisodeResult r = RunEpisode(m, control::ZeroController(2), s, &traj);
    ASSERT_TRUE(r.healthy()) << r.reason;
    for (const Sample& x : traj) {
      EXPECT_EQ(x.frame_contacts, 3) << ToString(e) << " at t = " << x.t;
      EXPECT_EQ(x.sphere_contacts, 0) << ToString(e) << " at t = " << x.t;
    }
    EXPECT_LT(r.distance_m, 0.001) << ToString(e);
    sag[static_cast<int>(e)] = r.frame_final.position.z() - r.sphere_final.position.z();
    // the mapping's residual: a share d (< 2 %) of the load carried rigidly
    EXPECT_NEAR(r.frame_final.position.z(), m.equilibrium.frame_height,
                0.05 * m.equilibrium.contact_compression)
        << ToString(e);
  }
  std::printf("settled sag: ODE %.6f m, MuJoCo %.6f m\n", sag[0], sag[1]);
  EXPECT_NEAR(sag[1], sag[0], 0.0005);
  EXPECT_NEAR(sag[1], m.equilibrium.sag, 0.0005);
}

TEST(Mujoco, FreeFallFollowsTheIntegratorsClosedFormInBothEngines) {
  // no ground, no springs (the world alone, the bodies apart): both fall
  // freely. Semi-implicit Euler: v_n = -g n h, z_n = z_0 - g h^2 n (n + 1) / 2,
  // which differs from z_0 - g t^2 / 2 by g h t / 2 (O(dt))
  const model::Model m = model::Compile(model::RobotSpec{});
  const double g = m.spec.simulation.gravity;
  Scene scene;
  scene.ground = false;
  const double h = scene.dt;
  for (EngineKind e : {EngineKind::kOde, EngineKind::kMujoco}) {
    const auto engine = MakeEngine(e, m, scene);
    const auto w = engine->MakeWorld();
    BodyState frame, sphere;
    frame.position = Vec3(0, 0, 2.0);
    frame.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Vec3(1, 0, 0)));
    sphere.position = Vec3(1.0, 0, 3.0);
    w->SetState(Body::kFrame, frame);
    w->SetState(Body::kSphere, sphere);
    double worst = 0, worst_continuous = 0;
    const int steps = 1000;
    for (int n = 1; n <= steps; ++n) {
      const ContactStats c = w->Step();
      EXPECT_EQ(c.frame_ground + c.sphere_ground + c.sphere_frame, 0);
      const double nn = n, t = n * h;
      const double drop = g * h * h * nn * (nn + 1) / 2;
      const BodyState f = w->GetState(Body::kFrame), s = w->GetState(Body::kSphere);
      worst = std::max(worst, std::abs(f.position.z() - (frame.position.z() - drop)));
      worst = std::max(worst, std::abs(s.position.z() - (sphere.position.z() - drop)));
      worst = std::max(worst, std::abs(f.linear_velocity.z() + g * h * nn));
      worst = std::max(worst, std::abs(s.linear_velocity.z() + g * h * nn));
      worst = std::max(worst, std::abs(f.position.x() - frame.position.x()));
      worst_continuous = std::max(worst_continuous,
                                  std::abs(s.position.z() - (sphere.position.z() - g * t * t / 2)));
    }
    EXPECT_LT(worst, 1e-6) << ToString(e);
    // the continuous closed form is off by g h t / 2 (4.9 mm at 1 s): the
    // comparison above is the integrator's, not a loose one
    EXPECT_NEAR(worst_continuous, g * h * (steps * h) / 2, 1e-6) << ToString(e);
  }
}

// ---- springs only: no contact, frame held, motors driven
TEST(Mujoco, SpringOnlyMotionAgreesWithOde) {
  const model::Model m = model::Compile(model::RobotSpec{});
  const control::Controller demo = control::ResolveController("demo");
  std::vector<Sample> traj[2];
  for (EngineKind e : {EngineKind::kOde, EngineKind::kMujoco}) {
    EpisodeSettings s = With(e);
    s.ground = false;
    s.frame_fixed = true;
    s.settle = false;
    s.duration = 2.0;
    s.record_stride = 10;
    const EpisodeResult r = RunEpisode(m, demo, s, &traj[static_cast<int>(e)]);
    ASSERT_TRUE(r.healthy()) << r.reason;
  }
  ASSERT_EQ(traj[0].size(), traj[1].size());
  double worst = 0, travel = 0;
  for (size_t i = 0; i < traj[0].size(); ++i) {
    worst = std::max(worst, (traj[0][i].sphere.position - traj[1][i].sphere.position).norm());
    travel = std::max(travel, (traj[0][i].sphere.position - traj[0][0].sphere.position).norm());
  }
  std::printf("spring-only: sphere moves %.4f m, engines differ by %.3g m at most\n", travel,
              worst);
  EXPECT_GT(travel, 0.005);  // the motors do move the sphere
  EXPECT_LT(worst, 1e-4);
}

// ---- the angular-velocity convention
TEST(Mujoco, AngularVelocityIsWorldFrame) {
  const model::Model m = model::Compile(model::RobotSpec{});
  Scene scene;
  scene.gravity = false;
  scene.ground = false;
  const auto engine = MakeEngine(EngineKind::kMujoco, m, scene);
  const auto w = engine->MakeWorld();
  BodyState s;
  s.position = Vec3(0.3, -0.2, 1.0);
  s.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
  s.angular_velocity = Vec3(0.0, 0.0, 2.0);  // about world z: not a body axis here
  w->SetState(Body::kSphere, s);
  EXPECT_LT((w->GetState(Body::kSphere).angular_velocity - s.angular_velocity).norm(), 1e-12);
  Kinematics k;
  w->GetKinematics(Body::kSphere, k);
  EXPECT_LT((k.angular_velocity - s.angular_velocity).norm(), 1e-12);
  EXPECT_LT((k.rotation - s.orientation.toRotationMatrix()).norm(), 1e-12);
  // one step without forces (the sphere's inertia is isotropic: no precession)
  // turns the body by h w about world z
  w->Step();
  const BodyState after = w->GetState(Body::kSphere);
  const Eigen::Quaterniond turn = after.orientation * s.orientation.inverse();
  const Eigen::AngleAxisd aa(turn);
  EXPECT_NEAR(aa.angle(), 2.0 * scene.dt, 1e-12);
  EXPECT_LT((aa.axis() - Vec3(0, 0, 1)).norm(), 1e-9);
  EXPECT_LT((after.angular_velocity - s.angular_velocity).norm(), 1e-12);
  EXPECT_LT((after.position - s.position).norm(), 1e-15);
}

TEST(Mujoco, ForceAtPointGivesTorqueAboutTheCentreOfMass) {
  // a force at an offset point turns the body by r x f over one step: the
  // change of world angular velocity is I^-1 (r x f) h (isotropic sphere)
  const model::Model m = model::Compile(model::RobotSpec{});
  Scene scene;
  scene.gravity = false;
  scene.ground = false;
  const auto engine = MakeEngine(EngineKind::kMujoco, m, scene);
  const auto w = engine->MakeWorld();
  BodyState s;
  s.position = Vec3(0, 0, 1);
  s.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(1.1, Vec3(0, 1, 0)));
  w->SetState(Body::kSphere, s);
  const Vec3 f(0, 2.0, 0), r(0.05, 0, 0);
  w->AddForceAtPoint(Body::kSphere, f, s.position + r);
  w->Step();
  const BodyState after = w->GetState(Body::kSphere);
  const double h = scene.dt;
  EXPECT_LT((after.linear_velocity - f / m.sphere_mass * h).norm(), 1e-12);
  const Vec3 expected_w = m.sphere_inertia.inverse() * r.cross(f) * h;
  EXPECT_LT((after.angular_velocity - expected_w).norm(), 1e-9);
  // and the force lasts one step only
  w->Step();
  EXPECT_LT((w->GetState(Body::kSphere).linear_velocity - after.linear_velocity).norm(), 1e-15);
}

// Determinism and the shared settled start are tested in every engine
// (determinism_test.cc, start_test.cc), the free vibration in episode_test.cc.

TEST(Mujoco, DemoControllerIsHealthyAndMovesTheRobot) {
  const model::Model m = model::Compile(model::RobotSpec{});
  const control::Controller demo = control::ResolveController("demo");
  const EpisodeResult ode = RunEpisode(m, demo, With(EngineKind::kOde));
  const EpisodeResult r = RunEpisode(m, demo, With(EngineKind::kMujoco));
  ASSERT_TRUE(r.healthy()) << r.reason;
  std::printf(
      "demo: distance ODE %.4f m, MuJoCo %.4f m; airborne %.3f / %.3f; frame contact %.3f / "
      "%.3f; warnings %ld / %ld\n",
      ode.distance_m, r.distance_m, ode.airborne_fraction, r.airborne_fraction,
      ode.frame_contact_fraction, r.frame_contact_fraction, ode.solver_warnings, r.solver_warnings);
  EXPECT_GT(r.distance_m, 0.05);  // > 5 cm in 7.5 s, as for ODE
  EXPECT_GT(r.airborne_fraction, 0.0);
  EXPECT_GT(r.frame_contact_fraction, 0.5);
  EXPECT_NEAR(r.airborne_fraction + r.frame_contact_fraction, 1.0, 1e-12);
  EXPECT_EQ(r.solver_warnings, 0);
}

TEST(Mujoco, ContactStatsCountAndMeasureThePoints) {
  // a frame lying on its base at rest: three vertex contacts with the ground,
  // as deep as the spec's stiffness says (weight / 3 / kp), less the
  // mapping's rigid residual share d
  const model::Model m = model::Compile(model::RobotSpec{});
  const auto engine = MakeEngine(EngineKind::kMujoco, m, Scene{});
  const auto w = engine->MakeWorld();
  BodyState frame;
  frame.position = Vec3(0, 0, m.equilibrium.frame_height);
  w->SetState(Body::kFrame, frame);
  BodyState sphere;
  sphere.position = Vec3(0, 0, 5.0);  // far away, falling: no contact
  w->SetState(Body::kSphere, sphere);
  ContactStats c;
  for (int i = 0; i < 2000; ++i) {
    c = w->Step();
    BodyState s = w->GetState(Body::kSphere);
    s.position = sphere.position;
    s.linear_velocity.setZero();
    w->SetState(Body::kSphere, s);
  }
  EXPECT_EQ(c.frame_ground, 3);
  EXPECT_EQ(c.sphere_ground, 0);
  EXPECT_EQ(c.sphere_frame, 0);
  const double load = m.frame_mass * m.spec.simulation.gravity / 3;
  const double depth = load / m.spec.contact.stiffness;
  EXPECT_NEAR(c.max_depth, depth, 0.03 * depth);
  EXPECT_EQ(w->solver_warnings(), 0);
  // the sphere dropped onto the frame: sphere-frame contacts
  sphere.position = Vec3(0, 0, m.equilibrium.frame_height + 0.5);
  w->SetState(Body::kSphere, sphere);
  int sphere_frame = 0;
  for (int i = 0; i < 600 && sphere_frame == 0; ++i) sphere_frame = w->Step().sphere_frame;
  EXPECT_GT(sphere_frame, 0);
}

TEST(Mujoco, FrictionHoldsBelowTheConeAndSlidesAboveIt) {
  // the frame alone on its base vertices, pushed horizontally at its centre
  // of mass: 3 N (under mu N = 5 * 7.6 N, under the 8.9 N that would tip it)
  // holds it as ODE's hard friction does (a viscous friction of kd per point
  // would slide at 3 N / 24 N*s/m = 0.12 m/s); with mu = 0.02 the same push
  // slides it at nearly (3 N - mu m g) / m
  for (double mu : {5.0, 0.02}) {
    model::RobotSpec spec;
    spec.contact.mu = spec.contact.mu2 = mu;
    const model::Model m = model::Compile(spec);
    double moved[2];
    for (EngineKind e : {EngineKind::kOde, EngineKind::kMujoco}) {
      const auto engine = MakeEngine(e, m, Scene{});
      const auto w = engine->MakeWorld();
      BodyState frame;
      frame.position = Vec3(0, 0, m.equilibrium.frame_height);
      w->SetState(Body::kFrame, frame);
      BodyState sphere;
      sphere.position = Vec3(2, 0, 5);  // far away: falls, touches nothing
      w->SetState(Body::kSphere, sphere);
      for (int i = 0; i < 1000; ++i) {  // 1 s
        w->AddForceAtPoint(Body::kFrame, Vec3(3.0, 0, 0), w->GetState(Body::kFrame).position);
        w->Step();
      }
      moved[static_cast<int>(e)] = w->GetState(Body::kFrame).position.x();
    }
    std::printf("friction mu %g: 3 N push for 1 s moves the frame %.3g m (ODE), %.3g m (MuJoCo)\n",
                mu, moved[0], moved[1]);
    if (mu > 1) {
      // what moves is the frame tilting on its soft contacts (0.2 mm), the same in both
      EXPECT_LT(std::abs(moved[1]), 1e-3);
      EXPECT_NEAR(moved[1], moved[0], 2e-5);
    } else {
      const double a = (3.0 - mu * m.frame_mass * m.spec.simulation.gravity) / m.frame_mass;
      EXPECT_NEAR(moved[1], a / 2, 0.05 * a / 2);
      EXPECT_NEAR(moved[1], moved[0], 0.05 * a / 2);
    }
  }
}

TEST(Mujoco, BlowUpIsDetectedAndNeverScores) {
  // absurd contact stiffness, and absurd springs at the largest step:
  // Validate refuses both (model::CheckTimeStep), so the compiled model is
  // edited past it, as a test of the health checks, the last line of defence
  model::Model stiff_contact = model::Compile(model::RobotSpec{});
  stiff_contact.spec.contact.stiffness = 1e9;
  model::Model stiff_spring = model::Compile(model::RobotSpec{});
  stiff_spring.spring_stiffness = 5e6;
  for (const model::Model* m : {&stiff_contact, &stiff_spring}) {
    EpisodeSettings s = With(EngineKind::kMujoco);
    if (m == &stiff_spring) s.dt = 0.02;
    const EpisodeResult r = RunEpisode(*m, control::ResolveController("demo"), s);
    EXPECT_FALSE(r.healthy());
    EXPECT_FALSE(r.reason.empty());
    EXPECT_EQ(r.distance_m, 0.0);
    EXPECT_EQ(r.speed_m_per_min, 0.0);
    EXPECT_TRUE(std::isfinite(r.failed_at_s));
    std::printf("blow-up: %s (%s)\n", ToString(r.status), r.reason.c_str());
  }
}

TEST(Mujoco, BadNumberResetReadsAsNonFiniteAndIsCounted) {
  // MuJoCo resets its data to the initial state after a bad qvel (> 1e10 or
  // NaN) and goes on: the world must not look healthy at the origin
  const model::Model m = model::Compile(model::RobotSpec{});
  const auto engine = MakeEngine(EngineKind::kMujoco, m, Scene{});
  const auto w = engine->MakeWorld();
  BodyState s;
  s.position = Vec3(0, 0, 1);
  s.linear_velocity = Vec3(1e11, 0, 0);
  w->SetState(Body::kSphere, s);
  EXPECT_EQ(w->solver_warnings(), 0);
  w->Step();
  EXPECT_GE(w->solver_warnings(), 1);
  for (Body b : {Body::kFrame, Body::kSphere}) {
    Kinematics k;
    w->GetKinematics(b, k);
    EXPECT_FALSE(std::isfinite(k.position.sum() + k.linear_velocity.sum()));
  }
  // and stays so, through a copy too
  w->Step();
  EXPECT_FALSE(std::isfinite(w->Clone()->GetState(Body::kSphere).position.sum()));
}

#endif  // TETRABOT_HAVE_MUJOCO

}  // namespace
}  // namespace tetrabot::sim
