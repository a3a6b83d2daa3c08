// The native engine's view of a compiled model and scene: every constant the
// kernel (kernel.h) reads, as plain doubles, computed once per engine. Shared
// by the scalar world, the episode driver and each instruction set's batch
// code; nothing here depends on the lane type, and nothing here has code
// (batch.cc, built for AVX2, includes it).
#pragma once

#include <array>

namespace tetrabot::sim::native {

inline constexpr int kVertices = 4;  // model::kMotors (native_engine.cc checks)
inline constexpr int kEdges = 6;     // model::kEdges
// contact candidates, each with its own friction impulse carried between
// steps (warm start): vertex - ground, tube end - ground (two per tube),
// sphere - ground, sphere - vertex, sphere - tube
inline constexpr int kVertexGround = 0;
inline constexpr int kTubeGround = kVertexGround + kVertices;
inline constexpr int kSphereGround = kTubeGround + 2 * kEdges;
inline constexpr int kSphereVertex = kSphereGround + 1;
inline constexpr int kSphereTube = kSphereVertex + kVertices;
inline constexpr int kCandidates = kSphereTube + kEdges;

// Projected Gauss-Seidel passes over the contacts' friction per step, each
// started from the last step's impulses (warm start: the solve converges
// over the steps while a contact persists). Measured: 1000 random genomes
// rank against ODE at Spearman 0.946, 0.945, 0.948 for 1, 2, 4 passes; a
// slope creeps 6.0, 5.8, 5.4 nm in 2 s and slides within 1e-7 of Coulomb's
// in each; 500 random genomes with 1 and with 2 passes rank against 8
// passes alike (0.988 and 0.990; median |difference| 0.10 and 0.09 mm, 90th
// percentile 4.6 and 5.2 mm: the pass count perturbs a chaotic gait as any
// other detail does, and a second pass brings no result nearer the
// converged solve). So one, at 16 % less time per episode than two.
inline constexpr int kFrictionPasses = 1;

struct Params {
  double dt = 0.001;  // s
  std::array<double, 3> gravity{0, 0, 0};  // m/s^2, world
  bool ground = true;
  bool frame_fixed = false;

  // bodies: masses and (isotropic) inertias, inverted; the frame's are 0
  // when it is held fixed (an infinite mass to the contacts)
  double frame_inv_mass = 0, frame_inv_inertia = 0;
  double sphere_inv_mass = 0, sphere_inv_inertia = 0;

  // geometry, body frames
  std::array<std::array<double, 3>, kVertices> vertex{};  // m, frame
  std::array<std::array<int, 2>, kEdges> edge{};
  double vertex_radius = 0, tube_radius = 0, sphere_radius = 0;  // m
  // tube ends can touch the ground before their vertex spheres only when the
  // tubes are the thicker: otherwise those candidates are never tested
  bool tube_ground = false;
  // the sphere can touch a tube or a vertex only when its centre is at least
  // this far (m) from the frame's centroid: below it, none is tested
  double sphere_frame_reach = 0;

  // mounts on the sphere (body frame) and springs
  std::array<std::array<double, 3>, kVertices> mount_centre{}, mount_u{}, mount_w{};
  std::array<double, kVertices> mount_radius{};
  double spring_k = 0, spring_l0 = 0, spring_c = 0;

  // servos: the law (the ideal servo's or the dc servo's, sim/servo.h), the
  // ideal servo's bounds, the range, and the dc servo's constants (disk side)
  bool dc_servo = false;
  double servo_max_speed = 0, servo_max_acceleration = 0, angle_min = 0, angle_max = 0;
  double dc_voltage = 0;           // V, the supply
  double dc_resistance = 0;        // ohm
  double dc_back_emf = 0;          // V*s/rad
  double dc_per_volt = 0;          // N*m/V, torque constant / resistance
  double dc_inertia = 0;           // kg*m^2
  double dc_slope = 0;             // rad, the compliance slope
  double dc_velocity_gain = 0;     // s

  // contact: the spec's penalty stiffness and damping per point, Coulomb mu
  // and mu2 (the two directions of the friction pyramid)
  double kp = 0, kd = 0, mu = 0, mu2 = 0;
  int max_contacts = 4;  // points per pair (only the capsule - plane pair has two)
};

}  // namespace tetrabot::sim::native

namespace tetrabot::sim::native {

// A body's state as 13 doubles: position (3), quaternion w x y z (4),
// linear velocity (3), angular velocity (3, world).
using BodyArray = std::array<double, 13>;

// The robot at t = 0, identical in every lane of a batch.
struct StartState {
  BodyArray frame{}, sphere{};
  std::array<double, kVertices> angle{}, speed{}, setpoint{};
  std::array<double, kVertices> load{};  // N*m, the dc servo's spring torque of the last step
  std::array<std::array<double, 3>, kCandidates> lambda{};
  // the last step's contacts: frame - ground, sphere - ground, sphere -
  // frame points, deepest (m)
  std::array<double, 4> contacts{};
};

// Health limits, as the episode's checks read them.
struct Health {
  double max_speed = 0, max_angular_speed = 0, max_penetration = 0;
};

// One lane's genome: its genes (control/controller.h's layout) and its
// motor permutation.
struct LaneGenome {
  const double* genes = nullptr;
  std::array<int, kVertices> permutation{0, 1, 2, 3};
};

// What the driver needs besides the parameters.
struct DriveSpec {
  int steps = 0;            // after t = 0
  int sines_per_motor = 1;  // the same in every lane
  Health health;
  int record_stride = 0;  // with a recorder (one lane only): every this many steps
  // the firmware's link (control::ServoLink; all 0: a set point every step)
  double link_rate_hz = 0;    // goals per second, 0: every step
  double link_step_rad = 0;   // one goal position, 0: continuous
  double link_latency_s = 0;  // s
  bool linked() const { return link_rate_hz > 0 || link_step_rad > 0 || link_latency_s > 0; }
};

// One lane's outcome: its status is decided by the episode's own check
// (sim/health.h), called by the driver for a lane its cheap test flags.
struct LaneOutcome {
  int status = 0;        // sim::Status
  char reason[224] = {};  // empty when healthy
  double failed_at = 0;  // s
  int steps = 0;         // steps taken after t = 0
  BodyArray frame{}, sphere{};  // final
  double frame_contact_steps = 0, airborne_steps = 0, sphere_ground_steps = 0,
         sphere_frame_steps = 0;
  double max_hop = 0;  // m, before clamping at 0
};

// One instant of one lane, for recording (the scalar path only).
struct Snapshot {
  double t = 0;
  BodyArray frame{}, sphere{};
  std::array<double, kVertices> angle{}, setpoint{}, length{}, tension{}, torque{}, speed{};
  std::array<double, kVertices> voltage{}, current{};  // the dc servo's motors (ideal: 0)
  int frame_contacts = 0, sphere_contacts = 0;
};
using Recorder = void (*)(void* context, const Snapshot& snapshot);

// The episode's health check of one state (sim/health.h), for the driver:
// true and `out` filled (status, reason, failed_at) when unhealthy at time t.
// Defined in native_engine.cc, compiled for the portable instruction set.
bool CheckLane(const Health& h, const BodyArray& frame, const BodyArray& sphere, double max_depth,
               double t, LaneOutcome& out);

}  // namespace tetrabot::sim::native
