#include "tetrabot/analysis/modes.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "tetrabot/control/controller.h"
#include "tetrabot/io/error.h"
#include "tetrabot/sim/episode.h"

namespace tetrabot::analysis {
namespace {

using model::Mat3;
using model::Vec3;

Mat3 Rotation(const Vec3& phi) {
  const double a = phi.norm();
  if (a < 1e-300) return Mat3::Identity();
  return Eigen::AngleAxisd(a, phi / a).toRotationMatrix();
}

// springs' elastic energy plus gravity, for a configuration q (see ModesResult)
double Potential(const model::Model& m, const Vec3& sphere_offset, const Eigen::VectorXd& q,
                 bool gravity) {
  const Vec3 xs = sphere_offset + q.segment<3>(0);
  const Mat3 rs = Rotation(q.segment<3>(3));
  Vec3 xf = Vec3::Zero();
  Mat3 rf = Mat3::Identity();
  if (q.size() == 12) {
    xf = q.segment<3>(6);
    rf = Rotation(q.segment<3>(9));
  }
  double v = 0;
  for (int i = 0; i < model::kMotors; ++i) {
    const double len =
        (xf + rf * m.vertices[i] - (xs + rs * model::MountPoint(m.mounts[i], 0.0))).norm();
    const double stretch = len - m.spring_rest_length;
    if (stretch > 0) v += 0.5 * m.spring_stiffness * stretch * stretch;
  }
  if (gravity) {
    const double g = m.spec.simulation.gravity;
    v += g * (m.sphere_mass * xs.z() + m.frame_mass * xf.z());
  }
  return v;
}

// the kinetic energy shares of a mode shape v, by body and motion (the
// coordinate groups of ModesResult: 3 per group, in the order of Motion)
std::vector<ModePart> Parts(const Eigen::VectorXd& v, const Eigen::MatrixXd& mass) {
  const char* axes = "xyz";
  std::vector<ModePart> parts;
  const double total = v.dot(mass * v);
  for (int g = 0; g < v.size() / 3; ++g) {
    const Eigen::Vector3d c = v.segment<3>(3 * g);
    const double e = c.dot(mass.block<3, 3>(3 * g, 3 * g) * c) / total;
    if (e < 0.02) continue;
    // the axis the motion is along (or about)
    std::string axis;
    for (int a = 0; a < 3; ++a) {
      if (std::abs(c[a]) > 0.3 * c.cwiseAbs().maxCoeff()) axis += axes[a];
    }
    parts.push_back({static_cast<Motion>(g), axis, e});
  }
  std::sort(parts.begin(), parts.end(),
            [](const ModePart& a, const ModePart& b) { return a.share > b.share; });
  return parts;
}

// "sphere translation z 97% + frame translation z 3%"
std::string Describe(const std::vector<ModePart>& parts) {
  const char* motions[4] = {"sphere translation", "sphere rotation", "frame translation",
                            "frame rotation"};
  std::string out;
  for (const ModePart& p : parts) {
    char pct[16];
    std::snprintf(pct, sizeof pct, " %.0f%%", 100 * p.share);
    out += (out.empty() ? "" : " + ") + std::string(motions[static_cast<int>(p.motion)]) + " " +
           p.axes + pct;
  }
  return out;
}

std::vector<Mode> Solve(const Eigen::MatrixXd& k, const Eigen::MatrixXd& mass, double zero_tol) {
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(k, mass);
  std::vector<Mode> modes;
  const double top = eig.eigenvalues().cwiseAbs().maxCoeff();
  for (int i = 0; i < k.rows(); ++i) {
    const double lambda = eig.eigenvalues()[i];
    if (lambda < zero_tol * top) continue;  // rigid-body motion of the free pair
    Mode m;
    m.frequency_hz = std::sqrt(lambda) / (2 * std::numbers::pi);
    m.shape = eig.eigenvectors().col(i);
    m.parts = Parts(m.shape, mass);
    m.description = Describe(m.parts);
    modes.push_back(m);
  }
  return modes;
}

Eigen::MatrixXd MassMatrix(const model::Model& m, bool free_frame) {
  const int n = free_frame ? 12 : 6;
  Eigen::MatrixXd mass = Eigen::MatrixXd::Zero(n, n);
  mass.block<3, 3>(0, 0) = m.sphere_mass * Mat3::Identity();
  mass.block<3, 3>(3, 3) = m.sphere_inertia;  // world frame = body frame at rest
  if (free_frame) {
    mass.block<3, 3>(6, 6) = m.frame_mass * Mat3::Identity();
    mass.block<3, 3>(9, 9) = m.frame_inertia;
  }
  return mass;
}

// a free vibration in ODE: the spectrum of `signal` of the recorded samples
MeasuredMode Measure(const model::Model& m, const ModesOptions& o, bool frame_fixed,
                     const sim::EpisodeSettings& base, const char* excitation,
                     double (*signal)(const sim::Sample&)) {
  sim::EpisodeSettings s = base;
  s.engine = o.engine;
  s.frame_fixed = frame_fixed;
  s.duration = o.duration;
  s.record_stride = 1;
  std::vector<sim::Sample> traj;
  const sim::EpisodeResult r = sim::RunEpisode(m, control::ZeroController(1), s, &traj);
  MeasuredMode mm;
  mm.on_ground = !frame_fixed;
  mm.scene = frame_fixed ? "frame fixed" : "on the ground";
  mm.excitation = excitation;
  if (!r.healthy()) {
    mm.excitation += " (unhealthy: " + r.reason + ")";
    return mm;
  }
  std::vector<double> x;
  x.reserve(traj.size());
  for (const sim::Sample& smp : traj) x.push_back(signal(smp));
  mm.spectrum = AmplitudeSpectrum(x, r.dt_s);
  mm.frequency_hz = PeakFrequency(mm.spectrum, 0.3, 50.0);
  return mm;
}

double NearestMode(const std::vector<Mode>& modes, double f) {
  double best = 0;
  for (const Mode& m : modes) {
    if (best == 0 || std::abs(m.frequency_hz - f) < std::abs(best - f)) best = m.frequency_hz;
  }
  return best;
}

}  // namespace

Eigen::MatrixXd PotentialHessian(const model::Model& m, const Vec3& sphere_offset, bool free_frame,
                                 bool gravity) {
  const int n = free_frame ? 12 : 6;
  const double h = 1e-5;  // m or rad: truncation error O(h^2), rounding ~1e-7 of the entries
  Eigen::MatrixXd hess(n, n);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  auto v = [&](int i, double di, int j, double dj) {
    Eigen::VectorXd p = q;
    p[i] += di;
    p[j] += dj;
    return Potential(m, sphere_offset, p, gravity);
  };
  for (int i = 0; i < n; ++i) {
    for (int j = i; j < n; ++j) {
      const double d =
          (v(i, h, j, h) - v(i, h, j, -h) - v(i, -h, j, h) + v(i, -h, j, -h)) / (4 * h * h);
      hess(i, j) = hess(j, i) = d;
    }
  }
  return hess;
}

void CheckModesOptions(const ModesOptions& o) {
  if (!(o.duration >= kMinModesDuration && o.duration <= kMaxModesDuration)) {
    throw io::InputError("--duration: " + std::to_string(o.duration) +
                         " is out of range, allowed [2, 600] s");
  }
}

ModesResult AnalyzeModes(const model::Model& m, const ModesOptions& o) {
  ModesResult r;
  r.eq4_sphere_hz = m.eq4_sphere_hz;
  r.eq4_frame_hz = m.eq4_frame_hz;
  r.reduced_mass_kg = m.sphere_mass * m.frame_mass / (m.sphere_mass + m.frame_mass);

  // (2) linearised: frame fixed with the sphere sagging; both bodies floating
  r.fixed_frame = Solve(PotentialHessian(m, m.equilibrium.sphere_offset, false, true),
                        MassMatrix(m, false), 1e-9);
  r.free_bodies = Solve(PotentialHessian(m, Vec3::Zero(), true, false), MassMatrix(m, true), 1e-6);

  // (3) measured: small free vibrations in ODE
  if (o.simulate) {
    sim::EpisodeSettings fixed;
    fixed.settle = false;
    fixed.sphere_offset = Vec3(0, 0, o.amplitude);
    auto z_rel = [](const sim::Sample& s) { return s.sphere.position.z() - s.frame.position.z(); };
    auto x_rel = [](const sim::Sample& s) { return s.sphere.position.x() - s.frame.position.x(); };
    auto twist = [](const sim::Sample& s) {
      return 2.0 * std::atan2(s.sphere.orientation.z(), s.sphere.orientation.w());
    };
    r.measured.push_back(Measure(m, o, true, fixed, "sphere displaced along z; its z", z_rel));
    fixed.sphere_offset = Vec3(o.amplitude, 0, 0);
    r.measured.push_back(Measure(m, o, true, fixed, "sphere displaced along x; its x", x_rel));
    fixed.sphere_offset = Vec3::Zero();
    // a twist about z of the same order as the displacements: amplitude / radius
    fixed.sphere_angular_velocity =
        Vec3(0, 0,
             o.amplitude / m.spec.sphere.radius * (2 * std::numbers::pi) *
                 r.fixed_frame.back().frequency_hz);
    r.measured.push_back(Measure(m, o, true, fixed, "sphere twisted about z; its angle", twist));
    for (MeasuredMode& mm : r.measured)
      mm.predicted_hz = NearestMode(r.fixed_frame, mm.frequency_hz);

    sim::EpisodeSettings ground;
    ground.settle = true;
    ground.sphere_offset = Vec3(0, 0, o.amplitude);
    r.measured.push_back(
        Measure(m, o, false, ground, "sphere displaced along z; sphere z minus frame z", z_rel));
  }
  return r;
}

}  // namespace tetrabot::analysis
