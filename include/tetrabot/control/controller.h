// The open-loop sine-sum controller of equation (5) and its genome.
//
// Each motor's set point is x(t) = sum_{i=1..n} (A_i + B_i sin(C_i t + D_i)):
// A offset (rad), B amplitude (rad), C frequency (rad/s), D phase (rad).
//
// Genome layout (L = 4 * m * n doubles, m = 4 motors, equation (6)):
//   gene[(motor * n + term) * 4 + param], param 0 = A, 1 = B, 2 = C, 3 = D,
// i.e. motor-major, then term, then A, B, C, D.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "tetrabot/model/model.h"

namespace tetrabot::control {

inline constexpr int kParamsPerTerm = 4;   // A, B, C, D
enum Param : int { kOffset = 0, kAmplitude = 1, kFrequency = 2, kPhase = 3 };

// Number of genes for n sines per motor: L = 4 * m * n.
constexpr int GenomeLength(int sines_per_motor) {
  return kParamsPerTerm * model::kMotors * sines_per_motor;
}
// Index of one gene in the genome.
constexpr int GeneIndex(int sines_per_motor, int motor, int term, int param) {
  return (motor * sines_per_motor + term) * kParamsPerTerm + param;
}

// motor i is driven by controller channel permutation[i]
using Permutation = std::array<int, model::kMotors>;
inline constexpr Permutation kIdentityPermutation{0, 1, 2, 3};

// A sine-sum controller: n terms per motor and an optional motor permutation
// (the paper's way to get three directions 120 degrees apart).
struct Controller {
  int sines_per_motor = 1;
  std::vector<double> genome;              // length GenomeLength(sines_per_motor)
  Permutation permutation = kIdentityPermutation;

  // Set point of `motor` at time t (rad), equation (5).
  double SetPoint(int motor, double t) const {
    const int channel = permutation[motor];
    const double* g = genome.data() + channel * sines_per_motor * kParamsPerTerm;
    double x = 0.0;
    for (int i = 0; i < sines_per_motor; ++i, g += kParamsPerTerm) {
      x += g[kOffset] + g[kAmplitude] * std::sin(g[kFrequency] * t + g[kPhase]);
    }
    return x;
  }
};

// Throws io::InputError (naming `source`) if the genome length does not match,
// a gene is not finite, a frequency is negative, or the permutation is not a
// permutation of 0..3.
void Validate(const Controller& c, const std::string& source);

// The controller of a bare genome (this layout; identity permutation), its
// sines per motor from its length L = 16 n. Throws io::InputError naming
// `source` unless L is a positive multiple of 16 and Validate passes.
Controller ControllerOfGenome(std::vector<double> genome, const std::string& source);

// Throws io::InputError (naming `source`, the motor and term, and the
// allowed range) if a sine of `c` is too fast for the time step `dt`: each
// must take 8 steps a period (frequency dt <= pi/4), the rule
// model::CheckTimeStep applies to the genome's bounds.
void CheckResolvedAt(const Controller& c, double dt, const std::string& source);

// Lower and upper bounds of every gene from the robot's genome spec.
struct GenomeBounds {
  std::vector<double> lower;
  std::vector<double> upper;
};
GenomeBounds Bounds(const model::GenomeSpec& spec, int sines_per_motor);

// The top motor (motor 0) idle: its offsets A and amplitudes B of every term
// get the zero-width bounds [0, 0] (its C and D keep theirs and do nothing).
// Such a gait keeps the robot's 3-fold symmetry about the vertical, so its
// cyclic permutations of the base motors turn it by 120 degrees (README
// "Directions by permutation"). Every optimiser draws and mutates within the
// bounds, so the genomes it makes have these genes exactly 0.
void HoldTopMotorIdle(GenomeBounds& bounds, int sines_per_motor);

// Whether motor 0's set point is 0 at all times: every term's A and B are 0.
bool TopMotorIdle(const Controller& c);

// Parses "1,2,0,3" (a permutation of 0..3); throws io::InputError.
Permutation ParsePermutation(const std::string& text, const std::string& source);

// A controller of all-zero genes: every motor held at angle 0.
Controller ZeroController(int sines_per_motor);

}  // namespace tetrabot::control
