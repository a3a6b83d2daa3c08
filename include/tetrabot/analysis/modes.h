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
#include "tetrabot/sim/engine.h"

namespace tetrabot::analysis {

// What moves in a mode: one body's translation or rotation.
enum class Motion { kSphereTranslation, kSphereRotation, kFrameTranslation, kFrameRotation };

// One body's share of a mode.
struct ModePart {
  Motion motion = Motion::kSphereTranslation;
  std::string axes;  // the axes it is along (or about), each within 30 % of the largest: "z", "xy"
  double share = 0;  // 1, of the mode's kinetic energy
};

struct Mode {
  double frequency_hz = 0;      // Hz
  Eigen::VectorXd shape;        // generalised coordinates (see ModesResult), mass-normalised
  std::vector<ModePart> parts;  // those with at least 2 % of the kinetic energy, largest first
  std::string description;      // the parts as text, e.g. "sphere translation z 100%"
};

// One free vibration simulated in ODE.
struct MeasuredMode {
  bool on_ground = false;   // the robot on the ground; else the frame held fixed
  std::string scene;        // "on the ground" or "frame fixed", for outputs
  std::string excitation;   // what was displaced, and which signal was analysed
  double frequency_hz = 0;  // Hz, spectrum peak; 0 when the episode was unhealthy
  double predicted_hz = 0;  // Hz, the nearest linearised mode (frame fixed), 0 if none
  Spectrum spectrum;        // of the analysed signal (m or rad), for the figure
};

struct ModesResult {
  // (1) equation (4) as printed: sqrt(4k/m_s), sqrt(4k/m_f)
  double eq4_sphere_hz = 0;  // Hz
  double eq4_frame_hz = 0;   // Hz
  // (2) linearised about the static equilibrium. Coordinates: sphere
  // translation x, y, z (m), sphere rotation vector x, y, z (rad), then for
  // `free` the same for the frame.
  std::vector<Mode> fixed_frame;  // 6 modes: frame held, gravity on, sphere sagging
  std::vector<Mode> free_bodies;  // 6 non-rigid modes: both bodies floating, no gravity
  double reduced_mass_kg = 0;     // m_s m_f / (m_s + m_f), the mass of free relative translation
  // (3) measured in the simulation
  std::vector<MeasuredMode> measured;
};

struct ModesOptions {
  bool simulate = true;      // also measure in the engine (part 3)
  sim::EngineKind engine = sim::EngineKind::kOde;  // the physics engine of every episode

  double duration = 20.0;    // s of each free vibration
  double amplitude = 0.001;  // m, initial displacement of the sphere
};

// The bounds of the free vibrations' duration a front end may set (s).
inline constexpr double kMinModesDuration = 2.0;
inline constexpr double kMaxModesDuration = 600.0;

// Throws io::InputError ("--duration: 1.000000 is out of range, allowed [2,
// 600] s", the CLI's option) unless the duration is within the bounds above.
void CheckModesOptions(const ModesOptions& options);

// All three parts. Throws what sim::RunEpisode throws (with `simulate`); an
// unhealthy free vibration is data (a MeasuredMode with frequency 0 and the
// reason in its excitation). It does not call CheckModesOptions.
ModesResult AnalyzeModes(const model::Model& model, const ModesOptions& options = {});

// The Hessian of the springs' potential energy (plus gravity) about a
// configuration, by central differences: exposed for tests. `free_frame`
// adds the frame's 6 coordinates. Units: J/m^2, J/(m rad), J/rad^2. Throws
// nothing.
Eigen::MatrixXd PotentialHessian(const model::Model& model, const model::Vec3& sphere_offset,
                                 bool free_frame, bool gravity);

}  // namespace tetrabot::analysis
