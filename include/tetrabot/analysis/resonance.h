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
#include <optional>
#include <string>
#include <vector>

#include "tetrabot/analysis/modes.h"
#include "tetrabot/analysis/spectrum.h"
#include "tetrabot/control/controller.h"
#include "tetrabot/model/model.h"
#include "tetrabot/model/paper.h"
#include "tetrabot/sim/episode.h"

namespace tetrabot::analysis {

// A spectrum peak.
struct Peak {
  double frequency_hz = 0;  // Hz, refined as PeakFrequency does
  double amplitude = 0;     // of the largest bin, unit of the signal
};

// The largest peak of `s` within [fmin, fmax] (Hz); zeros if there is none.
// Throws nothing.
Peak DominantPeak(const Spectrum& s, double fmin, double fmax);

// ---------------------------------------------------------------- natural frequencies

// What a natural frequency's mode is: outputs name it by its label, code
// tells kinds apart by this.
enum class NaturalKind {
  kVertical,          // frame fixed: the sphere's translation along z alone
  kHorizontal,        // frame fixed: the sphere's translation across z alone
  kTwist,             // frame fixed: the sphere's rotation about z alone
  kRocking,           // frame fixed: the sphere's rotation about a horizontal axis alone
  kOther,             // frame fixed: any other (mixed) mode, labelled "mode N"
  kVerticalOnGround,  // measured: the sphere's free vertical vibration, robot on the ground
};

// The label outputs print: "vertical", "horizontal", "twist", "rocking",
// "vertical on the ground"; "mode" for kOther (NaturalFrequencies adds the
// number).
const char* ToString(NaturalKind kind);

// The kind a label names: ToString's inverse, and kOther for "mode N" (N a
// number); none for any other text. For readers of results that keep only
// the label (a result.json's natural frequencies). Throws nothing.
std::optional<NaturalKind> NaturalKindFromLabel(const std::string& label);

// Whether the mode turns the sphere (twist, rocking) rather than moving its
// centre. A sweep drives the translations also at twice its frequency (the
// spring drive about offset 0 is even in the angle), the rotations not.
bool IsRotation(NaturalKind kind);

// The kind of a frame-fixed linearised mode of AnalyzeModes: a single
// sphere part along (or about) z or across it; kOther for anything else.
NaturalKind KindOf(const Mode& mode);

struct NaturalFrequency {
  NaturalKind kind = NaturalKind::kOther;
  std::string label;        // ToString(kind), "mode N" for kOther (N from 1, in order)
  std::string source;       // e.g. "linearised, frame fixed: sphere translation z 100%"
  double frequency_hz = 0;  // Hz
};

// The distinct frame-fixed linearised modes of AnalyzeModes (degenerate pairs
// once), then, with `simulate`, the vibration measured on the ground (left
// out when that episode is unhealthy). Throws what AnalyzeModes throws.
std::vector<NaturalFrequency> NaturalFrequencies(const model::Model& model, bool simulate,
                                                 sim::EngineKind engine = sim::EngineKind::kOde);

// How near a frequency must be to count as at a natural frequency (or at a
// half or double of it): |f / (multiple * natural) - 1| <= this. 5 %: the
// tolerance the best-gait experiment's "resonant" verdict and the report
// state. MatchNatural prefers the fundamental when it is this near.
inline constexpr double kNearNaturalTolerance = 0.05;

// Which natural frequency a frequency f is near: f ~ multiple * natural[index].
// The nearest with multiple 1 if it is within kNearNaturalTolerance;
// otherwise the nearest (on a log scale) among multiples 1/2 (f drives the
// mode through its second harmonic), 1 and 2. Natural frequencies <= 0 are
// skipped. Throws nothing.
struct NaturalMatch {
  int index = -1;       // into the natural frequencies; -1 if there are none or f <= 0
  double multiple = 1;  // 1, one of 0.5, 1 and 2
  double ratio = 0;     // 1, f / (multiple * natural[index])
};
NaturalMatch MatchNatural(double f, const std::vector<NaturalFrequency>& natural);

// Whether a match is near in the sense of kNearNaturalTolerance (false for
// no match).
bool IsNear(const NaturalMatch& match);

// ---------------------------------------------------------------- the controller's drive

// The controller's own drive of one motor: its largest term, terms of equal
// frequency summed as phasors (the demo has two at the same frequency on one
// motor), constant terms (C = 0) left out. `motor` in [0, kMotors); the
// controller's genome must match its sines_per_motor (not checked).
struct TermDrive {
  double frequency_hz = 0;  // C / (2 pi); 0 if every term is constant
  double amplitude = 0;     // rad, of the summed phasor
  double phase = 0;         // rad, in [0, 2 pi): x = ... + amplitude sin(C t + phase)
  int terms = 0;            // terms of equation (5) at that frequency
};
TermDrive LargestTerm(const control::Controller& c, int motor);

// The length (m) of spring `motor` at motor angle theta with the bodies held
// in their rest pose (frame at rest, sphere at its static equilibrium,
// unrotated): what the motor alone does to the spring. `motor` in [0,
// kMotors), theta in rad; throws nothing.
double SpringDriveLength(const model::Model& model, int motor, double theta);

// The angle (rad) between spring `motor` at rest (frame at rest, sphere at its
// static equilibrium, motors at 0) and its disk's axis u: the sag's tilt,
// which makes the spring drive first order about offset 0 (slope r sin(tilt)).
// Throws nothing.
double SpringTilt(const model::Model& model, int motor);

// The sphere's centre minus the frame's, in the frame's body axes (m).
// Throws nothing.
model::Vec3 SphereInFrame(const sim::Sample& s);

// What the sag does to the spring drive (see the top of this file): the
// largest tilt of a base spring against its disk's u, and the amplitude
// about offset 0 below which the first-order term r sin(tilt) theta it adds
// exceeds the second-order one, 4 sin(tilt) / (1 + r / L), L the spring
// drive length of a base motor at angle 0. Throws nothing.
struct SagTilt {
  double tilt_rad = 0;               // rad, the largest of the three base springs'
  double first_order_below_rad = 0;  // rad, drive amplitude B about offset 0
};
SagTilt BaseSpringTilt(const model::Model& model);

struct MotorResonance {
  TermDrive term;                   // from the genes
  Peak angle;                       // the simulated motor angle, rad
  Peak spring_drive;                // SpringDriveLength of the simulated angle, m
  Peak spring_length;               // the simulated spring length, m
  Spectrum angle_spectrum;          // rad
  Spectrum spring_drive_spectrum;   // m
  Spectrum spring_length_spectrum;  // m
};

struct DriveOptions {
  sim::EngineKind engine = sim::EngineKind::kOde;  // the physics engine of every episode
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
  std::array<double, 3> sphere_peak_to_peak{};   // m, per frame axis
  std::array<Spectrum, 3> sphere_axis_spectrum;  // m
  Spectrum sphere_spectrum;                      // m
  // the range of the motors' simulated drive (angle peak) frequencies, Hz
  double drive_min_hz = 0;
  double drive_max_hz = 0;
};

// Simulates the controller once (recording every ~5 ms) and takes the
// spectra of its signals after the transient. Throws std::invalid_argument
// if the duration leaves fewer than 1 s after the transient, and what
// sim::RunEpisode throws; an unhealthy episode is data (episode.status), its
// spectra those of what ran.
DriveResult AnalyzeDrive(const model::Model& model, const control::Controller& c,
                         const DriveOptions& options = {});

// ---------------------------------------------------------------- the sweep

// A single-sine controller (sines_per_motor = 1): every motor at offset A,
// amplitude B and frequency f; phases 0 for the top motor 0 and 0, 2 pi / 3,
// 4 pi / 3 for the base motors 1, 2, 3 (a travelling pattern around the base,
// as the paper's "shifted phases"). Hz, rad, rad; throws nothing.
control::Controller SweepController(double frequency_hz, double amplitude, double offset);

// The phase (deg, in [-180, 180]) of motor `motor`'s largest term relative
// to motor 0's, when both are at one frequency (within 1e-9 of it, relative)
// and motor 0's is above 0 Hz; none otherwise (motor 0 itself: 0 deg).
std::optional<double> PhaseRelativeToMotor0Deg(const DriveResult& drive, int motor);

struct SweepOptions {
  sim::EngineKind engine = sim::EngineKind::kOde;  // the physics engine of every episode
  double min_hz = 0.5;     // Hz, the lowest drive frequency
  double max_hz = 8.0;     // Hz, the highest (inclusive)
  double step_hz = 0.1;    // Hz
  double amplitude = 1.0;  // rad, B
  double offset = 0.8;     // rad, A: far from 0, so the spring drive is first order
  double duration = paper::kEpisodeDurationS;  // s, each episode (the paper's, II.C)
  double transient = 2.0;                      // s, left out of the amplitudes and spectra
  int threads = 0;                             // 0: every core. The results do not depend on it.
};

// min, min + step, ... up to max (inclusive, with a tolerance of 1e-9 step),
// Hz. Throws std::invalid_argument unless 0 < min <= max (finite) and step >
// 0, or for more than a million frequencies.
std::vector<double> SweepFrequencies(const SweepOptions& options);

struct SweepPoint {
  double frequency_hz = 0;  // Hz, the drive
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
  double from_hz = 0;     // Hz, first point of the run
  double to_hz = 0;       // Hz, last point of the run
  double peak_hz = 0;     // Hz, where the run's largest value is
  double peak_value = 0;  // that value, unit of the quantity (m for both kinds of band)
};

struct SweepResult {
  std::vector<SweepPoint> points;
  std::vector<SweepBand> distance_bands;   // strongest first
  std::vector<SweepBand> amplitude_bands;  // of sphere_peak_to_peak_m, strongest first
};

// Runs the episodes in parallel (one per frequency, each a pure function of
// its inputs). Throws std::invalid_argument for an empty or malformed range
// (SweepFrequencies), a duration not above the transient or threads < 0
// (ParallelFor); unhealthy
// episodes are points with healthy false.
SweepResult SweepFrequency(const model::Model& model, const SweepOptions& options);

// The bands of `values` (healthy points only) at least half their largest
// value, strongest first. The three vectors have one entry per point (not
// checked). Exposed for tests.
std::vector<SweepBand> Bands(const std::vector<double>& frequency_hz,
                             const std::vector<double>& values, const std::vector<bool>& healthy);

// Where a sweep's figure marks the natural frequencies: every natural
// frequency, and half of every translation's (IsRotation false: the sweep
// drives it through its second harmonic), that lie in [min_hz, max_hz]; in
// the order of `natural`, the fundamental before the half.
struct SweepMarker {
  double frequency_hz = 0;  // Hz
  int index = 0;            // into `natural`
  double multiple = 1;      // 1, 1 or 0.5
};
std::vector<SweepMarker> SweepMarkers(const std::vector<NaturalFrequency>& natural,
                                      const SweepOptions& options);

// ---------------------------------------------------------------- all of it

struct ResonanceOptions {
  DriveOptions drive;
  SweepOptions sweep;
  bool run_sweep = true;
  bool ground_mode = true;  // measure the on-the-ground mode (~0.3 s of simulation)
};

// The inputs a front end may set, and their bounds (the CLI's options).
inline constexpr double kMinDriveDuration = 3.0;    // s: the 2 s transient and 1 s of spectrum
inline constexpr double kMaxDriveDuration = 600.0;  // s
inline constexpr double kMaxSweepHz = 50.0;         // Hz; the analysed samples are 200 Hz
inline constexpr int kMaxSweepPoints = 2000;        // 1, frequencies of one sweep
inline constexpr int kMaxSweepThreads = 1024;       // 1

// Checks what a user sets: the drive's duration, the sweep's threads and,
// with run_sweep, its range and step. Throws io::InputError with one line
// naming the CLI's option, the value and the allowed range (e.g.
// "--sweep-min: 0 is out of range, allowed (0, 50] Hz").
void CheckResonanceOptions(const ResonanceOptions& options);

// With run_sweep, checks the sweep's amplitude against the servo's travel and
// its offset against the servo's range of `model`; throws io::InputError
// like CheckResonanceOptions.
void CheckSweepDrive(const model::Model& model, const ResonanceOptions& options);

struct ResonanceResult {
  std::vector<NaturalFrequency> natural;
  DriveResult drive;
  SweepResult sweep;  // empty without run_sweep
};

// NaturalFrequencies, AnalyzeDrive and, with run_sweep, SweepFrequency. Throws
// what they throw (std::invalid_argument for options they refuse); it does
// not call the Check functions above.
ResonanceResult AnalyzeResonance(const model::Model& model, const control::Controller& c,
                                 const ResonanceOptions& options = {});

}  // namespace tetrabot::analysis
