#include "tetrabot/analysis/firmware.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tetrabot/io/error.h"
#include "tetrabot/sim/episode.h"
#include "tetrabot/sim/episode_inputs.h"

namespace tetrabot::analysis {

void CheckFirmwareOptions(const FirmwareOptions& o) {
  if (o.rates_hz.empty() || o.rates_hz.size() > 32) {
    throw io::InputError("--rates: give 1 to 32 update rates, e.g. 30,50,100");
  }
  for (double f : o.rates_hz) sim::MakeServoLink({.update_rate_hz = f}, {.update_rate = "--rates"});
  if (o.position_steps != 0) {
    sim::MakeServoLink({.position_steps = o.position_steps});
  }
  sim::MakeServoLink({.position_range_deg = o.position_range_deg, .latency_ms = o.latency_s * 1e3});
  if (!(o.duration > 0.0 && o.duration <= sim::kMaxEpisodeDuration)) {
    char buf[120];
    std::snprintf(buf, sizeof buf, "--duration: %g is out of range, allowed (0, %g] s", o.duration,
                  sim::kMaxEpisodeDuration);
    throw io::InputError(buf);
  }
}

FirmwareResult AnalyzeFirmware(const model::Model& model, const control::Controller& c,
                               const FirmwareOptions& o) {
  std::vector<control::ServoLink> links{control::ServoLink{}};
  for (double f : o.rates_hz) {
    control::ServoLink l;
    l.update_rate_hz = f;
    l.position_range_deg = o.position_range_deg;
    l.latency_s = o.latency_s;
    links.push_back(l);
    if (o.position_steps > 0) {
      l.position_steps = o.position_steps;
      links.push_back(l);
    }
  }
  FirmwareResult r;
  for (const control::ServoLink& link : links) {
    sim::EpisodeSettings s;
    s.engine = o.engine;
    s.duration = o.duration;
    s.link = link;
    s.record_stride = 1;
    std::vector<sim::Sample> traj;
    const sim::EpisodeResult e = sim::RunEpisode(model, c, s, &traj);
    FirmwareRow row;
    row.link = link;
    row.healthy = e.healthy();
    row.distance_m = e.distance_m;
    row.heading_deg = e.heading_deg;
    for (const sim::Sample& smp : traj) {
      for (int i = 0; i < model::kMotors; ++i) {
        row.max_goal_error_rad = std::max(row.max_goal_error_rad,
                                          std::abs(smp.motor_setpoint[i] - c.SetPoint(i, smp.t)));
      }
    }
    r.rows.push_back(row);
  }
  const double base = r.rows.front().distance_m;
  for (FirmwareRow& row : r.rows) row.change = base > 0 ? row.distance_m / base - 1.0 : 0.0;
  return r;
}

}  // namespace tetrabot::analysis
