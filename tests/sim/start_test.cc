// Settle once: an episode started from the shared settled state (sim::Start,
// its world cloned) is bit-identical to one that settles itself, in every
// engine this build has, for the evaluator's settings and for the scene
// variations the analyses use; and a Start is shared safely by threads.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <thread>

#include "tetrabot/control/controller_io.h"
#include "tetrabot/formats/trajectory.h"
#include "tetrabot/optimise/rng.h"
#include "tetrabot/sim/episode.h"
#include "engines.h"

namespace tetrabot::sim {
namespace {

// every number of a result and its trajectory, as exact bits
std::string Fingerprint(const EpisodeResult& r, const std::vector<Sample>& traj) {
  std::string out = std::string(ToString(r.status)) + r.reason;
  const auto add = [&](double x) { out += std::to_string(std::bit_cast<std::uint64_t>(x)) + ","; };
  for (double x : {r.failed_at_s, r.dt_s, r.duration_s, r.distance_m, r.speed_m_per_min,
                   r.heading_deg, r.yaw_deg, r.max_hop_m, r.frame_contact_fraction,
                   r.airborne_fraction, r.sphere_ground_fraction, r.sphere_frame_fraction}) {
    add(x);
  }
  out += std::to_string(r.steps) + "," + std::to_string(r.solver_warnings) + ",";
  for (const BodyState* b : {&r.frame_final, &r.sphere_final}) {
    for (int i = 0; i < 3; ++i) {
      add(b->position[i]);
      add(b->linear_velocity[i]);
      add(b->angular_velocity[i]);
    }
    add(b->orientation.w());
    add(b->orientation.x());
    add(b->orientation.y());
    add(b->orientation.z());
  }
  return out + formats::TrajectoryCsv(traj);
}

std::string SelfSettled(const model::Model& m, const control::Controller& c,
                        const EpisodeSettings& s) {
  std::vector<Sample> traj;
  const EpisodeResult r = RunEpisode(m, c, s, &traj);
  return Fingerprint(r, traj);
}

std::string FromStart(const Start& start, const control::Controller& c) {
  std::vector<Sample> traj;
  const EpisodeResult r = RunEpisode(start, c, &traj);
  return Fingerprint(r, traj);
}

control::Controller RandomController(const model::Model& m, int n, std::uint64_t seed) {
  const control::GenomeBounds b = control::Bounds(m.spec.genome, n);
  optimise::Rng rng(seed);
  control::Controller c{n, std::vector<double>(b.lower.size())};
  for (std::size_t i = 0; i < c.genome.size(); ++i) c.genome[i] = rng.Uniform(b.lower[i], b.upper[i]);
  return c;
}

class StartTest : public ::testing::TestWithParam<EngineKind> {};

TEST_P(StartTest, EpisodesFromTheSharedSettledStateAreBitIdenticalToSelfSettledOnes) {
  const model::Model m = model::Compile(model::RobotSpec{});
  EpisodeSettings s;
  s.engine = GetParam();
  s.record_stride = 7;
  const Start start(m, s);
  std::vector<control::Controller> controllers{control::ResolveController("demo")};
  for (std::uint64_t seed = 1; seed <= 6; ++seed) controllers.push_back(RandomController(m, 2, seed));
  int moved = 0;
  for (const control::Controller& c : controllers) {
    const std::string self = SelfSettled(m, c, s);
    EXPECT_EQ(FromStart(start, c), self);
    // twice from one start: the start is not changed by an episode
    EXPECT_EQ(FromStart(start, c), self);
    std::vector<Sample> traj;
    moved += RunEpisode(start, c, &traj).distance_m > 1e-4;
  }
  // gaits that move (random genomes by 0.5-1 mm, the demo by about 0.7 m)
  EXPECT_EQ(moved, static_cast<int>(controllers.size()));
  EXPECT_GT(RunEpisode(start, controllers[0]).distance_m, 0.1);
  // the comparison can fail: another controller gives another fingerprint
  EXPECT_NE(FromStart(start, controllers[1]), SelfSettled(m, controllers[2], s));
}

TEST_P(StartTest, SceneVariationsToo) {
  const model::Model m = model::Compile(model::RobotSpec{});
  const control::Controller demo = control::ResolveController("demo");
  std::vector<EpisodeSettings> variants(5);
  for (EpisodeSettings& s : variants) {
    s.engine = GetParam();
    s.duration = 2.0;
    s.record_stride = 3;
  }
  variants[0].frame_fixed = true;
  variants[1].dt = 0.0005;
  variants[2].sphere_offset = Vec3(0.004, -0.002, 0.003);
  variants[2].sphere_velocity = Vec3(0.01, 0.02, 0);
  variants[3].ground = false;
  variants[3].gravity = false;
  variants[4].settle = false;
  for (const EpisodeSettings& s : variants) {
    const Start start(m, s);
    EXPECT_EQ(FromStart(start, demo), SelfSettled(m, demo, s));
  }
}

TEST_P(StartTest, ThreadsShareOneStart) {
  const model::Model m = model::Compile(model::RobotSpec{});
  EpisodeSettings s;
  s.engine = GetParam();
  s.duration = 3.0;
  const Start start(m, s);
  std::vector<control::Controller> cs;
  for (std::uint64_t seed = 11; seed <= 14; ++seed) cs.push_back(RandomController(m, 2, seed));
  std::vector<std::string> serial;
  for (const auto& c : cs) serial.push_back(SelfSettled(m, c, s));
  std::vector<std::string> par(cs.size());
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    threads.emplace_back([&, i] { par[i] = FromStart(start, cs[i]); });
  }
  for (auto& t : threads) t.join();
  for (std::size_t i = 0; i < cs.size(); ++i) EXPECT_EQ(par[i], serial[i]) << i;
}

// A world's copy, made mid-episode with a force added and not yet stepped,
// steps as its original does, bit for bit, while contacts come and go.
class WorldTest : public ::testing::TestWithParam<EngineKind> {};

TEST_P(WorldTest, ACopyStepsAsItsOriginal) {
  const model::Model m = model::Compile(model::RobotSpec{});
  const std::unique_ptr<const Engine> engine = MakeEngine(GetParam(), m, Scene{});
  std::unique_ptr<World> a = engine->MakeWorld();
  BodyState frame, sphere;
  frame.position = Vec3(0, 0, m.equilibrium.frame_height + 0.01);  // dropped from 1 cm
  sphere.position = frame.position + m.equilibrium.sphere_offset;
  a->SetState(Body::kFrame, frame);
  a->SetState(Body::kSphere, sphere);
  // a sideways push at a vertex and a vertical shake of the sphere: the
  // frame rocks and slides, the sphere strikes the tubes
  const auto push = [&](World& w, int k) {
    Kinematics f;
    w.GetKinematics(Body::kFrame, f);
    const Vec3 vertex = f.position + f.rotation * m.vertices[1];
    w.AddForceAtPoint(Body::kFrame, Vec3(3.0 * std::sin(0.02 * k), 1.0, 0), vertex);
    w.AddForceAtPoint(Body::kSphere, Vec3(0, 0, 40.0 * std::sin(0.05 * k)), f.position);
  };
  int contacts = 0;
  for (int k = 0; k < 300; ++k) {
    push(*a, k);
    const ContactStats c = a->Step();
    contacts += c.frame_ground + c.sphere_frame;
  }
  push(*a, 300);  // pending when copied
  const std::unique_ptr<World> b = a->Clone();
  for (int k = 301; k < 900; ++k) {
    const ContactStats ca = a->Step();
    const ContactStats cb = b->Step();
    ASSERT_EQ(ca.frame_ground, cb.frame_ground) << k;
    ASSERT_EQ(ca.sphere_frame, cb.sphere_frame) << k;
    ASSERT_EQ(ca.max_depth, cb.max_depth) << k;
    push(*a, k);
    push(*b, k);
  }
  EXPECT_GT(contacts, 0);
  for (Body body : {Body::kFrame, Body::kSphere}) {
    const BodyState x = a->GetState(body), y = b->GetState(body);
    EXPECT_EQ(x.position, y.position);
    EXPECT_EQ(x.orientation.coeffs(), y.orientation.coeffs());
    EXPECT_EQ(x.linear_velocity, y.linear_velocity);
    EXPECT_EQ(x.angular_velocity, y.angular_velocity);
  }
  EXPECT_EQ(a->solver_warnings(), b->solver_warnings());
  // the comparison can fail: a world pushed otherwise is elsewhere
  b->AddForceAtPoint(Body::kSphere, Vec3(5, 0, 0), a->GetState(Body::kSphere).position);
  a->Step();
  b->Step();
  EXPECT_NE(a->GetState(Body::kSphere).position, b->GetState(Body::kSphere).position);
}

INSTANTIATE_TEST_SUITE_P(Engines, WorldTest, ::testing::ValuesIn(testing::BuiltEngines()),
                         testing::EngineName());

INSTANTIATE_TEST_SUITE_P(Engines, StartTest, ::testing::ValuesIn(testing::BuiltEngines()),
                         testing::EngineName());

}  // namespace
}  // namespace tetrabot::sim
