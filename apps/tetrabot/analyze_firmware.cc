// tetrabot analyze firmware: a gait's distance with its servos commanded as
// firmware does (sampled, rounded to goal positions, delayed) against the
// perfect link's.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "analyze_common.h"
#include "tetrabot/analysis/firmware.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/io/number.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/sim/episode.h"
#include "tetrabot/sim/episode_inputs.h"

namespace tetrabot::cli {
namespace {

struct FirmwareArgs {
  Common common;
  std::string controller;
  std::vector<double> rates{30, 50, 100};
  int steps = control::kDx117PositionSteps;
  double range_deg = control::kDx117PositionRangeDeg;
  double latency_ms = 0;
  double duration = 7.5;
};

std::string RateText(const control::ServoLink& l) {
  return l.update_rate_hz > 0 ? io::Shortest(l.update_rate_hz) + " Hz" : "every step";
}
std::string StepsText(const control::ServoLink& l) {
  return l.position_steps > 0 ? std::to_string(l.position_steps) : "continuous";
}

int Firmware(const FirmwareArgs& a) {
  const Common& c = a.common;
  CheckOut(c.out);
  analysis::FirmwareOptions o;
  o.rates_hz = a.rates;
  o.position_steps = a.steps;
  o.position_range_deg = a.range_deg;
  o.latency_s = a.latency_ms * 1e-3;
  o.duration = a.duration;
  analysis::CheckFirmwareOptions(o);
  o.engine = EngineOf(c);
  const control::Controller controller = control::ResolveController(a.controller);
  const model::RobotSpec spec = model::ResolveRobotSpec(c.robot);
  sim::EpisodeSettings settings;
  settings.duration = o.duration;
  sim::CheckEpisodeInputs(spec, controller, settings, {.controller = a.controller});
  const model::Model m = model::Compile(spec, c.robot);
  const analysis::FirmwareResult r = analysis::AnalyzeFirmware(m, controller, o);

  std::ostringstream csv;
  csv << "update_rate_hz,position_steps,position_range_deg,latency_ms,healthy,distance_m,"
         "heading_deg,change,max_goal_error_rad\n";
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const analysis::FirmwareRow& row : r.rows) {
    const control::ServoLink& l = row.link;
    csv << io::Shortest(l.update_rate_hz) << ',' << l.position_steps << ','
        << io::Shortest(l.position_range_deg) << ',' << io::Shortest(l.latency_s * 1e3) << ','
        << (row.healthy ? "true" : "false") << ',' << io::Shortest(row.distance_m) << ','
        << io::Shortest(row.heading_deg) << ',' << io::Shortest(row.change) << ','
        << io::Shortest(row.max_goal_error_rad) << '\n';
    rows.push_back({{"update_rate_hz", l.update_rate_hz},
                    {"position_steps", l.position_steps},
                    {"position_range_deg", l.position_range_deg},
                    {"latency_ms", l.latency_s * 1e3},
                    {"healthy", row.healthy},
                    {"distance_m", row.distance_m},
                    {"heading_deg", row.heading_deg},
                    {"change", row.change},
                    {"max_goal_error_rad", row.max_goal_error_rad}});
  }
  if (c.json) {
    nlohmann::ordered_json j;
    j["robot"] = c.robot;
    j["controller"] = a.controller;
    j["engine"] = c.engine;
    j["duration_s"] = o.duration;
    j["links"] = rows;
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("firmware in the loop: %s on %s, %g s from rest in %s, latency %g ms\n\n",
                a.controller.c_str(), m.spec.name.c_str(), o.duration, c.engine.c_str(),
                a.latency_ms);
    std::printf(
        "  update rate   goal positions   distance    change   heading   largest goal error\n");
    for (const analysis::FirmwareRow& row : r.rows) {
      if (!row.healthy) {
        std::printf("  %-12s  %-15s  unhealthy\n", RateText(row.link).c_str(),
                    StepsText(row.link).c_str());
        continue;
      }
      std::printf("  %-12s  %-15s  %6.2f cm  %+6.1f %%  %6.1f deg  %.4f rad\n",
                  RateText(row.link).c_str(), StepsText(row.link).c_str(), row.distance_m * 100,
                  row.change * 100, row.heading_deg, row.max_goal_error_rad);
    }
  }
  if (!c.out.empty()) WriteOut(c.out, "firmware.csv", csv.str());
  for (const analysis::FirmwareRow& row : r.rows) {
    if (!row.healthy) return kExitUnhealthy;
  }
  return kExitOk;
}

}  // namespace

void AddAnalyzeFirmware(CLI::App* analyze, Action& action) {
  auto a = std::make_shared<FirmwareArgs>();
  CLI::App* sub = analyze->add_subcommand(
      "firmware",
      "a gait's distance with its servos commanded as firmware does: sampled at update rates, "
      "rounded to goal positions, delayed");
  AddCommon(sub, a->common);
  sub->add_option("controller", a->controller, "controller JSON file or a built-in name")
      ->required();
  sub->add_option("--rates", a->rates, "update rates, Hz, each in (0, 1000]")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--position-resolution", a->steps,
                  "goal positions over --position-range (DX-117: 1024); 0: the rates alone")
      ->capture_default_str();
  sub->add_option("--position-range", a->range_deg, "the span of the goal positions, degrees")
      ->capture_default_str();
  sub->add_option("--latency", a->latency_ms, "from sampling a goal to its effect, ms")
      ->capture_default_str();
  sub->add_option("--duration", a->duration, "simulated time after t = 0, s")
      ->capture_default_str();
  sub->callback([a, &action] { action = [a] { return Firmware(*a); }; });
}

}  // namespace tetrabot::cli
