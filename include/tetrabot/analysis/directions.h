// Directions of travel by motor permutation (paper III.B): "by permutating the
// motor assignments, movement in three directions spaced by 120 degrees can be
// generated from one controller".
#pragma once

#include <vector>

#include "tetrabot/control/controller.h"
#include "tetrabot/model/model.h"

namespace tetrabot::analysis {

struct DirectionRun {
  control::Permutation permutation;
  bool healthy = true;
  double distance_m = 0;
  double heading_deg = 0;     // direction of travel, world, from +x
  double yaw_deg = 0;         // change of the frame's heading
  std::vector<double> path_x, path_y;  // m, the frame centre, relative to the start
};

struct DirectionsResult {
  std::vector<DirectionRun> runs;   // the three base rotations first
  // heading of rotation k+1 minus rotation k (deg, folded to (-180, 180]), k = 0, 1, 2 (cyclic);
  // 120 or -120 each when the claim holds
  std::vector<double> gaps_deg;
};

// The three rotations of the base motors (top motor 0 fixed), or with `all`
// every one of the 24 permutations after them. `duration` in s.
DirectionsResult AnalyzeDirections(const model::Model& model, const control::Controller& c,
                                   double duration, bool all);

// a - b folded to (-180, 180] degrees
double AngleDifference(double a_deg, double b_deg);

}  // namespace tetrabot::analysis
