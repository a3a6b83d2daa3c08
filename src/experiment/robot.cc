// Experiment kind "robot": the robot's own numbers the paper states (natural
// frequencies, the tipping speed of III.D, power at rest and battery life).
#include "kinds.h"
#include "tetrabot/analysis/power.h"
#include "tetrabot/analysis/resonance.h"
#include "tetrabot/analysis/rolling.h"

namespace tetrabot::experiment {

records::RobotResult RunRobot(Context& c) {
  const Experiment& e = c.experiment;
  const double gait_power = e.Number("paper_gait_power_w", 0, 1000);
  const int directions = e.Integer("rolling_directions", 4, 3600);
  const double rest_duration = EpisodeDuration(c, "power_duration", 1, 3600);
  if (c.check_only) return {};
  c.board.Begin(e.name, 3);
  c.board.Set("modes", "natural frequencies");
  const std::vector<analysis::NaturalFrequency> natural =
      analysis::NaturalFrequencies(c.model, true, c.engine);
  c.board.Done("modes");
  if (c.Interrupted()) throw Interrupted{};

  c.board.Set("rolling", "tipping threshold");
  analysis::RollingOptions ro;
  ro.directions = directions;
  const analysis::RollingResult roll = analysis::AnalyzeRolling(c.model, ro);
  c.board.Done("rolling");
  if (c.Interrupted()) throw Interrupted{};

  c.board.Set("rest", "power at rest");
  analysis::PowerOptions po;
  po.engine = c.engine;
  po.duration = rest_duration;
  const analysis::PowerResult rest =
      analysis::AnalyzePower(c.model, control::ZeroController(1), po);
  c.board.Done("rest");
  const double energy = analysis::BatteryEnergyWh(c.model.spec.power);
  records::RobotResult out;
  out.rolling_directions = ro.directions;
  out.power_duration_s = po.duration;
  out.paper_gait_power_w = gait_power;
  out.natural = natural;
  out.eq4_sphere_hz = c.model.eq4_sphere_hz;
  out.eq4_frame_hz = c.model.eq4_frame_hz;
  out.rolling = {.threshold_m_per_s = roll.min_threshold,
                 .direction_deg = roll.min_psi_deg,
                 .threshold_half_dt_m_per_s = roll.min_threshold_half_dt,
                 .energy_bound_frame_m_per_s = roll.energy_bound_frame,
                 .energy_bound_both_m_per_s = roll.energy_bound_both,
                 .edge_min_normal_n = roll.edge.min_normal,
                 .edge_max_friction = roll.edge.max_friction};
  out.rest = rest;
  out.battery_energy_wh = energy;
  out.battery_life_at_paper_gait_power_h = analysis::BatteryLifeHours(energy, gait_power);
  out.battery_life_at_rest_h = analysis::BatteryLifeHours(energy, rest.mean_power_w);
  return out;
}

}  // namespace tetrabot::experiment
