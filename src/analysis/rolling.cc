#include "tetrabot/analysis/rolling.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <utility>

#include "tetrabot/analysis/gait.h"
#include "tetrabot/control/controller.h"
#include "tetrabot/io/error.h"
#include "tetrabot/sim/episode.h"

namespace tetrabot::analysis {
namespace {

using Eigen::Vector3d;
const Vector3d kAxis(0, -1, 0);  // the edge; a positive rotation tips the frame toward -x

Eigen::Matrix3d Rotation(double eta) { return Eigen::AngleAxisd(eta, kAxis).toRotationMatrix(); }

}  // namespace

namespace detail {

// One classic RK4 step of dt for a state of positions q and velocities qd,
// with accelerations accel(state).
template <class State, class Accel>
void Rk4Step(State& s, double dt, const Accel& accel) {
  auto deriv = [&](const State& x) { return std::make_pair(x.qd, accel(x)); };
  auto add = [](const State& x, const auto& k, double h) {
    State y = x;
    y.q = x.q + h * k.first;
    y.qd = x.qd + h * k.second;
    return y;
  };
  const auto k1 = deriv(s);
  const auto k2 = deriv(add(s, k1, dt / 2));
  const auto k3 = deriv(add(s, k2, dt / 2));
  const auto k4 = deriv(add(s, k3, dt));
  s.q += dt / 6 * (k1.first + 2 * k2.first + 2 * k3.first + k4.first);
  s.qd += dt / 6 * (k1.second + 2 * k2.second + 2 * k3.second + k4.second);
}

}  // namespace detail

RollingModel::RollingModel(const model::Model& m, bool ground) : m_(m), ground_(ground) {
  const double h = m.spec.frame.vertex_radius + m.centroid_to_vertex / 3.0;  // centroid at rest
  const Vector3d centre(0, 0, h);
  pivot_ = centre + 0.5 * (m.vertices[2] + m.vertices[3]);  // the edge of base vertices 2 and 3
  for (const model::Vec3& v : m.vertices) vertex_.push_back(centre + v - pivot_);
  for (const model::Mount& mt : m.mounts) mount_.push_back(model::MountPoint(mt, 0.0));
  centroid_ = centre - pivot_;
  r_ = centroid_.norm();
  beta_ = std::atan2(centroid_.z(), std::abs(centroid_.x()));
  tip_angle_ = std::numbers::pi / 2 - beta_;
  inertia_ = m.frame_inertia(1, 1) + m.frame_mass * r_ * r_ + m.sphere_inertia(1, 1);
}

RollingState RollingModel::Rest() const {
  RollingState s;
  const Vector3d sphere = pivot_ + centroid_ + m_.equilibrium.sphere_offset;
  s.q = Vector3d(0.0, sphere.x(), sphere.z());
  return s;
}

Vector3d RollingModel::Forces(const RollingState& s) const {
  const double eta = s.q[0];
  const Eigen::Matrix3d rot = Rotation(eta);
  const Vector3d sphere(s.q[1], 0.0, s.q[2]);
  const Vector3d sphere_vel(s.qd[1], 0.0, s.qd[2]);
  const double g = m_.spec.simulation.gravity;
  Vector3d q = Vector3d::Zero();
  // gravity: V = m_f g z_f(eta) + m_s g z_s
  q[0] -= m_.frame_mass * g * kAxis.cross(rot * centroid_).z();
  q[2] -= m_.sphere_mass * g;
  // springs: d = P + R (v - p) - s, tension along d
  for (int i = 0; i < model::kMotors; ++i) {
    const Vector3d arm = rot * (vertex_[i] - mount_[i]);
    const Vector3d d = pivot_ + arm - sphere;
    const double len = d.norm();
    const Vector3d n = d / len;
    const Vector3d dd_deta = kAxis.cross(arm);
    const double rate = n.dot(dd_deta * s.qd[0] - sphere_vel);
    const double t = model::SpringTension(len, rate, m_.spring_stiffness, m_.spring_rest_length,
                                          m_.spring_damping);
    q[0] -= t * n.dot(dd_deta);
    q[1] += t * n.x();  // dL/dx_s = -n_x
    q[2] += t * n.z();
  }
  return q;
}

Vector3d RollingModel::Acceleration(const RollingState& s) const {
  const Vector3d f = Forces(s);
  Vector3d a(f[0] / inertia_, f[1] / m_.sphere_mass, f[2] / m_.sphere_mass);
  // the ground holds the frame while the moment about the edge presses it down
  if (ground_ && s.q[0] <= 0.0 && s.qd[0] <= 0.0 && a[0] < 0.0) a[0] = 0.0;
  return a;
}

void RollingModel::Step(RollingState& s, double dt) const {
  detail::Rk4Step(s, dt, [this](const RollingState& x) { return Acceleration(x); });
  if (ground_ && s.q[0] < 0.0) {  // the frame lands back on its face: an inelastic impact
    s.q[0] = 0.0;
    s.qd[0] = 0.0;
  }
}

double RollingModel::LiftToTip(bool with_sphere) const {
  const double g = m_.spec.simulation.gravity;
  const Eigen::Matrix3d rot = Rotation(tip_angle_);
  double lift = m_.frame_mass * g * ((rot * centroid_).z() - centroid_.z());
  if (with_sphere) {
    const RollingState rest = Rest();
    const Vector3d sphere = Vector3d(rest.q[1], 0, rest.q[2]) - pivot_;
    lift += m_.sphere_mass * g * ((rot * sphere).z() - sphere.z());
  }
  return lift;
}

double RollingModel::Energy(const RollingState& s) const {
  const Eigen::Matrix3d rot = Rotation(s.q[0]);
  const Vector3d sphere(s.q[1], 0.0, s.q[2]);
  const double g = m_.spec.simulation.gravity;
  double e = 0.5 * inertia_ * s.qd[0] * s.qd[0] +
             0.5 * m_.sphere_mass * (s.qd[1] * s.qd[1] + s.qd[2] * s.qd[2]);
  e += m_.frame_mass * g * (pivot_ + rot * centroid_).z() + m_.sphere_mass * g * s.q[2];
  for (int i = 0; i < model::kMotors; ++i) {
    const double stretch =
        (pivot_ + rot * (vertex_[i] - mount_[i]) - sphere).norm() - m_.spring_rest_length;
    if (stretch > 0) e += 0.5 * m_.spring_stiffness * stretch * stretch;
  }
  return e;
}

bool Tips(const RollingModel& model, double speed, double psi, const RollingOptions& o) {
  RollingState s = model.Rest();
  s.qd[1] = -speed * std::cos(psi);  // outward (toward the edge) is -x
  s.qd[2] = speed * std::sin(psi);
  const int steps = static_cast<int>(std::ceil(o.horizon / o.dt));
  for (int k = 0; k < steps; ++k) {
    model.Step(s, o.dt);
    if (s.q[0] >= model.tip_angle()) return true;
    if (!std::isfinite(s.q[0])) return false;
  }
  return false;
}

namespace {

double Threshold(const RollingModel& model, double psi, const RollingOptions& o) {
  if (!Tips(model, o.max_speed, psi, o)) return std::numeric_limits<double>::infinity();
  double lo = 0.0, hi = o.max_speed;
  while (hi - lo > o.tolerance) {
    const double mid = 0.5 * (lo + hi);
    (Tips(model, mid, psi, o) ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace

void CheckRollingOptions(const RollingOptions& o) {
  if (o.directions < kMinRollingDirections || o.directions > kMaxRollingDirections) {
    throw io::InputError("--directions: " + std::to_string(o.directions) +
                         " is out of range, allowed [" + std::to_string(kMinRollingDirections) +
                         ", " + std::to_string(kMaxRollingDirections) + "]");
  }
  if (!(o.dt > 0 && o.dt <= kMaxRollingDt)) {
    throw io::InputError("--dt: out of range, allowed (0, 0.002] s");
  }
}

RollingResult AnalyzeRolling(const model::Model& m, const RollingOptions& o) {
  const RollingModel model(m);
  RollingResult r;
  r.tip_angle_deg = model.tip_angle() * 180 / std::numbers::pi;
  r.min_threshold = std::numeric_limits<double>::infinity();
  for (int k = 0; k < o.directions; ++k) {
    const double psi = -std::numbers::pi + 2 * std::numbers::pi * k / o.directions;
    const double t = Threshold(model, psi, o);
    r.psi_deg.push_back(psi * 180 / std::numbers::pi);
    r.threshold.push_back(t);
    if (t < r.min_threshold) {
      r.min_threshold = t;
      r.min_psi_deg = psi * 180 / std::numbers::pi;
    }
  }
  // error control: the most favourable threshold again with half the step
  RollingOptions half = o;
  half.dt = o.dt / 2;
  r.min_threshold_half_dt = Threshold(model, r.min_psi_deg * std::numbers::pi / 180, half);
  if (std::isfinite(r.min_threshold)) {
    r.edge = EdgeReaction(m, r.min_threshold, r.min_psi_deg * std::numbers::pi / 180, o);
  }
  // energy bounds: the sphere's kinetic energy equal to the lift to the tipping angle
  r.energy_bound_frame = std::sqrt(2 * model.LiftToTip(false) / m.sphere_mass);
  r.energy_bound_both = std::sqrt(2 * model.LiftToTip(true) / m.sphere_mass);
  return r;
}

RollingCheck CheckRollingSimulated(const model::Model& base, double speed, double psi, double mu,
                                   sim::EngineKind engine) {
  model::RobotSpec spec = base.spec;
  spec.contact.mu = spec.contact.mu2 = mu;
  const model::Model m = model::Compile(spec);
  sim::EpisodeSettings s;
  s.engine = engine;
  s.duration = 1.5;
  s.record_stride = 5;
  s.sphere_velocity = model::Vec3(-speed * std::cos(psi), 0.0, speed * std::sin(psi));
  std::vector<sim::Sample> traj;
  const sim::EpisodeResult e = sim::RunEpisode(m, control::ZeroController(1), s, &traj);
  RollingCheck c;
  c.mu = mu;
  c.speed = speed;
  c.healthy = e.healthy();
  if (traj.empty()) return c;
  // the edge's midpoint, world
  auto edge = [&](const sim::Sample& x) {
    return model::Vec3(x.frame.position +
                       x.frame.orientation * (0.5 * (m.vertices[2] + m.vertices[3])));
  };
  const double dt = traj.size() > 1 ? traj[1].t - traj[0].t : 0.0;
  for (size_t k = 0; k < traj.size(); ++k) {
    const sim::Sample& x = traj[k];
    const double up = (x.frame.orientation * model::Vec3::UnitZ()).z();
    c.max_tilt_deg =
        std::max(c.max_tilt_deg, std::acos(std::clamp(up, -1.0, 1.0)) * 180 / std::numbers::pi);
    if (x.frame_contacts == 0) c.airborne_s += dt;
    // sliding: the edge moving along the ground while the frame touches it
    if (k > 0 && x.frame_contacts > 0 && traj[k - 1].frame_contacts > 0) {
      const model::Vec3 d = edge(x) - edge(traj[k - 1]);
      c.edge_slip += std::hypot(d.x(), d.y());
    }
  }
  if (c.max_tilt_deg >= kTipTiltDeg) {
    c.outcome = "rolls";
  } else if (c.airborne_s > 0.01) {
    c.outcome = "hops";
  } else if (c.edge_slip > 0.01) {
    c.outcome = "slides";
  } else {
    c.outcome = "neither";
  }
  return c;
}

std::vector<RollingCheckAt> CheckThresholdsSimulated(const model::Model& m, const RollingResult& r,
                                                     sim::EngineKind engine) {
  // the direction nearest the horizontal push (psi 0)
  size_t horizontal = 0;
  for (size_t i = 0; i < r.psi_deg.size(); ++i) {
    if (std::abs(r.psi_deg[i]) < std::abs(r.psi_deg[horizontal])) horizontal = i;
  }
  constexpr double kDegToRad = std::numbers::pi / 180.0;
  std::vector<RollingCheckAt> out;
  for (const auto& [psi, v] : {std::pair{r.min_psi_deg, r.min_threshold},
                               std::pair{r.psi_deg[horizontal], r.threshold[horizontal]}}) {
    if (!std::isfinite(v)) continue;
    for (double mu : {m.spec.contact.mu, kHoldingMu}) {
      out.push_back({psi, CheckRollingSimulated(m, v, psi * kDegToRad, mu, engine)});
    }
  }
  return out;
}

}  // namespace tetrabot::analysis

namespace tetrabot::analysis {

using Vec5 = Eigen::Matrix<double, 5, 1>;

ConstrainedRollingModel::ConstrainedRollingModel(const model::Model& m) : m_(m) {
  const double h = m.spec.frame.vertex_radius + m.centroid_to_vertex / 3.0;
  centroid_ = Eigen::Vector3d(0, 0, h);
  pivot_ = centroid_ + 0.5 * (m.vertices[2] + m.vertices[3]);
  for (const model::Vec3& v : m.vertices) vertex_.push_back(v);
  for (const model::Mount& mt : m.mounts) mount_.push_back(model::MountPoint(mt, 0.0));
  inertia_ = m.frame_inertia(1, 1) + m.sphere_inertia(1, 1);
}

ConstrainedRollingModel::State ConstrainedRollingModel::From(const RollingState& r) const {
  const Eigen::Matrix3d rot =
      Eigen::AngleAxisd(r.q[0], Eigen::Vector3d(0, -1, 0)).toRotationMatrix();
  const Eigen::Vector3d c = pivot_ + rot * (centroid_ - pivot_);
  const Eigen::Vector3d cd = Eigen::Vector3d(0, -1, 0).cross(rot * (centroid_ - pivot_)) * r.qd[0];
  State s;
  s.q << c.x(), c.z(), r.q[0], r.q[1], r.q[2];
  s.qd << cd.x(), cd.z(), r.qd[0], r.qd[1], r.qd[2];
  return s;
}

RollingState ConstrainedRollingModel::Reduced(const State& s) const {
  RollingState r;
  r.q = Eigen::Vector3d(s.q[2], s.q[3], s.q[4]);
  r.qd = Eigen::Vector3d(s.qd[2], s.qd[3], s.qd[4]);
  return r;
}

void ConstrainedRollingModel::Solve(const State& s, Vec5& qdd, Eigen::Vector2d& reaction) const {
  const Eigen::Vector3d axis(0, -1, 0);
  const double eta = s.q[2], etad = s.qd[2];
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(eta, axis).toRotationMatrix();
  const Eigen::Vector3d c(s.q[0], 0, s.q[1]), cv(s.qd[0], 0, s.qd[1]);
  const Eigen::Vector3d sphere(s.q[3], 0, s.q[4]), sv(s.qd[3], 0, s.qd[4]);
  const double g = m_.spec.simulation.gravity;
  // generalised forces: gravity and springs
  Vec5 f = Vec5::Zero();
  f[1] = -m_.frame_mass * g;
  f[4] = -m_.sphere_mass * g;
  for (int i = 0; i < model::kMotors; ++i) {
    const Eigen::Vector3d arm = rot * (vertex_[i] - mount_[i]);
    const Eigen::Vector3d d = c + arm - sphere;
    const double len = d.norm();
    const Eigen::Vector3d n = d / len;
    const Eigen::Vector3d dd_deta = axis.cross(arm);
    const double rate = n.dot(cv + dd_deta * etad - sv);
    const double t = model::SpringTension(len, rate, m_.spring_stiffness, m_.spring_rest_length,
                                          m_.spring_damping);
    f[0] -= t * n.x();
    f[1] -= t * n.z();
    f[2] -= t * n.dot(dd_deta);
    f[3] += t * n.x();
    f[4] += t * n.z();
  }
  // the edge point of the frame, b relative to the centroid: Phi = c + R b - pivot = 0
  const Eigen::Vector3d b = rot * (pivot_ - centroid_);
  const Eigen::Vector3d db = axis.cross(b);    // d(R b)/d eta
  const Eigen::Vector3d ddb = axis.cross(db);  // d2(R b)/d eta2
  Eigen::Matrix<double, 2, 5> jac = Eigen::Matrix<double, 2, 5>::Zero();
  jac(0, 0) = 1;
  jac(1, 1) = 1;
  jac(0, 2) = db.x();
  jac(1, 2) = db.z();
  const Eigen::Vector3d phi = c + b - pivot_;
  const Eigen::Vector3d phid = cv + db * etad;
  const double a = 20.0;
  const Eigen::Vector2d rhs(-ddb.x() * etad * etad - 2 * a * phid.x() - a * a * phi.x(),
                            -ddb.z() * etad * etad - 2 * a * phid.z() - a * a * phi.z());
  Eigen::Matrix<double, 7, 7> k = Eigen::Matrix<double, 7, 7>::Zero();
  const double mass[5] = {m_.frame_mass, m_.frame_mass, inertia_, m_.sphere_mass, m_.sphere_mass};
  for (int i = 0; i < 5; ++i) k(i, i) = mass[i];
  k.block<5, 2>(0, 5) = -jac.transpose();
  k.block<2, 5>(5, 0) = jac;
  Eigen::Matrix<double, 7, 1> r;
  r << f, rhs;
  const Eigen::Matrix<double, 7, 1> x = k.partialPivLu().solve(r);
  qdd = x.head<5>();
  reaction = x.tail<2>();  // the force the edge exerts on the frame, world x and z
}

void ConstrainedRollingModel::Step(State& s, double dt) const {
  detail::Rk4Step(s, dt, [this](const State& x) {
    Vec5 qdd;
    Eigen::Vector2d lambda;
    Solve(x, qdd, lambda);
    return qdd;
  });
}

EdgeDemand EdgeReaction(const model::Model& m, double speed, double psi, const RollingOptions& o) {
  const RollingModel reduced(m, false);
  const ConstrainedRollingModel constrained(m);
  RollingState r = reduced.Rest();
  r.qd[1] = -speed * std::cos(psi);
  r.qd[2] = speed * std::sin(psi);
  ConstrainedRollingModel::State s = constrained.From(r);
  EdgeDemand d;
  d.min_normal = std::numeric_limits<double>::infinity();
  // friction is read where the edge carries at least a tenth of the robot's weight
  const double min_load = 0.1 * (m.frame_mass + m.sphere_mass) * m.spec.simulation.gravity;
  const int steps = static_cast<int>(std::ceil(o.horizon / o.dt));
  for (int k = 0; k < steps; ++k) {
    Vec5 qdd;
    Eigen::Vector2d lambda;
    constrained.Solve(s, qdd, lambda);
    d.min_normal = std::min(d.min_normal, lambda.y());
    if (lambda.y() > min_load)
      d.max_friction = std::max(d.max_friction, std::abs(lambda.x()) / lambda.y());
    if (s.q[2] >= reduced.tip_angle()) break;
    constrained.Step(s, o.dt);
  }
  return d;
}

}  // namespace tetrabot::analysis
