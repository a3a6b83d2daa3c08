// The ODE engine: the only code that includes <ode/ode.h>.
#include <ode/ode.h>

#include <algorithm>
#include <array>
#include <vector>
#include <cstdarg>
#include <cstring>
#include <mutex>

#include "../engines.h"
#include "tetrabot/sim/ode/contact.h"

namespace tetrabot::sim {
namespace {

// ---- per-process and per-thread initialisation, as ODE's documentation requires
// ODE's messages (e.g. "LCP internal error", from which it recovers) are
// counted per thread instead of printed: a backend reports how many its world
// caused, and the episode carries the count as data.
thread_local long t_ode_messages = 0;
extern "C" void CountOdeMessage(int, const char*, va_list) { ++t_ode_messages; }

void EnsureOdeInitialisedForThisThread() {
  static std::once_flag process_once;
  std::call_once(process_once, [] {
    dInitODE2(0);
    dSetMessageHandler(&CountOdeMessage);
  });
  struct ThreadData {
    ThreadData() { dAllocateODEDataForThread(dAllocateMaskAll); }
    ~ThreadData() { dCleanupODEAllDataForThread(); }
  };
  thread_local ThreadData data;
}

// collision categories: which geoms may touch which
constexpr unsigned long kGround = 1u << 0;
constexpr unsigned long kFrame = 1u << 1;
constexpr unsigned long kSphere = 1u << 2;

constexpr int kMaxContactsPerPair = 16;

// ---- the model's contact in ODE's terms
// The spec (model::ContactSpec) describes contact physically; ODE's contact
// joint takes it as:
//  - friction mu, mu2 -> dContact.surface.mu, mu2 with dContactApprox1, the
//    friction pyramid of Table I (the friction force in each direction at
//    most mu times the normal force; without it ODE reads mu as a force
//    limit); dContactMu2 only when mu2 != mu;
//  - stiffness kp and damping kd along the normal -> a soft constraint:
//    dContactSoftERP and dContactSoftCFM with ERP and CFM from
//    ode::ContactSoftness for the step in use, so that the same kp and kd give
//    the same contact at any dt (ODE manual, "Soft constraint and constraint
//    force mixing": ERP = h kp / (h kp + kd), CFM = 1 / (h kp + kd));
//  - max_contacts -> the most contact points dCollide may return per pair of
//    geoms, capped at kMaxContactsPerPair (the size of the buffer).
// Table I's CFM 0.1 (with ODE's default ERP 0.2) is what the default kp and
// kd give back at dt = 1 ms (a test checks it).

// ---- RAII handles
struct WorldDeleter {
  void operator()(dxWorld* w) const { dWorldDestroy(w); }
};
struct SpaceDeleter {
  void operator()(dxSpace* s) const { dSpaceDestroy(s); }
};
struct GroupDeleter {
  void operator()(dxJointGroup* g) const { dJointGroupDestroy(g); }
};
struct ThreadingDeleter {
  void operator()(dxThreadingImplementation* t) const { dThreadingFreeImplementation(t); }
};

}  // namespace

namespace ode {

SoftContact ContactSoftness(const model::ContactSpec& c, double dt) {
  const double denom = dt * c.stiffness + c.damping;
  return {dt * c.stiffness / denom, 1.0 / denom};
}

StiffnessDamping ContactFromSoftness(double erp, double cfm, double dt) {
  return {erp / (cfm * dt), (1.0 - erp) / cfm};
}

}  // namespace ode

namespace {

// ODE compiles nothing: the engine keeps the model and the contact surface,
// and each world builds its bodies and geoms from them.
class OdeEngine final : public Engine {
 public:
  OdeEngine(const model::Model& model, const Scene& scene) : model_(model), scene_(scene) {
    // surface of every contact (see "the model's contact in ODE's terms" above):
    // Table I's mode, the spec's friction, softness from its stiffness and damping
    const model::ContactSpec& c = model.spec.contact;
    const ode::SoftContact ec = ode::ContactSoftness(c, scene.dt);
    surface_.mode = dContactApprox1 | dContactSoftCFM | dContactSoftERP;
    surface_.mu = c.mu;
    surface_.mu2 = c.mu2;
    if (c.mu2 != c.mu) surface_.mode |= dContactMu2;
    surface_.soft_cfm = ec.cfm;
    surface_.soft_erp = ec.erp;
    max_contacts_ = std::min(c.max_contacts, kMaxContactsPerPair);
  }

  EngineKind kind() const override { return EngineKind::kOde; }
  const Scene& scene() const override { return scene_; }
  std::unique_ptr<World> MakeWorld() const override;

  const model::Model& model() const { return model_; }
  const dSurfaceParameters& surface() const { return surface_; }
  int max_contacts() const { return max_contacts_; }

 private:
  const model::Model& model_;
  Scene scene_;
  dSurfaceParameters surface_{};
  int max_contacts_ = 4;
};

class OdeWorld final : public World {
 public:
  explicit OdeWorld(const OdeEngine& engine)
      : engine_(engine), scene_(engine.scene()), surface_(engine.surface()),
        max_contacts_(engine.max_contacts()) {
    EnsureOdeInitialisedForThisThread();
    const model::Model& model = engine.model();
    const model::RobotSpec& spec = model.spec;
    const Scene& scene = scene_;
    world_.reset(dWorldCreate());
    // each world its own threading implementation: Debian's ODE asserts otherwise
    threading_.reset(dThreadingAllocateSelfThreadedImplementation());
    dWorldSetStepThreadingImplementation(
        world_.get(), dThreadingImplementationGetFunctions(threading_.get()), threading_.get());
    dWorldSetGravity(world_.get(), 0, 0, scene.gravity ? -spec.simulation.gravity : 0.0);
    dWorldSetAutoDisableFlag(world_.get(), 0);
    space_.reset(dSimpleSpaceCreate(nullptr));
    // geoms are destroyed with the space
    dSpaceSetCleanup(space_.get(), 1);
    contacts_.reset(dJointGroupCreate(0));

    // ---- frame: one body, 4 vertex spheres + 6 tubes at offsets
    frame_ = dBodyCreate(world_.get());
    dMass m;
    dMassSetZero(&m);
    const model::Mat3& fi = model.frame_inertia;
    dMassSetParameters(&m, model.frame_mass, 0, 0, 0, fi(0, 0), fi(1, 1), fi(2, 2), fi(0, 1),
                       fi(0, 2), fi(1, 2));
    dBodySetMass(frame_, &m);
    for (const model::Vec3& v : model.vertices) {
      dGeomID g = dCreateSphere(space_.get(), spec.frame.vertex_radius);
      geoms_.push_back(g);
      AttachAt(g, frame_, v, nullptr, kFrame, kGround | kSphere);
    }
    for (const auto& e : model.edges) {
      const model::Vec3 p = model.vertices[e[0]], q = model.vertices[e[1]];
      const model::Vec3 mid = 0.5 * (p + q);
      const model::Vec3 axis = (q - p).normalized();
      dGeomID g = dCreateCylinder(space_.get(), spec.frame.tube_radius, (q - p).norm());
      geoms_.push_back(g);
      dMatrix3 r;
      dRFromZAxis(r, axis.x(), axis.y(), axis.z());  // a cylinder's axis is its z
      AttachAt(g, frame_, mid, r, kFrame, kGround | kSphere);
    }
    if (scene.frame_fixed) {
      fixed_ = dJointCreateFixed(world_.get(), nullptr);
      dJointAttach(fixed_, frame_, nullptr);
      dJointSetFixed(fixed_);
    }

    // ---- central sphere
    sphere_ = dBodyCreate(world_.get());
    dMassSetZero(&m);
    const model::Mat3& si = model.sphere_inertia;
    dMassSetParameters(&m, model.sphere_mass, 0, 0, 0, si(0, 0), si(1, 1), si(2, 2), si(0, 1),
                       si(0, 2), si(1, 2));
    dBodySetMass(sphere_, &m);
    dGeomID sg = dCreateSphere(space_.get(), spec.sphere.radius);
    AttachAt(sg, sphere_, model::Vec3::Zero(), nullptr, kSphere, kGround | kFrame);
    sphere_geom_ = sg;
    geoms_.push_back(sg);

    if (scene.ground) {
      ground_ = dCreatePlane(space_.get(), 0, 0, 1, 0);
      geoms_.push_back(ground_);
      dGeomSetCategoryBits(ground_, kGround);
      dGeomSetCollideBits(ground_, kFrame | kSphere);
    }
  }

  ~OdeWorld() override {
    // joints and bodies belong to the world, geoms to the space: the handles'
    // order of destruction (contacts, space, world, threading) frees them all
    contacts_.reset();
    space_.reset();
    world_.reset();
    threading_.reset();
  }

  void SetState(Body b, const BodyState& s) override {
    SetBody(Id(b), s);
    if (b == Body::kFrame && fixed_ != nullptr) {
      dJointSetFixed(fixed_);
      fixed_at_ = s;
    }
  }

  // A new world with this one's bodies, bit for bit. ODE's setters
  // renormalise a quaternion (dBodySetQuaternion), which changes its last
  // bits about every other step, so the copy sets each body through them and
  // then writes the exact quaternion and rotation matrix back into the
  // body's own storage, which dBodyGetQuaternion and dBodyGetRotation point
  // to. The setters have marked the geoms moved: they recompute their poses
  // from these bits at the next collision, as the original's do after a
  // step. The fixed joint is set again at the pose it was set at. A moved
  // geom goes to the front of its space's list, and the list's order is the
  // order of the collision pairs, so of the contact joints, which the step's
  // solver sums in order: the copy's list is put in the original's order.
  // Forces added and not yet stepped are copied too. Nothing else of an ODE
  // world carries over a step: contact joints are emptied after each (a test,
  // WorldTest.ACopyStepsAsItsOriginal, steps a copy and its original side by
  // side). dSpaceGetGeom caches its last answer in the space: reading the
  // list is a write, so copies of one world are made one at a time.
  std::unique_ptr<World> Clone() const override {
    auto copy = std::make_unique<OdeWorld>(engine_);
    if (fixed_ != nullptr) {
      copy->SetState(Body::kFrame, fixed_at_);
    }
    for (Body b : {Body::kFrame, Body::kSphere}) {
      const dBodyID from = Id(b), to = copy->Id(b);
      SetBody(to, GetState(b));
      std::memcpy(const_cast<dReal*>(dBodyGetQuaternion(to)), dBodyGetQuaternion(from),
                  sizeof(dQuaternion));
      std::memcpy(const_cast<dReal*>(dBodyGetRotation(to)), dBodyGetRotation(from),
                  sizeof(dMatrix3));
      const dReal* f = dBodyGetForce(from);
      const dReal* t = dBodyGetTorque(from);
      dBodySetForce(to, f[0], f[1], f[2]);
      dBodySetTorque(to, t[0], t[1], t[2]);
    }
    const std::lock_guard<std::mutex> lock(clone_mutex_);
    // dSpaceAdd puts a geom at the front: adding the original's last first
    // leaves the copy's list in the original's order
    const int n = dSpaceGetNumGeoms(space_.get());
    for (int i = n - 1; i >= 0; --i) {
      const dGeomID g = dSpaceGetGeom(space_.get(), i);
      const auto at = std::find(geoms_.begin(), geoms_.end(), g) - geoms_.begin();
      const dGeomID twin = copy->geoms_[static_cast<std::size_t>(at)];
      dSpaceRemove(copy->space_.get(), twin);
      dSpaceAdd(copy->space_.get(), twin);
    }
    copy->warnings_ = warnings_;
    return copy;
  }

  BodyState GetState(Body b) const override {
    dBodyID id = Id(b);
    BodyState s;
    const dReal* p = dBodyGetPosition(id);
    const dReal* q = dBodyGetQuaternion(id);
    const dReal* v = dBodyGetLinearVel(id);
    const dReal* w = dBodyGetAngularVel(id);
    s.position = Vec3(p[0], p[1], p[2]);
    s.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    s.linear_velocity = Vec3(v[0], v[1], v[2]);
    s.angular_velocity = Vec3(w[0], w[1], w[2]);
    return s;
  }

  void GetKinematics(Body b, Kinematics& k) const override {
    dBodyID id = Id(b);
    const dReal* p = dBodyGetPosition(id);
    const dReal* r = dBodyGetRotation(id);  // 3x4, row-major
    const dReal* v = dBodyGetLinearVel(id);
    const dReal* w = dBodyGetAngularVel(id);
    k.position = Vec3(p[0], p[1], p[2]);
    k.rotation << r[0], r[1], r[2], r[4], r[5], r[6], r[8], r[9], r[10];
    k.linear_velocity = Vec3(v[0], v[1], v[2]);
    k.angular_velocity = Vec3(w[0], w[1], w[2]);
  }

  void AddForceAtPoint(Body b, const Vec3& f, const Vec3& p) override {
    dBodyAddForceAtPos(Id(b), f.x(), f.y(), f.z(), p.x(), p.y(), p.z());
  }

  ContactStats Step() override {
    stats_ = {};
    const long before = t_ode_messages;
    dSpaceCollide(space_.get(), this, &OdeWorld::NearCallback);
    dWorldStep(world_.get(), scene_.dt);
    dJointGroupEmpty(contacts_.get());
    warnings_ += t_ode_messages - before;
    return stats_;
  }

  long solver_warnings() const override { return warnings_; }

 private:
  dBodyID Id(Body b) const { return b == Body::kFrame ? frame_ : sphere_; }

  static void SetBody(dBodyID id, const BodyState& s) {
    dBodySetPosition(id, s.position.x(), s.position.y(), s.position.z());
    const dQuaternion q{s.orientation.w(), s.orientation.x(), s.orientation.y(), s.orientation.z()};
    dBodySetQuaternion(id, q);
    dBodySetLinearVel(id, s.linear_velocity.x(), s.linear_velocity.y(), s.linear_velocity.z());
    dBodySetAngularVel(id, s.angular_velocity.x(), s.angular_velocity.y(), s.angular_velocity.z());
  }

  static void AttachAt(dGeomID g, dBodyID body, const model::Vec3& offset, const dReal* rotation,
                       unsigned long category, unsigned long collide) {
    dGeomSetBody(g, body);
    dGeomSetOffsetPosition(g, offset.x(), offset.y(), offset.z());
    if (rotation != nullptr) dGeomSetOffsetRotation(g, rotation);
    dGeomSetCategoryBits(g, category);
    dGeomSetCollideBits(g, collide);
  }

  // contact callback: soft friction-pyramid contacts of Table I
  static void NearCallback(void* data, dGeomID a, dGeomID b) {
    auto* self = static_cast<OdeWorld*>(data);
    // ODE skips geoms of one body and pairs whose category/collide bits do not match
    std::array<dContact, kMaxContactsPerPair> contact;
    const int n = dCollide(a, b, self->max_contacts_, &contact[0].geom, sizeof(dContact));
    if (n <= 0) return;
    const bool ground = (a == self->ground_ || b == self->ground_);
    const bool sphere = (a == self->sphere_geom_ || b == self->sphere_geom_);
    for (int i = 0; i < n; ++i) {
      contact[i].surface = self->surface_;
      dJointID j = dJointCreateContact(self->world_.get(), self->contacts_.get(), &contact[i]);
      dJointAttach(j, dGeomGetBody(a), dGeomGetBody(b));
      self->stats_.max_depth = std::max(self->stats_.max_depth, double(contact[i].geom.depth));
    }
    if (ground && sphere) {
      self->stats_.sphere_ground += n;
    } else if (ground) {
      self->stats_.frame_ground += n;
    } else {
      self->stats_.sphere_frame += n;
    }
  }

  const OdeEngine& engine_;
  Scene scene_;
  std::unique_ptr<dxThreadingImplementation, ThreadingDeleter> threading_;
  std::unique_ptr<dxWorld, WorldDeleter> world_;
  std::unique_ptr<dxSpace, SpaceDeleter> space_;
  std::unique_ptr<dxJointGroup, GroupDeleter> contacts_;
  dBodyID frame_ = nullptr;
  dBodyID sphere_ = nullptr;
  dGeomID sphere_geom_ = nullptr;
  dGeomID ground_ = nullptr;
  std::vector<dGeomID> geoms_;  // every geom, in the order made
  mutable std::mutex clone_mutex_;  // Clone walks the space's list, which caches
  dJointID fixed_ = nullptr;
  BodyState fixed_at_;  // the frame's state when the fixed joint was last set
  dSurfaceParameters surface_{};
  int max_contacts_ = 4;
  ContactStats stats_;
  long warnings_ = 0;
};

std::unique_ptr<World> OdeEngine::MakeWorld() const { return std::make_unique<OdeWorld>(*this); }

}  // namespace

std::unique_ptr<const Engine> MakeOdeEngine(const model::Model& model, const Scene& scene) {
  return std::make_unique<OdeEngine>(model, scene);
}

}  // namespace tetrabot::sim
