#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <numbers>

#include "tetrabot/model/model.h"

namespace tetrabot::model {
namespace {

// inertia of a point-like body of mass m at offset c, about the origin
Mat3 ParallelAxis(double m, const Vec3& c) {
  return m * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());
}

// spring i's geometry for a sphere offset: vector from mount point to vertex
Vec3 SpringVector(const Model& model, int i, const Vec3& sphere_offset) {
  return model.vertices[i] - (sphere_offset + MountPoint(model.mounts[i], 0.0));
}

}  // namespace

Vec3 SpringForceOnSphere(const Model& model, const Vec3& sphere_offset) {
  Vec3 f = Vec3::Zero();
  for (int i = 0; i < kMotors; ++i) {
    const Vec3 d = SpringVector(model, i, sphere_offset);
    const double len = d.norm();
    f += SpringTension(len, 0.0, model.spring_stiffness, model.spring_rest_length, 0.0) * d / len;
  }
  return f;
}

Mat3 SpringStiffness(const Model& model, const Vec3& sphere_offset) {
  Mat3 k = Mat3::Zero();
  for (int i = 0; i < kMotors; ++i) {
    const Vec3 d = SpringVector(model, i, sphere_offset);
    const double len = d.norm();
    const double t = SpringTension(len, 0.0, model.spring_stiffness, model.spring_rest_length, 0.0);
    if (t <= 0.0) continue;  // a slack spring adds no stiffness
    const Vec3 n = d / len;
    const Mat3 nn = n * n.transpose();
    k += model.spring_stiffness * nn + (t / len) * (Mat3::Identity() - nn);
  }
  return k;
}

Model Compile(const RobotSpec& spec, const std::string& source) {
  Validate(spec, source);
  Model m;
  m.spec = spec;

  // ---- frame geometry: centroid at the origin, vertex 0 on top
  const double a = spec.frame.side_length;
  const double d = a * std::sqrt(6.0) / 4.0;
  const double rho = a / std::sqrt(3.0);
  m.centroid_to_vertex = d;
  m.vertices[0] = Vec3(0, 0, d);
  for (int j = 0; j < 3; ++j) {
    const double phi = 2.0 * std::numbers::pi * j / 3.0;
    m.vertices[j + 1] = Vec3(rho * std::cos(phi), rho * std::sin(phi), -d / 3.0);
  }
  m.edges = {{{0, 1}, {0, 2}, {0, 3}, {1, 2}, {2, 3}, {3, 1}}};

  // ---- frame mass distribution: 4 solid vertex spheres + 6 solid rods
  m.frame_mass = spec.frame.mass;
  m.vertex_mass = spec.frame.mass * spec.frame.vertex_mass_share / 4.0;
  m.tube_mass = spec.frame.mass * (1.0 - spec.frame.vertex_mass_share) / 6.0;
  const double rv = spec.frame.vertex_radius;
  const double rt = spec.frame.tube_radius;
  Mat3 inertia = Mat3::Zero();
  for (const Vec3& v : m.vertices) {
    inertia += 0.4 * m.vertex_mass * rv * rv * Mat3::Identity() + ParallelAxis(m.vertex_mass, v);
  }
  for (const auto& e : m.edges) {
    const Vec3 p = m.vertices[e[0]], q = m.vertices[e[1]];
    const Vec3 axis = (q - p).normalized();
    const Mat3 aa = axis * axis.transpose();
    const double len = (q - p).norm();
    const Mat3 local = m.tube_mass * ((3 * rt * rt + len * len) / 12.0 * (Mat3::Identity() - aa) +
                                      0.5 * rt * rt * aa);
    inertia += local + ParallelAxis(m.tube_mass, 0.5 * (p + q));
  }
  m.frame_inertia = inertia;

  // ---- sphere: uniform solid sphere (assumption)
  m.sphere_mass = spec.sphere.mass;
  m.sphere_inertia =
      0.4 * spec.sphere.mass * spec.sphere.radius * spec.sphere.radius * Mat3::Identity();

  // ---- mounts: disk plane holds u (toward the vertex) and w ("up" along the sphere)
  for (int i = 0; i < kMotors; ++i) {
    Mount& mount = m.mounts[i];
    mount.u = m.vertices[i].normalized();
    const Vec3 up(0, 0, 1);
    const Vec3 w = up - up.dot(mount.u) * mount.u;
    mount.w = w.norm() > 1e-9 ? Vec3(w.normalized()) : Vec3(1, 0, 0);
    mount.centre = spec.actuator.disk_offset * mount.u;
    mount.radius = spec.actuator.disk_radius;
  }

  // ---- springs
  m.spring_stiffness = spec.spring.stiffness;
  m.spring_rest_length = spec.spring.rest_length;
  m.spring_damping = spec.spring.damping;
  m.spring_length_centred = d - spec.actuator.disk_offset - spec.actuator.disk_radius;

  // ---- frequencies without gravity: isotropic stiffness of four tetrahedral springs
  {
    const double len = m.spring_length_centred;
    const double k = m.spring_stiffness;
    m.free_stiffness = k * (4.0 / 3.0 + 8.0 / 3.0 * (1.0 - m.spring_rest_length / len));
    m.free_frequency_hz = std::sqrt(m.free_stiffness / m.sphere_mass) / (2 * std::numbers::pi);
    m.eq4_sphere_hz = std::sqrt(4 * k / m.sphere_mass) / (2 * std::numbers::pi);
    m.eq4_frame_hz = std::sqrt(4 * k / m.frame_mass) / (2 * std::numbers::pi);
  }

  // ---- static equilibrium with gravity, frame held at rest: Newton on the springs
  Equilibrium& eq = m.equilibrium;
  const Vec3 weight(0, 0, -spec.simulation.gravity * m.sphere_mass);
  Vec3 x = Vec3::Zero();
  for (int iter = 0; iter < 100; ++iter) {
    const Vec3 residual = SpringForceOnSphere(m, x) + weight;
    if (residual.norm() < 1e-12) break;
    const Mat3 k = SpringStiffness(m, x);
    x += k.lu().solve(residual);
  }
  eq.sphere_offset = x;
  eq.sag = -x.z();
  eq.residual_torque = Vec3::Zero();
  for (int i = 0; i < kMotors; ++i) {
    const Vec3 dv = SpringVector(m, i, x);
    eq.spring_length[i] = dv.norm();
    eq.spring_tension[i] =
        SpringTension(eq.spring_length[i], 0.0, m.spring_stiffness, m.spring_rest_length, 0.0);
    eq.residual_torque +=
        MountPoint(m.mounts[i], 0.0).cross(eq.spring_tension[i] * dv.normalized());
  }
  eq.stiffness = SpringStiffness(m, x);
  Eigen::SelfAdjointEigenSolver<Mat3> eig(eq.stiffness / m.sphere_mass);
  for (int j = 0; j < 3; ++j) {
    eq.frequencies_hz[j] = std::sqrt(std::max(0.0, eig.eigenvalues()[j])) / (2 * std::numbers::pi);
  }
  // the frame rests on three vertices, each compressing its soft contact
  const double total_weight = (m.frame_mass + m.sphere_mass) * spec.simulation.gravity;
  eq.contact_compression = total_weight / 3.0 / spec.contact.stiffness;
  eq.frame_height = rv + d / 3.0 - eq.contact_compression;
  eq.floor_clearance = eq.frame_height + x.z() - spec.sphere.radius;
  return m;
}

}  // namespace tetrabot::model
