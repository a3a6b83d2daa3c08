// The physics engine interface: two rigid bodies (frame, sphere), their
// collision geoms and the ground, stepped with a fixed time step. The episode
// loop (sim/episode.cc) owns servos, springs and health; an engine owns the
// rest.
//
// An Engine is built once per (compiled model, scene): read-only, shared by
// every thread, holding whatever the engine compiles (for MuJoCo its
// mjModel). A World is one episode's state, made from an engine (an ODE
// world, a MuJoCo mjData); an episode makes a world, never an engine. The
// implementations live in src/sim/<engine>/, the only code that includes an
// engine's headers.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <stdexcept>
#include <string>

#include "tetrabot/common/names.h"
#include "tetrabot/model/model.h"

namespace tetrabot::sim {

using model::Mat3;
using model::Vec3;

// The physics engines. ODE is the default: it is the paper's engine (II.C).
// Native is this project's own, written for this robot alone (src/sim/native/).
enum class EngineKind : int { kOde = 0, kMujoco = 1, kNative = 2 };
inline constexpr NameTable<EngineKind, 3> kEngineNames{{"ode", "mujoco", "native"}};
inline const char* ToString(EngineKind e) { return kEngineNames(e); }

enum class Body : int { kFrame = 0, kSphere = 1 };

struct BodyState {
  Vec3 position = Vec3::Zero();                                     // m, centre of mass, world
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // body to world
  Vec3 linear_velocity = Vec3::Zero();                              // m/s
  Vec3 angular_velocity = Vec3::Zero();                             // rad/s, world
};

struct Kinematics {
  Vec3 position;          // m
  Mat3 rotation;          // body to world
  Vec3 linear_velocity;   // m/s
  Vec3 angular_velocity;  // rad/s, world
};

// What the scene contains beyond the robot (tests and analyses vary it).
struct Scene {
  bool gravity = true;       // gravity of the spec, or none
  bool ground = true;        // the ground plane z = 0, or none
  bool frame_fixed = false;  // the frame held in place where SetState last put it
  double dt = 0.001;         // s
};

// Contacts made in the last step.
struct ContactStats {
  int frame_ground = 0;    // contact points frame - ground
  int sphere_ground = 0;   // contact points sphere - ground
  int sphere_frame = 0;    // contact points sphere - frame tubes or vertices
  double max_depth = 0.0;  // m, deepest contact
};

// One episode's physical state. Not thread-safe: one thread at a time, except
// that const calls (GetState, GetKinematics, Clone) may run concurrently on a
// world nobody steps.
class World {
 public:
  virtual ~World() = default;
  virtual void SetState(Body b, const BodyState& s) = 0;
  virtual BodyState GetState(Body b) const = 0;
  // Position, rotation matrix (body to world) and velocities: what the
  // stepping loop needs, without building a quaternion.
  virtual void GetKinematics(Body b, Kinematics& k) const = 0;
  // Adds a force (N, world) at a world point (m) for the next step only.
  virtual void AddForceAtPoint(Body b, const Vec3& force, const Vec3& point) = 0;
  // Collides, creates contacts, steps the world by the scene's dt.
  virtual ContactStats Step() = 0;
  // Warnings the engine raised while stepping this world (e.g. ODE's
  // recoverable "LCP internal error"): counted, never printed.
  virtual long solver_warnings() const = 0;
  // An exact copy: stepping the copy gives, bit for bit, what stepping this
  // world would have given (the settled start is shared this way).
  virtual std::unique_ptr<World> Clone() const = 0;
};

struct EpisodeSettings;
namespace detail {
class EpisodeKernel;
}

class Engine {
 public:
  virtual ~Engine() = default;
  virtual EngineKind kind() const = 0;
  virtual const Scene& scene() const = 0;
  // A new world: both bodies at the origin, at rest. Thread-safe.
  virtual std::unique_ptr<World> MakeWorld() const = 0;
  // An engine that runs whole episodes itself, its loop fused with its
  // physics (the native engine, for SIMD batches), gives that loop with the
  // robot settled for `settings` (of this engine's scene); nullptr for the
  // others, whose worlds sim/episode.cc's loop drives. Thread-safe.
  virtual std::unique_ptr<const detail::EpisodeKernel> MakeKernel(
      const EpisodeSettings& settings) const;
};

// Asking for an engine this build does not have.
class EngineUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Whether this build has `kind` (MuJoCo is optional at build time).
bool EngineBuilt(EngineKind kind);
// What to do to get `kind` when it is not built: one sentence.
std::string EngineHint(EngineKind kind);

// The engine named `name`, built in: throws io::InputError "<where>: 'x' is
// not allowed, allowed ode, mujoco, native" for an unknown name, and one that says
// how to get it for an engine this build lacks. `where` names what gave it
// (e.g. "--engine").
EngineKind ParseEngine(const std::string& name, const std::string& where);

// The engine `kind` for `model` and `scene`; `model` must outlive it. Throws
// EngineUnavailable when this build lacks `kind`; otherwise nothing (the
// model is assumed valid: Compile checked it).
std::unique_ptr<const Engine> MakeEngine(EngineKind kind, const model::Model& model,
                                         const Scene& scene);

}  // namespace tetrabot::sim
