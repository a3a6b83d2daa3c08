// Electrical power, battery life and cost of transport of a gait (paper III.C,
// Table III): the simulated spring torque on each servo's disk and the disk's
// speed, through a DC motor model behind a gear train (the robot spec's
// `power` section), plus the electronics' standing power, averaged over an
// episode from rest that includes the start-up, as the paper measured it.
//
// Motor model, per servo, for the torque tau (N*m) the servo exerts on its disk
// and the disk's speed omega (rad/s):
//   omega_m = N omega                         motor speed, N the gear ratio
//   tau_m   = tau / (N eta)  if tau omega >= 0  the motor drives the load
//           = tau eta / N    if tau omega <  0  the load drives the motor
//   I       = tau_m / k_t                       current
//   V       = I R + k_t omega_m                 terminal voltage needed
//   P       = max(0, V I) = max(0, I^2 R + tau_m omega_m)
// eta the gear efficiency, k_t the torque constant (= back-EMF constant), R
// the winding resistance. No regeneration: power the load feeds back is
// dissipated, never returned to the batteries, and never offsets another
// motor's draw. A disk at rest (omega = 0: the servo at its set point, inside
// its dead band, or at an end stop) draws no current: the gear train holds
// it. The ideal motor driver draws V I from the supply.
//
// With the dc servo (actuator.servo dc) the motor's voltage u and current I
// are the simulation's own (sim/servo.h), and P = max(0, u I) per motor and
// step: again no regeneration. The power section's motor constants then go
// unused (the dc servo's are the actuator section's), and "voltage limited"
// means a motor driven at the full supply voltage.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "tetrabot/control/controller.h"
#include "tetrabot/model/model.h"
#include "tetrabot/sim/engine.h"
#include "tetrabot/sim/power.h"
#include "tetrabot/model/paper.h"

namespace tetrabot::analysis {

// The motor model above and the dc servo's operating point (sim/power.h,
// shared with a fitness that has a power objective).
using sim::DcMotorPower;
using sim::MotorPoint;
using sim::MotorPower;

// Energy stored in the battery packs (W*h): packs * voltage * capacity. Series
// or parallel, the energy is the same. Throws nothing.
double BatteryEnergyWh(const model::PowerSpec& spec);

// Hours the batteries last at a mean power (W): energy / power; infinite at
// 0 W (or below). Throws nothing.
double BatteryLifeHours(double energy_wh, double mean_power_w);

// A gait that travels less than this over the episode (m) does not move: its
// cost of transport is infinite.
inline constexpr double kMinTravel = 0.001;

struct PowerResult {
  bool healthy = true;
  std::string reason;         // why the episode stopped, if unhealthy
  double duration_s = 0;      // s, simulated after t = 0
  double sample_rate_hz = 0;  // Hz, power samples (every time step)

  double standing_power_w = 0;  // W, electronics (the spec's standing power)
  double mean_power_w = 0;      // W, total: standing + motors
  std::array<double, model::kMotors> motor_mean_power_w{};  // W, each motor
  std::array<double, model::kMotors> motor_peak_power_w{};  // W, each motor
  double peak_power_w = 0;                                  // W, total, highest sample
  double mean_mechanical_power_w = 0;   // W, delivered to the disks (tau omega > 0 summed)
  double voltage_limited_fraction = 0;  // share of samples with a motor needing > supply voltage
                                        // (dc servo: driven at the full supply voltage)
  double energy_j = 0;                  // J, mean power * duration

  double distance_m = 0;       // m, horizontal, frame centre
  double speed_m_per_min = 0;  // m/min
  double weight_n = 0;         // N, whole robot
  // energy / (distance * weight), infinite when the gait travels < kMinTravel
  double cost_of_transport = 0;        // 1, with the standing power
  double motor_cost_of_transport = 0;  // 1, motors only
  double battery_energy_wh = 0;        // W*h
  double battery_life_h = 0;           // h, at the mean power

  // for the figure: power in consecutive windows of `window_s`
  double window_s = 0;                 // s
  std::vector<double> window_t;        // s, centre of each window
  std::vector<double> window_power_w;  // W, total mean power in each window
};

struct PowerOptions {
  sim::EngineKind engine = sim::EngineKind::kOde;  // the physics engine of every episode
  double duration = paper::kPowerAveragingS;  // s, the paper's averaging period (III.C)
  double window = 0.5;  // s, averaging window of the figure's series (over a few gait cycles)
};

// The longest episode the power analysis takes (s): every step is recorded
// (about 0.4 kB each).
inline constexpr double kMaxPowerDuration = 300.0;

// Throws io::InputError ("--duration: 0 is out of range, allowed (0, 300] s",
// the option named as the CLI spells it) unless 0 < duration <=
// kMaxPowerDuration. Call it before anything is simulated.
void CheckPowerOptions(const PowerOptions& options);

// Runs the controller from rest (after the usual settling, motors at 0) and
// integrates the electrical power over every time step. Throws what
// sim::RunEpisode throws (std::invalid_argument for a genome that does not
// match its sines_per_motor); an episode that diverges is data (healthy
// false, reason), never an exception.
PowerResult AnalyzePower(const model::Model& model, const control::Controller& controller,
                         const PowerOptions& options = {});

// ---------------------------------------------------------------- against Table III

// The paper's Table III averaged two ways (W): the three gaits, and all four
// rows with the robot at rest. The paper's "average 3.00 W for all
// measurements" is neither exactly (3.01 and 2.45).
struct PaperPowerMeans {
  double gaits_w = 0;     // W, mean of the rows with sines > 0
  double all_rows_w = 0;  // W, mean of every row
};
PaperPowerMeans PaperTableIIIMeans();

// One controller to compare.
struct PowerInput {
  std::string label;               // how the output names it (the CLI: the argument)
  control::Controller controller;  // run from rest
};

struct PowerRow {
  std::string label;  // the input's label, or "not moving" for the robot at rest
  int sines = 0;      // 1, superimposed sines per motor; 0 for the robot at rest
  PowerResult result;
};

// Controllers beside the robot at rest and the paper's Table III.
struct PowerComparison {
  std::vector<PowerRow> rows;          // the inputs in order, then "not moving" (a zero controller)
  bool all_healthy = true;             // every row's episode healthy
  double battery_energy_wh = 0;        // W*h, BatteryEnergyWh of the spec
  double life_at_paper_average_h = 0;  // h, at paper::kAveragePowerW
  double life_at_standing_power_h = 0;  // h, at the spec's standing power (inf at 0 W)
  int healthy_gaits = 0;                // 1, healthy rows other than the rest row
  double gait_mean_power_w = 0;         // W, their mean; 0 when there are none
  double life_at_gait_mean_h = 0;       // h, at gait_mean_power_w; meaningless without gaits
  PaperPowerMeans paper;                // Table III's means
};

// AnalyzePower of each input, then of the robot at rest (ZeroController(1)).
// Throws what AnalyzePower throws; does not call CheckPowerOptions.
PowerComparison ComparePower(const model::Model& model, const std::vector<PowerInput>& inputs,
                             const PowerOptions& options = {});

}  // namespace tetrabot::analysis
