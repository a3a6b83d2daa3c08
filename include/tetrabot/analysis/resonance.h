// Resonance (paper III.A): "the fittest controller evolved actuates the motors
// close to a natural frequency of the structure with shifted phases". Two
// parts: the frequencies at which a given controller drives the robot
// (its genes, the simulated motor angles, the spring lengths, the sphere's
// motion relative to the frame) beside the natural frequencies of `modes`;
// and a sweep of a single-sine controller's frequency across the band (a
// frequency response: distance travelled and sphere amplitude against drive
// frequency).
//
// The disk geometry: angle 0 is the mount point nearest the vertex, and the
// spring's length is about L - r cos(theta) (exactly sqrt((D - r cos)^2 +
// (r sin)^2) for a spring along the disk's axis u, D = L(0) + r). A drive
// theta = B sin(wt) about offset 0 then changes the length at 2w (cos is
// even); one about a large offset A at w (first order, r sin(A) B). Two
// things spoil the 2w of a drive about 0:
//  - the sphere's sag tilts the three base springs by ~6 degrees against
//    their disks' u, which adds a first-order term r sin(tilt) theta at w; it
//    is the larger below B ~ 4 sin(tilt) / (1 + r/L) ~ 0.38 rad (the top
//    spring is along its u and stays at 2w);
//  - the mount point moves sideways, r sin(theta), at w, which shakes the
//    sphere at the drive frequency, so the simulated spring lengths mostly
//    follow the sphere at w.
// Hence both are reported: the "spring drive" (the length the motor alone
// imposes, bodies held in their rest pose) and the simulated spring length.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "tetrabot/analysis/spectrum.h"
#include "tetrabot/control/controller.h"
#include "tetrabot/model/model.h"
#include "tetrabot/model/paper.h"
#include "tetrabot/sim/episode.h"

namespace tetrabot::analysis {

// A spectrum peak.
struct Peak {
  double frequency_hz = 0;  // refined as PeakFrequency does
  double amplitude = 0;     // of the largest bin, unit of the signal
};

// The largest peak of `s` within [fmin, fmax]; zeros if there is none.
Peak DominantPeak(const Spectrum& s, double fmin, double fmax);

// ---------------------------------------------------------------- natural frequencies

struct NaturalFrequency {
  std::string label;   // "vertical", "horizontal", "twist", "rocking", "vertical on the ground"
  std::string source;  // e.g. "linearised, frame fixed: sphere translation z 100%"
  double frequency_hz = 0;
};

// The distinct frame-fixed linearised modes of AnalyzeModes (degenerate pairs
// once), then, with `simulate`, the vibration measured on the ground.
std::vector<NaturalFrequency> NaturalFrequencies(const model::Model& model, bool simulate);

// Which natural frequency a frequency f is near: f ~ multiple * natural[index].
// The nearest with multiple 1 if it is within 10 %; otherwise the nearest
// (on a log scale) among multiples 1/2 (f drives the mode through its second
// harmonic), 1 and 2.
struct NaturalMatch {
  int index = -1;       // into the natural frequencies; -1 if there are none or f <= 0
  double multiple = 1;  // 0.5, 1 or 2
  double ratio = 0;     // f / (multiple * natural[index])
};
NaturalMatch MatchNatural(double f, const std::vector<NaturalFrequency>& natural);

// ---------------------------------------------------------------- the controller's drive

// The controller's own drive of one motor: its largest term, terms of equal
// frequency summed as phasors (the demo has two at the same frequency on one
// motor), constant terms (C = 0) left out.
struct TermDrive {
  double frequency_hz = 0;  // C / (2 pi); 0 if every term is constant
  double amplitude = 0;     // rad, of the summed phasor
  double phase = 0;         // rad, in [0, 2 pi): x = ... + amplitude sin(C t + phase)
  int terms = 0;            // terms of equation (5) at that frequency
};
TermDrive LargestTerm(const control::Controller& c, int motor);

// The length (m) of spring `motor` at motor angle theta with the bodies held
// in their rest pose (frame at rest, sphere at its static equilibrium,
// unrotated): what the motor alone does to the spring.
double SpringDriveLength(const model::Model& model, int motor, double theta);

// The angle (rad) between spring `motor` at rest (frame at rest, sphere at its
// static equilibrium, motors at 0) and its disk's axis u: the sag's tilt,
// which makes the spring drive first order about offset 0 (slope r sin(tilt)).
double SpringTilt(const model::Model& model, int motor);

// The sphere's centre minus the frame's, in the frame's body axes (m).
model::Vec3 SphereInFrame(const sim::Sample& s);

struct MotorResonance {
  TermDrive term;      // from the genes
  Peak angle;          // the simulated motor angle, rad
  Peak spring_drive;   // SpringDriveLength of the simulated angle, m
  Peak spring_length;  // the simulated spring length, m
  Spectrum angle_spectrum;
  Spectrum spring_drive_spectrum;
  Spectrum spring_length_spectrum;
};

struct DriveOptions {
  double duration = paper::kEpisodeDurationS;  // s, the controller's episode (the paper's, II.C)
  double transient = 2.0;                      // s, left out of every spectrum and amplitude
  double fmin = 0.2;                           // Hz, where peaks are searched
  double fmax = 40.0;                          // Hz
  bool frame_fixed = false;  // hold the frame (for tests); the robot stands on the ground otherwise
};

struct DriveResult {
  sim::EpisodeResult episode;  // the controller's episode (distance, health)
  double sample_dt = 0;        // s, between the analysed samples
  int samples = 0;             // after the transient
  std::array<MotorResonance, model::kMotors> motors;
  std::array<Peak, 3> sphere_axis;  // the sphere relative to the frame, frame axes x, y, z; m
  Peak sphere;                      // of the three axes' spectra summed in power
  std::array<double, 3> sphere_peak_to_peak{};  // m, per frame axis
  std::array<Spectrum, 3> sphere_axis_spectrum;
  Spectrum sphere_spectrum;
};

// Simulates the controller once (recording every ~5 ms) and takes the
// spectra of its signals after the transient. Throws std::invalid_argument
// if the duration leaves fewer than 1 s after the transient.
DriveResult AnalyzeDrive(const model::Model& model, const control::Controller& c,
                         const DriveOptions& options = {});

// ---------------------------------------------------------------- the sweep

// A single-sine controller (sines_per_motor = 1): every motor at offset A,
// amplitude B and frequency f; phases 0 for the top motor 0 and 0, 2 pi / 3,
// 4 pi / 3 for the base motors 1, 2, 3 (a travelling pattern around the base,
// as the paper's "shifted phases").
control::Controller SweepController(double frequency_hz, double amplitude, double offset);

struct SweepOptions {
  double min_hz = 0.5;
  double max_hz = 8.0;
  double step_hz = 0.1;
  double amplitude = 1.0;  // rad, B
  double offset = 0.8;     // rad, A: far from 0, so the spring drive is first order
  double duration = paper::kEpisodeDurationS;  // s, each episode (the paper's, II.C)
  double transient = 2.0;                      // s, left out of the amplitudes and spectra
  int threads = 0;                             // 0: every core. The results do not depend on it.
};

// min, min + step, ... up to max (inclusive, with a tolerance of 1e-9 step).
std::vector<double> SweepFrequencies(const SweepOptions& options);

struct SweepPoint {
  double frequency_hz = 0;
  bool healthy = true;
  double distance_m = 0;                               // in the episode (0 when unhealthy)
  double sphere_peak_to_peak_m = 0;                    // the largest of the three below
  std::array<double, 3> sphere_axis_peak_to_peak_m{};  // relative to the frame, frame axes
  double sphere_hz = 0;           // dominant frequency of the sphere's relative motion
  double motor_peak_to_peak = 0;  // rad, simulated angle, mean over the motors
};

// A run of consecutive healthy sweep points where a quantity is at least half
// its largest value over the sweep.
struct SweepBand {
  double from_hz = 0;
  double to_hz = 0;
  double peak_hz = 0;
  double peak_value = 0;
};

struct SweepResult {
  std::vector<SweepPoint> points;
  std::vector<SweepBand> distance_bands;   // strongest first
  std::vector<SweepBand> amplitude_bands;  // of sphere_peak_to_peak_m, strongest first
};

// Runs the episodes in parallel (one per frequency, each a pure function of
// its inputs). Throws std::invalid_argument for an empty or malformed range.
SweepResult SweepFrequency(const model::Model& model, const SweepOptions& options);

// The bands of `values` (healthy points only) at least half their largest
// value, strongest first. Exposed for tests.
std::vector<SweepBand> Bands(const std::vector<double>& frequency_hz,
                             const std::vector<double>& values, const std::vector<bool>& healthy);

// ---------------------------------------------------------------- all of it

struct ResonanceOptions {
  DriveOptions drive;
  SweepOptions sweep;
  bool run_sweep = true;
  bool ground_mode = true;  // measure the on-the-ground mode (~0.3 s of simulation)
};

struct ResonanceResult {
  std::vector<NaturalFrequency> natural;
  DriveResult drive;
  SweepResult sweep;  // empty without run_sweep
};

ResonanceResult AnalyzeResonance(const model::Model& model, const control::Controller& c,
                                 const ResonanceOptions& options = {});

}  // namespace tetrabot::analysis
