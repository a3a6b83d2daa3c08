// The compiled robot: immutable, derived once from a validated RobotSpec.
// Shared read-only by every episode and thread (like MuJoCo's mjModel).
//
// Coordinates: the frame's body frame has its origin at the frame's centre of
// mass (the tetrahedron's centroid) and, at rest, coincides in orientation
// with the world frame: z up, vertex 0 on top, base vertices 1, 2, 3 at
// azimuth 0, 120 and 240 degrees. Motor i drives the spring of vertex i.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <string>

#include "tetrabot/model/spec.h"

namespace tetrabot::model {

inline constexpr int kMotors = 4;  // m of equation (6): one servo per vertex
inline constexpr int kEdges = 6;

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// Where a spring is mounted on the central sphere: a disk whose plane holds
// the direction u toward its vertex and a second direction w. At motor angle
// theta the mount point is centre + radius * (cos(theta) u + sin(theta) w), in
// the sphere's body frame: angle 0 is the rim point nearest the vertex.
struct Mount {
  Vec3 centre;    // m, disk centre, sphere body frame
  Vec3 u;         // 1, unit, toward the vertex at rest
  Vec3 w;         // 1, unit, perpendicular to u in the disk plane
  double radius;  // m
};

// Mount point at motor angle theta (rad), sphere body frame (m).
inline Vec3 MountPoint(const Mount& m, double theta) {
  return m.centre + m.radius * (std::cos(theta) * m.u + std::sin(theta) * m.w);
}
// Its derivative with respect to theta (m/rad).
inline Vec3 MountPointRate(const Mount& m, double theta) {
  return m.radius * (-std::sin(theta) * m.u + std::cos(theta) * m.w);
}

// Spring tension (N, >= 0) for a spring of the given length (m) and rate of
// lengthening (m/s): k * stretch plus damping along the spring; a slack spring
// pulls with zero force and the damping never makes a tension negative.
inline double SpringTension(double length, double rate, double stiffness, double rest_length,
                            double damping) {
  const double stretch = length - rest_length;
  if (stretch <= 0.0) return 0.0;
  const double t = stiffness * stretch + damping * rate;
  return t > 0.0 ? t : 0.0;
}

// Static equilibrium of the sphere in the frame at rest with all motors at 0
// (frame held in its rest pose, gravity on).
struct Equilibrium {
  Vec3 sphere_offset;                          // m, sphere centre minus frame centroid
  double sag;                                  // m, downward displacement from the centroid
  std::array<double, kMotors> spring_length;   // m
  std::array<double, kMotors> spring_tension;  // N
  Vec3 residual_torque;                        // N*m on the sphere (0 by symmetry)
  Mat3 stiffness;                              // N/m, translational stiffness of the springs
  Vec3 frequencies_hz;                         // Hz, translational modes, frame fixed, ascending
  double floor_clearance;                      // m, gap between sphere and ground at rest
  double frame_height;                         // m, frame centroid above the ground at rest
  double contact_compression;                  // m, ground compression of each base vertex
};

// The compiled, immutable robot.
struct Model {
  RobotSpec spec;  // the validated spec it was compiled from

  // frame
  double frame_mass;                             // kg
  Mat3 frame_inertia;                            // kg*m^2, about the centroid, body frame
  std::array<Vec3, kMotors> vertices;            // m, vertex centres, frame body frame
  std::array<std::array<int, 2>, kEdges> edges;  // vertex indices of each tube
  double centroid_to_vertex;                     // m, a sqrt(6)/4
  double vertex_mass;                            // kg, each vertex sphere
  double tube_mass;                              // kg, each tube

  // sphere
  double sphere_mass;   // kg
  Mat3 sphere_inertia;  // kg*m^2, solid sphere (assumption)
  std::array<Mount, kMotors> mounts;

  // spring
  double spring_stiffness;       // N/m
  double spring_rest_length;     // m
  double spring_damping;         // N*s/m
  double spring_length_centred;  // m, length with the sphere centred, motors at 0

  Equilibrium equilibrium;

  // frequency of the sphere's translation with the frame fixed and no gravity
  // (isotropic by symmetry): k (4/3 + 8/3 (1 - L0/L)), see README
  double free_stiffness;     // N/m
  double free_frequency_hz;  // Hz
  // the paper's equation (4): sqrt(4k/m_s) and sqrt(4k/m_f)
  double eq4_sphere_hz;  // Hz
  double eq4_frame_hz;   // Hz
};

// The two ends of spring i in world coordinates, for the frame and sphere at
// the given poses (position m, rotation body to world) and motor i at angle
// theta: the frame end is the vertex centre, the sphere end the mount point on
// the disk rim. The one place that says where a spring attaches (the episode's
// forces and the replay's drawing both use it).
struct SpringEnds {
  Vec3 vertex;     // m, world
  Vec3 mount_arm;  // m, world direction from the sphere's centre to the mount point
  Vec3 mount;      // m, world
};
inline SpringEnds SpringEndsAt(const Model& m, int i, const Vec3& frame_position,
                               const Mat3& frame_rotation, const Vec3& sphere_position,
                               const Mat3& sphere_rotation, double theta) {
  SpringEnds e;
  e.vertex = frame_position + frame_rotation * m.vertices[i];
  e.mount_arm = sphere_rotation * MountPoint(m.mounts[i], theta);
  e.mount = sphere_position + e.mount_arm;
  return e;
}

// Validates the spec (throws io::InputError naming `source`, the field and its
// allowed range, as Validate does) and compiles it: geometry, masses and
// inertias, mounts, the static equilibrium by Newton's method (100
// iterations at most, to a residual force of 1e-12 N) and the linearised
// frequencies. Nothing else throws; the result never changes afterwards.
Model Compile(const RobotSpec& spec, const std::string& source = "robot spec");

// Spring tensions' translational stiffness (N/m) at a sphere offset (m, from
// the frame's centroid; frame at rest, motors at 0): K = sum k n n^T + (T/L)
// (I - n n^T) over taut springs. Throws nothing.
Mat3 SpringStiffness(const Model& model, const Vec3& sphere_offset);

// Net spring force on the sphere (N) at a sphere offset (m; frame at rest,
// sphere unrotated, motors at 0, no damping). Throws nothing.
Vec3 SpringForceOnSphere(const Model& model, const Vec3& sphere_offset);

}  // namespace tetrabot::model
