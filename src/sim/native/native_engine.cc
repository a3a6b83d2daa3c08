// The native engine: this project's own physics of this one robot (kernel.h),
// behind the engine interface. Its worlds (NativeWorld) step the two bodies
// and their contacts for any caller; its episodes run in its own loop
// (driver.h, fused with the physics), one at a time or in SIMD lanes
// (batch.cc, built once per instruction set and chosen at run time).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>

#include "../engines.h"
#include "../episode_parts.h"
#include "batch.h"
#include "driver.h"
#include "tetrabot/sim/native/native.h"
#include "tetrabot/sim/servo.h"

namespace tetrabot::sim::native {

namespace k = portable;

static_assert(kVertices == model::kMotors && kEdges == model::kEdges);

namespace {

std::array<double, 3> A(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

// the isotropic moment of a model inertia, or a logic_error
double Isotropic(const Mat3& inertia, const char* body) {
  const double mean = inertia.trace() / 3.0;
  const double off = (inertia - mean * Mat3::Identity()).cwiseAbs().maxCoeff();
  if (!(mean > 0.0) || off > 1e-9 * mean) {
    throw std::logic_error(std::string("native engine: the ") + body +
                           "'s inertia is not isotropic");
  }
  return mean;
}

// distance (m) from the origin to the segment p-q
double DistanceToSegment(const Vec3& p, const Vec3& q) {
  const Vec3 axis = q - p;
  const double t = std::clamp(-p.dot(axis) / axis.squaredNorm(), 0.0, 1.0);
  return (p + t * axis).norm();
}

BodyArray ToArray(const BodyState& s) {
  Eigen::Quaterniond q = s.orientation.normalized();
  return {s.position.x(),        s.position.y(),        s.position.z(),
          q.w(),                 q.x(),                 q.y(),
          q.z(),                 s.linear_velocity.x(), s.linear_velocity.y(),
          s.linear_velocity.z(), s.angular_velocity.x(), s.angular_velocity.y(),
          s.angular_velocity.z()};
}

BodyState FromArray(const BodyArray& a) {
  BodyState s;
  s.position = Vec3(a[0], a[1], a[2]);
  s.orientation = Eigen::Quaterniond(a[3], a[4], a[5], a[6]);
  s.linear_velocity = Vec3(a[7], a[8], a[9]);
  s.angular_velocity = Vec3(a[10], a[11], a[12]);
  return s;
}

Kinematics KinematicsOf(const BodyArray& a) {
  Kinematics k;
  const k::Body<double> b = [&] {
    k::Body<double> x;
    k::Load(x, a);
    return x;
  }();
  const k::R3<double> r = k::Rotation(b);
  k.position = Vec3(a[0], a[1], a[2]);
  k.rotation << r.m[0], r.m[1], r.m[2], r.m[3], r.m[4], r.m[5], r.m[6], r.m[7], r.m[8];
  k.linear_velocity = Vec3(a[7], a[8], a[9]);
  k.angular_velocity = Vec3(a[10], a[11], a[12]);
  return k;
}

}  // namespace

// The constants for `model` and `scene`, with gravity along `gravity` (m/s^2,
// world). Throws std::logic_error if a body's inertia is not isotropic (the
// model's symmetric frame and solid sphere always are, to rounding: the
// kernel relies on it).
Params MakeParams(const model::Model& m, const Scene& scene, const Vec3& gravity) {
  const model::RobotSpec& spec = m.spec;
  Params p;
  p.dt = scene.dt;
  p.gravity = A(gravity);
  p.ground = scene.ground;
  p.frame_fixed = scene.frame_fixed;
  p.frame_inv_mass = scene.frame_fixed ? 0.0 : 1.0 / m.frame_mass;
  p.frame_inv_inertia = scene.frame_fixed ? 0.0 : 1.0 / Isotropic(m.frame_inertia, "frame");
  p.sphere_inv_mass = 1.0 / m.sphere_mass;
  p.sphere_inv_inertia = 1.0 / Isotropic(m.sphere_inertia, "sphere");
  for (int i = 0; i < kVertices; ++i) p.vertex[i] = A(m.vertices[i]);
  p.edge = m.edges;
  p.vertex_radius = spec.frame.vertex_radius;
  p.tube_radius = spec.frame.tube_radius;
  p.sphere_radius = spec.sphere.radius;
  p.tube_ground = p.tube_radius > p.vertex_radius;
  double reach = INFINITY;
  for (const Vec3& v : m.vertices) {
    reach = std::min(reach, v.norm() - (p.sphere_radius + p.vertex_radius));
  }
  for (const auto& e : m.edges) {
    reach = std::min(reach, DistanceToSegment(m.vertices[e[0]], m.vertices[e[1]]) -
                                (p.sphere_radius + p.tube_radius));
  }
  // a millimetre's margin below the exact reach
  p.sphere_frame_reach = std::max(0.0, reach - 1e-3);
  for (int i = 0; i < kVertices; ++i) {
    p.mount_centre[i] = A(m.mounts[i].centre);
    p.mount_u[i] = A(m.mounts[i].u);
    p.mount_w[i] = A(m.mounts[i].w);
    p.mount_radius[i] = m.mounts[i].radius;
  }
  p.spring_k = m.spring_stiffness;
  p.spring_l0 = m.spring_rest_length;
  p.spring_c = m.spring_damping;
  const model::ActuatorSpec& a = spec.actuator;
  p.servo_max_speed = a.max_speed;
  p.servo_max_acceleration = a.max_acceleration;
  p.angle_min = a.angle_min;
  p.angle_max = a.angle_max;
  p.dc_servo = a.servo == model::ServoKind::kDc;
  const DcServo dc = DcServoOf(spec);
  p.dc_voltage = dc.supply_voltage;
  p.dc_resistance = dc.resistance;
  p.dc_back_emf = dc.back_emf;
  p.dc_per_volt = dc.torque_constant / dc.resistance;
  p.dc_inertia = dc.inertia;
  p.dc_slope = dc.compliance_slope;
  p.dc_velocity_gain = dc.velocity_gain;
  p.kp = spec.contact.stiffness;
  p.kd = spec.contact.damping;
  p.mu = spec.contact.mu;
  p.mu2 = spec.contact.mu2;
  p.max_contacts = spec.contact.max_contacts;
  return p;
}

bool CheckLane(const Health& h, const BodyArray& frame, const BodyArray& sphere, double max_depth,
               double t, LaneOutcome& out) {
  const model::HealthSpec spec{h.max_speed, h.max_angular_speed, h.max_penetration};
  Status status = Status::kOk;
  std::string reason;
  if (detail::CheckHealth(spec, KinematicsOf(frame), KinematicsOf(sphere), max_depth, t, status,
                          reason)) {
    return false;
  }
  out.status = static_cast<int>(status);
  std::snprintf(out.reason, sizeof out.reason, "%s", reason.c_str());
  out.failed_at = t;
  return true;
}

namespace {

Vec3 SceneGravity(const model::Model& m, const Scene& scene) {
  return Vec3(0, 0, scene.gravity ? -m.spec.simulation.gravity : 0.0);
}

// ---------------------------------------------------------------- worlds
class NativeWorld final : public World {
 public:
  explicit NativeWorld(const Params& params) : p_(params) {
    s_ = {};
    s_.frame.qw = s_.sphere.qw = 1.0;
    ClearForces();
  }

  void SetState(Body b, const BodyState& state) override {
    k::Body<double>& body = b == Body::kFrame ? s_.frame : s_.sphere;
    k::Load(body, ToArray(state));
    if (b == Body::kFrame && p_.frame_fixed) {
      body.v = {0, 0, 0};
      body.w = {0, 0, 0};
    }
  }
  BodyState GetState(Body b) const override {
    return FromArray(k::LaneOf(b == Body::kFrame ? s_.frame : s_.sphere, 0));
  }
  void GetKinematics(Body b, Kinematics& out) const override {
    out = KinematicsOf(k::LaneOf(b == Body::kFrame ? s_.frame : s_.sphere, 0));
  }
  void AddForceAtPoint(Body b, const Vec3& f, const Vec3& point) override {
    const k::Body<double>& body = b == Body::kFrame ? s_.frame : s_.sphere;
    k::Wrench<double>& w = b == Body::kFrame ? frame_ : sphere_;
    const k::V3<double> force{f.x(), f.y(), f.z()};
    const k::V3<double> arm = k::V3<double>{point.x(), point.y(), point.z()} - body.p;
    w.f = w.f + force;
    w.t = w.t + k::Cross(arm, force);
  }
  ContactStats Step() override {
    k::Stats<double> stats;
    k::PhysicsStep(p_, s_, k::Rotation(s_.frame), frame_, sphere_, stats);
    ClearForces();
    ContactStats c;
    c.frame_ground = static_cast<int>(stats.frame_ground);
    c.sphere_ground = static_cast<int>(stats.sphere_ground);
    c.sphere_frame = static_cast<int>(stats.sphere_frame);
    c.max_depth = stats.max_depth;
    return c;
  }
  long solver_warnings() const override { return 0; }  // nothing to warn about: no solver fails
  std::unique_ptr<World> Clone() const override { return std::make_unique<NativeWorld>(*this); }

 private:
  void ClearForces() { frame_ = sphere_ = {{0, 0, 0}, {0, 0, 0}}; }

  Params p_;
  k::State<double> s_;
  k::Wrench<double> frame_, sphere_;
};

// ---------------------------------------------------------------- episodes
class NativeKernel final : public detail::EpisodeKernel {
 public:
  NativeKernel(const model::Model& m, const Params& params, const EpisodeSettings& settings)
      : m_(m), p_(params), isa_(BestInstructionSet()), lanes_(DefaultLanes(isa_)) {
    Settle(settings);
    spec_.health = {m.spec.health.max_speed, m.spec.health.max_angular_speed,
                    m.spec.health.max_penetration};
    spec_.steps = static_cast<int>(std::llround(settings.duration / p_.dt));
    spec_.record_stride = settings.record_stride;
    const control::ServoLink& link = settings.link;
    spec_.link_rate_hz = link.update_rate_hz;
    spec_.link_step_rad =
        link.position_steps > 0
            ? link.position_range_deg * (std::numbers::pi / 180.0) / link.position_steps
            : 0.0;
    spec_.link_latency_s = link.latency_s;
    const BodyState frame = FromArray(start_.frame);
    start_position_ = frame.position;
    start_yaw_ = detail::Yaw(KinematicsOf(start_.frame).rotation);
  }

  EpisodeResult Run(const control::Controller& c, std::vector<Sample>* trajectory) const override {
    if (trajectory != nullptr) {
      trajectory->clear();
      if (spec_.record_stride > 0) trajectory->reserve(spec_.steps / spec_.record_stride + 2);
    }
    if (!healthy_) return Unhealthy();
    DriveSpec spec = spec_;
    spec.sines_per_motor = c.sines_per_motor;
    const LaneGenome g{c.genome.data(), c.permutation};
    LaneOutcome o;
    struct Context {
      std::vector<Sample>* out;
    } context{trajectory};
    const Recorder recorder =
        trajectory != nullptr ? +[](void* ctx, const Snapshot& snap) {
          static_cast<Context*>(ctx)->out->push_back(SampleOf(snap));
        }
                              : nullptr;
    k::Drive<double>(p_, spec, start_, &g, 1, &o, recorder, &context);
    return Result(o);
  }

  void RunBatch(const control::Controller* const* cs, int count,
                EpisodeResult* results) const override {
    RunBatchWith(cs, count, results, lanes_, isa_);
  }

  int lanes() const override { return lanes_; }

  void RunBatchWith(const control::Controller* const* cs, int count, EpisodeResult* results,
                    int lanes, InstructionSet isa) const {
    if (!healthy_) {
      for (int i = 0; i < count; ++i) results[i] = Unhealthy();
      return;
    }
    DriveSpec spec = spec_;
    spec.sines_per_motor = count > 0 ? cs[0]->sines_per_motor : 1;
    for (int first = 0; first < count; first += lanes) {
      const int n = std::min(lanes, count - first);
      LaneGenome genomes[kMaxLanes];
      LaneOutcome outcomes[kMaxLanes];
      for (int i = 0; i < n; ++i) {
        genomes[i] = {cs[first + i]->genome.data(), cs[first + i]->permutation};
      }
      DriveLanes(isa, lanes, p_, spec, start_, genomes, n, outcomes);
      for (int i = 0; i < n; ++i) results[first + i] = Result(outcomes[i]);
    }
  }

 private:
  static Sample SampleOf(const Snapshot& snap) {
    Sample s;
    s.t = snap.t;
    s.frame = FromArray(snap.frame);
    s.sphere = FromArray(snap.sphere);
    for (int i = 0; i < kVertices; ++i) {
      s.motor_angle[i] = snap.angle[i];
      s.motor_setpoint[i] = snap.setpoint[i];
      s.spring_length[i] = snap.length[i];
      s.spring_force[i] = snap.tension[i];
      s.motor_torque[i] = snap.torque[i];
      s.motor_speed[i] = snap.speed[i];
      s.motor_voltage[i] = snap.voltage[i];
      s.motor_current[i] = snap.current[i];
    }
    s.frame_contacts = snap.frame_contacts;
    s.sphere_contacts = snap.sphere_contacts;
    return s;
  }

  // settle as sim/episode.cc's loop does: the static solution, the spec's
  // settle_time with the motors at 0, then the perturbations
  void Settle(const EpisodeSettings& settings) {
    k::State<double> s{};
    BodyState frame, sphere;
    detail::RestPoses(m_, settings, frame, sphere);
    k::Load(s.frame, ToArray(frame));
    k::Load(s.sphere, ToArray(sphere));
    const int settle_steps = detail::SettleSteps(m_, settings, p_.dt);
    k::Stats<double> stats{0, 0, 0, 0};
    for (int step = 0; step < settle_steps && healthy_; ++step) {
      const double t = -(settle_steps - step) * p_.dt;
      for (int i = 0; i < kVertices; ++i) s.setpoint[i] = 0.0;
      const k::R3<double> rf = k::Rotation(s.frame), rs = k::Rotation(s.sphere);
      k::Wrench<double> wf{{0, 0, 0}, {0, 0, 0}}, ws = wf;
      if (p_.dc_servo) {
        k::SpringOut<double> springs;
        k::ServosAndSprings<true>(p_, s, rf, rs, wf, ws, &springs);
      } else {
        k::ServosAndSprings<false>(p_, s, rf, rs, wf, ws,
                                   static_cast<k::SpringOut<double>*>(nullptr));
      }
      k::PhysicsStep(p_, s, rf, wf, ws, stats);
      Status status = Status::kOk;
      std::string reason;
      if (!detail::CheckHealth(m_.spec.health, KinematicsOf(k::LaneOf(s.frame, 0)),
                               KinematicsOf(k::LaneOf(s.sphere, 0)), stats.max_depth, t + p_.dt,
                               status, reason)) {
        healthy_ = false;
        status_ = status;
        reason_ = reason;
        failed_at_ = t + p_.dt;
      }
    }
    if (healthy_ && detail::Perturbs(settings)) {
      BodyState f = FromArray(k::LaneOf(s.frame, 0));
      BodyState b = FromArray(k::LaneOf(s.sphere, 0));
      detail::Perturb(settings, f, b);
      if (settings.start_yaw != 0.0) k::Load(s.frame, ToArray(f));  // else left bit for bit
      k::Load(s.sphere, ToArray(b));
    }
    start_.frame = k::LaneOf(s.frame, 0);
    start_.sphere = k::LaneOf(s.sphere, 0);
    for (int i = 0; i < kVertices; ++i) {
      start_.angle[i] = s.angle[i];
      start_.speed[i] = s.speed[i];
      start_.setpoint[i] = s.setpoint[i];
      start_.load[i] = s.load[i];
    }
    for (int c = 0; c < kCandidates; ++c) {
      start_.lambda[c] = {s.lambda[c][0], s.lambda[c][1], s.lambda[c][2]};
    }
    start_.contacts = {stats.frame_ground, stats.sphere_ground, stats.sphere_frame,
                       stats.max_depth};
  }

  EpisodeResult Base() const {
    EpisodeResult r;
    r.dt_s = p_.dt;
    r.start_position = start_position_;
    return r;
  }

  EpisodeResult Unhealthy() const {
    EpisodeResult r = Base();
    r.frame_final = FromArray(start_.frame);
    r.sphere_final = FromArray(start_.sphere);
    r.status = status_;
    r.reason = reason_;
    r.failed_at_s = failed_at_;
    return r;
  }

  EpisodeResult Result(const LaneOutcome& o) const {
    EpisodeResult r = Base();
    r.steps = o.steps;
    r.duration_s = o.steps * p_.dt;
    r.frame_final = FromArray(o.frame);
    r.sphere_final = FromArray(o.sphere);
    if (o.status != static_cast<int>(Status::kOk)) {
      r.status = static_cast<Status>(o.status);
      r.reason = o.reason;
      r.failed_at_s = o.failed_at;
      return r;
    }
    detail::Tally tally;
    tally.frame_contact_steps = static_cast<long>(o.frame_contact_steps);
    tally.airborne_steps = static_cast<long>(o.airborne_steps);
    tally.sphere_ground_steps = static_cast<long>(o.sphere_ground_steps);
    tally.sphere_frame_steps = static_cast<long>(o.sphere_frame_steps);
    tally.max_hop = o.max_hop;
    detail::Score(r, tally, start_yaw_, KinematicsOf(o.frame).rotation);
    return r;
  }

  const model::Model& m_;
  Params p_;
  InstructionSet isa_;
  int lanes_;
  DriveSpec spec_;
  StartState start_;
  bool healthy_ = true;
  Status status_ = Status::kOk;
  std::string reason_;
  double failed_at_ = 0.0;
  Vec3 start_position_ = Vec3::Zero();
  double start_yaw_ = 0.0;
};

class NativeEngine final : public Engine {
 public:
  NativeEngine(const model::Model& model, const Scene& scene, const Vec3& gravity)
      : model_(model), scene_(scene), params_(MakeParams(model, scene, gravity)) {}
  EngineKind kind() const override { return EngineKind::kNative; }
  const Scene& scene() const override { return scene_; }
  std::unique_ptr<World> MakeWorld() const override {
    return std::make_unique<NativeWorld>(params_);
  }
  std::unique_ptr<const detail::EpisodeKernel> MakeKernel(
      const EpisodeSettings& settings) const override {
    return std::make_unique<NativeKernel>(model_, params_, settings);
  }

 private:
  const model::Model& model_;
  Scene scene_;
  Params params_;
};

}  // namespace

// ---------------------------------------------------------------- public for tests and benchmarks
std::unique_ptr<World> MakeWorld(const model::Model& model, const Scene& scene,
                                 const Vec3& gravity) {
  return std::make_unique<NativeWorld>(MakeParams(model, scene, gravity));
}

std::vector<EpisodeResult> RunBatch(const Start& start,
                                    const std::vector<control::Controller>& controllers,
                                    int lanes, InstructionSet isa) {
  const auto* kernel = dynamic_cast<const NativeKernel*>(start.kernel());
  if (kernel == nullptr) throw std::invalid_argument("native::RunBatch: not a native start");
  if (!(lanes == 1 || lanes == 2 || lanes == 4 || lanes == 8)) {
    throw std::invalid_argument("native::RunBatch: lanes must be 1, 2, 4 or 8");
  }
  if (!InstructionSetRuns(isa)) {
    throw std::invalid_argument("native::RunBatch: this CPU lacks that instruction set");
  }
  for (const auto& c : controllers) {
    if (c.sines_per_motor != controllers.front().sines_per_motor ||
        static_cast<int>(c.genome.size()) != control::GenomeLength(c.sines_per_motor)) {
      throw std::invalid_argument("native::RunBatch: controllers of one genome layout only");
    }
  }
  std::vector<const control::Controller*> cs;
  for (const auto& c : controllers) cs.push_back(&c);
  std::vector<EpisodeResult> out(controllers.size());
  kernel->RunBatchWith(cs.data(), static_cast<int>(cs.size()), out.data(), lanes, isa);
  return out;
}

double Sin(double x) {
  double s, c;
  k::SinCos(x, s, c);
  return s;
}
double Cos(double x) {
  double s, c;
  k::SinCos(x, s, c);
  return c;
}

}  // namespace tetrabot::sim::native

namespace tetrabot::sim {
std::unique_ptr<const Engine> MakeNativeEngine(const model::Model& model, const Scene& scene) {
  return std::make_unique<native::NativeEngine>(model, scene,
                                                native::SceneGravity(model, scene));
}
}  // namespace tetrabot::sim
