// Rolling over an edge (paper III.D): the simplified model in which the frame
// tips about one ground edge held fixed (one rotational degree of freedom
// eta) and the central sphere moves in the plane normal to that edge (two
// degrees of freedom), connected by the four springs; and the check of its
// threshold in the full ODE simulation.
//
// Generalised coordinates q = (eta, x_s, z_s): eta (rad) the frame's rotation
// about the edge (0 at rest, positive tipping outward), x_s, z_s (m) the
// sphere centre in the plane normal to the edge (world x and z; the edge is
// the base edge of vertices 2 and 3, parallel to the world y axis at
// x = -a/(2 sqrt 3)). The sphere keeps the frame's orientation (its rotation
// relative to the frame is ignored, as in the paper's eq. 1-3), the servos are
// at 0. With a fixed edge the constraint forces do no work, so Lagrange's
// equations in q need no multipliers: M q'' = Q(q, q'), with the constant
// mass matrix M = diag(I_f + m_f r^2 + I_s, m_s, m_s) and Q the generalised
// forces of gravity, springs and spring damping. While eta = 0 and the
// moment about the edge presses the frame onto the ground, eta stays 0.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "tetrabot/model/model.h"
#include "tetrabot/model/paper.h"
#include "tetrabot/sim/engine.h"

namespace tetrabot::analysis {

struct RollingState {
  Eigen::Vector3d q = Eigen::Vector3d::Zero();   // eta (rad), x_s, z_s (m)
  Eigen::Vector3d qd = Eigen::Vector3d::Zero();  // rad/s, m/s
};

// The simplified model's geometry and dynamics.
class RollingModel {
 public:
  explicit RollingModel(const model::Model& m, bool ground = true);

  // generalised accelerations (rad/s^2, m/s^2, m/s^2)
  Eigen::Vector3d Acceleration(const RollingState& s) const;
  // kinetic + gravitational + elastic energy (J)
  double Energy(const RollingState& s) const;
  // one classic RK4 step of dt (s). None of the members throws.
  void Step(RollingState& s, double dt) const;
  // the rest state: frame on the ground, sphere at its static equilibrium
  RollingState Rest() const;
  // potential energy (J) to turn the frame (and, with `with_sphere`, the
  // sphere carried rigidly with it) from rest to the tipping angle
  double LiftToTip(bool with_sphere) const;

  double tip_angle() const { return tip_angle_; }  // rad: the centroid above the edge
  double beta() const { return beta_; }            // rad: the centroid's angle above the ground
  double pivot_to_centroid() const { return r_; }  // m
  double inertia() const { return inertia_; }      // kg m^2, frame + sphere rotation about the edge

 private:
  Eigen::Vector3d Forces(const RollingState& s) const;  // generalised forces Q
  const model::Model& m_;
  bool ground_;
  Eigen::Vector3d pivot_;                // a point of the edge
  std::vector<Eigen::Vector3d> vertex_;  // vertices relative to the pivot, at rest
  std::vector<Eigen::Vector3d> mount_;   // mount points relative to the sphere centre, at rest
  Eigen::Vector3d centroid_;             // relative to the pivot, at rest
  double r_ = 0, beta_ = 0, tip_angle_ = 0, inertia_ = 0;
};

// The same system with the frame a free planar body (centroid X, Z and
// rotation eta) held at the edge by two Lagrange multipliers, the edge's
// reaction force: M q'' = Q + J^T lambda, J q'' = -J' q' - 2a Phi' - a^2 Phi
// (Baumgarte, a = 20 /s). Coordinates (X, Z, eta, x_s, z_s). Without the
// ground it moves exactly as RollingModel with ground = false (a test), and
// lambda tells what the fixed edge must supply.
class ConstrainedRollingModel {
 public:
  explicit ConstrainedRollingModel(const model::Model& m);
  struct State {
    Eigen::Matrix<double, 5, 1> q, qd;
  };
  // from the reduced model's state
  State From(const RollingState& s) const;
  // eta, x_s, z_s of a state
  RollingState Reduced(const State& s) const;
  // accelerations and the edge's reaction (N, world x and z) on the frame
  void Solve(const State& s, Eigen::Matrix<double, 5, 1>& qdd, Eigen::Vector2d& reaction) const;
  void Step(State& s, double dt) const;

 private:
  const model::Model& m_;
  Eigen::Vector3d pivot_, centroid_;     // world, at rest
  std::vector<Eigen::Vector3d> vertex_;  // relative to the centroid, at rest
  std::vector<Eigen::Vector3d> mount_;   // relative to the sphere centre, at rest
  double inertia_ = 0;                   // frame + sphere rotation about the centroid axis
};

// What the fixed edge must supply while the sphere launched at `speed` in
// direction psi tips the frame (simplified model, no ground): the smallest
// normal reaction (negative: the edge would have to pull the frame down, so
// the robot lifts off) and the largest friction coefficient |tangential| /
// normal while the normal reaction carries at least 10 % of the robot's weight.
// Throws nothing.
struct EdgeDemand {
  double min_normal = 0;    // N
  double max_friction = 0;  // 1
};
struct RollingOptions;
EdgeDemand EdgeReaction(const model::Model& m, double speed, double psi_rad,
                        const RollingOptions& o);

struct RollingOptions {
  double dt = 2e-4;         // s, RK4 step
  double horizon = 1.0;     // s simulated per trial
  int directions = 36;      // directions of the sphere's initial velocity over the full circle
  double max_speed = 10.0;  // m/s, the largest speed tried
  double tolerance = 1e-3;  // m/s, of the bisection
};

struct RollingResult {
  // threshold speed against direction psi (deg, from the horizontal outward
  // direction over the edge, positive upward); infinity where even max_speed
  // does not tip
  std::vector<double> psi_deg;
  std::vector<double> threshold;     // m/s
  double min_threshold = 0;          // m/s, the most favourable direction
  double min_psi_deg = 0;            // deg, that direction
  double min_threshold_half_dt = 0;  // m/s, the same, integrated with dt / 2 (error control)
  // energy bounds: the sphere's kinetic energy equal to the lift of the frame's
  // centroid over the edge, and of both bodies' centres
  double energy_bound_frame = 0;  // m/s
  double energy_bound_both = 0;   // m/s
  double tip_angle_deg = 0;       // deg, the frame's rotation that puts the centroid above the edge
  double paper_threshold = paper::kTippingSpeedMPerS;  // m/s, III.D (1.4)
  EdgeDemand edge;                                     // at the most favourable threshold
};

// The bounds of the options a front end may set.
inline constexpr int kMinRollingDirections = 4;
inline constexpr int kMaxRollingDirections = 3600;
inline constexpr double kMaxRollingDt = 0.002;  // s, of the RK4 step (not the simulation's dt)

// Throws io::InputError with one line naming the CLI's option ("--directions:
// 2 is out of range, allowed [4, 3600]", "--dt: out of range, allowed (0,
// 0.002] s") unless directions and dt are within the bounds above.
void CheckRollingOptions(const RollingOptions& o);

// Whether the sphere launched from rest with velocity `speed` (m/s) in
// direction psi (rad) tips the frame over the edge within the horizon.
bool Tips(const RollingModel& model, double speed, double psi_rad, const RollingOptions& o);

// The threshold against direction, its error control, the energy bounds and
// what the edge must supply. Throws nothing; does not call
// CheckRollingOptions (directions < 1 leaves the curve empty).
RollingResult AnalyzeRolling(const model::Model& m, const RollingOptions& o = {});

// The full ODE check: the sphere given `speed` in direction psi at rest,
// friction mu for both directions; what the frame did.
struct RollingCheck {
  double mu = 0;            // 1, friction both directions
  double speed = 0;         // m/s
  std::string outcome;      // "rolls" (tipped over the edge), else "hops" (the whole
                            // robot left the ground), else "slides" (> 1 cm), else "neither"
  double max_tilt_deg = 0;  // deg, largest rotation of the frame
  double airborne_s = 0;    // s with no frame contact
  double edge_slip = 0;     // m, travel of the edge along the ground while touching it
  bool healthy = true;
};
// Throws io::InputError if mu is outside the spec's range (model::Compile),
// and what sim::RunEpisode throws; a diverging episode is data (healthy).
RollingCheck CheckRollingSimulated(const model::Model& m, double speed, double psi_rad, double mu,
                                   sim::EngineKind engine = sim::EngineKind::kOde);

// Friction enough for the edge to hold in the full simulation's check.
inline constexpr double kHoldingMu = 100.0;  // 1, the top of contact.mu's range

// One check of the threshold in the full simulation.
struct RollingCheckAt {
  double psi_deg = 0;  // deg, the direction (as RollingResult's psi_deg)
  RollingCheck check;
};

// The full simulation at the simplified model's thresholds: the most
// favourable direction, then the one nearest the horizontal push, each with
// the spec's friction and with mu = kHoldingMu (enough for the edge to
// hold); directions whose threshold is infinite are left out. `r` must have
// a non-empty curve; the episodes in `engine`. Throws what
// CheckRollingSimulated throws.
std::vector<RollingCheckAt> CheckThresholdsSimulated(const model::Model& m, const RollingResult& r,
                                                     sim::EngineKind engine = sim::EngineKind::kOde);

}  // namespace tetrabot::analysis
