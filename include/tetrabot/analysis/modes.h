// Vibration modes of the central sphere on its springs (paper II.A, eq. 4),
// three ways: the paper's formula as printed; the linearised model of the
// compiled robot about its static equilibrium; and frequencies measured in the
// ODE simulation from small free vibrations.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "tetrabot/analysis/spectrum.h"
#include "tetrabot/model/model.h"

namespace tetrabot::analysis {

struct Mode {
  double frequency_hz = 0;
  Eigen::VectorXd shape;     // generalised coordinates (see ModesResult), mass-normalised
  std::string description;   // e.g. "sphere translation z 100%"
};

// One free vibration simulated in ODE.
struct MeasuredMode {
  std::string scene;         // "frame fixed" or "on the ground"
  std::string excitation;    // what was displaced, and which signal was analysed
  double frequency_hz = 0;   // spectrum peak
  double predicted_hz = 0;   // the nearest linearised mode (frame fixed), 0 if none
  Spectrum spectrum;         // for the figure
};

struct ModesResult {
  // (1) equation (4) as printed: sqrt(4k/m_s), sqrt(4k/m_f)
  double eq4_sphere_hz = 0;
  double eq4_frame_hz = 0;
  // (2) linearised about the static equilibrium. Coordinates: sphere
  // translation x, y, z (m), sphere rotation vector x, y, z (rad), then for
  // `free` the same for the frame.
  std::vector<Mode> fixed_frame;   // 6 modes: frame held, gravity on, sphere sagging
  std::vector<Mode> free_bodies;   // 6 non-rigid modes: both bodies floating, no gravity
  double reduced_mass_kg = 0;      // m_s m_f / (m_s + m_f), the mass of free relative translation
  // (3) measured in the simulation
  std::vector<MeasuredMode> measured;
};

struct ModesOptions {
  bool simulate = true;      // also measure in ODE (part 3)
  double duration = 20.0;    // s of each free vibration
  double amplitude = 0.001;  // m, initial displacement of the sphere
};

ModesResult AnalyzeModes(const model::Model& model, const ModesOptions& options = {});

// The Hessian of the springs' potential energy (plus gravity) about a
// configuration, by central differences: exposed for tests. `free_frame`
// adds the frame's 6 coordinates.
Eigen::MatrixXd PotentialHessian(const model::Model& model, const model::Vec3& sphere_offset,
                                 bool free_frame, bool gravity);

}  // namespace tetrabot::analysis
