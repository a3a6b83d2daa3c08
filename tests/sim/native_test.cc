// Tests the native engine (src/sim/native/): its SIMD lanes and instruction
// sets against the one-at-a-time episode, bit for bit (failing lanes
// included); its polynomial sine; and its physics against ODE and against
// values derived here (rest, free vibration, energy and momentum in flight,
// static friction on a slope).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "tetrabot/control/controller.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/optimise/evaluator.h"
#include "tetrabot/optimise/problem.h"
#include "tetrabot/optimise/rng.h"
#include "tetrabot/sim/episode.h"
#include "tetrabot/sim/native/native.h"
#include "engines.h"

namespace tetrabot::sim {
namespace {

using testing::ZeroCrossingFrequency;

std::uint64_t Bits(double x) { return std::bit_cast<std::uint64_t>(x); }

// every field of two results, doubles compared as bits (so -0 != 0 and NaN
// == NaN of the same payload): a lane must be the scalar episode exactly
void ExpectBitIdentical(const EpisodeResult& a, const EpisodeResult& b, const std::string& where) {
  SCOPED_TRACE(where);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.solver_warnings, b.solver_warnings);
  const std::pair<const char*, std::pair<double, double>> numbers[] = {
      {"failed_at_s", {a.failed_at_s, b.failed_at_s}},
      {"dt_s", {a.dt_s, b.dt_s}},
      {"duration_s", {a.duration_s, b.duration_s}},
      {"distance_m", {a.distance_m, b.distance_m}},
      {"speed_m_per_min", {a.speed_m_per_min, b.speed_m_per_min}},
      {"heading_deg", {a.heading_deg, b.heading_deg}},
      {"yaw_deg", {a.yaw_deg, b.yaw_deg}},
      {"max_hop_m", {a.max_hop_m, b.max_hop_m}},
      {"frame_contact_fraction", {a.frame_contact_fraction, b.frame_contact_fraction}},
      {"airborne_fraction", {a.airborne_fraction, b.airborne_fraction}},
      {"sphere_ground_fraction", {a.sphere_ground_fraction, b.sphere_ground_fraction}},
      {"sphere_frame_fraction", {a.sphere_frame_fraction, b.sphere_frame_fraction}},
  };
  for (const auto& [name, ab] : numbers) {
    EXPECT_EQ(Bits(ab.first), Bits(ab.second)) << name << ": " << ab.first << " vs " << ab.second;
  }
  for (int i = 0; i < 3; ++i) EXPECT_EQ(Bits(a.start_position[i]), Bits(b.start_position[i]));
  const std::pair<const BodyState*, const BodyState*> bodies[] = {
      {&a.frame_final, &b.frame_final}, {&a.sphere_final, &b.sphere_final}};
  for (const auto& [x, y] : bodies) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(Bits(x->position[i]), Bits(y->position[i])) << "position " << i;
      EXPECT_EQ(Bits(x->linear_velocity[i]), Bits(y->linear_velocity[i])) << "velocity " << i;
      EXPECT_EQ(Bits(x->angular_velocity[i]), Bits(y->angular_velocity[i])) << "spin " << i;
    }
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(Bits(x->orientation.coeffs()[i]), Bits(y->orientation.coeffs()[i]))
          << "orientation " << i;
    }
  }
}

// random genomes uniform within the paper's bounds (as analysis/engines.cc
// draws them); every third one with its base motors' channels cycled, so
// that the lanes' permutations differ too
std::vector<control::Controller> RandomControllers(const model::Model& m, int sines, int count,
                                                   std::uint64_t seed) {
  const control::GenomeBounds b = control::Bounds(m.spec.genome, sines);
  optimise::Rng rng(seed);
  std::vector<control::Controller> out;
  for (int k = 0; k < count; ++k) {
    control::Controller c{sines, std::vector<double>(b.lower.size())};
    for (std::size_t i = 0; i < c.genome.size(); ++i) c.genome[i] = rng.Uniform(b.lower[i], b.upper[i]);
    if (k % 3 == 2) c.permutation = {0, 2, 3, 1};
    out.push_back(c);
  }
  return out;
}

std::vector<native::InstructionSet> RunnableSets() {
  std::vector<native::InstructionSet> out;
  for (std::size_t i = 0; i < native::kInstructionSetNames.size(); ++i) {
    const auto isa = static_cast<native::InstructionSet>(i);
    if (native::InstructionSetRuns(isa)) out.push_back(isa);
  }
  return out;
}

EpisodeSettings Native(double duration) {
  EpisodeSettings s;
  s.engine = EngineKind::kNative;
  s.duration = duration;
  return s;
}

// ---------------------------------------------------------------- lanes

// Every lane count and instruction set against RunEpisode one at a time,
// for batches whose sizes are not multiples of the lanes (23: spare lanes
// in the last group of 2, 4 and 8).
void ExpectBatchesMatchScalar(const Start& start, const std::vector<control::Controller>& cs,
                              const std::vector<EpisodeResult>& scalar) {
  for (native::InstructionSet isa : RunnableSets()) {
    for (int lanes : {1, 2, 4, 8}) {
      const std::vector<EpisodeResult> batch = native::RunBatch(start, cs, lanes, isa);
      ASSERT_EQ(batch.size(), cs.size());
      for (std::size_t i = 0; i < cs.size(); ++i) {
        ExpectBitIdentical(batch[i], scalar[i],
                           std::string(native::kInstructionSetNames(isa)) + " lanes " +
                               std::to_string(lanes) + " genome " + std::to_string(i));
      }
    }
  }
  const std::vector<EpisodeResult> episodes = RunEpisodes(start, cs);
  ASSERT_EQ(episodes.size(), cs.size());
  for (std::size_t i = 0; i < cs.size(); ++i) {
    ExpectBitIdentical(episodes[i], scalar[i], "RunEpisodes genome " + std::to_string(i));
  }
}

TEST(NativeLanes, EveryLaneCountAndInstructionSetIsTheScalarEpisodeBitForBit) {
  const model::Model m = model::Compile(model::RobotSpec{});
  const Start start(m, Native(paper::kEpisodeDurationS));
  EXPECT_EQ(start.lanes(), native::DefaultLanes(native::BestInstructionSet()));
  const std::vector<control::Controller> cs = RandomControllers(m, 2, 23, 7);
  std::vector<EpisodeResult> scalar;
  for (const auto& c : cs) scalar.push_back(RunEpisode(start, c));
  int healthy = 0;
  for (const EpisodeResult& r : scalar) healthy += r.healthy();
  EXPECT_EQ(healthy, 23);  // the default robot is healthy under random genomes
  ExpectBatchesMatchScalar(start, cs, scalar);
  // the comparison can fail: neighbouring genomes give other bits
  EXPECT_NE(Bits(scalar[0].distance_m), Bits(scalar[1].distance_m));
  // one sine per motor too (another genome layout through the same lanes)
  const std::vector<control::Controller> one = RandomControllers(m, 1, 5, 8);
  std::vector<EpisodeResult> one_scalar;
  for (const auto& c : one) one_scalar.push_back(RunEpisode(start, c));
  ExpectBatchesMatchScalar(start, one, one_scalar);
}

TEST(NativeLanes, TheDcServoToo) {
  const model::Model m = model::Compile(model::ResolveRobotSpec("dx117"));
  const Start start(m, Native(paper::kEpisodeDurationS));
  const std::vector<control::Controller> cs = RandomControllers(m, 2, 23, 7);
  std::vector<EpisodeResult> scalar;
  for (const auto& c : cs) scalar.push_back(RunEpisode(start, c));
  int healthy = 0;
  for (const EpisodeResult& r : scalar) healthy += r.healthy();
  EXPECT_EQ(healthy, 23);
  ExpectBatchesMatchScalar(start, cs, scalar);
  // the dc servo's law did run: other bits than the ideal servo's
  const model::Model ideal = model::Compile(model::RobotSpec{});
  EXPECT_NE(Bits(RunEpisode(ideal, cs[0], Native(paper::kEpisodeDurationS)).distance_m),
            Bits(scalar[0].distance_m));
}

TEST(NativeLanes, LanesThatFailAtDifferentStepsMatchTheScalarEpisodeAndTheOthersRunOn) {
  // a speed limit the random gaits cross (or not) at different times: the
  // failing lanes are stopped by a mask while the others go on
  // (0.6 m/s is below what Validate allows, 2 m/s: the compiled model is
  // edited past the check, as a test of the mask and not of a robot)
  model::Model m = model::Compile(model::RobotSpec{});
  m.spec.health.max_speed = 0.6;  // m/s
  const Start start(m, Native(3.0));
  const std::vector<control::Controller> cs = RandomControllers(m, 2, 21, 11);
  std::vector<EpisodeResult> scalar;
  for (const auto& c : cs) scalar.push_back(RunEpisode(start, c));
  int failed = 0;
  std::vector<int> fail_steps;
  for (const EpisodeResult& r : scalar) {
    if (r.healthy()) continue;
    ++failed;
    EXPECT_EQ(r.status, Status::kSpeed) << r.reason;
    fail_steps.push_back(r.steps);
  }
  std::sort(fail_steps.begin(), fail_steps.end());
  const int distinct =
      static_cast<int>(std::unique(fail_steps.begin(), fail_steps.end()) - fail_steps.begin());
  std::printf("speed limit 0.6 m/s: %d of %zu lanes fail, at %d distinct steps\n", failed,
              cs.size(), distinct);
  // some fail, at several different steps, and some run to the end
  EXPECT_GE(failed, 4);
  EXPECT_LE(failed, static_cast<int>(cs.size()) - 4);
  EXPECT_GE(distinct, 4);
  ExpectBatchesMatchScalar(start, cs, scalar);
}

TEST(NativeLanes, EvaluateBatchAndThreadsGiveTheOneAtATimeEvaluations) {
  const auto m = std::make_shared<const model::Model>(model::Compile(model::RobotSpec{}));
  const optimise::Problem p(m, 2, Native(2.0));
  EXPECT_EQ(p.batch_size(), native::DefaultLanes(native::BestInstructionSet()));
  std::vector<optimise::Genome> genomes;
  for (const auto& c : RandomControllers(*m, 2, 19, 21)) genomes.push_back(c.genome);
  std::vector<optimise::Evaluation> one;
  for (const auto& g : genomes) one.push_back(p.Evaluate(g));
  const auto expect_same = [&](const std::vector<optimise::Evaluation>& e, const char* what) {
    ASSERT_EQ(e.size(), one.size()) << what;
    for (std::size_t i = 0; i < one.size(); ++i) {
      EXPECT_EQ(Bits(e[i].fitness), Bits(one[i].fitness)) << what << " genome " << i;
      EXPECT_EQ(e[i].healthy, one[i].healthy) << what << " genome " << i;
    }
  };
  expect_same(p.EvaluateBatch(genomes), "EvaluateBatch");
  optimise::ThreadEvaluator t1(1), t2(2);
  expect_same(t1.Evaluate(p, genomes), "1 thread");
  expect_same(t2.Evaluate(p, genomes), "2 threads");
  EXPECT_NE(Bits(one[0].fitness), Bits(one[1].fitness));
}

// ---------------------------------------------------------------- sine

// distance in units in the last place between two finite doubles
std::int64_t Ulps(double a, double b) {
  const auto ordered = [](double x) {
    const auto i = std::bit_cast<std::int64_t>(x);
    return i < 0 ? std::numeric_limits<std::int64_t>::min() - i : i;
  };
  const std::int64_t d = ordered(a) - ordered(b);
  return d < 0 ? -d : d;
}

TEST(NativeSine, WithinTwoUlpsOfTheLibraryAwayFromItsZeros) {
  // fdlibm's kernels after a Cody-Waite reduction by pi/2 in three 33-bit
  // parts, against glibc's correctly rounded sin and cos. Within 2 ulp
  // wherever |result| > 1e-10. Nearer a zero the reduced argument's
  // absolute error is what is left: pi/2 minus its three parts (fdlibm's
  // pio2_3t, 8.5e-32) times the quadrant n = x 2/pi, which fdlibm takes
  // out in a further step and this reduction does not: at most 5.4e-27 for
  // |x| <= 1e5, against a result of 1e-10 and more (an ulp of 1.3e-26), but
  // thousands of ulps of a result of 1e-19 at x = -29 pi/2 (the set points
  // never notice: an angle off by 1e-29 rad). There the error is within
  // that tail plus 2 ulp.
  optimise::Rng rng(3);
  std::int64_t worst_sin = 0, worst_cos = 0;
  double worst_sin_x = 0, worst_cos_x = 0, worst_near_zero = 0;  // the last relative to the bound
  long near_zero = 0;
  const auto check = [&](double x) {
    const double bound = std::abs(x) * (2 / std::numbers::pi) * 8.5e-32 * 1.01 + 1e-300;
    for (int f = 0; f < 2; ++f) {
      const double got = f == 0 ? native::Sin(x) : native::Cos(x);
      const double want = f == 0 ? std::sin(x) : std::cos(x);
      if (std::abs(want) > 1e-10) {
        const std::int64_t e = Ulps(got, want);
        std::int64_t& worst = f == 0 ? worst_sin : worst_cos;
        if (e > worst) worst = e, (f == 0 ? worst_sin_x : worst_cos_x) = x;
      } else {
        ++near_zero;
        // the absolute error against the reduction's tail plus 2 ulp (the
        // rounding of the reduced argument and of the library)
        const double ulp = std::abs(std::nextafter(want, 2.0) - want);
        worst_near_zero = std::max(worst_near_zero, std::abs(got - want) / (bound + 2 * ulp));
      }
    }
  };
  for (int i = 0; i < 1000000; ++i) check(rng.Uniform(-1e5, 1e5));
  for (int i = 0; i < 1000000; ++i) check(rng.Uniform(-10, 10));
  // the quadrant boundaries (odd multiples of pi/4, where the rounding of
  // x 2/pi picks the quadrant) and the zeros (multiples of pi/2), a few
  // doubles either side, up to |x| = 1e5
  for (int k = -63600; k <= 63600; k += 7) {
    for (double centre : {k * std::numbers::pi / 4, k * std::numbers::pi / 2}) {
      double x = centre;
      for (int j = 0; j < 4; ++j) x = std::nextafter(x, -INFINITY);
      for (int j = 0; j < 9; ++j, x = std::nextafter(x, INFINITY)) check(x);
    }
  }
  std::printf("native sine: worst %lld ulp (x = %.17g), cosine: worst %lld ulp (x = %.17g); "
              "%ld results under 1e-10: worst error %.3g of n 8.5e-32 + 2 ulp\n",
              static_cast<long long>(worst_sin), worst_sin_x, static_cast<long long>(worst_cos),
              worst_cos_x, near_zero, worst_near_zero);
  EXPECT_LE(worst_sin, 2);
  EXPECT_LE(worst_cos, 2);
  EXPECT_GT(near_zero, 1000);
  EXPECT_LE(worst_near_zero, 1.0);
  EXPECT_EQ(Bits(native::Sin(0.0)), Bits(0.0));
  EXPECT_EQ(native::Cos(0.0), 1.0);
  EXPECT_EQ(native::Sin(-0.0), 0.0);
  EXPECT_EQ(native::Cos(-0.0), 1.0);
  // the comparison can fail: a shifted argument is many ulps away
  EXPECT_GT(Ulps(native::Sin(1.0), std::sin(1.0 + 1e-12)), 2);
}

// ---------------------------------------------------------------- rest

TEST(NativePhysics, AtRestAgreesWithOdeAndTheStaticSolution) {
  // the settled default robot, motors at 0, 2 s: the frame's height and the
  // sphere's sag (frame z - sphere z) in native within 0.1 mm of ODE's. Both
  // engines settle from the compiled statics (model.equilibrium), whose
  // contact is ODE's soft contact as a spring kp (both engines' normal force
  // at rest) and whose springs are the same law, so both stay on it: within
  // 1 um of frame_height and sag (what rounding and the settle's residual
  // motion leave)
  const model::Model m = model::Compile(model::RobotSpec{});
  double height[2], sag[2];
  int k = 0;
  for (EngineKind e : {EngineKind::kOde, EngineKind::kNative}) {
    EpisodeSettings s;
    s.engine = e;
    s.duration = 2.0;
    s.record_stride = 100;
    std::vector<Sample> traj;
    const EpisodeResult r = RunEpisode(m, control::ZeroController(2), s, &traj);
    ASSERT_TRUE(r.healthy()) << r.reason;
    for (const Sample& x : traj) {
      EXPECT_EQ(x.frame_contacts, 3) << ToString(e) << " at t = " << x.t;
      EXPECT_EQ(x.sphere_contacts, 0) << ToString(e) << " at t = " << x.t;
    }
    height[k] = r.frame_final.position.z();
    sag[k] = r.frame_final.position.z() - r.sphere_final.position.z();
    EXPECT_NEAR(height[k], m.equilibrium.frame_height, 1e-6) << ToString(e);
    EXPECT_NEAR(sag[k], m.equilibrium.sag, 1e-6) << ToString(e);
    EXPECT_LT(r.distance_m, 1e-6) << ToString(e);
    ++k;
  }
  std::printf("at rest: frame height ODE %.9f, native %.9f, statics %.9f m; sag ODE %.9f, "
              "native %.9f, statics %.9f m\n",
              height[0], height[1], m.equilibrium.frame_height, sag[0], sag[1], m.equilibrium.sag);
  EXPECT_NEAR(height[1], height[0], 1e-4);
  EXPECT_NEAR(sag[1], sag[0], 1e-4);
}

TEST(NativePhysics, SagFromTheCentreMatchesOdeAndTheStaticSolution) {
  // as Episode.SagMatchesTheStaticSolution: the sphere started at the
  // centroid, the frame held, heavy spring damping so that it comes to rest
  // in 8 s (both engines' residual speed < 0.1 mm/s): native within 0.1 mm of
  // ODE and of the statics
  model::RobotSpec spec;
  spec.spring.damping = 15.0;
  const model::Model m = model::Compile(spec);
  double sag[2];
  int k = 0;
  for (EngineKind e : {EngineKind::kOde, EngineKind::kNative}) {
    EpisodeSettings s;
    s.engine = e;
    s.settle = false;
    s.frame_fixed = true;
    s.duration = 8.0;
    s.sphere_offset = -m.equilibrium.sphere_offset;
    const EpisodeResult r = RunEpisode(m, control::ZeroController(1), s);
    ASSERT_TRUE(r.healthy()) << r.reason;
    EXPECT_LT(r.sphere_final.linear_velocity.norm(), 1e-4) << ToString(e);
    sag[k++] = r.frame_final.position.z() - r.sphere_final.position.z();
  }
  std::printf("sag from the centre: ODE %.9f, native %.9f, statics %.9f m\n", sag[0], sag[1],
              m.equilibrium.sag);
  EXPECT_NEAR(sag[1], sag[0], 1e-4);
  EXPECT_NEAR(sag[1], m.equilibrium.sag, 1e-4);
}

// ---------------------------------------------------------------- free vibration

TEST(NativePhysics, FreeVibrationWithinOnePercentOfTheLinearisedModel) {
  // FreeVibration.MatchesLinearisedFourSpringModel (every engine, 2 %) at
  // 1 % for native: gravity and ground off, frame held, undamped springs, a
  // 1 mm displacement along x, y, z oscillates at sqrt(K/m), K = k (4/3 +
  // 8/3 (1 - L0/L)). Semi-implicit Euler's period error is O((omega dt)^2)
  // (about 1e-4 here) and the zero-crossing estimate over 3 s is good to a
  // fraction of a percent
  model::RobotSpec spec;
  spec.spring.damping = 0.0;
  const model::Model m = model::Compile(spec);
  const double k = spec.spring.stiffness, l0 = spec.spring.rest_length;
  const double len = m.centroid_to_vertex - spec.actuator.disk_offset - spec.actuator.disk_radius;
  const double stiffness = k * (4.0 / 3.0 + 8.0 / 3.0 * (1.0 - l0 / len));
  const double expected_hz = std::sqrt(stiffness / spec.sphere.mass) / (2 * std::numbers::pi);
  for (const Vec3& dir : {Vec3(1, 0, 0), Vec3(0, 0, 1), Vec3(0, 1, 0)}) {
    EpisodeSettings s = Native(3.0);
    s.gravity = false;
    s.ground = false;
    s.frame_fixed = true;
    s.settle = false;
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
    const double hz = ZeroCrossingFrequency(t, x);
    std::printf("native free vibration along (%g %g %g): %.5f Hz, linearised %.5f Hz\n", dir.x(),
                dir.y(), dir.z(), hz, expected_hz);
    EXPECT_NEAR(hz, expected_hz, 0.01 * expected_hz) << dir.transpose();
  }
  // and the vertical one is the model's own linearised mode (its
  // frequencies are ascending; the vertical one is among them)
  double nearest = INFINITY;
  for (int i = 0; i < 3; ++i) nearest = std::min(nearest, std::abs(m.equilibrium.frequencies_hz[i] - expected_hz));
  EXPECT_LT(nearest, 0.05 * expected_hz);
}

// ---------------------------------------------------------------- energy and momentum

struct Energy {
  double kinetic = 0, spring = 0;
  double total() const { return kinetic + spring; }
};

Energy EnergyOf(const model::Model& m, const Sample& x) {
  Energy e;
  const auto body = [&](const BodyState& b, double mass, const Mat3& inertia) {
    const Mat3 r = b.orientation.normalized().toRotationMatrix();
    const Mat3 world = r * inertia * r.transpose();
    return 0.5 * mass * b.linear_velocity.squaredNorm() +
           0.5 * b.angular_velocity.dot(world * b.angular_velocity);
  };
  e.kinetic = body(x.frame, m.frame_mass, m.frame_inertia) +
              body(x.sphere, m.sphere_mass, m.sphere_inertia);
  for (double len : x.spring_length) {
    const double stretch = std::max(0.0, len - m.spring_rest_length);  // slack springs store nothing
    e.spring += 0.5 * m.spring_stiffness * stretch * stretch;
  }
  return e;
}

struct Flight {
  double energy = 0, spring_energy = 0;    // J, at the start
  double worst = 0;                        // J, largest |E - E0|
  double first_second = 0, last_second = 0;  // J, the same within the first and the last second
  double mean_first = 0, mean_last = 0;    // J, mean E - E0 over the first and the last second
  double kinetic_swing = 0;                // J, max - min of the kinetic energy
  double momentum = 0, worst_momentum = 0;  // kg m/s, |p0| and largest |p - p0|
  double moved = 0;                        // m, the frame's largest excursion
  int contacts = 0;
};

// no gravity, no ground, undamped springs, motors held at 0, both bodies
// free, 10 s at `dt`: the sphere started off centre with a velocity and a spin
Flight Fly(const model::Model& m, double dt, const EpisodeSettings& s0) {
  EpisodeSettings s = s0;
  s.dt = dt;
  std::vector<Sample> traj;
  const EpisodeResult r = RunEpisode(m, control::ZeroController(1), s, &traj);
  EXPECT_TRUE(r.healthy()) << r.reason;
  EXPECT_EQ(traj.size(), static_cast<std::size_t>(std::llround(s.duration / dt)) + 1);
  Flight f;
  const Energy e0 = EnergyOf(m, traj.front());
  f.energy = e0.total();
  f.spring_energy = e0.spring;
  const Vec3 p0 = m.frame_mass * traj.front().frame.linear_velocity +
                  m.sphere_mass * traj.front().sphere.linear_velocity;
  f.momentum = p0.norm();
  double kmin = INFINITY, kmax = 0;
  int n_first = 0, n_last = 0;
  for (const Sample& x : traj) {
    const Energy e = EnergyOf(m, x);
    const double dev = e.total() - e0.total();
    f.worst = std::max(f.worst, std::abs(dev));
    if (x.t <= 1.0) f.first_second = std::max(f.first_second, std::abs(dev)), f.mean_first += dev, ++n_first;
    if (x.t >= s.duration - 1.0) f.last_second = std::max(f.last_second, std::abs(dev)), f.mean_last += dev, ++n_last;
    kmin = std::min(kmin, e.kinetic);
    kmax = std::max(kmax, e.kinetic);
    const Vec3 p = m.frame_mass * x.frame.linear_velocity + m.sphere_mass * x.sphere.linear_velocity;
    f.worst_momentum = std::max(f.worst_momentum, (p - p0).norm());
    f.moved = std::max(f.moved, (x.frame.position - traj.front().frame.position).norm());
    f.contacts += x.frame_contacts + x.sphere_contacts;
  }
  f.mean_first /= n_first;
  f.mean_last /= n_last;
  f.kinetic_swing = kmax - kmin;
  return f;
}

TEST(NativePhysics, FrictionlessFlightKeepsEnergyAndMomentum) {
  // The springs are the only forces, internal: the total momentum stays
  // what the sphere was given, to rounding, and the energy (both bodies'
  // kinetic, translational and rotational, and the taut springs'
  // 0.5 k stretch^2, which holds most of it: the springs are pretensioned)
  // oscillates within O(dt) of its start without drifting: semi-implicit
  // Euler is symplectic, its energy error bounded and proportional to dt
  model::RobotSpec spec;
  spec.spring.damping = 0.0;
  const model::Model m = model::Compile(spec);
  EpisodeSettings s = Native(10.0);
  s.gravity = false;
  s.ground = false;
  s.settle = false;
  s.sphere_offset = Vec3(0.003, -0.002, 0.002);
  s.sphere_velocity = Vec3(0.05, 0.03, -0.04);
  s.sphere_angular_velocity = Vec3(2.0, -1.0, 3.0);
  s.record_stride = 1;
  const Flight f = Fly(m, 0.001, s);
  const Flight h = Fly(m, 0.0005, s);
  for (const Flight* x : {&f, &h}) {
    std::printf("flight at dt %s: energy %.6g J (springs %.4g J), kinetic swing %.3g J, worst "
                "change %.3g J (%.3g of the total), in the first second %.3g J, the last %.3g J "
                "(means %.3g, %.3g J); momentum %.3g kg m/s, worst change %.3g\n",
                x == &f ? "1 ms" : "0.5 ms", x->energy, x->spring_energy, x->kinetic_swing,
                x->worst, x->worst / x->energy, x->first_second, x->last_second, x->mean_first,
                x->mean_last, x->momentum, x->worst_momentum);
    EXPECT_EQ(x->contacts, 0);
    EXPECT_GT(x->moved, 0.01);  // the frame flies off with its share of the momentum
    // energy does move between the bodies and the springs, far more than is lost
    EXPECT_GT(x->kinetic_swing, 20 * x->worst);
    // no drift: the last second's excursion and mean as the first's (a
    // drift of 1e-4 J over 10 s, a fifth of the oscillation, would fail)
    EXPECT_LT(x->last_second, 1.1 * x->first_second);
    EXPECT_LT(std::abs(x->mean_last - x->mean_first), 0.1 * x->first_second);
    // each step adds f dt and -f dt to the two bodies: only rounding remains
    EXPECT_LT(x->worst_momentum, 1e-14);
    EXPECT_NEAR(x->momentum, m.sphere_mass * s.sphere_velocity.norm(), 1e-15);
  }
  // measured at 1 ms: 5.4e-4 J, 4.8e-4 of the total (2 % of the kinetic
  // swing); the bound is 1.5 times that
  EXPECT_LT(f.worst, 7.5e-4 * f.energy);
  // O(dt): half the step, half the error (within 10 %)
  EXPECT_NEAR(h.worst / f.worst, 0.5, 0.05);
}

// ---------------------------------------------------------------- friction on a slope

// The frame alone on its three base vertices on a slope of `theta` (gravity
// turned about y: downhill is +x), the sphere far away where it falls and
// touches nothing. The frame starts at rest at the depth where the penalty
// contacts carry its weight's normal part (kp depth = m g cos theta / 3).
struct Slope {
  std::unique_ptr<World> world;
  double g = 0;
};

Slope OnSlope(const model::Model& m, double theta) {
  Slope out;
  out.g = m.spec.simulation.gravity;
  const Vec3 gravity(out.g * std::sin(theta), 0, -out.g * std::cos(theta));
  out.world = native::MakeWorld(m, Scene{}, gravity);
  double lowest = INFINITY;
  for (const Vec3& v : m.vertices) lowest = std::min(lowest, v.z());
  const double depth = m.frame_mass * out.g * std::cos(theta) / (3 * m.spec.contact.stiffness);
  BodyState frame;
  frame.position = Vec3(0, 0, -lowest + m.spec.frame.vertex_radius - depth);
  out.world->SetState(Body::kFrame, frame);
  BodyState sphere;
  sphere.position = Vec3(-50, 0, 1000);  // falls 20 m in 2 s: uphill of the frame, far above
  out.world->SetState(Body::kSphere, sphere);
  return out;
}

TEST(NativeFriction, StaysPutBelowTheFrictionAngle) {
  // mu = 0.5: the friction angle is atan 0.5 = 26.57 deg. At 20 deg the
  // frame sticks: after 1 s (the transient as the load shifts to the
  // downhill vertex, the frame tilting on its soft contacts) its centre
  // moves less than 1 um in 2 s (measured: 5e-9 m, the tail of the transient)
  model::RobotSpec spec;
  spec.contact.mu = spec.contact.mu2 = 0.5;
  const model::Model m = model::Compile(spec);
  Slope slope = OnSlope(m, 20.0 * std::numbers::pi / 180);
  for (int i = 0; i < 1000; ++i) slope.world->Step();
  const BodyState at_rest = slope.world->GetState(Body::kFrame);
  const Vec3 settled = at_rest.position;
  int contacts = 0;
  double worst = 0;
  for (int i = 0; i < 2000; ++i) {
    const ContactStats c = slope.world->Step();
    contacts = std::max(contacts, c.frame_ground);
    EXPECT_EQ(c.sphere_ground + c.sphere_frame, 0);
    worst = std::max(worst, (slope.world->GetState(Body::kFrame).position - settled).norm());
  }
  const BodyState f = slope.world->GetState(Body::kFrame);
  // the transient's move is the tilt: the frame turned about y by `pitch`
  // on its contacts, its centre 'height' above them carried downhill by
  // height pitch, as a rigid rotation about the ground moves it
  const double pitch = 2 * std::asin(at_rest.orientation.normalized().y());
  const double height = settled.z();
  std::printf("slope 20 deg, mu 0.5: the frame moves %.3g m in 2 s (settled at x = %.4g m, "
              "tilted %.3g mrad: height * tilt = %.4g m)\n",
              worst, settled.x(), 1e3 * pitch, height * pitch);
  EXPECT_EQ(contacts, 3);
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(f.linear_velocity.norm(), 1e-8);
  EXPECT_NEAR(settled.x(), height * pitch, 0.1 * std::abs(height * pitch));
}

TEST(NativeFriction, SlidesAboveTheFrictionAngleAtCoulombsAcceleration) {
  // at 35 deg (above the friction angle, below tipping) every contact
  // slides with friction mu N: the frame accelerates downhill at
  // g (sin theta - mu cos theta), whatever the load's share between the
  // vertices; measured from its velocity between 0.5 s and 2 s
  model::RobotSpec spec;
  spec.contact.mu = spec.contact.mu2 = 0.5;
  const model::Model m = model::Compile(spec);
  const double theta = 35.0 * std::numbers::pi / 180;
  Slope slope = OnSlope(m, theta);
  for (int i = 0; i < 500; ++i) slope.world->Step();
  const BodyState a = slope.world->GetState(Body::kFrame);
  int fewest = 3;
  for (int i = 0; i < 1500; ++i) fewest = std::min(fewest, slope.world->Step().frame_ground);
  const BodyState b = slope.world->GetState(Body::kFrame);
  const double accel = (b.linear_velocity.x() - a.linear_velocity.x()) / 1.5;
  const double expected = slope.g * (std::sin(theta) - 0.5 * std::cos(theta));
  std::printf("slope 35 deg, mu 0.5: the frame slides at %.6f m/s^2, Coulomb %.6f m/s^2 (%.3g %%)\n",
              accel, expected, 100 * (accel / expected - 1));
  EXPECT_EQ(fewest, 3);  // on all three vertices throughout: it slides, never tips
  EXPECT_NEAR(accel, expected, 0.01 * expected);
  EXPECT_LT(std::abs(b.linear_velocity.y()), 1e-6 * b.linear_velocity.x());  // straight downhill
  EXPECT_LT(b.angular_velocity.norm(), 1e-6);
  // and below the friction angle (the test above) it did not: the bound can fail
  EXPECT_GT(b.position.x() - a.position.x(), 1.0);
}

}  // namespace
}  // namespace tetrabot::sim
