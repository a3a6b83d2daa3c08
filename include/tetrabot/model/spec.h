// The editable robot specification: plain structs with the defaults of the
// paper's prototype (Table I, Table II) and named assumptions where the paper
// is silent. A spec is what a user edits (YAML); it is validated and compiled
// into an immutable Model (model/model.h) before any simulation.
//
// Every field states its unit. The embedded default YAML
// (scenarios/default-robot.yaml) carries the source of every value.
#pragma once

#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tetrabot/common/names.h"
#include "tetrabot/model/paper.h"

namespace tetrabot::model {

// ---------------------------------------------------------------- frame
// The rigid tetrahedral frame: one rigid body, 4 vertex spheres and 6 edge
// tubes as collision geoms.
struct FrameSpec {
  double mass = paper::kFrameMassKg;         // kg, total frame mass (Table II: 0.776)
  double side_length = paper::kSideLengthM;  // m, tetrahedron edge, vertex centre to vertex
                                             // centre (Table II: 0.480)
  double vertex_radius = 0.020;              // m, radius of each vertex sphere (assumption)
  double tube_radius = 0.008;                // m, outer radius of each edge tube (assumption)
  double vertex_mass_share = 0.5;  // 1, share of the frame mass in the 4 vertices (assumption)
};

// ---------------------------------------------------------------- sphere
// The central sphere carrying the four servos; a second rigid body.
struct SphereSpec {
  double mass = paper::kSphereMassKg;     // kg (Table II: 1.392)
  double radius = paper::kSphereRadiusM;  // m (Table II: 0.070)
};

// ---------------------------------------------------------------- springs
// Four identical extension springs, vertex to mount point. Pull only.
struct SpringSpec {
  double stiffness = paper::kSpringStiffnessNPerM;  // N/m (Table II: 360)
  double rest_length = 0.150;                       // m, unstretched length (assumption)
  double damping = 0.2;                             // N*s/m, along the spring (assumption)
};

// ---------------------------------------------------------------- servos
// One servo per spring; it turns a disk whose rim carries the spring's mount
// point. The disk plane contains the direction to its vertex (a pulley), so
// turning the disk lengthens or shortens the spring.
//
// Two servo laws (sim/servo.h): `ideal` tracks the set point within the speed
// and acceleration bounds whatever the load (no torque limit: the default,
// the law of every committed result); `dc` is a DC motor behind the gearbox
// driven by a proportional position controller, with the datasheet of the
// paper's Dynamixel DX-117 at its rated voltage, fed from power.supply_voltage
// through power.gear_ratio. Its line is four-quadrant: the spring can
// back-drive the gearbox (the DX's spur gears do).
enum class ServoKind { kIdeal, kDc };
inline constexpr NameTable<ServoKind, 2> kServoNames{{"ideal", "dc"}};

struct ActuatorSpec {
  double disk_radius = 0.030;  // m, mount point distance from the disk axis (assumption)
  double disk_offset = 0.075;  // m, sphere centre to disk centre, toward the vertex (assumption)
  ServoKind servo = ServoKind::kIdeal;  // the servo law
  // ideal servo
  double max_speed = 6.5;      // rad/s, servo speed bound (assumption; see README)
  double max_acceleration = 200.0;  // rad/s^2, servo acceleration bound (assumption)
  double angle_min = -2.6;          // rad, lower end of the servo range (assumption)
  double angle_max = 2.6;           // rad, upper end of the servo range (assumption)
  // dc servo: datasheet values at the disk (output) side, at rated_voltage
  double rated_voltage = 18.5;   // V (DX-117 datasheet)
  double stall_torque = 3.7;     // N*m (DX-117 datasheet, at 18.5 V)
  double stall_current = 1.9;    // A (DX-117 datasheet, at 18.5 V)
  double no_load_speed = 8.90;   // rad/s (DX-117 datasheet: 85 rpm at 18.5 V)
  double compliance_slope = 0.162;  // rad, error of full supply voltage (DX-117 default
                                    // compliance slope 32 units x 0.29 degrees)
  double velocity_gain = 0.0;    // s, D term of the controller (the DX firmware is P only)
  double rotor_inertia = 1e-7;   // kg*m^2, at the motor shaft (assumption: a 16-17 mm
                                 // coreless motor); reflected as rotor_inertia gear_ratio^2
};

// ---------------------------------------------------------------- contact
// Contact of the robot's geoms with the ground and with each other: Coulomb
// friction in two directions along the ground, and a soft contact, a spring
// and damper along the contact normal at every contact point, at most
// max_contacts points per pair of touching geoms. Stated in physical terms so
// that it means the same at any time step and for any engine; each engine
// maps it to its own terms (sim/ode/ for ODE's).
//
// Table I gives the paper's contact in ODE's terms (a friction pyramid and a
// soft constraint, CFM 0.1); its values are converted: the stiffness and
// damping below are what CFM 0.1 with ODE's default ERP 0.2 amount to at a
// 1 ms step (paper.h; a test checks the conversion).
struct ContactSpec {
  double mu = paper::kContactMu;    // 1, Coulomb friction, first direction (Table I: 5.0)
  double mu2 = paper::kContactMu2;  // 1, Coulomb friction, second direction (Table I: 5.0)
  double stiffness = 2000.0;        // N/m, normal, per contact point (Table I, converted)
  double damping = 8.0;             // N*s/m, normal, per contact point (Table I, converted)
  int max_contacts = 4;             // 1, contact points per pair of geoms (assumption)
};

// ---------------------------------------------------------------- simulation

// The time steps anything accepts (s): the spec's simulation.dt, the CLI's
// --dt and sim::RunEpisode all check [kMinTimeStep, kMaxTimeStep]. Input
// bounds against nonsense, not accuracy promises: 1/100 and 20 times the
// default step. CheckTimeStep bounds a step further by what the robot's
// stiffest parts and fastest drive allow.
inline constexpr double kMinTimeStep = 1e-5;
inline constexpr double kMaxTimeStep = 0.02;
// The most steps one episode may take (its settling not counted): 2.8 hours
// of robot time at 1 ms; about 30 s of ODE on this project's 2-core machine.
inline constexpr double kMaxEpisodeSteps = 1e7;

struct SimulationSpec {
  double dt = 0.001;         // s, fixed time step (assumption), [kMinTimeStep, kMaxTimeStep]
  double gravity = 9.81;     // m/s^2, downward
  double settle_time = 1.0;  // s, settling before t = 0 with motors at 0
};

// ---------------------------------------------------------------- health
// Bounds beyond which an episode is declared numerically unhealthy.
struct HealthSpec {
  double max_speed = 30.0;           // m/s, any body
  double max_angular_speed = 300.0;  // rad/s, any body
  double max_penetration = 0.03;     // m, depth of any ground contact
};

// ---------------------------------------------------------------- controller layout
// Search space of the sine-sum controller (equation 5): bounds of each gene.
struct GenomeSpec {
  int sines_per_motor = 2;                  // n of equation (5)
  double offset_min = -1.3;                 // rad, A (two terms span the servo range)
  double offset_max = 1.3;                  // rad
  double amplitude_min = 0.0;               // rad, B
  double amplitude_max = 1.3;               // rad
  double frequency_min = 0.0;               // rad/s, C
  double frequency_max = 40.0;              // rad/s
  double phase_min = 0.0;                   // rad, D
  double phase_max = 2 * std::numbers::pi;  // rad
};

// ---------------------------------------------------------------- power
// Electrical power of the servos and electronics (paper III.C, Table III): a
// DC motor behind a gear train per servo, plus the electronics' standing
// power, fed by the battery packs of II.E. Only the standing power, the
// supply voltage and the packs are the paper's; the motor and gear constants
// are assumptions for the Dynamixel DX-117 (a 12 V class servo, gear
// reduction about 1/192, stall torque about 3.7 N*m), see README.
struct PowerSpec {
  double standing_power = paper::kStandingPowerW;   // W, electronics and idle servos, robot at
                                                    // rest (Table III: 0.77)
  double supply_voltage = paper::kBatteryVoltageV;  // V, servo supply (II.E: 15 V packs)
  double torque_constant = 0.009;   // N*m/A, = back-EMF constant V*s/rad (assumption)
  double winding_resistance = 5.0;  // ohm, motor terminal resistance (assumption)
  double gear_ratio = 192.6;        // 1, motor turns per disk turn (assumption: DX-117 1/192.6)
  double gear_efficiency = 0.7;     // 1, gear train, both directions of power flow (assumption)
  int battery_packs = paper::kBatteryPacks;              // 1, number of packs (II.E: 2)
  double battery_voltage = paper::kBatteryVoltageV;      // V, nominal voltage of each pack
                                                         // (II.E: 15)
  double battery_capacity = paper::kBatteryCapacityMah;  // mA*h, charge of each pack
                                                         // (II.E: 2200)
};

// The whole editable robot.
struct RobotSpec {
  std::string name = "tetrabot-prototype";
  FrameSpec frame;
  SphereSpec sphere;
  SpringSpec spring;
  ActuatorSpec actuator;
  ContactSpec contact;
  SimulationSpec simulation;
  HealthSpec health;
  GenomeSpec genome;
  PowerSpec power;
};

// A number field of the spec's field table, found by its YAML path: what
// randomised conditions vary (robust/conditions.h). `value` points into the
// spec it was found in.
struct NumberField {
  double* value;
  double min, max;  // the allowed range
  bool open_min;    // min itself excluded
  const char* unit;
};
// The real-valued field `path` (e.g. "contact.mu") of `spec`, or nullopt when
// the table has no such field (integer and choice fields are not found).
std::optional<NumberField> FindNumberField(RobotSpec& spec, std::string_view path);
// The paths FindNumberField finds, in the table's order.
std::vector<std::string> NumberFieldPaths();

// Throws io::InputError naming `source`, the field and its allowed range for
// the first field out of range (in the order of the spec's field table), or
// for bounds that contradict each other. Returns normally for a valid spec.
void Validate(const RobotSpec& spec, const std::string& source);

// The sphere against the frame: their reduced mass (kg), and the spring
// damping (N*s/m) that damps their relative motion critically. Four springs
// of a tetrahedron give 4k/3 and 4c/3 along any axis (the sum of n n^T over
// the four directions is 4/3 I; the tension's stiffness left out), so the
// damping ratio is c / sqrt(3 k m_r). Validate refuses more than critical.
double ReducedMass(const RobotSpec& spec);
double CriticalSpringDamping(const RobotSpec& spec);

// Throws io::InputError ("WHAT: ...", with the allowed range; WHAT names the
// file and field, "FILE: field 'simulation.dt'", or the option, "--dt")
// unless the step `dt` suits `spec`:
// - in [kMinTimeStep, kMaxTimeStep];
// - stable and resolved for the explicit forces. Each stiff part is a mass
//   on a spring and damper, stepped by semi-implicit Euler (the native
//   engine's contact, every engine's springs). That is stable while
//   (w dt)^2 + 2 (c/m) dt < 4, w^2 = k/m; the rule asks for <= 1, a margin of
//   4 (w dt <= 1 undamped, MuJoCo's "time constant >= 2 steps" is about
//   w dt <= 0.5). The contact: four vertices' stiffness and damping on the
//   frame's mass (ODE and MuJoCo solve it implicitly, the native engine
//   does not; the rule holds in every engine so that a spec means the same
//   in each); the springs: four of them on the reduced mass;
// - fine enough for the drive: each sine of the genome's fastest frequency
//   takes at least 8 steps a period (frequency_max dt <= pi/4).
// Validate checks simulation.dt with it; the CLI's --dt also goes through it.
void CheckTimeStep(const RobotSpec& spec, double dt, const std::string& what);

// Throws io::InputError ("WHAT: ...", as CheckTimeStep) unless an episode of
// `duration` seconds at step `dt` takes at least one step and at most
// kMaxEpisodeSteps.
void CheckEpisodeSteps(double duration, double dt, const std::string& what);

}  // namespace tetrabot::model
