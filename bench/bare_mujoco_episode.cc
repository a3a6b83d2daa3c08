// The default episode written as a bare MuJoCo loop: the reference against
// which the project's episode loop (sim/episode.cc + sim/mujoco/
// mujoco_engine.cc) is timed with MuJoCo. Only numbers are read from the
// compiled Model and the Controller; the scene is written as MJCF, loaded
// from MuJoCo's virtual file system and stepped with the plain MuJoCo C API
// and plain scalar math, without any project code.
//
// The per-step arithmetic reproduces the project's results bit for bit: the
// same MJCF numbers, geoms and contact pairs in the same order, the same
// contact parameters from the compiled body_invweight0, the springs summed
// in Eigen's order (bare_ode_episode.cc says which), each body's force and
// torque about its centre of mass accumulated spring by spring as the
// project's world does, the rotation from the qpos quaternion by
// mju_quat2Mat and the world angular velocity by mju_mulMatVec, as the
// project's world reads them. The benchmark checks the distances are
// identical.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "tetrabot/control/controller.h"
#include "tetrabot/model/model.h"

namespace {

// R is 3x3, row-major. out = R v, summed in Eigen's order.
inline void Rotate(const mjtNum* r, const double* v, double* out) {
  out[0] = (r[0] * v[0] + r[1] * v[1]) + r[2] * v[2];
  out[1] = (r[3] * v[0] + r[4] * v[1]) + r[5] * v[2];
  out[2] = r[6] * v[0] + (r[7] * v[1] + r[8] * v[2]);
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

std::string Num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

void Silent(const char*) {}

// The scene as MJCF: two free bodies, vertex spheres, tube capsules, the
// sphere, the ground plane, explicit contact pairs.
std::string Mjcf(const tetrabot::model::Model& model) {
  const tetrabot::model::RobotSpec& spec = model.spec;
  const std::string s = " ";
  std::string x = "<mujoco model=\"tetrabot\">\n";
  x += "<compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
  x += "<option timestep=\"" + Num(spec.simulation.dt) + "\" gravity=\"" + Num(0) + s + Num(0) + s +
       Num(-spec.simulation.gravity) +
       "\" integrator=\"Euler\" cone=\"elliptic\" solver=\"Newton\" iterations=\"100\""
       " tolerance=\"1e-10\"/>\n";
  x += "<size nconmax=\"64\" njmax=\"256\"/>\n";
  x += "<default><geom contype=\"0\" conaffinity=\"0\" condim=\"3\"/></default>\n";
  x += "<worldbody>\n<geom name=\"ground\" type=\"plane\" size=\"0 0 1\"/>\n";
  auto inertial = [&](double mass, const tetrabot::model::Mat3& i) {
    return "<inertial pos=\"0 0 0\" mass=\"" + Num(mass) + "\" fullinertia=\"" + Num(i(0, 0)) + s +
           Num(i(1, 1)) + s + Num(i(2, 2)) + s + Num(i(0, 1)) + s + Num(i(0, 2)) + s +
           Num(i(1, 2)) + "\"/>\n";
  };
  x += "<body name=\"frame\">\n<joint name=\"frame\" type=\"free\"/>\n";
  x += inertial(model.frame_mass, model.frame_inertia);
  for (int i = 0; i < 4; ++i) {
    const auto& v = model.vertices[i];
    x += "<geom name=\"v" + std::to_string(i) + "\" type=\"sphere\" size=\"" +
         Num(spec.frame.vertex_radius) + "\" pos=\"" + Num(v.x()) + s + Num(v.y()) + s +
         Num(v.z()) + "\"/>\n";
  }
  for (int e = 0; e < 6; ++e) {
    const auto& p = model.vertices[model.edges[e][0]];
    const auto& q = model.vertices[model.edges[e][1]];
    x += "<geom name=\"t" + std::to_string(e) + "\" type=\"capsule\" size=\"" +
         Num(spec.frame.tube_radius) + "\" fromto=\"" + Num(p.x()) + s + Num(p.y()) + s +
         Num(p.z()) + s + Num(q.x()) + s + Num(q.y()) + s + Num(q.z()) + "\"/>\n";
  }
  x += "</body>\n<body name=\"sphere\">\n<joint name=\"sphere\" type=\"free\"/>\n";
  x += inertial(model.sphere_mass, model.sphere_inertia);
  x += "<geom name=\"ball\" type=\"sphere\" size=\"" + Num(spec.sphere.radius) + "\"/>\n";
  x += "</body>\n</worldbody>\n<contact>\n";
  const std::string friction =
      Num(spec.contact.mu) + s + Num(spec.contact.mu2) + s + Num(0) + s + Num(0) + s + Num(0);
  auto pair = [&](const std::string& a, const std::string& b) {
    x += "<pair geom1=\"" + a + "\" geom2=\"" + b + "\" condim=\"3\" friction=\"" + friction +
         "\"/>\n";
  };
  const char* frame_geoms[10] = {"v0", "v1", "v2", "v3", "t0", "t1", "t2", "t3", "t4", "t5"};
  for (const char* f : frame_geoms) pair(f, "ground");
  pair("ball", "ground");
  for (const char* f : frame_geoms) pair(f, "ball");
  x += "</contact>\n</mujoco>\n";
  return x;
}

// The compiled scene with its contact parameters: solref (-kp A, -kd A),
// solimp (d, d, ...) with d = dt kd A clamped to [1e-4, 0.5], A the pair's
// body_invweight0 sum; impratio from the smallest d.
mjModel* Compile(const tetrabot::model::Model& model) {
  mju_user_warning = &Silent;
  const std::string xml = Mjcf(model);
  std::unique_ptr<mjVFS> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  mj_makeEmptyFileVFS(vfs.get(), "tetrabot.xml", static_cast<int>(xml.size()));
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), "tetrabot.xml")], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML("tetrabot.xml", vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (m == nullptr) {
    std::fprintf(stderr, "bare MuJoCo: %s\n", error);
    return nullptr;
  }
  const double dt = model.spec.simulation.dt;
  const double kp = model.spec.contact.stiffness, kd = model.spec.contact.damping;
  double smallest = 1.0;
  for (int p = 0; p < m->npair; ++p) {
    const int b1 = m->geom_bodyid[m->pair_geom1[p]], b2 = m->geom_bodyid[m->pair_geom2[p]];
    const double a = m->body_invweight0[2 * b1] + m->body_invweight0[2 * b2];
    const double damping = kd * a;
    const double d = Clamp(dt * damping, 1e-4, 0.5);
    m->pair_solref[2 * p] = -(kp * a);
    m->pair_solref[2 * p + 1] = -damping;
    mjtNum* imp = m->pair_solimp + 5 * p;
    imp[0] = imp[1] = d;
    imp[2] = 0.001;
    imp[3] = 0.5;
    imp[4] = 2;
    smallest = std::min(smallest, d);
  }
  m->opt.impratio = (1.0 - smallest) / (smallest * 1e-3);
  return m;
}

}  // namespace

// One episode of `model` driven by `controller`: settle = false, the spec's
// dt, 7.5 s, started from the static equilibrium. Returns the horizontal
// distance (m) the frame's centre travelled, or -1 if the state is not finite
// or MuJoCo reset it. Builds the model and data each time, as RunEpisode does.
double BareMujocoEpisodeDistance(const tetrabot::model::Model& model,
                                 const tetrabot::control::Controller& controller) {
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
  const double max_speed = act.max_speed, max_acc = act.max_acceleration, angle_min = act.angle_min,
               angle_max = act.angle_max;
  const int n_terms = controller.sines_per_motor;
  const double* genes[4];
  for (int i = 0; i < 4; ++i) {
    genes[i] = controller.genome.data() + controller.permutation[i] * n_terms * 4;
  }

  mjModel* m = Compile(model);
  if (m == nullptr) return -1.0;
  mjData* d = mj_makeData(m);

  // ---- the static equilibrium: frame on three vertices, sphere sagging, at rest
  mjtNum* fp = d->qpos;  // frame: position, quaternion (w, x, y, z)
  mjtNum* sp = d->qpos + 7;
  const mjtNum* fv = d->qvel;  // frame: linear, angular (body frame)
  const mjtNum* sv = d->qvel + 6;
  const auto& eq = model.equilibrium;
  const double fz = eq.frame_height;
  fp[0] = 0;
  fp[1] = 0;
  fp[2] = fz;
  sp[0] = 0 + eq.sphere_offset.x();
  sp[1] = 0 + eq.sphere_offset.y();
  sp[2] = fz + eq.sphere_offset.z();
  for (mjtNum* q : {fp + 3, sp + 3}) {
    q[0] = 1;
    q[1] = q[2] = q[3] = 0;
  }
  mju_zero(d->qvel, m->nv);
  const double start_x = fp[0], start_y = fp[1];

  double angle[4] = {0, 0, 0, 0}, speed[4] = {0, 0, 0, 0};
  mjtNum fr[9], sr[9], fw[3], sw[3];
  bool reset = false;
  for (int step = 0; step < steps && !reset; ++step) {
    const double t = step * dt;
    for (int i = 0; i < 4; ++i) {
      // set point: sum of A + B sin(C t + D)
      double x = 0.0;
      const double* g = genes[i];
      for (int term = 0; term < n_terms; ++term, g += 4)
        x += g[0] + g[1] * std::sin(g[2] * t + g[3]);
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
    // the bodies' rotations and world angular velocities
    mju_quat2Mat(fr, fp + 3);
    mju_quat2Mat(sr, sp + 3);
    mju_mulMatVec(fw, fr, fv + 3, 3, 3);
    mju_mulMatVec(sw, sr, sv + 3, 3, 3);
    double acc[2][6] = {};  // frame, sphere: force, torque about the centre of mass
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
      double v[3], p[3], dd[3], rel[3];
      for (int j = 0; j < 3; ++j) {
        v[j] = fp[j] + rv[j];
        p[j] = sp[j] + arm[j];
        dd[j] = v[j] - p[j];
        rel[j] = v[j] - fp[j];
      }
      const double len = std::sqrt(Dot(dd, dd));
      const double n[3] = {dd[0] / len, dd[1] / len, dd[2] / len};
      double wf[3], ws[3], dv[3];
      Cross(fw, rel, wf);
      Cross(sw, arm, ws);
      for (int j = 0; j < 3; ++j) {
        dv[j] = (fv[j] + wf[j]) - ((sv[j] + ws[j]) + rate[j] * speed[i]);
      }
      const double stretch = len - l0;
      if (stretch <= 0.0) continue;  // slack: pull only
      const double tension = k_spring * stretch + c_spring * Dot(n, dv);
      if (!(tension > 0.0)) continue;
      const double f[3] = {tension * n[0], tension * n[1], tension * n[2]};
      const double mf[3] = {-f[0], -f[1], -f[2]};
      // sphere at the mount point, then the frame at the vertex
      const double rs[3] = {p[0] - sp[0], p[1] - sp[1], p[2] - sp[2]};
      const double rf[3] = {v[0] - fp[0], v[1] - fp[1], v[2] - fp[2]};
      for (int b = 1; b >= 0; --b) {
        const double* r = b == 1 ? rs : rf;
        const double* ff = b == 1 ? f : mf;
        double* a = acc[b];
        a[0] += ff[0];
        a[1] += ff[1];
        a[2] += ff[2];
        a[3] += r[1] * ff[2] - r[2] * ff[1];
        a[4] += r[2] * ff[0] - r[0] * ff[2];
        a[5] += r[0] * ff[1] - r[1] * ff[0];
      }
    }
    mju_copy(d->xfrc_applied + 6, acc[0], 6);   // body 1: the frame
    mju_copy(d->xfrc_applied + 12, acc[1], 6);  // body 2: the sphere
    mj_step(m, d);
    mju_zero(d->xfrc_applied, 6 * m->nbody);
    reset = d->warning[mjWARN_BADQPOS].number + d->warning[mjWARN_BADQVEL].number +
                d->warning[mjWARN_BADQACC].number >
            0;
  }

  const double dx = fp[0] - start_x, dy = fp[1] - start_y;
  const bool finite = !reset && std::isfinite(fp[0] + fp[1] + fp[2] + sp[0] + sp[1] + sp[2]);
  mj_deleteData(d);
  mj_deleteModel(m);
  return finite ? std::hypot(dx, dy) : -1.0;
}
