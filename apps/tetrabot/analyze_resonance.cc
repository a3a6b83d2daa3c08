// tetrabot analyze resonance: the frequencies at which a controller drives the
// robot beside its natural frequencies (paper III.A), and the frequency
// response of a single-sine controller swept across the band.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>

#include "analyze_common.h"
#include "tetrabot/analysis/resonance.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/io/record.h"
#include "tetrabot/io/svg.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/records/analysis.h"

namespace tetrabot::cli {
namespace {

using nlohmann::ordered_json;

constexpr double kRadToDeg = 180 / std::numbers::pi;
constexpr const char* kPaper =
    "the fittest controller evolved actuates the motors close to a natural frequency of the "
    "structure with shifted phases (III.A)";

struct ResonanceArgs {
  Common common;
  std::string controller;
  double duration = analysis::DriveOptions{}.duration;
  double sweep_min = 0.5;
  double sweep_max = 8.0;
  double sweep_step = 0.1;
  double sweep_amplitude = 1.0;
  double sweep_offset = 0.8;
  bool no_sweep = false;
  int threads = 0;
};

std::string Num(double x, const char* fmt = "%g") {
  char buf[48];
  std::snprintf(buf, sizeof buf, fmt, x);
  return buf;
}

// "N5" or "N1/2" or "2 N1"
std::string MatchName(const analysis::NaturalMatch& m) {
  if (m.index < 0) return "-";
  const std::string n = "N" + std::to_string(m.index + 1);
  if (m.multiple == 0.5) return n + "/2";
  if (m.multiple == 2.0) return "2 " + n;
  return n;
}

std::string MatchText(double f, const std::vector<analysis::NaturalFrequency>& nat) {
  const analysis::NaturalMatch m = analysis::MatchNatural(f, nat);
  if (m.index < 0) return "-";
  return MatchName(m) + " x" + Num(m.ratio, "%.3f");
}

// f against every natural frequency, and the match (the record a best-gait
// result holds too)
ordered_json MatchJson(double f, const std::vector<analysis::NaturalFrequency>& nat) {
  ordered_json ratios = ordered_json::array();
  for (const auto& n : nat) ratios.push_back(io::detail::ToJsonValue(f / n.frequency_hz));
  ordered_json j;
  j["ratios"] = ratios;  // f / natural, in the order of natural_frequencies
  j["nearest"] = io::Write(records::Match(f, nat), records::MatchFields());
  return j;
}

ordered_json PeakJson(const analysis::Peak& p, const char* unit, double scale,
                      const std::vector<analysis::NaturalFrequency>& nat) {
  ordered_json j;
  j["frequency_hz"] = p.frequency_hz;
  j[std::string("amplitude_") + unit] = p.amplitude * scale;
  const ordered_json m = MatchJson(p.frequency_hz, nat);
  j["ratios"] = m["ratios"];
  j["nearest"] = m["nearest"];
  return j;
}

// the spectrum summed over motors (or axes), up to fmax, normalised to its peak
io::PlotSeries SpectrumSeries(const std::string& label,
                              const std::vector<const analysis::Spectrum*>& s, double fmax) {
  io::PlotSeries out;
  out.label = label;
  if (s.empty() || s[0]->frequency_hz.empty()) return out;
  std::vector<double> sum;
  for (size_t k = 0; k < s[0]->frequency_hz.size() && s[0]->frequency_hz[k] <= fmax; ++k) {
    double v = 0;
    for (const analysis::Spectrum* x : s) v += x->amplitude[k];
    out.x.push_back(s[0]->frequency_hz[k]);
    sum.push_back(v);
  }
  const double peak = sum.empty() ? 0 : *std::max_element(sum.begin(), sum.end());
  for (double v : sum) out.y.push_back(peak > 0 ? v / peak : 0);
  return out;
}

int Resonance(const ResonanceArgs& a) {
  const Common& c = a.common;
  CheckOut(c.out);
  analysis::ResonanceOptions o;
  o.drive.duration = a.duration;
  o.run_sweep = !a.no_sweep;
  o.sweep.min_hz = a.sweep_min;
  o.sweep.max_hz = a.sweep_max;
  o.sweep.step_hz = a.sweep_step;
  o.sweep.amplitude = a.sweep_amplitude;
  o.sweep.offset = a.sweep_offset;
  o.sweep.threads = a.threads;
  o.drive.engine = o.sweep.engine = EngineOf(c);
  analysis::CheckResonanceOptions(o);
  const model::Model m = model::Compile(model::ResolveRobotSpec(c.robot), c.robot);
  model::CheckEpisodeSteps(a.duration, m.spec.simulation.dt, "--duration");
  const control::Controller ctrl = control::ResolveController(a.controller);
  analysis::CheckSweepDrive(m, o);

  const analysis::ResonanceResult r = analysis::AnalyzeResonance(m, ctrl, o);
  const std::vector<analysis::NaturalFrequency>& nat = r.natural;
  const analysis::DriveResult& d = r.drive;
  const sim::EpisodeResult& e = d.episode;
  const double fmin_drive = d.drive_min_hz, fmax_drive = d.drive_max_hz;

  if (c.json) {
    ordered_json j;
    j["controller"] = a.controller;
    j["robot"] = c.robot;
    j["engine"] = c.engine;
    j["paper"] = kPaper;
    ordered_json jn = ordered_json::array();
    for (size_t i = 0; i < nat.size(); ++i) {
      jn.push_back({{"name", "N" + std::to_string(i + 1)},
                    {"label", nat[i].label},
                    {"frequency_hz", nat[i].frequency_hz},
                    {"source", nat[i].source}});
    }
    j["natural_frequencies"] = jn;
    j["episode"] = {{"healthy", e.healthy()},
                    {"reason", e.reason},
                    {"duration_s", e.duration_s},
                    {"distance_cm", e.distance_m * 100},
                    {"spectra_from_s", o.drive.transient},
                    {"sample_dt_s", d.sample_dt}};
    ordered_json motors = ordered_json::array();
    for (int i = 0; i < model::kMotors; ++i) {
      const analysis::MotorResonance& mr = d.motors[i];
      ordered_json term = PeakJson({mr.term.frequency_hz, mr.term.amplitude}, "rad", 1.0, nat);
      term["phase_rad"] = mr.term.phase;
      term["terms"] = mr.term.terms;
      const std::optional<double> phase = analysis::PhaseRelativeToMotor0Deg(d, i);
      term["phase_relative_to_motor0_deg"] = phase ? io::detail::ToJsonValue(*phase) : nullptr;
      motors.push_back({{"motor", i},
                        {"term", term},
                        {"angle", PeakJson(mr.angle, "rad", 1.0, nat)},
                        {"spring_drive", PeakJson(mr.spring_drive, "mm", 1e3, nat)},
                        {"spring_length", PeakJson(mr.spring_length, "mm", 1e3, nat)}});
    }
    j["motors"] = motors;
    ordered_json sphere;
    const char* axes[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) {
      ordered_json p = PeakJson(d.sphere_axis[k], "mm", 1e3, nat);
      p["peak_to_peak_mm"] = d.sphere_peak_to_peak[k] * 1e3;
      sphere[axes[k]] = p;
    }
    sphere["overall"] = PeakJson(d.sphere, "mm", 1e3, nat);
    j["sphere_relative_to_frame"] = sphere;
    if (o.run_sweep) {
      ordered_json sw;
      sw["controller"] =
          "single sine per motor; phases 0 (top motor 0), 0, 120, 240 deg (base motors 1, 2, 3)";
      sw["offset_rad"] = o.sweep.offset;
      sw["amplitude_rad"] = o.sweep.amplitude;
      sw["duration_s"] = o.sweep.duration;
      sw["amplitude_from_s"] = o.sweep.transient;
      ordered_json pts = ordered_json::array();
      for (const auto& p : r.sweep.points) {
        pts.push_back(
            {{"frequency_hz", p.frequency_hz},
             {"healthy", p.healthy},
             {"distance_cm", p.distance_m * 100},
             {"sphere_peak_to_peak_mm", p.sphere_peak_to_peak_m * 1e3},
             {"sphere_axis_peak_to_peak_mm",
              {p.sphere_axis_peak_to_peak_m[0] * 1e3, p.sphere_axis_peak_to_peak_m[1] * 1e3,
               p.sphere_axis_peak_to_peak_m[2] * 1e3}},
             {"sphere_hz", p.sphere_hz},
             {"motor_peak_to_peak_rad", p.motor_peak_to_peak}});
      }
      sw["points"] = pts;
      auto bands = [&](const std::vector<analysis::SweepBand>& v, double scale) {
        ordered_json b = ordered_json::array();
        for (const auto& x : v) {
          ordered_json y = {{"from_hz", x.from_hz},
                            {"to_hz", x.to_hz},
                            {"peak_hz", x.peak_hz},
                            {"peak", x.peak_value * scale}};
          y["nearest"] = MatchJson(x.peak_hz, nat)["nearest"];
          b.push_back(y);
        }
        return b;
      };
      sw["distance_bands_cm"] = bands(r.sweep.distance_bands, 100);
      sw["amplitude_bands_mm"] = bands(r.sweep.amplitude_bands, 1e3);
      j["sweep"] = sw;
    }
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("resonance: controller %s on robot %s\n\n", a.controller.c_str(),
                m.spec.name.c_str());
    std::printf("natural frequencies (tetrabot analyze modes):\n");
    for (size_t i = 0; i < nat.size(); ++i) {
      std::printf("  N%zu %7.3f Hz  %-24s %s\n", i + 1, nat[i].frequency_hz, nat[i].label.c_str(),
                  nat[i].source.c_str());
    }
    std::printf("\nthe controller, %.1f s on the ground: ", e.duration_s);
    if (e.healthy()) {
      std::printf("healthy, %.2f cm\n", e.distance_m * 100);
    } else {
      std::printf("UNHEALTHY (%s); spectra of what ran\n", e.reason.c_str());
    }
    std::printf("dominant frequencies, spectra of t = %.1f..%.1f s; ratio f / N:\n",
                o.drive.transient, e.duration_s);
    std::printf("  %-36s %8s %12s ", "", "Hz", "amplitude");
    for (size_t i = 0; i < nat.size(); ++i)
      std::printf(" %6s", ("N" + std::to_string(i + 1)).c_str());
    std::printf("   nearest\n");
    auto row = [&](const std::string& name, const analysis::Peak& p, const std::string& amp) {
      std::printf("  %-36s %8.3f %12s ", name.c_str(), p.frequency_hz, amp.c_str());
      for (const auto& n : nat) std::printf(" %6.3f", p.frequency_hz / n.frequency_hz);
      std::printf("   %s\n", MatchText(p.frequency_hz, nat).c_str());
    };
    for (int i = 0; i < model::kMotors; ++i) {
      const analysis::MotorResonance& mr = d.motors[i];
      const std::string head = "motor " + std::to_string(i) + "  ";
      row(head + (mr.term.terms > 1 ? "genes: " + std::to_string(mr.term.terms) + " terms summed"
                                    : std::string("genes: largest term")),
          {mr.term.frequency_hz, mr.term.amplitude}, Num(mr.term.amplitude, "%.3f rad"));
      row("         simulated angle", mr.angle, Num(mr.angle.amplitude, "%.3f rad"));
      row("         spring drive (motor alone)", mr.spring_drive,
          Num(mr.spring_drive.amplitude * 1e3, "%.2f mm"));
      row("         spring length (simulated)", mr.spring_length,
          Num(mr.spring_length.amplitude * 1e3, "%.2f mm"));
    }
    const char* axes[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) {
      row(std::string("sphere - frame, frame axis ") + axes[k], d.sphere_axis[k],
          Num(d.sphere_peak_to_peak[k] * 1e3, "%.1f mm p-p"));
    }
    row("sphere - frame, all axes", d.sphere, Num(d.sphere.amplitude * 1e3, "%.2f mm"));
    std::printf("  phases of the largest terms relative to motor 0:");
    for (int i = 1; i < model::kMotors; ++i) {
      if (const std::optional<double> phase = analysis::PhaseRelativeToMotor0Deg(d, i)) {
        std::printf("  motor %d %+.0f deg", i, *phase);
      } else {
        std::printf("  motor %d (other frequency)", i);
      }
    }
    const analysis::SagTilt tilt = analysis::BaseSpringTilt(m);
    std::printf(
        "\n\n  (spring drive: the length the motor alone gives its spring, bodies held in their\n"
        "   rest pose: about L - r cos(angle), so a drive about offset 0 changes it at twice\n"
        "   the drive frequency; one about a large offset at the drive frequency. The base\n"
        "   springs, tilted %.1f deg by the sphere's sag, also change at the drive frequency,\n"
        "   by r sin(tilt) angle, the larger term below %.2f rad of amplitude about offset 0.\n"
        "   The mount point also moves sideways, r sin(angle), at the drive frequency; that\n"
        "   shakes the sphere, and the simulated spring lengths follow the sphere.)\n",
        tilt.tilt_rad * kRadToDeg, tilt.first_order_below_rad);

    if (o.run_sweep) {
      std::printf(
          "\nfrequency sweep: one sine per motor, offset %.2f rad, amplitude %.2f rad, phases 0 "
          "(top motor 0),\n0, 120, 240 deg (base motors 1, 2, 3); %.1f s episodes, sphere "
          "amplitude after %.1f s\n",
          o.sweep.offset, o.sweep.amplitude, o.sweep.duration, o.sweep.transient);
      std::printf("  %7s %11s %14s %10s %14s\n", "f Hz", "distance", "sphere p-p", "sphere Hz",
                  "motor p-p");
      for (const auto& p : r.sweep.points) {
        if (!p.healthy) {
          std::printf("  %7.3f  unhealthy\n", p.frequency_hz);
          continue;
        }
        std::printf("  %7.3f %8.2f cm %11.1f mm %10.3f %10.2f rad\n", p.frequency_hz,
                    p.distance_m * 100, p.sphere_peak_to_peak_m * 1e3, p.sphere_hz,
                    p.motor_peak_to_peak);
      }
      auto bands = [&](const char* what, const std::vector<analysis::SweepBand>& v, double scale,
                       const char* unit) {
        std::printf("  %s at least half its largest:", what);
        if (v.empty()) std::printf(" nowhere (zero throughout)");
        for (const auto& b : v) {
          std::printf("\n    %.2f-%.2f Hz, peak %.2f %s at %.2f Hz (%s)", b.from_hz, b.to_hz,
                      b.peak_value * scale, unit, b.peak_hz, MatchText(b.peak_hz, nat).c_str());
        }
        std::printf("\n");
      };
      bands("distance", r.sweep.distance_bands, 100, "cm");
      bands("sphere amplitude", r.sweep.amplitude_bands, 1e3, "mm");
    }

    std::printf("\nthe paper: %s\n", kPaper);
    std::printf("here:      the motors are driven at %.3f-%.3f Hz (simulated angles); nearest: %s",
                fmin_drive, fmax_drive, MatchText(fmin_drive, nat).c_str());
    if (fmax_drive != fmin_drive) std::printf(" .. %s", MatchText(fmax_drive, nat).c_str());
    std::printf("\n           the sphere moves at %.3f Hz (%s)\n", d.sphere.frequency_hz,
                MatchText(d.sphere.frequency_hz, nat).c_str());
    if (o.run_sweep && !r.sweep.distance_bands.empty()) {
      const auto& b = r.sweep.distance_bands.front();
      std::printf("           the sweep travels farthest at %.2f Hz (%.2f cm, %s)\n", b.peak_hz,
                  b.peak_value * 100, MatchText(b.peak_hz, nat).c_str());
    }
  }

  if (!c.out.empty()) {
    // the summary
    std::string csv = "kind,name,frequency_hz,amplitude,unit,nearest,ratio\n";
    for (size_t i = 0; i < nat.size(); ++i) {
      csv += "natural,N" + std::to_string(i + 1) + " " + nat[i].label + "," +
             std::to_string(nat[i].frequency_hz) + ",,Hz,,\n";
    }
    auto line = [&](const std::string& kind, const std::string& name, const analysis::Peak& p,
                    double scale, const char* unit) {
      const analysis::NaturalMatch mt = analysis::MatchNatural(p.frequency_hz, nat);
      csv += kind + "," + name + "," + std::to_string(p.frequency_hz) + "," +
             std::to_string(p.amplitude * scale) + "," + unit + "," + MatchName(mt) + "," +
             std::to_string(mt.ratio) + "\n";
    };
    for (int i = 0; i < model::kMotors; ++i) {
      const auto& mr = d.motors[i];
      const std::string motor = "motor" + std::to_string(i);
      line("term", motor, {mr.term.frequency_hz, mr.term.amplitude}, 1.0, "rad");
      line("angle", motor, mr.angle, 1.0, "rad");
      line("spring_drive", motor, mr.spring_drive, 1e3, "mm");
      line("spring_length", motor, mr.spring_length, 1e3, "mm");
    }
    const char* axes[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) line("sphere", axes[k], d.sphere_axis[k], 1e3, "mm");
    line("sphere", "all", d.sphere, 1e3, "mm");
    WriteOut(c.out, "resonance.csv", csv);

    // the spectra, up to 20 Hz
    std::string sp = "frequency_hz";
    for (int i = 0; i < model::kMotors; ++i) {
      sp += ",motor" + std::to_string(i) + "_angle_rad,spring" + std::to_string(i) +
            "_drive_m,spring" + std::to_string(i) + "_length_m";
    }
    sp += ",sphere_x_m,sphere_y_m,sphere_z_m,sphere_m\n";
    const auto& bins = d.sphere_spectrum.frequency_hz;
    for (size_t k = 0; k < bins.size() && bins[k] <= 20.0; ++k) {
      sp += std::to_string(bins[k]);
      for (const auto& mr : d.motors) {
        sp += "," + Num(mr.angle_spectrum.amplitude[k], "%.6g") + "," +
              Num(mr.spring_drive_spectrum.amplitude[k], "%.6g") + "," +
              Num(mr.spring_length_spectrum.amplitude[k], "%.6g");
      }
      for (int a2 = 0; a2 < 3; ++a2)
        sp += "," + Num(d.sphere_axis_spectrum[a2].amplitude[k], "%.6g");
      sp += "," + Num(d.sphere_spectrum.amplitude[k], "%.6g") + "\n";
    }
    WriteOut(c.out, "resonance_spectra.csv", sp);

    io::Plot p;
    p.title = "Spectra of the motion under " + a.controller + "; N1..N" +
              std::to_string(nat.size()) + ": natural frequencies";
    p.x_label = "frequency (Hz)";
    p.y_label = "amplitude (normalised, summed over motors)";
    const double fplot = std::clamp(2.5 * fmax_drive, 10.0, 40.0);
    std::vector<const analysis::Spectrum*> angle, drive, length;
    for (const auto& mr : d.motors) {
      angle.push_back(&mr.angle_spectrum);
      drive.push_back(&mr.spring_drive_spectrum);
      length.push_back(&mr.spring_length_spectrum);
    }
    p.series.push_back(SpectrumSeries("motor angles", angle, fplot));
    p.series.push_back(SpectrumSeries("spring drive (motor alone)", drive, fplot));
    p.series.push_back(SpectrumSeries("spring lengths (simulated)", length, fplot));
    p.series.push_back(SpectrumSeries("sphere relative to the frame", {&d.sphere_spectrum}, fplot));
    for (size_t i = 0; i < nat.size(); ++i) {
      // short labels: the lines crowd around 3-4 Hz (names in resonance.csv and the table)
      p.markers.push_back({nat[i].frequency_hz, "N" + std::to_string(i + 1), "#888888"});
    }
    WriteOut(c.out, "resonance_spectra.svg", io::ToSvg(p));

    if (o.run_sweep) {
      std::string sw =
          "frequency_hz,healthy,distance_cm,sphere_peak_to_peak_mm,sphere_x_mm,"
          "sphere_y_mm,sphere_z_mm,sphere_hz,motor_peak_to_peak_rad\n";
      double dmax = 0, amax = 0;
      for (const auto& x : r.sweep.points) {
        sw += std::to_string(x.frequency_hz) + (x.healthy ? ",1," : ",0,") +
              std::to_string(x.distance_m * 100) + "," +
              std::to_string(x.sphere_peak_to_peak_m * 1e3) + "," +
              std::to_string(x.sphere_axis_peak_to_peak_m[0] * 1e3) + "," +
              std::to_string(x.sphere_axis_peak_to_peak_m[1] * 1e3) + "," +
              std::to_string(x.sphere_axis_peak_to_peak_m[2] * 1e3) + "," +
              std::to_string(x.sphere_hz) + "," + std::to_string(x.motor_peak_to_peak) + "\n";
        if (x.healthy) {
          dmax = std::max(dmax, x.distance_m);
          amax = std::max(amax, x.sphere_peak_to_peak_m);
        }
      }
      WriteOut(c.out, "resonance_sweep.csv", sw);
      io::Plot q;
      q.title = "Frequency response of a single-sine controller (" + a.controller + " drives at " +
                Num(fmin_drive, "%.2f") + " Hz)";
      q.x_label = "drive frequency (Hz)";
      q.y_label = "normalised to the largest";
      io::PlotSeries dist{
          "distance in " + Num(o.sweep.duration) + " s (max " + Num(dmax * 100, "%.1f") + " cm)",
          {},
          {}};
      io::PlotSeries amp{"sphere peak-to-peak (max " + Num(amax * 1e3, "%.1f") + " mm)", {}, {}};
      for (const auto& x : r.sweep.points) {
        if (!x.healthy) continue;
        dist.x.push_back(x.frequency_hz);
        dist.y.push_back(dmax > 0 ? x.distance_m / dmax : 0);
        amp.x.push_back(x.frequency_hz);
        amp.y.push_back(amax > 0 ? x.sphere_peak_to_peak_m / amax : 0);
      }
      q.series.push_back(std::move(dist));
      q.series.push_back(std::move(amp));
      for (const analysis::SweepMarker& k : analysis::SweepMarkers(nat, o.sweep)) {
        const std::string n = "N" + std::to_string(k.index + 1);
        q.markers.push_back({k.frequency_hz, k.multiple == 1.0 ? n : n + "/2", "#888888"});
      }
      WriteOut(c.out, "resonance_sweep.svg", io::ToSvg(q));
    }
  }
  return e.healthy() ? kExitOk : kExitUnhealthy;
}

}  // namespace

void AddAnalyzeResonance(CLI::App* analyze, Action& action) {
  auto a = std::make_shared<ResonanceArgs>();
  CLI::App* sub = analyze->add_subcommand(
      "resonance",
      "drive frequencies of a controller against the natural ones, and a frequency "
      "sweep (paper III.A)");
  AddCommon(sub, a->common);
  sub->add_option("controller", a->controller, "controller JSON file or built-in name")->required();
  sub->add_option("--duration", a->duration, "s, the controller's episode (the sweep's are 7.5 s)")
      ->capture_default_str();
  sub->add_option("--sweep-min", a->sweep_min, "Hz, lowest sweep frequency")->capture_default_str();
  sub->add_option("--sweep-max", a->sweep_max, "Hz, highest sweep frequency")
      ->capture_default_str();
  sub->add_option("--sweep-step", a->sweep_step, "Hz, sweep step")->capture_default_str();
  sub->add_option("--sweep-amplitude", a->sweep_amplitude, "rad, B of every motor in the sweep")
      ->capture_default_str();
  sub->add_option("--sweep-offset", a->sweep_offset, "rad, A of every motor in the sweep")
      ->capture_default_str();
  sub->add_flag("--no-sweep", a->no_sweep, "only the controller, no sweep");
  sub->add_option("--threads", a->threads, "sweep worker threads, 0 = every core")
      ->capture_default_str();
  sub->callback([a, &action] { action = [a] { return Resonance(*a); }; });
}

}  // namespace tetrabot::cli
