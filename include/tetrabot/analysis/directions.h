// Directions of travel by motor permutation (paper III.B): "by permutating the
// motor assignments, movement in three directions spaced by 120 degrees can be
// generated from one controller".
#pragma once

#include <vector>

#include "tetrabot/control/controller.h"
#include "tetrabot/model/model.h"
#include "tetrabot/sim/engine.h"

namespace tetrabot::analysis {

struct DirectionRun {
  control::Permutation permutation;  // motor i driven by the controller's channel permutation[i]
  bool healthy = true;
  double distance_m = 0;               // m, horizontal, frame centre
  double heading_deg = 0;              // direction of travel, world, from +x
  double yaw_deg = 0;                  // change of the frame's heading
  std::vector<double> path_x, path_y;  // m, the frame centre, relative to the start
};

struct DirectionsResult {
  std::vector<DirectionRun> runs;  // the three base rotations first
  // heading of rotation k+1 minus rotation k (deg, folded to (-180, 180]), k = 0, 1, 2 (cyclic);
  // 120 or -120 each when the claim holds
  std::vector<double> gaps_deg;
};

// The longest episode a front end may ask for (s).
inline constexpr double kMaxDirectionsDuration = 3600.0;

// Throws io::InputError ("--duration: out of range, allowed (0, 3600] s", the
// CLI's option) unless 0 < duration <= kMaxDirectionsDuration.
void CheckDirectionsDuration(double duration_s);

// The three rotations of the base motors (top motor 0 fixed), or with `all`
// every one of the 24 permutations after them. `duration` in s. Throws what
// sim::RunEpisode throws; an unhealthy run is data (healthy false). It does
// not call CheckDirectionsDuration. The episodes in `engine`.
DirectionsResult AnalyzeDirections(const model::Model& model, const control::Controller& c,
                                   double duration, bool all,
                                   sim::EngineKind engine = sim::EngineKind::kOde);

// a - b folded to (-180, 180] degrees. Throws nothing.
double AngleDifference(double a_deg, double b_deg);

}  // namespace tetrabot::analysis
