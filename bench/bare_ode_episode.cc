// The default episode written as a bare ODE loop: the reference against which
// the project's episode loop (sim/episode.cc + sim/ode/ode_backend.cc) is
// timed. Only numbers are read from the compiled Model and the Controller;
// the scene is built and stepped with the plain ODE C API and plain scalar
// math, without any project code.
//
// The per-step arithmetic reproduces the project's results bit for bit. The
// project does its vector math with Eigen, whose fixed-size 3x3 * 3 product,
// norm and dot product (SSE2, the default x86-64 target) add the first two
// terms of rows 0 and 1 in a packet and the last term afterwards,
// (a0 + a1) + a2, but reduce row 2 of a product as a0 + (a1 + a2). The
// scalar code below keeps that order (floating-point addition is not
// associative), so both loops apply the same forces to the last bit and the
// benchmark can check that the distances are identical. (Summing row 2 the
// other way moves the 7.5 s distance by about 3e-14 m.)
#include <ode/ode.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "tetrabot/control/controller.h"
#include "tetrabot/model/model.h"

namespace {

constexpr unsigned long kGroundBit = 1u << 0;
constexpr unsigned long kFrameBit = 1u << 1;
constexpr unsigned long kSphereBit = 1u << 2;
constexpr int kMaxContacts = 16;

// ODE's rotation matrices are 3x4, row-major: R(i, j) = r[4 i + j].
// out = R v, summed in Eigen's order (see above).
inline void Rotate(const dReal* r, const double* v, double* out) {
  out[0] = (r[0] * v[0] + r[1] * v[1]) + r[2] * v[2];
  out[1] = (r[4] * v[0] + r[5] * v[1]) + r[6] * v[2];
  out[2] = r[8] * v[0] + (r[9] * v[1] + r[10] * v[2]);
}

inline void Cross(const double* a, const double* b, double* out) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

inline double Dot(const double* a, const double* b) {
  return (a[0] * b[0] + a[1] * b[1]) + a[2] * b[2];
}

inline double Clamp(double v, double lo, double hi) { return v < lo ? lo : (hi < v ? hi : v); }

struct Mount {
  double centre[3], u[3], w[3];
  double radius;
};

struct Collide {
  dWorldID world;
  dJointGroupID group;
  dSurfaceParameters surface;
  int max_contacts;
};

void NearCallback(void* data, dGeomID a, dGeomID b) {
  auto* c = static_cast<Collide*>(data);
  dContact contact[kMaxContacts];
  const int n = dCollide(a, b, c->max_contacts, &contact[0].geom, sizeof(dContact));
  for (int i = 0; i < n; ++i) {
    contact[i].surface = c->surface;
    dJointID j = dJointCreateContact(c->world, c->group, &contact[i]);
    dJointAttach(j, dGeomGetBody(a), dGeomGetBody(b));
  }
}

void Attach(dGeomID g, dBodyID body, const double* offset, const dReal* rotation,
            unsigned long category, unsigned long collide) {
  dGeomSetBody(g, body);
  dGeomSetOffsetPosition(g, offset[0], offset[1], offset[2]);
  if (rotation != nullptr) dGeomSetOffsetRotation(g, rotation);
  dGeomSetCategoryBits(g, category);
  dGeomSetCollideBits(g, collide);
}

void InitOdeOnce() {
  // the benchmarks run on one thread: initialise the library and its data for it once
  static const bool done = [] {
    dInitODE2(0);
    dAllocateODEDataForThread(dAllocateMaskAll);
    return true;
  }();
  (void)done;
}

}  // namespace

// One episode of `model` driven by `controller`: settle = false, the spec's
// dt, 7.5 s, started from the static equilibrium. Returns the horizontal
// distance (m) the frame's centre travelled, or -1 if the state is not finite.
double BareOdeEpisodeDistance(const tetrabot::model::Model& model,
                              const tetrabot::control::Controller& controller) {
  InitOdeOnce();
  const tetrabot::model::RobotSpec& spec = model.spec;
  const double dt = spec.simulation.dt;
  const int steps = static_cast<int>(std::llround(7.5 / dt));

  // ---- numbers of the robot, as plain arrays
  double vertex[4][3];
  Mount mount[4];
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 3; ++j) {
      vertex[i][j] = model.vertices[i][j];
      mount[i].centre[j] = model.mounts[i].centre[j];
      mount[i].u[j] = model.mounts[i].u[j];
      mount[i].w[j] = model.mounts[i].w[j];
    }
    mount[i].radius = model.mounts[i].radius;
  }
  const double k_spring = model.spring_stiffness, l0 = model.spring_rest_length,
               c_spring = model.spring_damping;
  const tetrabot::model::ActuatorSpec& act = spec.actuator;
  const double max_speed = act.max_speed, max_acc = act.max_acceleration,
               angle_min = act.angle_min, angle_max = act.angle_max;
  const int n_terms = controller.sines_per_motor;
  const double* genes[4];
  for (int i = 0; i < 4; ++i) {
    genes[i] = controller.genome.data() + controller.permutation[i] * n_terms * 4;
  }

  // ---- world, space, contact group
  dWorldID world = dWorldCreate();
  dThreadingImplementationID threading = dThreadingAllocateSelfThreadedImplementation();
  dWorldSetStepThreadingImplementation(world, dThreadingImplementationGetFunctions(threading),
                                       threading);
  dWorldSetGravity(world, 0, 0, -spec.simulation.gravity);
  dWorldSetAutoDisableFlag(world, 0);
  dSpaceID space = dSimpleSpaceCreate(nullptr);
  dSpaceSetCleanup(space, 1);
  dJointGroupID group = dJointGroupCreate(0);

  Collide collide{};
  collide.world = world;
  collide.group = group;
  collide.surface.mode = dContactApprox1 | dContactSoftCFM | dContactSoftERP;
  collide.surface.mu = spec.contact.mu;
  collide.surface.mu2 = spec.contact.mu2;
  if (spec.contact.mu2 != spec.contact.mu) collide.surface.mode |= dContactMu2;
  const double denom = dt * spec.contact.stiffness + spec.contact.damping;
  collide.surface.soft_erp = dt * spec.contact.stiffness / denom;
  collide.surface.soft_cfm = 1.0 / denom;
  collide.max_contacts = std::min(spec.contact.max_contacts, kMaxContacts);

  // ---- frame: one body, 4 vertex spheres + 6 tubes
  dBodyID frame = dBodyCreate(world);
  dMass m;
  dMassSetZero(&m);
  const auto& fi = model.frame_inertia;
  dMassSetParameters(&m, model.frame_mass, 0, 0, 0, fi(0, 0), fi(1, 1), fi(2, 2), fi(0, 1),
                     fi(0, 2), fi(1, 2));
  dBodySetMass(frame, &m);
  for (int i = 0; i < 4; ++i) {
    Attach(dCreateSphere(space, spec.frame.vertex_radius), frame, vertex[i], nullptr, kFrameBit,
           kGroundBit | kSphereBit);
  }
  for (const auto& e : model.edges) {
    const double* p = vertex[e[0]];
    const double* q = vertex[e[1]];
    const double mid[3] = {0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1]), 0.5 * (p[2] + q[2])};
    const double d[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
    const double len = std::sqrt((d[0] * d[0] + d[1] * d[1]) + d[2] * d[2]);
    dMatrix3 r;
    dRFromZAxis(r, d[0] / len, d[1] / len, d[2] / len);  // a cylinder's axis is its z
    Attach(dCreateCylinder(space, spec.frame.tube_radius, len), frame, mid, r, kFrameBit,
           kGroundBit | kSphereBit);
  }

  // ---- central sphere, ground
  dBodyID sphere = dBodyCreate(world);
  dMassSetZero(&m);
  const auto& si = model.sphere_inertia;
  dMassSetParameters(&m, model.sphere_mass, 0, 0, 0, si(0, 0), si(1, 1), si(2, 2), si(0, 1),
                     si(0, 2), si(1, 2));
  dBodySetMass(sphere, &m);
  const double zero[3] = {0, 0, 0};
  Attach(dCreateSphere(space, spec.sphere.radius), sphere, zero, nullptr, kSphereBit,
         kGroundBit | kFrameBit);
  dGeomID ground = dCreatePlane(space, 0, 0, 1, 0);
  dGeomSetCategoryBits(ground, kGroundBit);
  dGeomSetCollideBits(ground, kFrameBit | kSphereBit);

  // ---- the static equilibrium: frame on three vertices, sphere sagging, at rest
  const auto& eq = model.equilibrium;
  const dQuaternion identity = {1, 0, 0, 0};
  const double fz = eq.frame_height;
  dBodySetPosition(frame, 0, 0, fz);
  dBodySetQuaternion(frame, identity);
  dBodySetLinearVel(frame, 0, 0, 0);
  dBodySetAngularVel(frame, 0, 0, 0);
  dBodySetPosition(sphere, 0 + eq.sphere_offset.x(), 0 + eq.sphere_offset.y(),
                   fz + eq.sphere_offset.z());
  dBodySetQuaternion(sphere, identity);
  dBodySetLinearVel(sphere, 0, 0, 0);
  dBodySetAngularVel(sphere, 0, 0, 0);

  double angle[4] = {0, 0, 0, 0}, speed[4] = {0, 0, 0, 0};
  const dReal* fp = dBodyGetPosition(frame);  // pointers into the bodies: stable
  const dReal* fr = dBodyGetRotation(frame);
  const dReal* fv = dBodyGetLinearVel(frame);
  const dReal* fw = dBodyGetAngularVel(frame);
  const dReal* sp = dBodyGetPosition(sphere);
  const dReal* sr = dBodyGetRotation(sphere);
  const dReal* sv = dBodyGetLinearVel(sphere);
  const dReal* sw = dBodyGetAngularVel(sphere);
  const double start_x = fp[0], start_y = fp[1];

  for (int step = 0; step < steps; ++step) {
    const double t = step * dt;
    for (int i = 0; i < 4; ++i) {
      // set point: sum of A + B sin(C t + D)
      double x = 0.0;
      const double* g = genes[i];
      for (int term = 0; term < n_terms; ++term, g += 4) x += g[0] + g[1] * std::sin(g[2] * t + g[3]);
      // servo: bounded speed and acceleration toward the set point, in range
      const double target = Clamp(x, angle_min, angle_max);
      const double error = target - angle[i];
      const double magnitude = std::min(
          std::min(max_speed, std::sqrt(2.0 * max_acc * std::abs(error))), std::abs(error) / dt);
      const double wanted = std::copysign(magnitude, error);
      const double dv_max = max_acc * dt;
      speed[i] += Clamp(wanted - speed[i], -dv_max, dv_max);
      angle[i] += speed[i] * dt;
      if (angle[i] < angle_min || angle[i] > angle_max) {
        angle[i] = Clamp(angle[i], angle_min, angle_max);
        speed[i] = 0.0;
      }
    }
    for (int i = 0; i < 4; ++i) {
      // spring i: vertex of the frame to the mount point on the sphere's disk
      const Mount& mt = mount[i];
      const double ca = std::cos(angle[i]), sa = std::sin(angle[i]);
      double local[3], rate_local[3], rv[3], arm[3], rate[3];
      for (int j = 0; j < 3; ++j) {
        local[j] = mt.centre[j] + mt.radius * (ca * mt.u[j] + sa * mt.w[j]);
        rate_local[j] = mt.radius * (-sa * mt.u[j] + ca * mt.w[j]);
      }
      Rotate(fr, vertex[i], rv);
      Rotate(sr, local, arm);
      Rotate(sr, rate_local, rate);
      double v[3], p[3], d[3], rel[3];
      for (int j = 0; j < 3; ++j) {
        v[j] = fp[j] + rv[j];
        p[j] = sp[j] + arm[j];
        d[j] = v[j] - p[j];
        rel[j] = v[j] - fp[j];
      }
      const double len = std::sqrt(Dot(d, d));
      const double n[3] = {d[0] / len, d[1] / len, d[2] / len};
      double wf[3], ws[3], dv[3];
      Cross(fw, rel, wf);
      Cross(sw, arm, ws);
      for (int j = 0; j < 3; ++j) {
        dv[j] = (fv[j] + wf[j]) - ((sv[j] + ws[j]) + rate[j] * speed[i]);
      }
      const double stretch = len - l0;
      if (stretch <= 0.0) continue;  // slack: pull only
      double tension = k_spring * stretch + c_spring * Dot(n, dv);
      if (!(tension > 0.0)) continue;
      const double f[3] = {tension * n[0], tension * n[1], tension * n[2]};
      dBodyAddForceAtPos(sphere, f[0], f[1], f[2], p[0], p[1], p[2]);
      dBodyAddForceAtPos(frame, -f[0], -f[1], -f[2], v[0], v[1], v[2]);
    }
    dSpaceCollide(space, &collide, &NearCallback);
    dWorldStep(world, dt);
    dJointGroupEmpty(group);
  }

  const double dx = fp[0] - start_x, dy = fp[1] - start_y;
  const bool finite = std::isfinite(fp[0] + fp[1] + fp[2] + sp[0] + sp[1] + sp[2]);
  dJointGroupDestroy(group);
  dSpaceDestroy(space);
  dWorldDestroy(world);
  dThreadingFreeImplementation(threading);
  return finite ? std::hypot(dx, dy) : -1.0;
}
