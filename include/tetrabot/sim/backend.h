// The physics backend interface: two rigid bodies (frame, sphere), their
// collision geoms and the ground, stepped with a fixed time step. The episode
// loop (sim/episode.cc) owns servos, springs and health; the backend owns the
// engine. sim/ode/ is the only implementation and the only code that includes
// ODE's headers.
#pragma once

#include <Eigen/Geometry>
#include <memory>

#include "tetrabot/model/model.h"

namespace tetrabot::sim {

using model::Mat3;
using model::Vec3;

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
  bool frame_fixed = false;  // the frame held in place by a fixed joint
  double dt = 0.001;         // s
};

// Contacts made in the last step.
struct ContactStats {
  int frame_ground = 0;    // contact points frame - ground
  int sphere_ground = 0;   // contact points sphere - ground
  int sphere_frame = 0;    // contact points sphere - frame tubes or vertices
  double max_depth = 0.0;  // m, deepest contact
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual void SetState(Body b, const BodyState& s) = 0;
  virtual BodyState GetState(Body b) const = 0;
  // Position, rotation matrix (body to world) and velocities: what the
  // stepping loop needs, without building a quaternion.
  virtual void GetKinematics(Body b, Kinematics& k) const = 0;
  // Adds a force (N, world) at a world point (m) for the next step.
  virtual void AddForceAtPoint(Body b, const Vec3& force, const Vec3& point) = 0;
  // Collides, creates contacts, steps the world by the scene's dt.
  virtual ContactStats Step() = 0;
  // Warnings the engine raised while stepping this world (e.g. ODE's
  // recoverable "LCP internal error"): counted, never printed.
  virtual long solver_warnings() const = 0;
};

// An ODE world for `model` and `scene`. Safe to call from any thread; each
// backend has its own world and threading implementation. Throws nothing;
// the model is assumed valid (Compile checked it).
std::unique_ptr<Backend> MakeOdeBackend(const model::Model& model, const Scene& scene);

// The model's soft contact (stiffness kp, N/m, and damping kd, N*s/m, per
// contact point) in ODE's terms at time step dt (s): the error reduction
// parameter ERP = dt kp / (dt kp + kd) (1) and the constraint force mixing
// CFM = 1 / (dt kp + kd) (s/kg, as ODE reads it for a contact). The ODE
// engine uses them (sim/ode/ode_backend.cc, which says how the rest of the
// contact maps); `robot show` prints them. dt > 0 and kp, kd not both 0, as
// a valid spec has; throws nothing.
struct OdeSoftContact {
  double erp = 0;  // 1
  double cfm = 0;  // s/kg
};
OdeSoftContact OdeContactSoftness(const model::ContactSpec& contact, double dt);

// The inverse, for a surface given in ODE's terms (an experiment that varies
// Table I's CFM): the stiffness kp = ERP / (CFM dt) and damping kd = (1 -
// ERP) / CFM per contact point that OdeContactSoftness maps back to erp and
// cfm at dt. cfm > 0 and dt > 0; throws nothing.
struct ContactStiffnessDamping {
  double stiffness = 0;  // N/m
  double damping = 0;    // N*s/m
};
ContactStiffnessDamping ContactFromOdeSoftness(double erp, double cfm, double dt);

}  // namespace tetrabot::sim
