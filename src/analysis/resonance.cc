#include "tetrabot/analysis/resonance.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

#include "tetrabot/analysis/modes.h"
#include "tetrabot/common/parallel.h"
#include "tetrabot/io/error.h"

namespace tetrabot::analysis {
namespace {

constexpr double kSampleInterval = 0.005;  // s, ~200 Hz: far above any drive or mode

// steps between recorded samples for the model's time step
int RecordStride(double dt) {
  return std::max(1, static_cast<int>(std::lround(kSampleInterval / dt)));
}

std::string Num(double x) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

double PeakToPeak(const std::vector<double>& x) {
  if (x.empty()) return 0.0;
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  return *hi - *lo;
}

// sqrt(sum of squares) of spectra of equal length: a direction-free spectrum of a vector signal
Spectrum PowerSum(const std::array<Spectrum, 3>& s) {
  Spectrum out;
  out.frequency_hz = s[0].frequency_hz;
  out.amplitude.assign(s[0].amplitude.size(), 0.0);
  for (size_t k = 0; k < out.amplitude.size(); ++k) {
    double sum = 0;
    for (const Spectrum& a : s) sum += a.amplitude[k] * a.amplitude[k];
    out.amplitude[k] = std::sqrt(sum);
  }
  return out;
}

// the sphere's relative position per frame axis, samples at t >= transient
std::array<std::vector<double>, 3> SphereSignals(const std::vector<sim::Sample>& traj,
                                                 double transient) {
  std::array<std::vector<double>, 3> x;
  for (const sim::Sample& s : traj) {
    if (s.t < transient) continue;
    const model::Vec3 d = SphereInFrame(s);
    for (int a = 0; a < 3; ++a) x[a].push_back(d[a]);
  }
  return x;
}

SweepPoint RunSweepPoint(const model::Model& m, const SweepOptions& o, double f) {
  sim::EpisodeSettings s;
  s.engine = o.engine;
  s.duration = o.duration;
  s.record_stride = RecordStride(m.spec.simulation.dt);
  std::vector<sim::Sample> traj;
  const sim::EpisodeResult e =
      sim::RunEpisode(m, SweepController(f, o.amplitude, o.offset), s, &traj);
  SweepPoint p;
  p.frequency_hz = f;
  p.healthy = e.healthy();
  if (!p.healthy) return p;
  p.distance_m = e.distance_m;
  const std::array<std::vector<double>, 3> x = SphereSignals(traj, o.transient);
  std::array<Spectrum, 3> spectra;
  const double dt = e.dt_s * s.record_stride;
  for (int a = 0; a < 3; ++a) {
    p.sphere_axis_peak_to_peak_m[a] = PeakToPeak(x[a]);
    p.sphere_peak_to_peak_m = std::max(p.sphere_peak_to_peak_m, p.sphere_axis_peak_to_peak_m[a]);
    spectra[a] = AmplitudeSpectrum(x[a], dt);
  }
  if (!spectra[0].amplitude.empty())
    p.sphere_hz = DominantPeak(PowerSum(spectra), 0.2, 40.0).frequency_hz;
  for (int i = 0; i < model::kMotors; ++i) {
    std::vector<double> angle;
    for (const sim::Sample& smp : traj) {
      if (smp.t >= o.transient) angle.push_back(smp.motor_angle[i]);
    }
    p.motor_peak_to_peak += PeakToPeak(angle) / model::kMotors;
  }
  return p;
}

}  // namespace

Peak DominantPeak(const Spectrum& s, double fmin, double fmax) {
  Peak p;
  p.frequency_hz = PeakFrequency(s, fmin, fmax);
  // the bin PeakFrequency refines: the largest inside the band
  for (size_t k = 1; k + 1 < s.amplitude.size(); ++k) {
    if (s.frequency_hz[k] < fmin || s.frequency_hz[k] > fmax) continue;
    p.amplitude = std::max(p.amplitude, s.amplitude[k]);
  }
  return p;
}

// ---------------------------------------------------------------- natural frequencies

const char* ToString(NaturalKind kind) {
  switch (kind) {
    case NaturalKind::kVertical:
      return "vertical";
    case NaturalKind::kHorizontal:
      return "horizontal";
    case NaturalKind::kTwist:
      return "twist";
    case NaturalKind::kRocking:
      return "rocking";
    case NaturalKind::kOther:
      return "mode";
    case NaturalKind::kVerticalOnGround:
      return "vertical on the ground";
  }
  return "mode";
}

std::optional<NaturalKind> NaturalKindFromLabel(const std::string& label) {
  for (NaturalKind k : {NaturalKind::kVertical, NaturalKind::kHorizontal, NaturalKind::kTwist,
                        NaturalKind::kRocking, NaturalKind::kVerticalOnGround}) {
    if (label == ToString(k)) return k;
  }
  // "mode N", as NaturalFrequencies numbers the others
  const std::string prefix = std::string(ToString(NaturalKind::kOther)) + " ";
  if (label.size() > prefix.size() && label.compare(0, prefix.size(), prefix) == 0 &&
      label.find_first_not_of("0123456789", prefix.size()) == std::string::npos) {
    return NaturalKind::kOther;
  }
  return std::nullopt;
}

bool IsRotation(NaturalKind kind) {
  return kind == NaturalKind::kTwist || kind == NaturalKind::kRocking;
}

NaturalKind KindOf(const Mode& mode) {
  // one part only: a mode that mixes bodies or motions has no short name
  if (mode.parts.size() != 1) return NaturalKind::kOther;
  const ModePart& p = mode.parts[0];
  if (p.motion == Motion::kSphereTranslation) {
    return p.axes == "z" ? NaturalKind::kVertical : NaturalKind::kHorizontal;
  }
  if (p.motion == Motion::kSphereRotation) {
    return p.axes == "z" ? NaturalKind::kTwist : NaturalKind::kRocking;
  }
  return NaturalKind::kOther;
}

std::vector<NaturalFrequency> NaturalFrequencies(const model::Model& m, bool simulate,
                                                 sim::EngineKind engine) {
  ModesOptions o;
  o.simulate = simulate;
  o.engine = engine;
  const ModesResult r = AnalyzeModes(m, o);
  std::vector<NaturalFrequency> out;
  for (size_t k = 0; k < r.fixed_frame.size(); ++k) {
    const Mode& mode = r.fixed_frame[k];
    // a degenerate pair (the two horizontal directions) once
    if (!out.empty() &&
        std::abs(mode.frequency_hz - out.back().frequency_hz) < 1e-3 * out.back().frequency_hz) {
      continue;
    }
    const NaturalKind kind = KindOf(mode);
    const std::string label = kind == NaturalKind::kOther ? "mode " + std::to_string(out.size() + 1)
                                                          : std::string(ToString(kind));
    out.push_back({kind, label, "linearised, frame fixed: " + mode.description, mode.frequency_hz});
  }
  for (const MeasuredMode& mm : r.measured) {
    if (!mm.on_ground || !(mm.frequency_hz > 0)) continue;
    out.push_back({NaturalKind::kVerticalOnGround, ToString(NaturalKind::kVerticalOnGround),
                   "measured, free vibration on the ground: " + mm.excitation, mm.frequency_hz});
  }
  return out;
}

NaturalMatch MatchNatural(double f, const std::vector<NaturalFrequency>& natural) {
  NaturalMatch best;
  if (!(f > 0)) return best;
  auto consider = [&](double multiple) {
    for (size_t i = 0; i < natural.size(); ++i) {
      if (!(natural[i].frequency_hz > 0)) continue;
      const double ratio = f / (multiple * natural[i].frequency_hz);
      if (best.index < 0 || std::abs(std::log(ratio)) < std::abs(std::log(best.ratio))) {
        best = {static_cast<int>(i), multiple, ratio};
      }
    }
  };
  consider(1.0);
  if (IsNear(best)) return best;
  consider(0.5);
  consider(2.0);
  return best;
}

bool IsNear(const NaturalMatch& match) {
  return match.index >= 0 && std::abs(match.ratio - 1) <= kNearNaturalTolerance;
}

// ---------------------------------------------------------------- the controller's drive

TermDrive LargestTerm(const control::Controller& c, int motor) {
  const int n = c.sines_per_motor;
  const double* g = c.genome.data() + c.permutation[motor] * n * control::kParamsPerTerm;
  auto gene = [&](int term, int param) { return g[term * control::kParamsPerTerm + param]; };
  TermDrive best;
  std::vector<bool> used(n, false);
  for (int i = 0; i < n; ++i) {
    const double ci = gene(i, control::kFrequency);
    if (used[i] || !(ci > 0)) continue;
    // every term of this frequency, summed as phasors B e^{iD}
    std::complex<double> sum = 0;
    int terms = 0;
    for (int j = i; j < n; ++j) {
      const double cj = gene(j, control::kFrequency);
      if (used[j] || std::abs(cj - ci) > 1e-9 * std::max(ci, 1.0)) continue;
      used[j] = true;
      sum += std::polar(gene(j, control::kAmplitude), gene(j, control::kPhase));
      ++terms;
    }
    const double amplitude = std::abs(sum);
    if (best.terms == 0 || amplitude > best.amplitude) {
      double phase = std::arg(sum);
      if (phase < 0) phase += 2 * std::numbers::pi;
      best = {ci / (2 * std::numbers::pi), amplitude, phase, terms};
    }
  }
  return best;
}

double SpringDriveLength(const model::Model& m, int motor, double theta) {
  const model::Vec3 mount = m.equilibrium.sphere_offset + model::MountPoint(m.mounts[motor], theta);
  return (m.vertices[motor] - mount).norm();
}

double SpringTilt(const model::Model& m, int motor) {
  const model::Vec3 mount = m.equilibrium.sphere_offset + model::MountPoint(m.mounts[motor], 0.0);
  const model::Vec3 n = (m.vertices[motor] - mount).normalized();
  return std::atan2(n.cross(m.mounts[motor].u).norm(), n.dot(m.mounts[motor].u));
}

SagTilt BaseSpringTilt(const model::Model& m) {
  SagTilt t;
  for (int i = 1; i < model::kMotors; ++i) t.tilt_rad = std::max(t.tilt_rad, SpringTilt(m, i));
  t.first_order_below_rad =
      4 * std::sin(t.tilt_rad) / (1 + m.spec.actuator.disk_radius / SpringDriveLength(m, 1, 0));
  return t;
}

model::Vec3 SphereInFrame(const sim::Sample& s) {
  return s.frame.orientation.conjugate() * (s.sphere.position - s.frame.position);
}

DriveResult AnalyzeDrive(const model::Model& m, const control::Controller& c,
                         const DriveOptions& o) {
  if (!(o.transient >= 0) || !(o.duration - o.transient >= 1.0)) {
    throw std::invalid_argument("AnalyzeDrive: the duration must exceed the transient by 1 s");
  }
  sim::EpisodeSettings s;
  s.engine = o.engine;
  s.duration = o.duration;
  s.frame_fixed = o.frame_fixed;
  s.record_stride = RecordStride(m.spec.simulation.dt);
  std::vector<sim::Sample> traj;
  DriveResult r;
  r.episode = sim::RunEpisode(m, c, s, &traj);
  r.sample_dt = r.episode.dt_s * s.record_stride;
  for (int i = 0; i < model::kMotors; ++i) {
    MotorResonance& mr = r.motors[i];
    mr.term = LargestTerm(c, i);
    std::vector<double> angle, drive, length;
    for (const sim::Sample& smp : traj) {
      if (smp.t < o.transient) continue;
      angle.push_back(smp.motor_angle[i]);
      drive.push_back(SpringDriveLength(m, i, smp.motor_angle[i]));
      length.push_back(smp.spring_length[i]);
    }
    r.samples = static_cast<int>(angle.size());
    mr.angle_spectrum = AmplitudeSpectrum(angle, r.sample_dt);
    mr.spring_drive_spectrum = AmplitudeSpectrum(drive, r.sample_dt);
    mr.spring_length_spectrum = AmplitudeSpectrum(length, r.sample_dt);
    mr.angle = DominantPeak(mr.angle_spectrum, o.fmin, o.fmax);
    mr.spring_drive = DominantPeak(mr.spring_drive_spectrum, o.fmin, o.fmax);
    mr.spring_length = DominantPeak(mr.spring_length_spectrum, o.fmin, o.fmax);
  }
  const std::array<std::vector<double>, 3> x = SphereSignals(traj, o.transient);
  for (int a = 0; a < 3; ++a) {
    r.sphere_peak_to_peak[a] = PeakToPeak(x[a]);
    r.sphere_axis_spectrum[a] = AmplitudeSpectrum(x[a], r.sample_dt);
    r.sphere_axis[a] = DominantPeak(r.sphere_axis_spectrum[a], o.fmin, o.fmax);
  }
  r.sphere_spectrum = PowerSum(r.sphere_axis_spectrum);
  r.sphere = DominantPeak(r.sphere_spectrum, o.fmin, o.fmax);
  r.drive_min_hz = INFINITY;
  for (const MotorResonance& mr : r.motors) {
    r.drive_min_hz = std::min(r.drive_min_hz, mr.angle.frequency_hz);
    r.drive_max_hz = std::max(r.drive_max_hz, mr.angle.frequency_hz);
  }
  return r;
}

std::optional<double> PhaseRelativeToMotor0Deg(const DriveResult& d, int motor) {
  const double f0 = d.motors[0].term.frequency_hz, fi = d.motors[motor].term.frequency_hz;
  if (!(f0 > 0 && std::abs(fi - f0) <= 1e-9 * f0)) return std::nullopt;
  // in [-180, 180]; 180 / pi is the double 57.29577951308232
  constexpr double kRadToDeg = 180 / std::numbers::pi;
  return std::remainder(d.motors[motor].term.phase - d.motors[0].term.phase, 2 * std::numbers::pi) *
         kRadToDeg;
}

// ---------------------------------------------------------------- the sweep

control::Controller SweepController(double f, double amplitude, double offset) {
  control::Controller c;
  c.sines_per_motor = 1;
  c.genome.assign(control::GenomeLength(1), 0.0);
  for (int i = 0; i < model::kMotors; ++i) {
    c.genome[control::GeneIndex(1, i, 0, control::kOffset)] = offset;
    c.genome[control::GeneIndex(1, i, 0, control::kAmplitude)] = amplitude;
    c.genome[control::GeneIndex(1, i, 0, control::kFrequency)] = 2 * std::numbers::pi * f;
    c.genome[control::GeneIndex(1, i, 0, control::kPhase)] =
        i == 0 ? 0.0 : 2 * std::numbers::pi * (i - 1) / 3.0;
  }
  return c;
}

std::vector<double> SweepFrequencies(const SweepOptions& o) {
  if (!(o.min_hz > 0) || !(o.max_hz >= o.min_hz) || !(o.step_hz > 0) || !std::isfinite(o.max_hz)) {
    throw std::invalid_argument("SweepFrequencies: need 0 < min <= max and step > 0");
  }
  const double n = std::floor((o.max_hz - o.min_hz) / o.step_hz + 1e-9);
  if (n > 1e6) throw std::invalid_argument("SweepFrequencies: more than a million frequencies");
  std::vector<double> f;
  for (int k = 0; k <= static_cast<int>(n); ++k) f.push_back(o.min_hz + k * o.step_hz);
  return f;
}

std::vector<SweepBand> Bands(const std::vector<double>& f, const std::vector<double>& v,
                             const std::vector<bool>& healthy) {
  double top = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    if (healthy[i]) top = std::max(top, v[i]);
  }
  std::vector<SweepBand> bands;
  if (!(top > 0)) return bands;
  for (size_t i = 0; i < v.size();) {
    if (!healthy[i] || v[i] < 0.5 * top) {
      ++i;
      continue;
    }
    SweepBand b{f[i], f[i], f[i], v[i]};
    for (; i < v.size() && healthy[i] && v[i] >= 0.5 * top; ++i) {
      b.to_hz = f[i];
      if (v[i] > b.peak_value) {
        b.peak_value = v[i];
        b.peak_hz = f[i];
      }
    }
    bands.push_back(b);
  }
  std::stable_sort(bands.begin(), bands.end(), [](const SweepBand& a, const SweepBand& b) {
    return a.peak_value > b.peak_value;
  });
  return bands;
}

SweepResult SweepFrequency(const model::Model& m, const SweepOptions& o) {
  if (!(o.transient >= 0) || !(o.duration > o.transient)) {
    throw std::invalid_argument("SweepFrequency: the duration must exceed the transient");
  }
  const std::vector<double> f = SweepFrequencies(o);
  SweepResult r;
  r.points.resize(f.size());
  // one episode per task, each written to its own slot: the same results on any number of threads
  ParallelFor(static_cast<int>(f.size()), o.threads,
              [&](int i) { r.points[i] = RunSweepPoint(m, o, f[i]); });
  std::vector<double> distance, amplitude;
  std::vector<bool> healthy;
  for (const SweepPoint& p : r.points) {
    distance.push_back(p.distance_m);
    amplitude.push_back(p.sphere_peak_to_peak_m);
    healthy.push_back(p.healthy);
  }
  r.distance_bands = Bands(f, distance, healthy);
  r.amplitude_bands = Bands(f, amplitude, healthy);
  return r;
}

std::vector<SweepMarker> SweepMarkers(const std::vector<NaturalFrequency>& natural,
                                      const SweepOptions& o) {
  std::vector<SweepMarker> out;
  for (size_t i = 0; i < natural.size(); ++i) {
    for (double multiple : {1.0, 0.5}) {
      const double f = multiple * natural[i].frequency_hz;
      if (f < o.min_hz || f > o.max_hz) continue;
      // halves of the sphere's translations only (what the sweep's second harmonic drives)
      if (multiple == 0.5 && IsRotation(natural[i].kind)) continue;
      out.push_back({f, static_cast<int>(i), multiple});
    }
  }
  return out;
}

// ---------------------------------------------------------------- all of it

void CheckResonanceOptions(const ResonanceOptions& o) {
  const double duration = o.drive.duration;
  if (!(duration >= kMinDriveDuration && duration <= kMaxDriveDuration)) {
    throw io::InputError("--duration: " + Num(duration) + " is out of range, allowed [" +
                         Num(kMinDriveDuration) + ", " + Num(kMaxDriveDuration) + "] s");
  }
  const int threads = o.sweep.threads;
  if (threads < 0 || threads > kMaxSweepThreads) {
    throw io::InputError("--threads: " + std::to_string(threads) +
                         " is out of range, allowed [0, " + std::to_string(kMaxSweepThreads) +
                         "] (0: every core)");
  }
  if (!o.run_sweep) return;
  const SweepOptions& w = o.sweep;
  if (!(w.min_hz > 0 && w.min_hz <= kMaxSweepHz)) {
    throw io::InputError("--sweep-min: " + Num(w.min_hz) + " is out of range, allowed (0, " +
                         Num(kMaxSweepHz) + "] Hz");
  }
  if (!(w.max_hz > 0 && w.max_hz <= kMaxSweepHz)) {
    throw io::InputError("--sweep-max: " + Num(w.max_hz) + " is out of range, allowed (0, " +
                         Num(kMaxSweepHz) + "] Hz");
  }
  if (!(w.min_hz < w.max_hz)) {
    throw io::InputError("--sweep-min: " + Num(w.min_hz) + " Hz must be below --sweep-max " +
                         Num(w.max_hz) + " Hz");
  }
  if (!(w.step_hz > 0)) {
    throw io::InputError("--sweep-step: " + Num(w.step_hz) + " must be > 0 Hz");
  }
  // as SweepFrequencies counts them
  const double points = std::floor((w.max_hz - w.min_hz) / w.step_hz + 1e-9) + 1;
  if (points > kMaxSweepPoints) {
    char n[32];
    std::snprintf(n, sizeof n, "%.0f", points);
    throw io::InputError("--sweep-step: " + Num(w.step_hz) + " Hz gives " + n +
                         " frequencies, at most " + std::to_string(kMaxSweepPoints));
  }
}

void CheckSweepDrive(const model::Model& m, const ResonanceOptions& o) {
  if (!o.run_sweep) return;
  const model::ActuatorSpec& s = m.spec.actuator;
  const double span = s.angle_max - s.angle_min;
  const SweepOptions& w = o.sweep;
  if (!(w.amplitude >= 0 && w.amplitude <= span)) {
    throw io::InputError("--sweep-amplitude: " + Num(w.amplitude) +
                         " is out of range, allowed [0, " + Num(span) +
                         "] rad (the servo's travel)");
  }
  if (!(w.offset >= s.angle_min && w.offset <= s.angle_max)) {
    throw io::InputError("--sweep-offset: " + Num(w.offset) + " is out of range, allowed [" +
                         Num(s.angle_min) + ", " + Num(s.angle_max) + "] rad (the servo's range)");
  }
}

ResonanceResult AnalyzeResonance(const model::Model& m, const control::Controller& c,
                                 const ResonanceOptions& o) {
  ResonanceResult r;
  r.natural = NaturalFrequencies(m, o.ground_mode, o.drive.engine);
  r.drive = AnalyzeDrive(m, c, o.drive);
  if (o.run_sweep) r.sweep = SweepFrequency(m, o.sweep);
  return r;
}

}  // namespace tetrabot::analysis
