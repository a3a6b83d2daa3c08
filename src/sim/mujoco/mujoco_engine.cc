// The MuJoCo engine: the only code that includes <mujoco/mujoco.h>.
//
// The Engine is the compiled mjModel (built once per model and scene, shared
// read-only by every thread); a World is one mjData.
//
// ---- the model in MuJoCo's terms
//  - Two bodies with exactly the model's masses and full inertia tensors
//    (<inertial fullinertia>, centre of mass at the body origin, as ODE's
//    body positions are centres of mass). MuJoCo stores the tensor in its
//    principal axes (body_inertia, body_iquat): the same tensor to rounding.
//  - Geoms as ODE's: a sphere of spec.frame.vertex_radius at every vertex,
//    a tube of spec.frame.tube_radius along every edge, the central sphere,
//    the ground plane z = 0 when the scene has one. The tubes are capsules
//    where ODE has cylinders: MuJoCo's cylinder collisions are its weakest
//    (general convex, few points). A capsule from vertex centre to vertex
//    centre has the cylinder's surface except its two end caps, and those lie
//    inside the vertex spheres (tube radius < vertex radius): the union of the
//    frame's geoms, what anything can touch, is the same; only the contact
//    points generated differ (a capsule gives at most 2 against the plane, 1
//    against the sphere, with smooth normals).
//  - Collision rules by explicit contact pairs (every geom contype =
//    conaffinity = 0, so MuJoCo makes no other contact): each frame geom with
//    the ground and with the sphere, the sphere with the ground; the frame
//    never with itself. Pairs rather than contype/conaffinity bits because
//    each pair gets its own solref (it depends on the pair's effective mass,
//    below) and its own two friction coefficients (mu, mu2).
//  - Contact (include/tetrabot/sim/mujoco/contact.h derives it): condim 3,
//    elliptic cone, friction (mu, mu2, 0, 0, 0) per pair; with mu2 != mu the
//    elliptic cone is anisotropic, mu along the contact frame's first
//    tangent and mu2 along the second (ODE's pyramid uses its own first
//    direction: both arbitrary, as the spec does not say which is which);
//    solref = (-kp A~, -kd A~) and solimp = (d, d, 0.001, 0.5, 2) with
//    d = dt kd A~, A~ the pair's body_invweight0 sum read from the compiled
//    model; impratio from the smallest d, so friction is nearly hard and
//    removes a sticking contact's slip in one step.
//  - max_contacts: MuJoCo's collision functions make their own number of
//    points per pair (sphere-plane and sphere-sphere 1, capsule-plane at most
//    2, capsule-sphere 1), never more than 2 here, so a spec max_contacts >= 2
//    (the default is 4) changes nothing and max_contacts = 1 is not honoured
//    (ODE's cylinder-plane can make up to max_contacts points).
//  - Integrator Euler: semi-implicit Euler (velocity first, position with the
//    new velocity), ODE's integrator; it evaluates the springs' forces, which
//    the episode computes once per step, at the state they were computed
//    for (RK4 would hold them for four stages at other states), one
//    evaluation per step. Solver Newton (exact to the tolerance in a few
//    iterations at this size), cone elliptic: the mapping above is derived
//    for the elliptic cone's rows. MuJoCo's pyramidal default regularises
//    its rows otherwise (each edge's diagApprox (1 + mu^2) A~, one R shared
//    by the edges): with the same parameters the settled sphere hung 26.7 mm
//    below the frame's centre instead of ODE's and the statics' 21.4 mm and
//    the demo gait went 0.24 m instead of 0.69 m (measured at 1 ms).
//  - scene.frame_fixed: the frame is a mocap body (no joint), at the pose
//    SetState last gave it: exactly still, with no constraint to drift or
//    solve, as ODE's fixed joint holds it (up to that joint's error). Forces
//    on it are dropped, as the fixed joint absorbs them. Its pairs with the
//    ground are left out (a contact between two bodies without dofs carries
//    no force: MuJoCo would make rows with an empty Jacobian), so a held
//    frame counts no frame-ground contacts where ODE counts some.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "../engines.h"
#include "tetrabot/sim/mujoco/contact.h"

namespace tetrabot::sim {
namespace {

// ---- MuJoCo's messages
// mju_warning's messages are not printed: each mjData counts its warnings
// (d->warning[i].number), which the world sums. mju_error must not print or
// exit the process: it throws (through MuJoCo's C frames: Debian builds them
// with unwind tables). The handlers are process-wide, installed once.
extern "C" void SilentWarning(const char*) {}
extern "C" void ThrowingError(const char* msg) {
  throw std::runtime_error(std::string("MuJoCo error: ") + msg);
}
void InstallHandlersOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_warning = &SilentWarning;
    mju_user_error = &ThrowingError;
  });
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
struct VfsDeleter {
  void operator()(mjVFS* v) const {
    mj_deleteVFS(v);
    delete v;
  }
};

constexpr int kFrameBody = 1, kSphereBody = 2;  // body ids: 0 is the world

// "%.17g": a double written so that the parser reads back the same bits
std::string Num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}
std::string Nums(std::initializer_list<double> xs) {
  std::string s;
  for (double x : xs) {
    if (!s.empty()) s += ' ';
    s += Num(x);
  }
  return s;
}

// The spec compiled to MJCF text (solref and solimp placeholders: they need
// the compiled body_invweight0, and are set in the mjModel afterwards).
std::string Mjcf(const model::Model& model, const Scene& scene) {
  const model::RobotSpec& spec = model.spec;
  const double g = scene.gravity ? spec.simulation.gravity : 0.0;
  std::string x;
  x += "<mujoco model=\"tetrabot\">\n";
  x += "<compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
  x += "<option timestep=\"" + Num(scene.dt) + "\" gravity=\"" + Nums({0, 0, -g}) +
       "\" integrator=\"Euler\" cone=\"elliptic\" solver=\"Newton\" iterations=\"100\""
       " tolerance=\"1e-10\"/>\n";
  x += "<size nconmax=\"64\" njmax=\"256\"/>\n";
  x += "<default><geom contype=\"0\" conaffinity=\"0\" condim=\"3\"/></default>\n";
  x += "<worldbody>\n";
  if (scene.ground) x += "<geom name=\"ground\" type=\"plane\" size=\"0 0 1\"/>\n";
  const model::Mat3& fi = model.frame_inertia;
  x += std::string("<body name=\"frame\"") + (scene.frame_fixed ? " mocap=\"true\"" : "") + ">\n";
  if (!scene.frame_fixed) x += "<joint name=\"frame\" type=\"free\"/>\n";
  x += "<inertial pos=\"0 0 0\" mass=\"" + Num(model.frame_mass) + "\" fullinertia=\"" +
       Nums({fi(0, 0), fi(1, 1), fi(2, 2), fi(0, 1), fi(0, 2), fi(1, 2)}) + "\"/>\n";
  for (int i = 0; i < model::kMotors; ++i) {
    const model::Vec3& v = model.vertices[i];
    x += "<geom name=\"v" + std::to_string(i) + "\" type=\"sphere\" size=\"" +
         Num(spec.frame.vertex_radius) + "\" pos=\"" + Nums({v.x(), v.y(), v.z()}) + "\"/>\n";
  }
  for (int e = 0; e < model::kEdges; ++e) {
    const model::Vec3& p = model.vertices[model.edges[e][0]];
    const model::Vec3& q = model.vertices[model.edges[e][1]];
    x += "<geom name=\"t" + std::to_string(e) + "\" type=\"capsule\" size=\"" +
         Num(spec.frame.tube_radius) + "\" fromto=\"" +
         Nums({p.x(), p.y(), p.z(), q.x(), q.y(), q.z()}) + "\"/>\n";
  }
  x += "</body>\n";
  const model::Mat3& si = model.sphere_inertia;
  x += "<body name=\"sphere\">\n<joint name=\"sphere\" type=\"free\"/>\n";
  x += "<inertial pos=\"0 0 0\" mass=\"" + Num(model.sphere_mass) + "\" fullinertia=\"" +
       Nums({si(0, 0), si(1, 1), si(2, 2), si(0, 1), si(0, 2), si(1, 2)}) + "\"/>\n";
  x += "<geom name=\"ball\" type=\"sphere\" size=\"" + Num(spec.sphere.radius) + "\"/>\n";
  x += "</body>\n</worldbody>\n<contact>\n";
  const std::string friction = Nums({spec.contact.mu, spec.contact.mu2, 0, 0, 0});
  auto pair = [&](const std::string& a, const std::string& b) {
    x += "<pair geom1=\"" + a + "\" geom2=\"" + b + "\" condim=\"3\" friction=\"" + friction +
         "\"/>\n";
  };
  std::vector<std::string> frame_geoms;
  for (int i = 0; i < model::kMotors; ++i) frame_geoms.push_back("v" + std::to_string(i));
  for (int e = 0; e < model::kEdges; ++e) frame_geoms.push_back("t" + std::to_string(e));
  if (scene.ground && !scene.frame_fixed) {
    for (const std::string& f : frame_geoms) pair(f, "ground");
  }
  if (scene.ground) pair("ball", "ground");
  for (const std::string& f : frame_geoms) pair(f, "ball");
  x += "</contact>\n</mujoco>\n";
  return x;
}

class MujocoEngine final : public Engine {
 public:
  MujocoEngine(const model::Model& model, const Scene& scene) : scene_(scene) {
    InstallHandlersOnce();
    const std::string xml = Mjcf(model, scene);
    // loaded from MuJoCo's virtual file system: no file on disk
    std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
    mj_defaultVFS(vfs.get());
    const char* name = "tetrabot.xml";
    if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) {
      throw std::runtime_error("MuJoCo: cannot make the model's file in the VFS");
    }
    const int idx = mj_findFileVFS(vfs.get(), name);
    std::memcpy(vfs->filedata[idx], xml.data(), xml.size());
    char error[1000] = "";
    m_.reset(mj_loadXML(name, vfs.get(), error, sizeof error));
    if (!m_) throw std::runtime_error(std::string("MuJoCo cannot load the model: ") + error);

    // contact parameters per pair, from the pair's inverse effective mass
    // A~ = body_invweight0 of both bodies (MuJoCo's efc_diagApprox for the
    // normal row); see contact.h
    mjModel* m = m_.get();
    double smallest = 1.0;
    for (int p = 0; p < m->npair; ++p) {
      const int b1 = m->geom_bodyid[m->pair_geom1[p]], b2 = m->geom_bodyid[m->pair_geom2[p]];
      const double inverse_mass = m->body_invweight0[2 * b1] + m->body_invweight0[2 * b2];
      const mujoco::SoftContact c = mujoco::ContactFor(model.spec.contact, inverse_mass, scene.dt);
      m->pair_solref[mjNREF * p + 0] = -c.stiffness;
      m->pair_solref[mjNREF * p + 1] = -c.damping;
      mjtNum* imp = m->pair_solimp + mjNIMP * p;
      imp[0] = imp[1] = c.impedance;
      imp[2] = 0.001;
      imp[3] = 0.5;
      imp[4] = 2;
      smallest = std::min(smallest, c.impedance);
    }
    m->opt.impratio = mujoco::FrictionImpRatio(smallest);

    ground_geom_ = mj_name2id(m, mjOBJ_GEOM, "ground");  // -1 without ground
    sphere_geom_ = mj_name2id(m, mjOBJ_GEOM, "ball");
    for (int b : {kFrameBody, kSphereBody}) {
      const int j = m->body_jntadr[b];
      qpos_[b - 1] = j < 0 ? -1 : m->jnt_qposadr[j];
      dof_[b - 1] = j < 0 ? -1 : m->jnt_dofadr[j];
    }
  }

  EngineKind kind() const override { return EngineKind::kMujoco; }
  const Scene& scene() const override { return scene_; }
  std::unique_ptr<World> MakeWorld() const override;

  const mjModel* m() const { return m_.get(); }
  int ground_geom() const { return ground_geom_; }
  int sphere_geom() const { return sphere_geom_; }
  // qpos and qvel addresses of body b's free joint; -1 for the held frame
  int qpos(Body b) const { return qpos_[static_cast<int>(b)]; }
  int dof(Body b) const { return dof_[static_cast<int>(b)]; }

 private:
  Scene scene_;
  std::unique_ptr<mjModel, ModelDeleter> m_;
  int ground_geom_ = -1;
  int sphere_geom_ = -1;
  std::array<int, 2> qpos_{};
  std::array<int, 2> dof_{};
};

// ---- one episode's mjData
// Forces: AddForceAtPoint accumulates each body's force and its torque about
// the centre of mass, (p - com) x f; Step writes them into xfrc_applied
// (which acts at the centre of mass and would persist between steps) right
// before mj_step and clears them after. Velocities: a free joint's angular
// qvel is in the body frame; BodyState and Kinematics say world, so the
// world converts both ways with the rotation of the qpos quaternion
// (w, x, y, z). After mj_step, xpos and xmat are those of the state before
// the step: the world reads qpos, never them.
class MujocoWorld final : public World {
 public:
  explicit MujocoWorld(const MujocoEngine& engine) : engine_(engine), m_(engine.m()) {
    d_.reset(mj_makeData(m_));
    if (!d_) throw std::runtime_error("MuJoCo: cannot allocate mjData");
  }

  void SetState(Body b, const BodyState& s) override {
    mjData* d = d_.get();
    const Eigen::Quaterniond& o = s.orientation;
    const mjtNum quat[4] = {o.w(), o.x(), o.y(), o.z()};
    const int q = engine_.qpos(b);
    if (q < 0) {  // the held frame: a mocap body
      mju_copy3(d->mocap_pos, s.position.data());
      mju_copy4(d->mocap_quat, quat);
      return;
    }
    mju_copy3(d->qpos + q, s.position.data());
    mju_copy4(d->qpos + q + 3, quat);
    mjtNum r[9];
    mju_quat2Mat(r, d->qpos + q + 3);
    const int v = engine_.dof(b);
    mju_copy3(d->qvel + v, s.linear_velocity.data());
    mju_mulMatTVec(d->qvel + v + 3, r, s.angular_velocity.data(), 3, 3);  // world to body
  }

  BodyState GetState(Body b) const override {
    Kinematics k;
    GetKinematics(b, k);
    BodyState s;
    s.position = k.position;
    const mjtNum* quat = Quat(b);
    s.orientation = Eigen::Quaterniond(quat[0], quat[1], quat[2], quat[3]);
    s.linear_velocity = k.linear_velocity;
    s.angular_velocity = k.angular_velocity;
    return s;
  }

  void GetKinematics(Body b, Kinematics& k) const override {
    const mjData* d = d_.get();
    const int q = engine_.qpos(b);
    mjtNum r[9];
    mju_quat2Mat(r, Quat(b));
    k.rotation << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8];
    if (q < 0) {
      k.position = Vec3(d->mocap_pos[0], d->mocap_pos[1], d->mocap_pos[2]);
      k.linear_velocity.setZero();
      k.angular_velocity.setZero();
      return;
    }
    const mjtNum* p = d->qpos + q;
    const mjtNum* v = d->qvel + engine_.dof(b);
    k.position = Vec3(p[0], p[1], p[2]);
    k.linear_velocity = Vec3(v[0], v[1], v[2]);
    mjtNum w[3];
    mju_mulMatVec(w, r, v + 3, 3, 3);  // body to world
    k.angular_velocity = Vec3(w[0], w[1], w[2]);
  }

  void AddForceAtPoint(Body b, const Vec3& f, const Vec3& p) override {
    const int q = engine_.qpos(b);
    if (q < 0) return;  // the held frame: its mocap body takes any force
    const mjtNum* com = d_->qpos + q;
    const double r[3] = {p.x() - com[0], p.y() - com[1], p.z() - com[2]};
    double* acc = force_[static_cast<int>(b)].data();  // force, then torque
    acc[0] += f.x();
    acc[1] += f.y();
    acc[2] += f.z();
    acc[3] += r[1] * f.z() - r[2] * f.y();
    acc[4] += r[2] * f.x() - r[0] * f.z();
    acc[5] += r[0] * f.y() - r[1] * f.x();
  }

  // Contacts are those mj_step made: collided at the state before the step,
  // as ODE's are (collide, then step).
  ContactStats Step() override {
    mjData* d = d_.get();
    mju_copy(d->xfrc_applied + 6 * kFrameBody, force_[0].data(), 6);
    mju_copy(d->xfrc_applied + 6 * kSphereBody, force_[1].data(), 6);
    // MuJoCo's own counters: zeroed before each step, as mj_resetData (after
    // a bad number) zeroes them too; the world keeps the total
    for (mjWarningStat& w : d->warning) w.number = 0;
    try {
      mj_step(m_, d);
    } catch (const std::runtime_error&) {
      // mju_error inside the step (ThrowingError): the state is lost, which
      // the episode reads as non-finite (below), never as an exception
      blown_up_ = true;
      ++warnings_;
    }
    mju_zero(d->xfrc_applied, 6 * m_->nbody);
    force_ = {};
    long raised = 0;
    for (const mjWarningStat& w : d->warning) raised += w.number;
    warnings_ += raised;
    // A bad number in qpos, qvel or qacc makes MuJoCo reset the data to the
    // model's initial state and go on: the world would look healthy at the
    // origin. It is not: its state is made non-finite for the episode's
    // health check (status non-finite) and stays so.
    if (d->warning[mjWARN_BADQPOS].number + d->warning[mjWARN_BADQVEL].number +
            d->warning[mjWARN_BADQACC].number >
        0) {
      blown_up_ = true;
    }
    if (blown_up_) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      std::fill(d->qpos, d->qpos + m_->nq, nan);
      std::fill(d->qvel, d->qvel + m_->nv, nan);
    }

    ContactStats s;
    const int ground = engine_.ground_geom(), sphere = engine_.sphere_geom();
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      const bool on_ground = c.geom1 == ground || c.geom2 == ground;
      const bool on_sphere = c.geom1 == sphere || c.geom2 == sphere;
      if (on_ground && on_sphere) {
        ++s.sphere_ground;
      } else if (on_ground) {
        ++s.frame_ground;
      } else {
        ++s.sphere_frame;
      }
      s.max_depth = std::max(s.max_depth, -c.dist);  // dist < 0: penetrating
    }
    return s;
  }

  long solver_warnings() const override { return warnings_; }

  // mj_copyData copies all of mjData (state, warm start, contacts,
  // counters): stepping the copy gives what stepping this would.
  std::unique_ptr<World> Clone() const override {
    auto copy = std::make_unique<MujocoWorld>(engine_);
    mj_copyData(copy->d_.get(), m_, d_.get());
    copy->force_ = force_;
    copy->warnings_ = warnings_;
    copy->blown_up_ = blown_up_;
    return copy;
  }

 private:
  const mjtNum* Quat(Body b) const {
    const int q = engine_.qpos(b);
    return q < 0 ? d_->mocap_quat : d_->qpos + q + 3;
  }

  const MujocoEngine& engine_;
  const mjModel* m_;
  std::unique_ptr<mjData, DataDeleter> d_;
  std::array<std::array<double, 6>, 2> force_{};  // per body: force (N), torque (N*m), world
  long warnings_ = 0;
  bool blown_up_ = false;
};

std::unique_ptr<World> MujocoEngine::MakeWorld() const {
  return std::make_unique<MujocoWorld>(*this);
}

}  // namespace

std::unique_ptr<const Engine> MakeMujocoEngine(const model::Model& model, const Scene& scene) {
  return std::make_unique<MujocoEngine>(model, scene);
}

}  // namespace tetrabot::sim
