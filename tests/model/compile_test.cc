// Tests src/model/compile.cc against closed forms derived here.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tetrabot/model/model.h"

namespace tetrabot::model {
namespace {

TEST(Compile, TetrahedronGeometry) {
  const Model m = Compile(RobotSpec{});
  const double a = 0.480;
  for (const auto& e : m.edges) {
    EXPECT_NEAR((m.vertices[e[0]] - m.vertices[e[1]]).norm(), a, 1e-12);
  }
  Vec3 sum = Vec3::Zero();
  for (const Vec3& v : m.vertices) {
    EXPECT_NEAR(v.norm(), a * std::sqrt(6.0) / 4.0, 1e-12);
    sum += v;
  }
  EXPECT_LT(sum.norm(), 1e-12);  // centroid at the origin
  EXPECT_GT(m.vertices[0].z(), 0.0);
  for (int i = 1; i < 4; ++i) EXPECT_NEAR(m.vertices[i].z(), -a * std::sqrt(6.0) / 12.0, 1e-12);
}

TEST(Compile, FrameInertiaMatchesClosedForm) {
  const RobotSpec s;
  const Model m = Compile(s);
  // vertices: 4 m_v (2/5 r^2 + 2/3 D^2); rods of length a, radius r with their midpoints at
  // distance a/(2 sqrt 2): a rod's moment about an axis through the centroid, summed over the
  // 6 rods of a regular tetrahedron, is isotropic: 6 m_t ((r^2/2 + (3r^2+a^2)/12 * 2)/3 + (2/3)
  // c^2)
  const double a = s.frame.side_length, r = s.frame.tube_radius, rv = s.frame.vertex_radius;
  const double mv = s.frame.mass * s.frame.vertex_mass_share / 4;
  const double mt = s.frame.mass * (1 - s.frame.vertex_mass_share) / 6;
  const double d2 = 3.0 * a * a / 8.0;
  const double c2 = a * a / 8.0;
  const double vertices = 4 * mv * (0.4 * rv * rv + 2.0 / 3.0 * d2);
  const double rods =
      6 * mt * ((0.5 * r * r + 2 * (3 * r * r + a * a) / 12.0) / 3.0 + 2.0 / 3.0 * c2);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(m.frame_inertia(i, i), vertices + rods, 1e-12);
    for (int j = 0; j < 3; ++j) {
      if (i != j) {
        EXPECT_NEAR(m.frame_inertia(i, j), 0.0, 1e-12);
      }
    }
  }
}

TEST(Compile, GravityFreeStiffnessOfFourTetrahedralSprings) {
  const Model m = Compile(RobotSpec{});
  // K = sum k n n^T + (T/L)(I - n n^T); sum over tetrahedral n of n n^T = 4/3 I
  const double len = m.spring_length_centred, k = m.spring_stiffness;
  const double t = k * (len - m.spring_rest_length);
  const double expected = 4.0 / 3.0 * k + 8.0 / 3.0 * t / len;
  EXPECT_NEAR(m.free_stiffness, expected, 1e-9);
  const Mat3 kk = SpringStiffness(m, Vec3::Zero());
  EXPECT_LT((kk - expected * Mat3::Identity()).norm(), 1e-9);
  EXPECT_NEAR(m.eq4_sphere_hz, std::sqrt(4 * 360.0 / 1.392) / (2 * std::numbers::pi), 1e-12);
  EXPECT_NEAR(m.eq4_frame_hz, std::sqrt(4 * 360.0 / 0.776) / (2 * std::numbers::pi), 1e-12);
}

TEST(Compile, EquilibriumBalancesGravityAndIsSymmetric) {
  const RobotSpec s;
  const Model m = Compile(s);
  const Equilibrium& eq = m.equilibrium;
  const Vec3 net = SpringForceOnSphere(m, eq.sphere_offset) + Vec3(0, 0, -9.81 * s.sphere.mass);
  EXPECT_LT(net.norm(), 1e-9);
  EXPECT_NEAR(eq.sphere_offset.x(), 0.0, 1e-12);
  EXPECT_NEAR(eq.sphere_offset.y(), 0.0, 1e-12);
  EXPECT_GT(eq.sag, 0.0);
  EXPECT_LT(eq.residual_torque.norm(), 1e-9);
  EXPECT_NEAR(eq.spring_tension[1], eq.spring_tension[2], 1e-9);
  EXPECT_NEAR(eq.spring_tension[1], eq.spring_tension[3], 1e-9);
  EXPECT_GT(eq.spring_tension[0], eq.spring_tension[1]);  // the top spring carries the weight
  for (double t : eq.spring_tension) EXPECT_GT(t, 0.0);   // none slack at rest
  // the frame stands on its three soft contacts under the total weight
  EXPECT_NEAR(eq.contact_compression, (0.776 + 1.392) * 9.81 / 3 / s.contact.stiffness, 1e-12);
  EXPECT_GT(eq.floor_clearance, 0.0);  // the sphere hangs clear of the floor
}

TEST(Compile, SlackSpringAddsNoStiffness) {
  const Model m = Compile(RobotSpec{});
  // move the sphere far toward vertex 0: its spring goes slack
  const Vec3 x = 0.8 * (m.spring_length_centred - m.spring_rest_length) * m.mounts[0].u * 2.0;
  const Mat3 k = SpringStiffness(m, x);
  Mat3 expected = Mat3::Zero();
  for (int i = 1; i < kMotors; ++i) {
    const Vec3 d = m.vertices[i] - (x + MountPoint(m.mounts[i], 0.0));
    const double len = d.norm();
    const Vec3 n = d / len;
    const double t = m.spring_stiffness * (len - m.spring_rest_length);
    expected +=
        m.spring_stiffness * n * n.transpose() + t / len * (Mat3::Identity() - n * n.transpose());
  }
  const Vec3 d0 = m.vertices[0] - (x + MountPoint(m.mounts[0], 0.0));
  ASSERT_LT(d0.norm(), m.spring_rest_length);
  EXPECT_LT((k - expected).norm(), 1e-9);
}

TEST(Compile, MountPointsMoveOnTheDisk) {
  const Model m = Compile(RobotSpec{});
  for (const Mount& mount : m.mounts) {
    EXPECT_NEAR(mount.u.dot(mount.w), 0.0, 1e-12);
    for (double th : {0.0, 0.7, -1.9, 2.5}) {
      EXPECT_NEAR((MountPoint(mount, th) - mount.centre).norm(), 0.030, 1e-12);
      // numerical derivative
      const double h = 1e-6;
      const Vec3 num = (MountPoint(mount, th + h) - MountPoint(mount, th - h)) / (2 * h);
      EXPECT_LT((num - MountPointRate(mount, th)).norm(), 1e-8);
    }
    // angle 0 is the rim point nearest the vertex: turning either way lengthens the spring
    EXPECT_GT((MountPoint(mount, 0.0) - MountPoint(mount, 0.5)).dot(mount.u), 0.0);
  }
}

}  // namespace
}  // namespace tetrabot::model
