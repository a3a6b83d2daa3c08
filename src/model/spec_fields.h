// The one table of robot spec fields: YAML path, unit, allowed range and the
// source of the default. Reading, validation and the commented YAML that
// `tetrabot robot default` prints are all driven by it, so they cannot drift
// apart.
#pragma once

#include "../io/yaml_fields.h"
#include "tetrabot/model/spec.h"

namespace tetrabot::model::detail {

using io::yaml::EnumChoice;
using io::yaml::Range;

// Where the ranges come from, where several fields share a reason. Where the
// physics gives no bound, a scale rule: the tool is for robots of this kind,
// from a tenth to ten times the prototype's size (a thousandth to a thousand
// times its mass; the masses are held to 1/100 to 100 times).
inline constexpr const char* kMassScale =
    "1/100 to 100 times the default, the prototype's scale (Table II)";
inline constexpr const char* kLengthScale =
    "1/10 to 10 times the default, the prototype's scale (Table II)";
inline constexpr const char* kShare = "a share";
inline constexpr const char* kServoSpeed =
    "0.1 rad/s (a 300 deg sweep in 52 s) to 100 rad/s, a direct drive; servos lie between the "
    "paper's 1.13 and about 26 rad/s (0.04 s per 60 deg)";
inline constexpr const char* kServoTravel =
    "one turn either way, a multi-turn servo; the DX-117 travels 300 deg (ROBOTIS e-Manual)";
inline constexpr const char* kSupply = "servo supplies, 4.8 V hobby servos to 48 V drives";
inline constexpr const char* kFriction =
    "real pairs lie in 0.04 (PTFE) to about 2 (rubber on dry concrete); Table I's 5 is ODE "
    "practice for grip, 100 grips as if infinite";
inline constexpr const char* kDrive =
    "0 to 160 Hz, beyond any servo's bandwidth; the time step bounds the maximum further";
inline constexpr const char* kPhase = "two periods either way: D is periodic in 2 pi";

// The field table of RobotSpec (see io/yaml_fields.h for the visitor protocol).
template <class V, class Spec>
void VisitSpecFields(V& v, Spec& s) {
  v.Section("frame", "rigid tetrahedral frame: one body, 4 vertex spheres + 6 edge tubes");
  v.Field("frame.mass", s.frame.mass, Range{0.01, 100, false, kMassScale}, "kg", "Table II (776 g)");
  v.Field("frame.side_length", s.frame.side_length, Range{0.05, 5, false, kLengthScale}, "m",
          "Table II (480 mm), vertex centre to vertex centre");
  v.Field("frame.vertex_radius", s.frame.vertex_radius, Range{0.002, 0.2, false, kLengthScale}, "m",
          "assumption: 2 cm rubber-coated vertex spheres (Fig. 2 (d), (g))");
  v.Field("frame.tube_radius", s.frame.tube_radius, Range{0.0008, 0.08, false, kLengthScale}, "m",
          "assumption: 16 mm carbon-fibre tubes");
  v.Field("frame.vertex_mass_share", s.frame.vertex_mass_share, Range{0, 1, false, kShare}, "1",
          "assumption: half of the frame mass in the printed ABS vertices, half in the tubes");

  v.Section("sphere", "central sphere carrying the servos, controller and batteries");
  v.Field("sphere.mass", s.sphere.mass, Range{0.01, 100, false, kMassScale}, "kg", "Table II (1392 g)");
  v.Field("sphere.radius", s.sphere.radius, Range{0.007, 0.7, false, kLengthScale}, "m", "Table II (70 mm)");

  v.Section("spring", "four extension springs, vertex to mount point; they pull only");
  v.Field("spring.stiffness", s.spring.stiffness,
          Range{3.6, 36000, false,
                "1/100 to 100 times Table II's 360 N/m: rubber cord to a stiff coil spring"}, "N/m", "Table II (360 N/m)");
  v.Field("spring.rest_length", s.spring.rest_length,
          Range{0, 1.5, false,
                "0, an ideal zero-length spring, to 10 times the assumed 15 cm; the frame bounds "
                "it further"}, "m",
          "assumption: pre-stretched about 4 cm at rest, sphere sags about 2 cm");
  v.Field("spring.damping", s.spring.damping,
          Range{0, 1000, false, "at most critical damping, a rule of its own bounds it further"}, "N*s/m",
          "assumption: light damping (0-0.5 keeps moderate gaits, 2 kills them)");

  v.Section("actuator",
            "servo turning a disk (pulley) whose rim carries the spring mount point; angle 0 "
            "puts the mount point nearest the vertex");
  v.Field("actuator.disk_radius", s.actuator.disk_radius, Range{0.003, 0.3, false, kLengthScale}, "m",
          "assumption: 3 cm disk (locomotion grows with disk size)");
  v.Field("actuator.disk_offset", s.actuator.disk_offset,
          Range{0, 0.75, false, "0 to 10 times the default; the frame bounds it further"}, "m",
          "assumption: disk centre 5 mm outside the sphere surface");
  EnumChoice(v, "actuator.servo", s.actuator.servo, kServoNames,
             "ideal: bounded speed and acceleration, no torque limit (every committed result); "
             "dc: DX-117 DC motor behind the gearbox, P controller, back-drivable");
  v.Field("actuator.max_speed", s.actuator.max_speed, Range{0.1, 100, false, kServoSpeed}, "rad/s",
          "assumption: a typical servo; the paper's literal 1.130 rad/s cannot move the robot "
          "(preset paper-literal-servo)");
  v.Field("actuator.max_acceleration", s.actuator.max_acceleration,
          Range{1, 1e4, false,
                "1e4 rad/s^2 reaches 10 rad/s in 1 ms, beyond what a geared rotor allows"}, "rad/s^2",
          "assumption: the paper says only that the acceleration was smoothed");
  v.Field("actuator.angle_min", s.actuator.angle_min, Range{-6.3, 6.3, false, kServoTravel}, "rad",
          "assumption: about 300 degrees of Dynamixel DX-117 travel");
  v.Field("actuator.angle_max", s.actuator.angle_max, Range{-6.3, 6.3, false, kServoTravel}, "rad",
          "assumption: about 300 degrees of Dynamixel DX-117 travel");
  v.Field("actuator.rated_voltage", s.actuator.rated_voltage, Range{3, 60, false, kSupply}, "V",
          "dc servo: DX-117 datasheet (ROBOTIS e-Manual), the voltage of the next three");
  v.Field("actuator.stall_torque", s.actuator.stall_torque,
          Range{0.01, 100, false,
                "micro servos (about 0.02 N*m) to the largest Dynamixels (about 40 N*m, ROBOTIS "
                "e-Manual)"}, "N*m",
          "dc servo: DX-117 datasheet, 3.7 N*m at 18.5 V (at the disk, gear losses included)");
  v.Field("actuator.stall_current", s.actuator.stall_current,
          Range{0.01, 100, false, "micro servos (about 0.1 A) to industrial drives (tens of A)"}, "A",
          "dc servo: DX-117 datasheet, 1.9 A at 18.5 V");
  v.Field("actuator.no_load_speed", s.actuator.no_load_speed, Range{0.1, 100, false, kServoSpeed}, "rad/s",
          "dc servo: DX-117 datasheet, 85 rpm at 18.5 V");
  v.Field("actuator.compliance_slope", s.actuator.compliance_slope,
          Range{1e-3, 6.3, false,
                "1e-3 rad, a 12-bit encoder's step (1.5e-3 rad), to one turn; the DX's slopes of "
                "1 to 254 x 0.29 deg lie between (ROBOTIS e-Manual)"}, "rad",
          "dc servo: DX-117 default compliance slope 32 x 0.29 deg; error of full voltage");
  v.Field("actuator.velocity_gain", s.actuator.velocity_gain,
          Range{0, 10, false, "0, the DX's P-only firmware, to a D term far beyond any servo's"}, "s",
          "dc servo: an optional D term; the DX firmware is P only");
  v.Field("actuator.rotor_inertia", s.actuator.rotor_inertia,
          Range{1e-10, 1e-4, false,
                "rotors of 6 to 60 mm motors, about 1e-9 to 1e-5 kg*m^2 (maxon, Faulhaber "
                "catalogues)"}, "kg*m^2",
          "dc servo: assumption, a 16-17 mm coreless motor at its shaft; times gear_ratio^2");

  v.Section("contact",
            "ground contact, Table I: dContactApprox1 | dContactSoftCFM; softness as "
            "stiffness and damping so that ERP and CFM follow the time step");
  v.Field("contact.mu", s.contact.mu, Range{0, 100, false, kFriction}, "1", "Table I (5.0)");
  v.Field("contact.mu2", s.contact.mu2, Range{0, 100, false, kFriction}, "1", "Table I (5.0)");
  v.Field("contact.stiffness", s.contact.stiffness,
          Range{10, 1e8, false,
                "per point, a foam mat (about 1e2 N/m) to steel on concrete (about 1e8 N/m); "
                "the time-step rule bounds it further"}, "N/m",
          "Table I: soft CFM 0.1 with ODE's default ERP 0.2 at dt = 1 ms, kp = ERP/(CFM dt)");
  v.Field("contact.damping", s.contact.damping,
          Range{0, 1e5, false, "0 to far past critical; the time-step rule bounds it further"}, "N*s/m",
          "Table I: kd = (1 - ERP)/CFM at dt = 1 ms");
  v.Field("contact.max_contacts", s.contact.max_contacts,
          Range{1, 16, false, "one point to 16; four fix a face"}, "1",
          "assumption: contact points per geom pair");

  v.Section("simulation", "time stepping (a fixed step, in every engine)");
  v.Field("simulation.dt", s.simulation.dt,
          Range{kMinTimeStep, kMaxTimeStep, false,
                "1/100 to 20 times the 1 ms of Table I's contact; the contact, springs and "
                "genome bound it further"}, "s",
          "assumption: 1 ms, the step Table I's contact values refer to");
  v.Field("simulation.gravity", s.simulation.gravity,
          Range{0, 30, false,
                "0, free fall, to 24.8 m/s^2 at Jupiter's cloud tops; Mars 3.71, Moon 1.62 "
                "(NASA planetary fact sheets)"}, "m/s^2", "standard gravity");
  v.Field("simulation.settle_time", s.simulation.settle_time,
          Range{0, 60, false, "0, the static solution, to a minute, many damping times"}, "s",
          "assumption: settling from the static solution before t = 0, motors at 0");

  v.Section("health", "an episode beyond these bounds stops and is reported unhealthy");
  v.Field("health.max_speed", s.health.max_speed,
          Range{2, 1000, false,
                "above the built-in gaits' fastest body (1.2 m/s, native) to 3 times the speed "
                "of sound"}, "m/s",
          "assumption: 10 times any speed seen in a healthy gait");
  v.Field("health.max_angular_speed", s.health.max_angular_speed,
          Range{30, 1e5, false,
                "twice the built-in gaits' fastest turning (the sphere, 15 rad/s, native) to 1e5"}, "rad/s",
          "assumption: far above any healthy gait");
  v.Field("health.max_penetration", s.health.max_penetration,
          Range{1e-4, 1, false,
                "0.1 mm to 1 m; it must also exceed the static contact compression"}, "m",
          "assumption: deeper ground contact means the contact solver has failed");

  v.Section("genome",
            "search space of the sine-sum controller, equation (5): per motor n terms "
            "A + B sin(C t + D)");
  v.Field("genome.sines_per_motor", s.genome.sines_per_motor,
          Range{1, 64, false, "the paper's 2, 4 and 8 with room to spare"}, "1",
          "paper: n = 2 for the prototype gait (2, 4, 8 in the optimiser comparison)");
  v.Field("genome.offset_min", s.genome.offset_min, Range{-6.3, 6.3, false, kServoTravel}, "rad",
          "assumption: with n = 2 the offsets together span the servo range");
  v.Field("genome.offset_max", s.genome.offset_max, Range{-6.3, 6.3, false, kServoTravel}, "rad", "assumption");
  v.Field("genome.amplitude_min", s.genome.amplitude_min, Range{-6.3, 6.3, false, kServoTravel}, "rad", "assumption");
  v.Field("genome.amplitude_max", s.genome.amplitude_max, Range{-6.3, 6.3, false, kServoTravel}, "rad", "assumption");
  v.Field("genome.frequency_min", s.genome.frequency_min, Range{0, 1000, false, kDrive}, "rad/s", "assumption");
  v.Field("genome.frequency_max", s.genome.frequency_max, Range{0, 1000, false, kDrive}, "rad/s",
          "assumption: up to 6.4 Hz, twice the vertical resonance");
  v.Field("genome.phase_min", s.genome.phase_min, Range{-12.6, 12.6, false, kPhase}, "rad", "assumption");
  v.Field("genome.phase_max", s.genome.phase_max, Range{-12.6, 12.6, false, kPhase}, "rad", "assumption: 2 pi");

  v.Section("power",
            "electrical power (analyze power): per servo a DC motor behind a gear train, "
            "P = I^2 R + k_t I omega_m, I = motor torque / k_t, no regeneration; plus the "
            "electronics' standing power; battery packs");
  v.Field("power.standing_power", s.power.standing_power,
          Range{0, 1000, false, "0 to a kilowatt of electronics"}, "W",
          "Table III, 'not moving' (0.77 W)");
  v.Field("power.supply_voltage", s.power.supply_voltage, Range{3, 60, false, kSupply}, "V",
          "II.E: the 15 V battery packs feed the servos");
  v.Field("power.torque_constant", s.power.torque_constant,
          Range{1e-4, 1, false,
                "catalogue motors, about 1 mN*m/A (6 mm) to 1 N*m/A (large industrial)"}, "N*m/A",
          "assumption: DX-117 class coreless motor; with the gear ratio a no-load disk speed "
          "of 8.7 rad/s at 15 V");
  v.Field("power.winding_resistance", s.power.winding_resistance,
          Range{0.01, 1000, false,
                "catalogue terminal resistances, about 0.03 ohm (large) to hundreds (6 mm)"}, "ohm",
          "assumption: stall current 3 A at 15 V, stall torque 3.6 N*m at the disk (DX-117 about "
          "3.7 N*m)");
  v.Field("power.gear_ratio", s.power.gear_ratio,
          Range{1, 1e4, false, "1, a direct drive, to 1e4; servo gear trains are 100 to 500"}, "1",
          "assumption: Dynamixel DX-117 gear reduction 1/192.6 (maker's data, not the paper)");
  v.Field("power.gear_efficiency", s.power.gear_efficiency,
          Range{0, 1, true, "an efficiency, above 0 for power to pass"}, "1",
          "assumption: a multi-stage spur gear train, both directions of power flow");
  v.Field("power.battery_packs", s.power.battery_packs, Range{1, 100, false, "1 to 100 packs"}, "1",
          "II.E: two battery packs in the sphere");
  v.Field("power.battery_voltage", s.power.battery_voltage,
          Range{1, 100, false, "one 1.2 V cell to a 100 V pack"}, "V",
          "II.E: 15 V each");
  v.Field("power.battery_capacity", s.power.battery_capacity,
          Range{10, 1e6, false, "a 10 mA*h coin cell to a 1000 A*h pack"}, "mA*h",
          "II.E: 2200 mAh each");
}

}  // namespace tetrabot::model::detail
