#include "tetrabot/analysis/power.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "tetrabot/io/error.h"
#include "tetrabot/sim/episode.h"

namespace tetrabot::analysis {

double BatteryEnergyWh(const model::PowerSpec& spec) {
  return spec.battery_packs * spec.battery_voltage * spec.battery_capacity * 1e-3;
}

double BatteryLifeHours(double energy_wh, double mean_power_w) {
  return mean_power_w > 0 ? energy_wh / mean_power_w : std::numeric_limits<double>::infinity();
}

void CheckPowerOptions(const PowerOptions& options) {
  if (!(options.duration > 0 && options.duration <= kMaxPowerDuration)) {
    char buf[120];
    std::snprintf(buf, sizeof buf, "--duration: %g is out of range, allowed (0, %g] s",
                  options.duration, kMaxPowerDuration);
    throw io::InputError(buf);
  }
}

PowerResult AnalyzePower(const model::Model& model, const control::Controller& controller,
                         const PowerOptions& options) {
  const model::PowerSpec& spec = model.spec.power;
  sim::EpisodeSettings s;
  s.engine = options.engine;
  s.duration = options.duration;
  s.record_stride = 1;  // every step: 1 kHz at the default 1 ms, as the paper sampled
  std::vector<sim::Sample> traj;
  const sim::EpisodeResult e = sim::RunEpisode(model, controller, s, &traj);

  PowerResult r;
  r.healthy = e.healthy();
  r.reason = e.reason;
  r.duration_s = e.duration_s;
  r.sample_rate_hz = 1.0 / e.dt_s;
  r.standing_power_w = spec.standing_power;
  r.window_s = options.window;

  // the samples at t = k dt, k < steps, each holding for the step that follows
  const size_t n = std::min(traj.size(), static_cast<size_t>(e.steps));
  const int per_window = std::max(1, static_cast<int>(std::llround(options.window / e.dt_s)));
  // the dc servo's motors carry their own electrical state; the ideal servo's
  // go through MotorPower
  const bool dc = model.spec.actuator.servo == model::ServoKind::kDc;
  std::array<double, model::kMotors> sum{};
  double mechanical = 0, window_sum = 0;
  long limited = 0;
  int in_window = 0;
  for (size_t k = 0; k < n; ++k) {
    const sim::Sample& smp = traj[k];
    double total = spec.standing_power;
    bool over = false;
    for (int i = 0; i < model::kMotors; ++i) {
      const MotorPoint p = dc ? DcMotorPower(smp.motor_voltage[i], smp.motor_current[i])
                              : MotorPower(spec, smp.motor_torque[i], smp.motor_speed[i]);
      sum[i] += p.power;
      r.motor_peak_power_w[i] = std::max(r.motor_peak_power_w[i], p.power);
      total += p.power;
      mechanical += std::max(0.0, smp.motor_torque[i] * smp.motor_speed[i]);
      // the dc servo is limited by construction: it saturates at the supply
      over = over || (dc ? std::abs(p.voltage) >= spec.supply_voltage
                         : std::abs(p.voltage) > spec.supply_voltage);
    }
    limited += over;
    r.peak_power_w = std::max(r.peak_power_w, total);
    window_sum += total;
    if (++in_window == per_window || k + 1 == n) {
      r.window_t.push_back((static_cast<double>(k + 1) - 0.5 * in_window) * e.dt_s);
      r.window_power_w.push_back(window_sum / in_window);
      window_sum = 0;
      in_window = 0;
    }
  }
  r.mean_power_w = spec.standing_power;
  if (n > 0) {
    for (int i = 0; i < model::kMotors; ++i) {
      r.motor_mean_power_w[i] = sum[i] / static_cast<double>(n);
      r.mean_power_w += r.motor_mean_power_w[i];
    }
    r.mean_mechanical_power_w = mechanical / static_cast<double>(n);
    r.voltage_limited_fraction = static_cast<double>(limited) / static_cast<double>(n);
  } else {
    r.peak_power_w = spec.standing_power;
  }
  r.energy_j = r.mean_power_w * r.duration_s;

  r.distance_m = e.distance_m;
  r.speed_m_per_min = e.speed_m_per_min;
  r.weight_n = (model.frame_mass + model.sphere_mass) * model.spec.simulation.gravity;
  const double travel_work = r.distance_m * r.weight_n;  // J, per unit cost of transport
  if (r.healthy && r.distance_m >= kMinTravel && travel_work > 0) {
    r.cost_of_transport = r.energy_j / travel_work;
    r.motor_cost_of_transport = (r.mean_power_w - spec.standing_power) * r.duration_s / travel_work;
  } else {
    r.cost_of_transport = r.motor_cost_of_transport = std::numeric_limits<double>::infinity();
  }
  r.battery_energy_wh = BatteryEnergyWh(spec);
  r.battery_life_h = BatteryLifeHours(r.battery_energy_wh, r.mean_power_w);
  return r;
}

// ---------------------------------------------------------------- against Table III

PaperPowerMeans PaperTableIIIMeans() {
  // summed term by term in the table's order, as the CLI always printed them
  PaperPowerMeans m;
  for (const paper::PowerRow& t : paper::kTableIII) {
    m.all_rows_w += t.power_w / paper::kTableIII.size();
    if (t.sines > 0) m.gaits_w += t.power_w / (paper::kTableIII.size() - 1);
  }
  return m;
}

PowerComparison ComparePower(const model::Model& model, const std::vector<PowerInput>& inputs,
                             const PowerOptions& options) {
  PowerComparison c;
  for (const PowerInput& in : inputs) {
    c.rows.push_back(
        {in.label, in.controller.sines_per_motor, AnalyzePower(model, in.controller, options)});
  }
  c.rows.push_back({"not moving", 0, AnalyzePower(model, control::ZeroController(1), options)});
  double gait_sum = 0;
  for (size_t k = 0; k < c.rows.size(); ++k) {
    const PowerResult& r = c.rows[k].result;
    c.all_healthy = c.all_healthy && r.healthy;
    if (k + 1 == c.rows.size() || !r.healthy) continue;  // the rest row is no gait
    gait_sum += r.mean_power_w;
    ++c.healthy_gaits;
  }
  if (c.healthy_gaits > 0) c.gait_mean_power_w = gait_sum / c.healthy_gaits;
  const model::PowerSpec& p = model.spec.power;
  c.battery_energy_wh = BatteryEnergyWh(p);
  c.life_at_paper_average_h = BatteryLifeHours(c.battery_energy_wh, paper::kAveragePowerW);
  c.life_at_standing_power_h = BatteryLifeHours(c.battery_energy_wh, p.standing_power);
  c.life_at_gait_mean_h = BatteryLifeHours(c.battery_energy_wh, c.gait_mean_power_w);
  c.paper = PaperTableIIIMeans();
  return c;
}

}  // namespace tetrabot::analysis
