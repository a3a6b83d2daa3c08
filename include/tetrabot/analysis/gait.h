// What kind of motion a gait is, read off a recorded episode (paper III.A:
// "hopping of the robot, sliding of the vertices, and a combination of both";
// rolling "was not observed"), and the shape of its path on the ground (III.B:
// "a path slightly curved towards the right").
#pragma once
#include <string>
#include <vector>

#include "tetrabot/model/model.h"
#include "tetrabot/sim/episode.h"

namespace tetrabot::analysis {

// The phase of one recorded instant.
enum class GaitPhase {
  kAirborne,  // no vertex touches the ground (a hop)
  kSliding,   // a vertex on the ground moves along it faster than kSlideSpeed
  kResting,   // on the ground, no vertex sliding
  kRolling,   // the frame tilted past the tipping angle (over an edge)
};
// "airborne", "sliding", "resting", "rolling".
const char* ToString(GaitPhase p);

inline constexpr double kSlideSpeed = 0.01;  // m/s, a touching vertex faster than this slides
inline constexpr double kTipTiltDeg = 54.7356103172;  // deg, 90 - atan(1/sqrt 2): over an edge

// The phase of one sample: rolling first (the frame's z tilted by at least
// kTipTiltDeg), then airborne, sliding, resting. Throws nothing.
GaitPhase PhaseOf(const model::Model& model, const sim::Sample& s);

struct GaitShares {
  int samples = 0;      // 1, samples classified
  double airborne = 0;  // 1, share of samples in each phase
  double sliding = 0;
  double resting = 0;
  double rolling = 0;
  // "rolling" when any rolling (> 1 %), else "mixed" when hopping and sliding
  // both exceed 5 %, else "hopping" or "sliding" when that one does, else
  // "stationary"
  std::string label;
};
// Every sample's PhaseOf; "stationary" with zero shares for no samples.
// Throws nothing.
GaitShares ClassifyGait(const model::Model& model, const std::vector<sim::Sample>& samples);

// The path of the frame's centre on the ground, cut into windows of `window_s`:
// the heading of each window's displacement and how it turns.
struct PathShape {
  double length_m = 0;            // summed window displacements
  double net_heading_deg = 0;     // of the whole displacement, from +x
  double curvature_per_m = 0;     // 1/m, heading turned (rad) / length; > 0 curves left, < 0 right
  double turn_deg = 0;            // heading of the last window minus the first, unwrapped
  double heading_spread_deg = 0;  // deg, standard deviation of the window headings
  std::vector<double> window_heading_deg;  // deg, from +x, each window's
};
// Zeros for fewer than 2 samples or window_s <= 0 (s). Throws nothing.
PathShape AnalyzePath(const std::vector<sim::Sample>& samples, double window_s);

}  // namespace tetrabot::analysis
