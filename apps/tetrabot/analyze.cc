// tetrabot analyze: the paper's analyses, each a table beside the paper's
// figure, with --json, and --out DIR for its figure (SVG) and data (CSV).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "analyze_common.h"
#include "commands.h"
#include "tetrabot/analysis/directions.h"
#include "tetrabot/analysis/modes.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
#include "tetrabot/io/svg.h"
#include "tetrabot/model/paper.h"
#include "tetrabot/model/spec_io.h"

namespace tetrabot::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

std::string Pct(double measured, double predicted) {
  if (predicted <= 0) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.2f %%", 100 * (measured / predicted - 1));
  return buf;
}

// ---------------------------------------------------------------- modes

int Modes(const Common& c, double duration) {
  CheckOut(c.out);
  analysis::ModesOptions o;
  o.duration = duration;
  o.engine = EngineOf(c);
  analysis::CheckModesOptions(o);
  const model::Model m = model::Compile(model::ResolveRobotSpec(c.robot), c.robot);
  model::CheckEpisodeSteps(duration, m.spec.simulation.dt, "--duration");
  const analysis::ModesResult r = analysis::AnalyzeModes(m, o);

  if (c.json) {
    ordered_json j;
    j["robot"] = c.robot;
    j["engine"] = c.engine;
    j["paper_eq4_hz"] = {{"sphere", r.eq4_sphere_hz}, {"frame", r.eq4_frame_hz}};
    auto modes = [](const std::vector<analysis::Mode>& v) {
      ordered_json a = ordered_json::array();
      for (const auto& x : v) {
        a.push_back(
            {{"frequency_hz", x.frequency_hz},
             {"description", x.description},
             {"shape", std::vector<double>(x.shape.data(), x.shape.data() + x.shape.size())}});
      }
      return a;
    };
    j["linearised"] = {{"frame_fixed", modes(r.fixed_frame)},
                       {"free_bodies", modes(r.free_bodies)},
                       {"reduced_mass_kg", r.reduced_mass_kg}};
    ordered_json meas = ordered_json::array();
    for (const auto& x : r.measured) {
      meas.push_back({{"scene", x.scene},
                      {"excitation", x.excitation},
                      {"frequency_hz", x.frequency_hz},
                      {"linearised_hz", x.predicted_hz}});
    }
    j["measured"] = meas;
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("vibration modes of the central sphere on its springs (robot %s)\n\n",
                m.spec.name.c_str());
    std::printf("(1) the paper, equation (4): sqrt(4k/m_s) = %.3f Hz, sqrt(4k/m_f) = %.3f Hz\n\n",
                r.eq4_sphere_hz, r.eq4_frame_hz);
    std::printf(
        "(2) linearised about the static equilibrium (tetrahedral springs, pre-tension, "
        "sag)\n");
    std::printf("    frame held fixed, gravity on, sphere sagging %.2f mm:\n",
                m.equilibrium.sag * 1e3);
    for (const auto& x : r.fixed_frame) {
      std::printf("      %7.3f Hz  %s\n", x.frequency_hz, x.description.c_str());
    }
    std::printf(
        "    both bodies free (floating, no gravity; relative translation has the "
        "reduced mass %.3f kg):\n",
        r.reduced_mass_kg);
    for (const auto& x : r.free_bodies) {
      std::printf("      %7.3f Hz  %s\n", x.frequency_hz, x.description.c_str());
    }
    std::printf(
        "\n(3) measured in the %s simulation: %.0f s free vibration, peak of the "
        "spectrum\n",
        c.engine.c_str(), duration);
    for (const auto& x : r.measured) {
      std::printf("      %-14s %-52s %7.3f Hz", x.scene.c_str(), x.excitation.c_str(),
                  x.frequency_hz);
      if (x.predicted_hz > 0) {
        std::printf("   linearised %.3f Hz (%s)", x.predicted_hz,
                    Pct(x.frequency_hz, x.predicted_hz).c_str());
      }
      std::printf("\n");
    }
    std::printf(
        "\nWhy (1) and (2) differ: see the README, 'Natural frequencies: equation (4) "
        "against the model'.\n");
  }

  if (!c.out.empty()) {
    std::string csv = "method,scene,frequency_hz,description\n";
    csv += "paper eq4,sphere sqrt(4k/m_s)," + std::to_string(r.eq4_sphere_hz) + ",\n";
    csv += "paper eq4,frame sqrt(4k/m_f)," + std::to_string(r.eq4_frame_hz) + ",\n";
    for (const auto& x : r.fixed_frame) {
      csv +=
          "linearised,frame fixed," + std::to_string(x.frequency_hz) + "," + x.description + "\n";
    }
    for (const auto& x : r.free_bodies) {
      csv +=
          "linearised,free bodies," + std::to_string(x.frequency_hz) + "," + x.description + "\n";
    }
    for (const auto& x : r.measured) {
      csv +=
          "measured," + x.scene + "," + std::to_string(x.frequency_hz) + "," + x.excitation + "\n";
    }
    WriteOut(c.out, "modes.csv", csv);
    io::Plot p;
    p.title = "Free vibrations of the sphere (spectra) and predicted modes";
    p.x_label = "frequency (Hz)";
    p.y_label = "amplitude (normalised)";
    for (const auto& x : r.measured) {
      io::PlotSeries s;
      s.label = x.scene + ": " + x.excitation.substr(0, x.excitation.find(';'));
      double peak = 0;
      for (size_t k = 0; k < x.spectrum.frequency_hz.size(); ++k) {
        if (x.spectrum.frequency_hz[k] > 12) break;
        peak = std::max(peak, x.spectrum.amplitude[k]);
      }
      for (size_t k = 0; k < x.spectrum.frequency_hz.size(); ++k) {
        if (x.spectrum.frequency_hz[k] > 12) break;
        s.x.push_back(x.spectrum.frequency_hz[k]);
        s.y.push_back(peak > 0 ? x.spectrum.amplitude[k] / peak : 0);
      }
      p.series.push_back(std::move(s));
    }
    p.markers.push_back({r.eq4_sphere_hz, "eq. (4) sphere", "#d62728"});
    p.markers.push_back({r.eq4_frame_hz, "eq. (4) frame", "#d62728"});
    for (const auto& x : r.fixed_frame) p.markers.push_back({x.frequency_hz, "", "#888888"});
    WriteOut(c.out, "modes.svg", io::ToSvg(p));
  }
  return kExitOk;
}

// ---------------------------------------------------------------- directions

std::string PermText(const control::Permutation& p) {
  return std::to_string(p[0]) + "," + std::to_string(p[1]) + "," + std::to_string(p[2]) + "," +
         std::to_string(p[3]);
}

int Directions(const Common& c, const std::string& controller_arg, double duration, bool all) {
  CheckOut(c.out);
  analysis::CheckDirectionsDuration(duration);
  const sim::EngineKind engine = EngineOf(c);
  const model::Model m = model::Compile(model::ResolveRobotSpec(c.robot), c.robot);
  model::CheckEpisodeSteps(duration, m.spec.simulation.dt, "--duration");
  const control::Controller ctrl = control::ResolveController(controller_arg);
  const analysis::DirectionsResult r = analysis::AnalyzeDirections(m, ctrl, duration, all, engine);
  if (c.json) {
    ordered_json j;
    j["controller"] = controller_arg;
    j["engine"] = c.engine;
    j["duration_s"] = duration;
    ordered_json runs = ordered_json::array();
    for (const auto& x : r.runs) {
      runs.push_back({{"permutation", x.permutation},
                      {"healthy", x.healthy},
                      {"distance_cm", x.distance_m * 100},
                      {"heading_deg", x.heading_deg},
                      {"yaw_deg", x.yaw_deg}});
    }
    j["runs"] = runs;
    j["gaps_deg"] = r.gaps_deg;
    j["paper"] = "three directions 120 degrees apart (III.B)";
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("directions by motor permutation: %s, %.1f s episodes\n", controller_arg.c_str(),
                duration);
    std::printf(
        "(motor i driven by channel P[i]; the first three rotate the base motors, the "
        "top motor 0 stays)\n\n");
    std::printf("  permutation   distance    heading   frame yaw\n");
    for (const auto& x : r.runs) {
      if (!x.healthy) {
        std::printf("  %-12s  unhealthy\n", PermText(x.permutation).c_str());
        continue;
      }
      std::printf("  %-12s %7.2f cm  %+7.1f deg  %+7.1f deg\n", PermText(x.permutation).c_str(),
                  x.distance_m * 100, x.heading_deg, x.yaw_deg);
    }
    std::printf("\n  angle between the rotations: %+.1f, %+.1f, %+.1f deg\n", r.gaps_deg[0],
                r.gaps_deg[1], r.gaps_deg[2]);
    std::printf("  the paper: three directions 120 degrees apart (+120 or -120 each)\n");
    std::printf(
        "  (the top motor's disk swings in one vertical plane, which breaks the 3-fold\n"
        "   symmetry the claim needs unless the top motor is idle; see the README)\n");
  }
  if (!c.out.empty()) {
    std::string csv = "permutation,healthy,distance_cm,heading_deg,yaw_deg\n";
    for (const auto& x : r.runs) {
      csv += "\"" + PermText(x.permutation) + "\"," + (x.healthy ? "1," : "0,") +
             std::to_string(x.distance_m * 100) + "," + std::to_string(x.heading_deg) + "," +
             std::to_string(x.yaw_deg) + "\n";
    }
    WriteOut(c.out, "directions.csv", csv);
    io::Plot p;
    p.title = "Paths of the frame centre under motor permutations";
    p.x_label = "x (m)";
    p.y_label = "y (m)";
    p.equal_axes = true;
    for (const auto& x : r.runs) p.series.push_back({PermText(x.permutation), x.path_x, x.path_y});
    WriteOut(c.out, "directions.svg", io::ToSvg(p));
  }
  return kExitOk;
}

}  // namespace

void AddAnalyze(CLI::App& app, Action& action) {
  CLI::App* analyze = app.add_subcommand("analyze", "the paper's analyses");
  analyze->require_subcommand(1);

  auto mc = std::make_shared<Common>();
  auto mdur = std::make_shared<double>(analysis::ModesOptions{}.duration);
  CLI::App* modes = analyze->add_subcommand(
      "modes", "vibration frequencies: eq. (4), the linearised model, and the simulation");
  AddCommon(modes, *mc);
  modes->add_option("--duration", *mdur, "s of each simulated free vibration")
      ->capture_default_str();
  modes->callback([mc, mdur, &action] { action = [mc, mdur] { return Modes(*mc, *mdur); }; });

  auto dc = std::make_shared<Common>();
  auto dctrl = std::make_shared<std::string>();
  auto ddur = std::make_shared<double>(paper::kEpisodeDurationS);
  auto dall = std::make_shared<bool>(false);
  CLI::App* dirs = analyze->add_subcommand(
      "directions", "headings of a controller under motor permutations (paper III.B)");
  AddCommon(dirs, *dc);
  dirs->add_option("controller", *dctrl, "controller JSON file or built-in name")->required();
  dirs->add_option("--duration", *ddur, "episode length, s")->capture_default_str();
  dirs->add_flag("--all", *dall, "all 24 permutations, not only the 3 base rotations");
  dirs->callback([dc, dctrl, ddur, dall, &action] {
    action = [dc, dctrl, ddur, dall] { return Directions(*dc, *dctrl, *ddur, *dall); };
  });

  AddAnalyzeRolling(analyze, action);
  AddAnalyzeResonance(analyze, action);
  AddAnalyzePower(analyze, action);
  AddAnalyzeEngines(analyze, action);
  AddAnalyzeFirmware(analyze, action);
}

}  // namespace tetrabot::cli
