// tetrabot analyze power: electrical power, battery life and cost of transport
// of one or more controllers and of the robot at rest, beside the paper's
// Table III (III.C).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analyze_common.h"
#include "tetrabot/analysis/power.h"
#include "tetrabot/sim/servo.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/svg.h"
#include "tetrabot/model/paper.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/records/analysis.h"

namespace tetrabot::cli {
namespace {

using nlohmann::ordered_json;

ordered_json Number(double x) { return std::isfinite(x) ? ordered_json(x) : ordered_json(nullptr); }

std::string Fixed(double x, int decimals) {
  if (!std::isfinite(x)) return "inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  return buf;
}

std::string CsvText(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

std::string CsvNumber(double x) { return std::isfinite(x) ? std::to_string(x) : "inf"; }

int Power(const Common& c, const std::vector<std::string>& controllers, double duration) {
  // ---- every input checked before anything is simulated or written
  CheckOut(c.out);
  analysis::PowerOptions o;
  o.duration = duration;
  o.engine = EngineOf(c);
  analysis::CheckPowerOptions(o);
  const model::Model m = model::Compile(model::ResolveRobotSpec(c.robot), c.robot);
  model::CheckEpisodeSteps(duration, m.spec.simulation.dt, "--duration");
  std::vector<analysis::PowerInput> inputs;
  for (const std::string& arg : controllers) {
    inputs.push_back({arg, control::ResolveController(arg)});
  }

  const analysis::PowerComparison cmp = analysis::ComparePower(m, inputs, o);
  const std::vector<analysis::PowerRow>& rows = cmp.rows;
  const model::PowerSpec& p = m.spec.power;
  const double energy_wh = cmp.battery_energy_wh;
  const int gaits = cmp.healthy_gaits;
  const double gait_mean = cmp.gait_mean_power_w;

  if (c.json) {
    ordered_json j;
    j["robot"] = c.robot;
    j["engine"] = c.engine;
    j["duration_s"] = duration;
    j["model"] = {{"standing_power_w", p.standing_power},
                  {"supply_voltage_v", p.supply_voltage},
                  {"torque_constant_nm_per_a", p.torque_constant},
                  {"winding_resistance_ohm", p.winding_resistance},
                  {"gear_ratio", p.gear_ratio},
                  {"gear_efficiency", p.gear_efficiency},
                  {"regeneration", false}};
    ordered_json a = ordered_json::array();
    for (const analysis::PowerRow& row : rows) {
      const analysis::PowerResult& r = row.result;
      ordered_json x;
      x["controller"] = row.label;
      x["sines_per_motor"] = row.sines;
      x.update(io::Write(r, records::PowerFields()));
      a.push_back(x);
    }
    j["rows"] = a;
    j["battery"] = {{"packs", p.battery_packs},
                    {"pack_voltage_v", p.battery_voltage},
                    {"pack_capacity_mah", p.battery_capacity},
                    {"energy_wh", energy_wh},
                    {"life_at_paper_average_h", Number(cmp.life_at_paper_average_h)},
                    {"life_at_standing_power_h", Number(cmp.life_at_standing_power_h)},
                    {"life_at_simulated_gait_mean_h",
                     gaits > 0 ? Number(cmp.life_at_gait_mean_h) : ordered_json(nullptr)}};
    ordered_json paper = ordered_json::array();
    for (const auto& t : paper::kTableIII) {
      paper.push_back({{"gait", t.gait}, {"sines", t.sines}, {"power_w", t.power_w}});
    }
    j["paper"] = {{"table_iii", paper},
                  {"average_power_w", paper::kAveragePowerW},
                  {"claimed_battery_life_h", paper::kBatteryLifeH},
                  {"mean_of_gaits_w", cmp.paper.gaits_w},
                  {"mean_of_all_rows_w", cmp.paper.all_rows_w}};
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf(
        "electrical power of servos and electronics (robot %s): %.1f s from rest, start-up "
        "included, sampled every step (%.0f Hz)\n",
        m.spec.name.c_str(), duration, rows.front().result.sample_rate_hz);
    const bool dc = m.spec.actuator.servo == model::ServoKind::kDc;
    if (dc) {
      const sim::DcServo d = sim::DcServoOf(m.spec);
      std::printf(
          "motor model: the dc servo's own P = max(0, u I) per servo (no regeneration), "
          "R %g ohm, k_e %g V*s/rad,\n  k_t %g N*m/A at the disk, supply %g V; standing "
          "power %g W (Table III); see the README\n\n",
          d.resistance, d.back_emf, d.torque_constant, d.supply_voltage, p.standing_power);
    } else {
      std::printf(
          "motor model: P = I^2 R + k_t I omega_m >= 0 per servo (no regeneration), "
          "k_t %g N*m/A, R %g ohm,\n  gear 1:%g at efficiency %g, supply %g V; standing "
          "power %g W (Table III); see the README\n\n",
          p.torque_constant, p.winding_resistance, p.gear_ratio, p.gear_efficiency,
          p.supply_voltage, p.standing_power);
    }
    std::printf("  %-22s %5s %8s %31s %8s %9s %8s %8s %8s %8s\n", "controller", "sines", "mean",
                "each motor 0 / 1 / 2 / 3", "peak", "distance", "speed", "CoT", "CoT mot",
                "battery");
    std::printf("  %-22s %5s %8s %31s %8s %9s %8s %8s %8s %8s\n", "", "(1)", "(W)", "(W)", "(W)",
                "(m)", "(m/min)", "(1)", "(1)", "(h)");
    for (const analysis::PowerRow& row : rows) {
      const analysis::PowerResult& r = row.result;
      std::string each;
      for (int i = 0; i < model::kMotors; ++i) {
        each += (i ? " / " : "") + Fixed(r.motor_mean_power_w[i], 3);
      }
      std::printf("  %-22s %5d %8.3f %31s %8.2f %9.3f %8.3f %8s %8s %8.1f%s\n", row.label.c_str(),
                  row.sines, r.mean_power_w, each.c_str(), r.peak_power_w, r.distance_m,
                  r.speed_m_per_min, Fixed(r.cost_of_transport, 1).c_str(),
                  Fixed(r.motor_cost_of_transport, 1).c_str(), r.battery_life_h,
                  r.healthy ? "" : ("  UNHEALTHY: " + r.reason).c_str());
    }
    std::printf(
        "  (CoT: cost of transport, energy / (distance * weight %.2f N), with and without "
        "the standing power;\n   inf: travels less than %.0f mm. For scale: Honda ASIMO "
        "about 3.2, human walking about 0.2, Collins et al., Science 2005)\n",
        rows.front().result.weight_n, analysis::kMinTravel * 1e3);
    for (const analysis::PowerRow& row : rows) {
      if (row.result.voltage_limited_fraction > 0) {
        std::printf(dc ? "  %s: a motor is driven at the full %g V supply in %.1f %% of the samples\n"
                       : "  %s: a motor needs more than the %g V supply in %.1f %% of the samples "
                         "(the servo model does not limit it)\n",
                    row.label.c_str(), p.supply_voltage, 100 * row.result.voltage_limited_fraction);
      }
    }
    std::printf(
        "\nthe paper, Table III (prototype, measured current and voltage, 1 kHz, average "
        "over 20 s from rest):\n");
    std::printf("  %-12s %5s %8s\n", "gait", "sines", "(W)");
    for (const auto& t : paper::kTableIII) {
      std::printf("  %-12s %5d %8.2f\n", t.gait, t.sines, t.power_w);
    }
    std::printf(
        "  'average 3.00 W for all measurements': the three gaits average %.2f W, all "
        "four rows %.2f W\n",
        cmp.paper.gaits_w, cmp.paper.all_rows_w);
    std::printf("  simulated here: the gaits average %s W, at rest %.2f W\n",
                gaits > 0 ? Fixed(gait_mean, 2).c_str() : "-", rows.back().result.mean_power_w);
    std::printf(
        "\nbattery: %d packs x %g V x %g mAh = %.1f W*h (in series or in parallel, the "
        "same energy)\n",
        p.battery_packs, p.battery_voltage, p.battery_capacity, energy_wh);
    std::printf("  at the paper's 3.00 W average: %.1f h; the paper claims %.0f h\n",
                cmp.life_at_paper_average_h, paper::kBatteryLifeH);
    std::printf("  at rest (%.2f W): %.1f h\n", p.standing_power, cmp.life_at_standing_power_h);
    if (gaits > 0) {
      std::printf("  at the simulated gaits' average (%.2f W): %.1f h\n", gait_mean,
                  cmp.life_at_gait_mean_h);
    }
  }

  if (!c.out.empty()) {
    std::string csv =
        "controller,sines_per_motor,healthy,mean_power_w,motor0_w,motor1_w,motor2_w,motor3_w,"
        "peak_power_w,mechanical_power_w,energy_j,distance_m,speed_m_per_min,cost_of_transport,"
        "motor_cost_of_transport,battery_life_h\n";
    for (const analysis::PowerRow& row : rows) {
      const analysis::PowerResult& r = row.result;
      csv += CsvText(row.label) + "," + std::to_string(row.sines) + "," + (r.healthy ? "1" : "0") +
             "," + CsvNumber(r.mean_power_w);
      for (double w : r.motor_mean_power_w) csv += "," + CsvNumber(w);
      csv += "," + CsvNumber(r.peak_power_w) + "," + CsvNumber(r.mean_mechanical_power_w) + "," +
             CsvNumber(r.energy_j) + "," + CsvNumber(r.distance_m) + "," +
             CsvNumber(r.speed_m_per_min) + "," + CsvNumber(r.cost_of_transport) + "," +
             CsvNumber(r.motor_cost_of_transport) + "," + CsvNumber(r.battery_life_h) + "\n";
    }
    for (const auto& t : paper::kTableIII) {
      csv += std::string("paper gait ") + t.gait + "," + std::to_string(t.sines) + ",," +
             CsvNumber(t.power_w) + ",,,,,,,,,,,,\n";
    }
    WriteOut(c.out, "power.csv", csv);

    std::string series = "controller,t_s,power_w\n";
    for (const analysis::PowerRow& row : rows) {
      for (size_t k = 0; k < row.result.window_t.size(); ++k) {
        series += CsvText(row.label) + "," + std::to_string(row.result.window_t[k]) + "," +
                  std::to_string(row.result.window_power_w[k]) + "\n";
      }
    }
    WriteOut(c.out, "power_series.csv", series);

    io::Plot plot;
    plot.title = "Electrical power from rest (" + Fixed(rows.front().result.window_s, 2) +
                 " s means); paper, Table III: 2.86-3.11 W moving, 0.77 W at rest";
    plot.x_label = "time (s)";
    plot.y_label = "power (W)";
    for (const analysis::PowerRow& row : rows) {
      plot.series.push_back({row.label + " (mean " + Fixed(row.result.mean_power_w, 2) + " W)",
                             row.result.window_t, row.result.window_power_w});
    }
    plot.series.push_back({"paper: average 3.00 W",
                           {0.0, duration},
                           {paper::kAveragePowerW, paper::kAveragePowerW},
                           "#7f7f7f"});
    WriteOut(c.out, "power.svg", io::ToSvg(plot));
  }
  return cmp.all_healthy ? kExitOk : kExitUnhealthy;
}

}  // namespace

void AddAnalyzePower(CLI::App* analyze, Action& action) {
  auto pc = std::make_shared<Common>();
  auto pctrl = std::make_shared<std::vector<std::string>>();
  auto pdur = std::make_shared<double>(analysis::PowerOptions{}.duration);
  CLI::App* power = analyze->add_subcommand(
      "power", "electrical power, battery life and cost of transport (paper III.C, Table III)");
  AddCommon(power, *pc);
  power
      ->add_option("controllers", *pctrl,
                   "controller JSON files or built-in names (a 'not moving' row is added)")
      ->required();
  power->add_option("--duration", *pdur, "s of each episode from rest (the paper: 20)")
      ->capture_default_str();
  power->callback([pc, pctrl, pdur, &action] {
    action = [pc, pctrl, pdur] { return Power(*pc, *pctrl, *pdur); };
  });
}

}  // namespace tetrabot::cli
