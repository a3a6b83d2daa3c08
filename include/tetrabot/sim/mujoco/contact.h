// The model's engine-neutral contact (model::ContactSpec: stiffness and
// damping per contact point, friction, points per pair) in MuJoCo's terms.
// No MuJoCo header: `robot show` and the README can state the mapping too.
//
// MuJoCo's soft constraint (MuJoCo 2.2, engine_core_constraint.c), for one
// contact's normal row with impedance d (solimp d0 = d1 = d: constant) and a
// negative solref (-k_s, -b_s): the reference acceleration is
// aref = -(b_s/d) v - (k_s/d) r (r the signed distance, v its rate), the
// regulariser R = (1 - d)/d * A~ (A~ = efc_diagApprox, MuJoCo's
// approximation of the row's inverse effective mass: the sum of the two
// bodies' body_invweight0, 1/m for a free body whose centre of mass is its
// origin) and the solved normal force (cone inactive) is
//   f = (aref - a0) / (A + R) = (k_s (-r) + b_s (-v) - d a0) / (d A + (1 - d) A~)
// with A the row's true inverse effective mass and a0 the unconstrained
// acceleration along the normal. With A = A~:
//   f = (k_s / A~) depth + (b_s / A~) depth_rate - d a0 / A~.
// So k_s = kp A~ and b_s = kd A~ give ODE's per-point spring-damper
// f = kp depth + kd depth_rate plus a residual -d a0 / A~: a share d of the
// force that would stop the contact rigidly (and a relative O(d (A/A~ - 1))
// where A differs from A~, e.g. a vertex whose contact also turns the frame).
// At rest the depth is (1 - d) times ODE's. The smaller d, the closer; d -> 1
// (MuJoCo's "hard" end) would make the contact rigid and only its static
// depth soft: not ODE's contact.
//
// Friction (elliptic cone, condim 3) shares d and b_s: its rows have
// aref = -(b_s/d) v_t and R_f = R / impratio. The choice d = dt b_s (= dt kd
// A~) makes b_s/d = 1/dt: a sticking contact's slip velocity is removed in
// one step, as ODE's hard friction rows do; a large impratio (R_f / A~ =
// (1 - d)/(d impratio) <= kFrictionLeak) makes the friction rows nearly hard,
// so an applied tangential acceleration leaks through only by that share.
// d is clamped to [kMinImpedance, kMaxImpedance] (MuJoCo clamps to [1e-4,
// 0.9999] anyway): at the default contact and 1 ms, d is 0.006 (sphere -
// ground), 0.010 (frame - ground) and 0.016 (sphere - frame), so the frame
// rests 1 % less deep than in ODE (a test checks the depth). For comparison,
// MuJoCo's usual d = 0.9 with the same k_s and b_s measured a tenth of ODE's
// depth (0.13 mm instead of 1.27 mm per vertex, as (1 - d) says), the
// settled frame 3.2 mm higher and the demo gait 0.85 m instead of 0.69 m.
#pragma once

#include <algorithm>

#include "tetrabot/model/model.h"

namespace tetrabot::sim::mujoco {

inline constexpr double kMinImpedance = 1e-4;  // MuJoCo's mjMINIMP
// With d clamped at kMaxImpedance (dt b_s > 0.5) the friction rows' dt b_s/d
// exceeds 1 and overshoots, unstable beyond 2 (dt kd A~ > 1; the default kd
// gives dt kd A~ <= 0.32 at the largest dt, 0.02 s).
inline constexpr double kMaxImpedance = 0.5;
inline constexpr double kFrictionLeak = 1e-3;  // R_f / A~ at the smallest impedance

// One contact pair's parameters: solref = (-stiffness, -damping), solimp =
// (impedance, impedance, 0.001, 0.5, 2).
struct SoftContact {
  double stiffness = 0;  // k_s = kp A~, 1/s^2 (N/m per kg of effective mass)
  double damping = 0;    // b_s = kd A~, 1/s
  double impedance = 0;  // d, 1
};

// For a pair of bodies whose inverse effective mass (MuJoCo's A~: the sum of
// the bodies' body_invweight0, 1/kg) is `inverse_mass`, at time step dt (s).
// Throws nothing.
inline SoftContact ContactFor(const model::ContactSpec& c, double inverse_mass, double dt) {
  SoftContact s;
  s.stiffness = c.stiffness * inverse_mass;
  s.damping = c.damping * inverse_mass;
  s.impedance = std::clamp(dt * s.damping, kMinImpedance, kMaxImpedance);
  return s;
}

// The global impratio that keeps every pair's friction leak R_f / A~ =
// (1 - d)/(d impratio) at most kFrictionLeak, for the smallest impedance of
// the pairs in use. Throws nothing.
inline double FrictionImpRatio(double smallest_impedance) {
  return (1.0 - smallest_impedance) / (smallest_impedance * kFrictionLeak);
}

// The three pairs' parameters for `model` at time step dt (s), with A~ =
// 1/m for a free body (MuJoCo's body_invweight0 of a free body whose centre
// of mass is its origin, to rounding; the engine reads body_invweight0 from
// the compiled model) and 0 for the held frame (a mocap body), and the
// impratio of the pairs in use: what `robot show` can print. Throws nothing.
struct Contacts {
  SoftContact frame_ground;  // unused with the frame held
  SoftContact sphere_ground;
  SoftContact sphere_frame;
  double impratio = 1;
};
inline Contacts ContactsFor(const model::Model& model, double dt, bool frame_fixed = false) {
  const model::ContactSpec& c = model.spec.contact;
  const double frame = frame_fixed ? 0.0 : 1.0 / model.frame_mass;
  const double sphere = 1.0 / model.sphere_mass;
  Contacts out;
  out.frame_ground = ContactFor(c, frame, dt);
  out.sphere_ground = ContactFor(c, sphere, dt);
  out.sphere_frame = ContactFor(c, frame + sphere, dt);
  double smallest = std::min(out.sphere_ground.impedance, out.sphere_frame.impedance);
  if (!frame_fixed) smallest = std::min(smallest, out.frame_ground.impedance);
  out.impratio = FrictionImpRatio(smallest);
  return out;
}

}  // namespace tetrabot::sim::mujoco
