#include "tetrabot/sim/episode.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "episode_parts.h"
#include "tetrabot/sim/mission.h"
#include "tetrabot/sim/servo.h"

namespace tetrabot::sim {
namespace {
constexpr double kRadToDeg = 180 / std::numbers::pi;
}  // namespace

namespace detail {

bool CheckHealth(const model::HealthSpec& h, const Kinematics& frame, const Kinematics& sphere,
                 double max_depth, double t, Status& status, std::string& reason) {
  const Kinematics* bodies[2] = {&frame, &sphere};
  const char* names[2] = {"frame", "sphere"};
  char what[160];
  auto fail = [&](Status s) {
    char full[224];
    std::snprintf(full, sizeof full, "%s at t = %.4f s", what, t);
    status = s;
    reason = full;
    return false;
  };
  for (int b = 0; b < 2; ++b) {
    const Kinematics& k = *bodies[b];
    const double sum =
        k.position.sum() + k.rotation.sum() + k.linear_velocity.sum() + k.angular_velocity.sum();
    if (!std::isfinite(sum)) {
      std::snprintf(what, sizeof what, "state of the %s is not finite", names[b]);
      return fail(Status::kNonFinite);
    }
    // squared norms: no square root on the healthy path
    if (k.linear_velocity.squaredNorm() > h.max_speed * h.max_speed) {
      const double v = k.linear_velocity.norm();
      std::snprintf(what, sizeof what, "speed of the %s %.4g m/s exceeds health.max_speed %.4g",
                    names[b], v, h.max_speed);
      return fail(Status::kSpeed);
    }
    if (k.angular_velocity.squaredNorm() > h.max_angular_speed * h.max_angular_speed) {
      const double w = k.angular_velocity.norm();
      std::snprintf(what, sizeof what,
                    "angular speed of the %s %.4g rad/s exceeds health.max_angular_speed %.4g",
                    names[b], w, h.max_angular_speed);
      return fail(Status::kAngularSpeed);
    }
  }
  if (max_depth > h.max_penetration) {
    std::snprintf(what, sizeof what, "contact depth %.4g m exceeds health.max_penetration %.4g",
                  max_depth, h.max_penetration);
    return fail(Status::kPenetration);
  }
  return true;
}

double Yaw(const Mat3& r) { return std::atan2(r(1, 0), r(0, 0)); }

void RestPoses(const model::Model& model, const EpisodeSettings& settings, BodyState& frame,
               BodyState& sphere) {
  const model::Equilibrium& eq = model.equilibrium;
  frame = BodyState{};
  frame.position = Vec3(0, 0, eq.frame_height);
  sphere = BodyState{};
  sphere.position = frame.position + (settings.gravity ? eq.sphere_offset : Vec3::Zero());
}

int SettleSteps(const model::Model& model, const EpisodeSettings& settings, double dt) {
  return settings.settle ? static_cast<int>(std::llround(model.spec.simulation.settle_time / dt))
                         : 0;
}

bool Perturbs(const EpisodeSettings& settings) {
  return !settings.sphere_offset.isZero() || !settings.sphere_velocity.isZero() ||
         !settings.sphere_angular_velocity.isZero() || settings.start_yaw != 0.0;
}

void Perturb(const EpisodeSettings& settings, BodyState& frame, BodyState& sphere) {
  sphere.position += settings.sphere_offset;
  sphere.linear_velocity += settings.sphere_velocity;
  sphere.angular_velocity += settings.sphere_angular_velocity;
  if (settings.start_yaw == 0.0) return;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(settings.start_yaw, Vec3::UnitZ()));
  const Mat3 r = q.toRotationMatrix();
  const Vec3 pivot = frame.position;
  for (BodyState* b : {&frame, &sphere}) {
    b->position = pivot + r * (b->position - pivot);
    b->orientation = (q * b->orientation).normalized();
    b->linear_velocity = r * b->linear_velocity;
    b->angular_velocity = r * b->angular_velocity;
  }
}

void Score(EpisodeResult& r, const Tally& tally, double start_yaw, const Mat3& final_rotation) {
  const int k = r.steps;
  const Vec3 travel = r.frame_final.position - r.start_position;
  r.distance_m = std::hypot(travel.x(), travel.y());
  r.speed_m_per_min = r.duration_s > 0 ? r.distance_m / r.duration_s * 60.0 : 0.0;
  r.heading_deg = std::atan2(travel.y(), travel.x()) * kRadToDeg;
  double yaw = (Yaw(final_rotation) - start_yaw) * kRadToDeg;
  r.yaw_deg = std::remainder(yaw, 360.0);
  r.max_hop_m = std::max(0.0, tally.max_hop);
  if (k > 0) {
    r.frame_contact_fraction = double(tally.frame_contact_steps) / k;
    r.airborne_fraction = double(tally.airborne_steps) / k;
    r.sphere_ground_fraction = double(tally.sphere_ground_steps) / k;
    r.sphere_frame_fraction = double(tally.sphere_frame_steps) / k;
  }
}

// The controller in charge at time t: the last to take over at or before t
// (a picosecond of slack for the clocks' rounding), else the first.
const control::Controller& ControllerAt(const std::vector<ScheduledController>& s, double t) {
  for (auto it = s.rbegin(); it != s.rend(); ++it) {
    if (it->from_s <= t + 1e-12) return it->controller;
  }
  return s.front().controller;
}

// Everything one episode changes: the world, servos and counters. Copying a
// stepper (Copy) copies its world exactly: how episodes share a settled start.
class Stepper {
 public:
  Stepper(const model::Model& m, std::unique_ptr<World> world, double dt)
      : m_(m), dt_(dt), backend_(std::move(world)) {
    const model::ActuatorSpec& a = m.spec.actuator;
    limits_ = {a.max_speed, a.max_acceleration, a.angle_min, a.angle_max};
    dc_servo_ = a.servo == model::ServoKind::kDc;
    dc_ = DcServoOf(m.spec);
  }

  // An exact copy, its world cloned; thread-safe against other copies.
  std::unique_ptr<Stepper> Copy() const {
    auto s = std::make_unique<Stepper>(m_, backend_->Clone(), dt_);
    s->servo_ = servo_;
    s->setpoint_ = setpoint_;
    s->length_ = length_;
    s->tension_ = tension_;
    s->load_ = load_;
    s->frame_ = frame_;
    s->sphere_ = sphere_;
    s->last_contacts_ = last_contacts_;
    s->status_ = status_;
    s->reason_ = reason_;
    s->failed_at_ = failed_at_;
    return s;
  }

  World& backend() { return *backend_; }
  const World& backend() const { return *backend_; }
  void set_controller(const control::Controller* c) { c_ = c; }
  void set_link(const control::ServoLink& link) { link_ = link; }
  // A mission's controllers by the time each took over (sim/mission.h): a
  // goal sampled before a switch is the previous controller's, as firmware
  // still sends the old gait's goals while they are under way. Null: c_ alone.
  void set_schedule(const std::vector<ScheduledController>* s) { schedule_ = s; }

  // servos toward the set points at time t (or 0 while settling), and the
  // spring forces on both bodies for the step from t; the dc servo is
  // loaded by its spring's torque of the last ApplySprings
  void Prepare(double t, bool controlled) {
    CommandSetPoints(t, controlled);
    for (int i = 0; i < model::kMotors; ++i) {
      if (dc_servo_) {
        StepDcServo(dc_, setpoint_[i], load_[i], dt_, servo_[i]);
      } else {
        StepServo(limits_, setpoint_[i], dt_, servo_[i]);
      }
    }
    ApplySprings();
    if (dc_servo_) {
      for (int i = 0; i < model::kMotors; ++i) load_[i] = MotorTorque(i);
    }
  }

  // the set points at time t: the controller's, through the firmware's link
  // when it has one (control/servo_link.h: the goal sampled, rounded and
  // delayed, 0 before the first arrives); 0 while settling
  void CommandSetPoints(double t, bool controlled) {
    if (controlled && !link_.active()) {
      for (int i = 0; i < model::kMotors; ++i) setpoint_[i] = c_->SetPoint(i, t);
      return;
    }
    const long goal = controlled ? control::GoalIndex(link_, t) : -1;
    if (goal == -1) {
      setpoint_.fill(0.0);
      return;
    }
    const double goal_t = control::GoalTime(link_, t, goal);
    const control::Controller& c = schedule_ ? ControllerAt(*schedule_, goal_t) : *c_;
    for (int i = 0; i < model::kMotors; ++i) {
      setpoint_[i] = control::Quantise(link_, c.SetPoint(i, goal_t));
    }
  }

  // one physics step to t + dt; false when the new state is unhealthy
  bool Advance(double t) {
    last_contacts_ = backend_->Step();
    LoadKinematics();
    return CheckHealth(t + dt_);
  }

  // spring lengths and tensions for the current state and motor angles, and
  // their forces applied at both ends (equal and opposite)
  void ApplySprings() {
    const double k = m_.spring_stiffness, l0 = m_.spring_rest_length, c = m_.spring_damping;
    for (int i = 0; i < model::kMotors; ++i) {
      const model::SpringEnds ends = Ends(i);
      const Vec3& vertex = ends.vertex;
      const Vec3& mount_arm = ends.mount_arm;
      const Vec3& mount = ends.mount;
      const Vec3 d = vertex - mount;
      const double len = d.norm();
      const Vec3 n = d / len;
      const Vec3 v_vertex =
          frame_.linear_velocity + frame_.angular_velocity.cross(vertex - frame_.position);
      const Vec3 v_mount =
          sphere_.linear_velocity + sphere_.angular_velocity.cross(mount_arm) +
          sphere_.rotation * model::MountPointRate(m_.mounts[i], servo_[i].angle) * servo_[i].speed;
      const double tension = model::SpringTension(len, n.dot(v_vertex - v_mount), k, l0, c);
      length_[i] = len;
      tension_[i] = tension;
      if (tension > 0.0) {
        const Vec3 f = tension * n;  // pulls the sphere toward the vertex
        backend_->AddForceAtPoint(Body::kSphere, f, mount);
        backend_->AddForceAtPoint(Body::kFrame, -f, vertex);
      }
    }
  }

  // torque (N*m) the servo must exert on disk i to hold or turn it against its
  // spring, for the state of the last ApplySprings: the spring's tension along
  // n (mount point to vertex) does the work T n . dx_mount/dtheta on the disk;
  // the massless disk needs the opposite from its motor. Computed only when
  // recording, and for the dc servo's load.
  double MotorTorque(int i) const {
    if (!(tension_[i] > 0.0)) return 0.0;
    const model::SpringEnds ends = Ends(i);
    const Vec3 n = (ends.vertex - ends.mount).normalized();
    const Vec3 rate = sphere_.rotation * model::MountPointRate(m_.mounts[i], servo_[i].angle);
    return -tension_[i] * n.dot(rate);
  }

  // spring i's ends for the current state and motor angle
  model::SpringEnds Ends(int i) const {
    return model::SpringEndsAt(m_, i, frame_.position, frame_.rotation, sphere_.position,
                               sphere_.rotation, servo_[i].angle);
  }

  void LoadKinematics() {
    backend_->GetKinematics(Body::kFrame, frame_);
    backend_->GetKinematics(Body::kSphere, sphere_);
  }

  // height of the lowest vertex sphere above the ground (m)
  double LowestVertexClearance() const {
    double lowest = INFINITY;
    for (const Vec3& v : m_.vertices) {
      lowest = std::min(lowest, frame_.position.z() + frame_.rotation.row(2).dot(v));
    }
    return lowest - m_.spec.frame.vertex_radius;
  }

  bool CheckHealth(double t) {
    std::string reason;
    if (detail::CheckHealth(m_.spec.health, frame_, sphere_, last_contacts_.max_depth, t, status_,
                            reason)) {
      return true;
    }
    reason_ = std::move(reason);
    failed_at_ = t;
    return false;
  }

  void Record(double t, std::vector<Sample>& out) const {
    Sample s;
    s.t = t;
    s.frame = backend_->GetState(Body::kFrame);
    s.sphere = backend_->GetState(Body::kSphere);
    for (int i = 0; i < model::kMotors; ++i) {
      s.motor_angle[i] = servo_[i].angle;
      s.motor_setpoint[i] = setpoint_[i];
      s.spring_length[i] = length_[i];
      s.spring_force[i] = tension_[i];
      s.motor_torque[i] = MotorTorque(i);
      s.motor_speed[i] = servo_[i].speed;
      s.motor_voltage[i] = servo_[i].voltage;
      s.motor_current[i] = servo_[i].current;
    }
    s.frame_contacts = last_contacts_.frame_ground;
    s.sphere_contacts = last_contacts_.sphere_ground;
    out.push_back(s);
  }

  double dt() const { return dt_; }
  const Kinematics& frame() const { return frame_; }
  const ContactStats& contacts() const { return last_contacts_; }
  Status status() const { return status_; }
  const std::string& reason() const { return reason_; }
  double failed_at() const { return failed_at_; }

 private:
  const model::Model& m_;
  const control::Controller* c_ = nullptr;
  const std::vector<ScheduledController>* schedule_ = nullptr;
  control::ServoLink link_{};
  double dt_;
  std::unique_ptr<World> backend_;
  ServoLimits limits_;
  bool dc_servo_ = false;  // the dc servo's law, else the ideal servo's
  DcServo dc_;
  std::array<ServoState, model::kMotors> servo_{};
  std::array<double, model::kMotors> setpoint_{};
  std::array<double, model::kMotors> length_{};
  std::array<double, model::kMotors> tension_{};
  std::array<double, model::kMotors> load_{};  // N*m, the dc servo's: MotorTorque
  Kinematics frame_{};
  Kinematics sphere_{};
  ContactStats last_contacts_{};
  Status status_ = Status::kOk;
  std::string reason_;
  double failed_at_ = 0.0;
};

}  // namespace detail

namespace {

using detail::Stepper;
using detail::Yaw;

// the time step of `settings`, checked with the duration
double CheckedStep(const model::Model& model, const EpisodeSettings& settings) {
  const double dt = settings.dt.value_or(model.spec.simulation.dt);
  if (!(dt >= model::kMinTimeStep && dt <= model::kMaxTimeStep) ||
      !(settings.duration >= 0.0 && settings.duration / dt <= model::kMaxEpisodeSteps)) {
    char why[160];
    std::snprintf(why, sizeof why,
                  "RunEpisode: dt must be in [%g, %g] s and duration in [0, %g] steps",
                  model::kMinTimeStep, model::kMaxTimeStep, model::kMaxEpisodeSteps);
    throw std::invalid_argument(why);
  }
  return dt;
}

void CheckController(const control::Controller& controller) {
  if (static_cast<int>(controller.genome.size()) !=
      control::GenomeLength(controller.sines_per_motor)) {
    throw std::invalid_argument("RunEpisode: genome length does not match sines_per_motor");
  }
}

std::unique_ptr<const Engine> EngineFor(const model::Model& model, const EpisodeSettings& settings,
                                        double dt) {
  return MakeEngine(settings.engine, model,
                    Scene{settings.gravity, settings.ground, settings.frame_fixed, dt});
}

// A world of `engine` brought to t = 0: the static solution, settled, then
// perturbed as `settings` say.
std::unique_ptr<Stepper> Settle(const model::Model& model, const Engine& engine,
                                const EpisodeSettings& settings) {
  const double dt = engine.scene().dt;
  auto owned = std::make_unique<Stepper>(model, engine.MakeWorld(), dt);
  Stepper& stepper = *owned;
  World& backend = stepper.backend();

  // ---- start from the static solution: frame on three vertices, sphere sagging
  BodyState frame, sphere;
  detail::RestPoses(model, settings, frame, sphere);
  backend.SetState(Body::kFrame, frame);
  backend.SetState(Body::kSphere, sphere);
  stepper.LoadKinematics();

  // ---- settle with the motors at 0
  const int settle_steps = detail::SettleSteps(model, settings, dt);
  bool healthy = true;
  for (int k = 0; k < settle_steps && healthy; ++k) {
    const double t = -(settle_steps - k) * dt;
    stepper.Prepare(t, false);
    healthy = stepper.Advance(t);
  }

  // ---- perturb
  if (healthy && detail::Perturbs(settings)) {
    BodyState f = backend.GetState(Body::kFrame);
    BodyState s = backend.GetState(Body::kSphere);
    detail::Perturb(settings, f, s);
    if (settings.start_yaw != 0.0) backend.SetState(Body::kFrame, f);  // else left bit for bit
    backend.SetState(Body::kSphere, s);
    stepper.LoadKinematics();
  }
  return owned;
}

// Drives a stepper at t = 0 (from Settle or a copy of it) with `controller`.
EpisodeResult Drive(Stepper& stepper, const control::Controller& controller,
                    const EpisodeSettings& settings, std::vector<Sample>* trajectory) {
  const double dt = stepper.dt();
  World& backend = stepper.backend();
  stepper.set_controller(&controller);
  stepper.set_link(settings.link);
  bool healthy = stepper.status() == Status::kOk;
  EpisodeResult r;
  r.dt_s = dt;
  r.start_position = stepper.frame().position;
  const double start_yaw = Yaw(stepper.frame().rotation);
  const int steps = static_cast<int>(std::llround(settings.duration / dt));
  const int stride = settings.record_stride;
  if (trajectory != nullptr) {
    trajectory->clear();
    if (stride > 0) trajectory->reserve(steps / stride + 2);
  }
  long frame_contact_steps = 0, airborne_steps = 0, sphere_ground_steps = 0, sphere_frame_steps = 0;
  double max_hop = healthy ? stepper.LowestVertexClearance() : 0.0;
  int k = 0;
  for (; k < steps && healthy; ++k) {
    const double t = k * dt;
    stepper.Prepare(t, true);
    if (trajectory != nullptr && stride > 0 && k % stride == 0) stepper.Record(t, *trajectory);
    healthy = stepper.Advance(t);
    const ContactStats& c = stepper.contacts();
    frame_contact_steps += c.frame_ground > 0;
    airborne_steps += c.frame_ground == 0;
    sphere_ground_steps += c.sphere_ground > 0;
    sphere_frame_steps += c.sphere_frame > 0;
    max_hop = std::max(max_hop, stepper.LowestVertexClearance());
  }
  r.steps = k;
  r.duration_s = k * dt;
  r.solver_warnings = backend.solver_warnings();
  r.frame_final = backend.GetState(Body::kFrame);
  r.sphere_final = backend.GetState(Body::kSphere);
  if (!healthy) {
    r.status = stepper.status();
    r.reason = stepper.reason();
    r.failed_at_s = stepper.failed_at();
    return r;  // no score for a run that blew up
  }
  if (trajectory != nullptr && stride > 0 && k % stride == 0) {
    stepper.Prepare(k * dt, true);  // the final instant's motors and springs (never stepped)
    stepper.Record(k * dt, *trajectory);
  }
  detail::Score(
      r, {frame_contact_steps, airborne_steps, sphere_ground_steps, sphere_frame_steps, max_hop},
      start_yaw, stepper.frame().rotation);
  return r;
}

}  // namespace

Start::Start(const model::Model& model, const EpisodeSettings& settings)
    : model_(model), settings_(settings) {
  engine_ = EngineFor(model, settings, CheckedStep(model, settings));
  kernel_ = engine_->MakeKernel(settings);
  if (kernel_ == nullptr) settled_ = Settle(model, *engine_, settings);
}

Start::~Start() = default;

int Start::lanes() const { return kernel_ != nullptr ? kernel_->lanes() : 1; }

EpisodeResult RunEpisode(const Start& start, const control::Controller& controller,
                         std::vector<Sample>* trajectory) {
  CheckController(controller);
  if (const detail::EpisodeKernel* k = start.kernel()) return k->Run(controller, trajectory);
  const std::unique_ptr<Stepper> stepper = start.settled()->Copy();
  return Drive(*stepper, controller, start.settings(), trajectory);
}

std::vector<EpisodeResult> RunEpisodes(const Start& start,
                                       const std::vector<control::Controller>& controllers) {
  for (const control::Controller& c : controllers) CheckController(c);
  std::vector<EpisodeResult> out(controllers.size());
  const detail::EpisodeKernel* k = start.kernel();
  if (k == nullptr) {
    for (std::size_t i = 0; i < controllers.size(); ++i) out[i] = RunEpisode(start, controllers[i]);
    return out;
  }
  // batches of one sines_per_motor, in order
  std::size_t i = 0;
  while (i < controllers.size()) {
    std::vector<const control::Controller*> batch;
    const std::size_t first = i;
    const int lanes = k->lanes();
    while (i < controllers.size() && static_cast<int>(batch.size()) < lanes &&
           controllers[i].sines_per_motor == controllers[first].sines_per_motor) {
      batch.push_back(&controllers[i++]);
    }
    k->RunBatch(batch.data(), static_cast<int>(batch.size()), &out[first]);
  }
  return out;
}

EpisodeResult RunEpisode(const model::Model& model, const control::Controller& controller,
                         const EpisodeSettings& settings, std::vector<Sample>* trajectory) {
  CheckController(controller);
  const std::unique_ptr<const Engine> engine =
      EngineFor(model, settings, CheckedStep(model, settings));
  if (const auto kernel = engine->MakeKernel(settings)) return kernel->Run(controller, trajectory);
  const std::unique_ptr<Stepper> stepper = Settle(model, *engine, settings);
  return Drive(*stepper, controller, settings, trajectory);
}

// ---------------------------------------------------------------- missions
// (sim/mission.h): the generic loop of Drive, its step count and clock
// running on across Runs

namespace {
EpisodeSettings MissionSettings(EpisodeSettings s) {
  s.duration = 0.0;  // each Run gives its own
  return s;
}
Pose PoseOf(const Kinematics& frame) {
  return Pose{frame.position.x(), frame.position.y(), Yaw(frame.rotation)};
}
}  // namespace

Mission::Mission(const model::Model& model, const EpisodeSettings& settings)
    : model_(model), settings_(MissionSettings(settings)) {
  engine_ = EngineFor(model_, settings_, CheckedStep(model_, settings_));
  stepper_ = Settle(model_, *engine_, settings_);
}

Mission::~Mission() = default;

Segment Mission::Run(const control::Controller& controller, double duration,
                     std::vector<Sample>* trajectory) {
  CheckController(controller);
  const double dt = stepper_->dt();
  if (!(duration >= 0.0 && duration / dt <= model::kMaxEpisodeSteps)) {
    throw std::invalid_argument("Mission::Run: duration must be in [0, kMaxEpisodeSteps] steps");
  }
  Segment seg;
  seg.start_s = time();
  seg.start = pose();
  const long steps = std::llround(duration / dt);
  const int stride = settings_.record_stride;
  // firmware in the loop, as Drive's; the goals still under way at a switch
  // are the previous controllers' (the schedule holds those a goal sampled
  // from now on can still be of: a latency and an update period back)
  const double now = time();
  const control::ServoLink& link = settings_.link;
  const double horizon =
      link.latency_s + (link.update_rate_hz > 0.0 ? 1.0 / link.update_rate_hz : 0.0) + dt;
  while (schedule_.size() > 1 && schedule_[1].from_s <= now - horizon) {
    schedule_.erase(schedule_.begin());
  }
  schedule_.push_back({now, controller});
  stepper_->set_controller(&controller);
  stepper_->set_schedule(&schedule_);
  stepper_->set_link(link);
  bool healthy = stepper_->status() == Status::kOk;
  for (long k = 0; k < steps && healthy; ++k) {
    const double t = static_cast<double>(steps_) * dt;  // as Drive's k * dt
    stepper_->Prepare(t, true);
    if (trajectory != nullptr && stride > 0 && steps_ % stride == 0) {
      stepper_->Record(t, *trajectory);
    }
    healthy = stepper_->Advance(t);
    ++steps_;
  }
  stepper_->set_controller(nullptr);
  stepper_->set_schedule(nullptr);
  seg.end_s = healthy ? time() : stepper_->failed_at();
  seg.end = pose();
  seg.status = stepper_->status();
  seg.reason = stepper_->reason();
  return seg;
}

double Mission::time() const { return static_cast<double>(steps_) * stepper_->dt(); }
long Mission::steps() const { return steps_; }
double Mission::dt() const { return stepper_->dt(); }
Pose Mission::pose() const { return PoseOf(stepper_->frame()); }
BodyState Mission::frame() const { return stepper_->backend().GetState(Body::kFrame); }
BodyState Mission::sphere() const { return stepper_->backend().GetState(Body::kSphere); }
Status Mission::status() const { return stepper_->status(); }
const std::string& Mission::reason() const { return stepper_->reason(); }

}  // namespace tetrabot::sim
