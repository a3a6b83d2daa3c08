// One episode: the robot settled to rest, then driven by a controller for a
// fixed time. A pure function of (model, controller, settings), the engine
// included: the same inputs give a bit-identical result on any thread.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tetrabot/common/names.h"
#include "tetrabot/control/controller.h"
#include "tetrabot/control/servo_link.h"
#include "tetrabot/model/model.h"
#include "tetrabot/model/paper.h"
#include "tetrabot/sim/engine.h"

namespace tetrabot::sim {

struct EpisodeSettings {
  EngineKind engine = EngineKind::kOde;        // the physics engine
  double duration = paper::kEpisodeDurationS;  // s, the paper's episode (II.C: 7.5)
  std::optional<double> dt;                    // s, overrides the spec's time step
  bool settle = true;                          // settle for the spec's settle_time before t = 0
  // scene variations for tests and analyses
  bool gravity = true;
  bool ground = true;
  bool frame_fixed = false;
  Vec3 sphere_offset = Vec3::Zero();            // m, added to the sphere's position at t = 0
  Vec3 sphere_velocity = Vec3::Zero();          // m/s, given to the sphere at t = 0
  Vec3 sphere_angular_velocity = Vec3::Zero();  // rad/s, world, given to the sphere at t = 0
  // rad, the settled robot turned about the vertical through the frame's
  // centre at t = 0 (after the sphere's perturbation): the same robot facing
  // another way, which matters because friction is a pyramid along x and y
  double start_yaw = 0.0;
  // trajectory recording: every `record_stride`-th step; 0 records nothing
  int record_stride = 0;
  // how the servos are commanded (firmware in the loop); the default link
  // commands the controller's set point at every step
  control::ServoLink link{};
};

// Why an episode stopped early; kOk when it ran to the end. Checked after
// every step, settling included, in this order for the frame, then the
// sphere, then the deepest contact; the first that fails stops the episode
// (EpisodeResult::reason says which body and the values). A diverging simulation is data, never an
// exception.
enum class Status {
  kOk,            // ran to the end: healthy
  kNonFinite,     // a body's position, rotation or velocity is not finite (NaN or inf)
  kSpeed,         // a body is faster than health.max_speed (m/s)
  kAngularSpeed,  // a body turns faster than health.max_angular_speed (rad/s)
  kPenetration,   // a contact is deeper than health.max_penetration (m): the solver failed
};
// Each status's name in files and messages, in the enum's order.
inline constexpr NameTable<Status, 5> kStatusNames{
    {"ok", "non-finite", "speed", "angular-speed", "penetration"}};
inline const char* ToString(Status s) { return kStatusNames(s); }

// One recorded instant.
struct Sample {
  double t;  // s, 0 at the start of the episode
  BodyState frame;
  BodyState sphere;
  std::array<double, model::kMotors> motor_angle;     // rad
  std::array<double, model::kMotors> motor_setpoint;  // rad
  std::array<double, model::kMotors> spring_length;   // m
  std::array<double, model::kMotors> spring_force;    // N, tension
  std::array<double, model::kMotors> motor_torque;    // N*m the servo must exert on its disk
  std::array<double, model::kMotors> motor_speed;     // rad/s, of the disk
  // the dc servo's motor (actuator.servo dc; 0 for the ideal servo), over the
  // step that follows t
  std::array<double, model::kMotors> motor_voltage;  // V, u
  std::array<double, model::kMotors> motor_current;  // A
  int frame_contacts;                                 // contact points frame - ground
  int sphere_contacts;                                // contact points sphere - ground
};

struct EpisodeResult {
  Status status = Status::kOk;
  std::string reason;        // empty when healthy
  double failed_at_s = 0.0;  // s, time of the failure
  int steps = 0;             // steps taken after t = 0
  double dt_s = 0.0;         // s, the step used
  double duration_s = 0.0;   // s, simulated time after t = 0
  long solver_warnings = 0;  // recoverable warnings of the physics engine, settling included

  // locomotion (zero when unhealthy: a blown-up run never scores)
  double distance_m = 0.0;              // m, horizontal, frame centre, start to end
  double speed_m_per_min = 0.0;         // m/min
  double heading_deg = 0.0;             // deg, direction of travel, world, from +x
  double yaw_deg = 0.0;                 // deg, change of the frame's heading
  double max_hop_m = 0.0;               // m, highest rise of the lowest vertex above the ground
  double frame_contact_fraction = 0.0;  // share of steps with the frame touching the ground
  double airborne_fraction = 0.0;       // share of steps with no vertex on the ground
  double sphere_ground_fraction = 0.0;  // share of steps with the sphere on the ground
  double sphere_frame_fraction = 0.0;   // share of steps with the sphere touching the frame

  Vec3 start_position = Vec3::Zero();  // m, frame centre at t = 0
  BodyState frame_final;
  BodyState sphere_final;

  bool healthy() const { return status == Status::kOk; }
};

namespace detail {
class Stepper;
class EpisodeKernel;
}  // namespace detail

// The robot at t = 0 for (model, settings): the engine built once, the
// robot settled (settings.settle: the spec's settle_time with the motors at
// 0) and perturbed (settings.sphere_*). The same for every controller, so an
// evaluator computes it once and starts each episode from a copy of its
// world: bit-identical to an episode that settles itself (a test). Const and
// thread-safe once made; `model` must outlive it.
class Start {
 public:
  // Throws what RunEpisode throws for the settings (std::invalid_argument,
  // EngineUnavailable); what the physics does while settling is in the
  // status of every episode started from it.
  Start(const model::Model& model, const EpisodeSettings& settings);
  ~Start();
  Start(const Start&) = delete;
  Start& operator=(const Start&) = delete;

  const model::Model& model() const { return model_; }
  const EpisodeSettings& settings() const { return settings_; }
  const Engine& engine() const { return *engine_; }
  // the settled stepper of an engine driven by the generic loop (else null)
  const detail::Stepper* settled() const { return settled_.get(); }
  // the settled loop of an engine with its own (the native engine; else null)
  const detail::EpisodeKernel* kernel() const { return kernel_.get(); }
  // episodes RunEpisodes runs side by side (SIMD lanes; 1 for a generic engine)
  int lanes() const;

 private:
  const model::Model& model_;
  EpisodeSettings settings_;
  std::unique_ptr<const Engine> engine_;
  std::unique_ptr<detail::Stepper> settled_;
  std::unique_ptr<const detail::EpisodeKernel> kernel_;
};

// Runs one episode from `start` for its settings' duration, driven by
// `controller`; otherwise as RunEpisode below. Thread-safe.
EpisodeResult RunEpisode(const Start& start, const control::Controller& controller,
                         std::vector<Sample>* trajectory = nullptr);

// Runs one episode from `start` for each controller, results[i] for
// controllers[i], each bit-identical to RunEpisode(start, controllers[i]) (a
// test): an engine with its own loop (the native engine) runs them
// start.lanes() at a time in SIMD lanes, the others one after another. Throws
// what RunEpisode throws, before simulating anything.
std::vector<EpisodeResult> RunEpisodes(const Start& start,
                                       const std::vector<control::Controller>& controllers);

// Runs one episode: settle (settings.settle: the spec's settle_time with the
// motors at 0), then drive for settings.duration. `trajectory`, if given, is
// cleared and receives the recorded samples: every record_stride-th step
// from t = 0, and the final instant when it falls on the stride; up to the
// failure when unhealthy.
// Throws std::invalid_argument, before simulating anything, if the
// controller's genome length does not match its sines_per_motor, if the time
// step (settings.dt, else the spec's) is not in (0, model::kMaxTimeStep] or
// if the duration is negative, and EngineUnavailable for an engine this
// build lacks. Anything the physics does is in the result's status; a pure
// function of its inputs (bit-identical on any thread).
EpisodeResult RunEpisode(const model::Model& model, const control::Controller& controller,
                         const EpisodeSettings& settings,
                         std::vector<Sample>* trajectory = nullptr);

}  // namespace tetrabot::sim
