// The paper's numbers, once: J. Neubert and H. Lipson, "Tetrabot: Resonance
// Based Locomotion for Harsh Environments" (shared/paper/tetrabot-paper.md). Every value carries
// its unit (in the name or the comment) and where the paper gives it: a table, or the section.
// Nothing here is tuned or derived; the spec defaults, the analyses, the optimiser defaults and the
// report's claims table read these so that a paper value is written in one place.
//
// Why in model/: it is the lowest room of the physics (it depends only on
// io/), so every room that needs a paper value (model's spec defaults,
// control, sim, analysis, optimise, experiment, report) may include it
// without a new dependency. It is header-only constants, namespace
// tetrabot::paper, and includes nothing.
#pragma once

#include <array>

namespace tetrabot::paper {

// ---------------------------------------------------------------- Table I: contact
// "Contact joint simulation parameters", the ODE contact the paper used:
// contact mode dContactApprox1 | dContactSoftCFM (friction pyramid, soft
// constraint). The spec does not take these ODE terms directly: it takes a
// contact stiffness and damping (model/spec.h, ContactSpec), which these
// values give at kContactReferenceDtS with ODE's default ERP.
inline constexpr double kContactMu = 5.0;   // 1, Coulomb friction coefficient (Table I)
inline constexpr double kContactMu2 = 5.0;  // 1, the same, 2nd direction (Table I)
// ODE's soft CFM, s/kg as ODE reads it (Table I, "constraint mixing force parameter")
inline constexpr double kContactSoftCfm = 0.1;
// Not the paper's: ODE's documented default ERP (the paper gives none) and
// the time step at which Table I's CFM is read (the paper gives none either).
inline constexpr double kOdeDefaultErp = 0.2;         // 1, ODE's default (dWorldSetERP)
inline constexpr double kContactReferenceDtS = 1e-3;  // s, assumption: 1 ms

// ---------------------------------------------------------------- Table II: prototype
// "Prototype design parameters".
inline constexpr double kFrameMassKg = 0.776;    // kg, mass of frame (Table II: 776 g)
inline constexpr double kSphereMassKg = 1.392;   // kg, mass of central sphere (Table II: 1392 g)
inline constexpr double kSideLengthM = 0.480;    // m, tetrahedron side length (Table II: 480 mm)
inline constexpr double kSphereRadiusM = 0.070;  // m, radius of centre sphere (Table II: 70 mm)
inline constexpr double kSpringStiffnessNPerM = 360.0;  // N/m, spring constant (Table II)

// ---------------------------------------------------------------- II.D, II.E: the prototype's
// parts
inline constexpr int kBatteryPacks = 2;                // 1, II.E: "two 15V battery packs"
inline constexpr double kBatteryVoltageV = 15.0;       // V, each pack (II.E)
inline constexpr double kBatteryCapacityMah = 2200.0;  // mA*h, each pack (II.E)
// II.D: "the actuators' speed of rotation was bounded at 1.130 rad/s" (the
// simulation's servo; see README for why the default spec does not use it)
inline constexpr double kServoMaxSpeedRadPerS = 1.130;  // rad/s

// ---------------------------------------------------------------- II.C: the evolutionary search
inline constexpr double kEpisodeDurationS = 7.5;  // s, "simulation duration ... 7.5 seconds"
inline constexpr int kGaPopulation = 100;         // 1, "a generation of size 100"
inline constexpr int kGaSurvivors = 50;  // 1, "the best 50 chromosomes" replace the 50 worst
inline constexpr double kGaMutationRate = 0.05;    // 1 per gene, "random mutation at a rate of 5%"
inline constexpr double kGaConvergedShare = 0.95;  // 1, "for all genes 95% or more ... identical"
inline constexpr int kGaRunsPerSetting = 3;        // 1, II.C: GA and hill climber "run three times"
inline constexpr std::array<int, 3> kComparedSinesPerMotor{2, 4, 8};  // 1, II.C: sine waves

// ---------------------------------------------------------------- III.A, III.B: results
inline constexpr double kBestSimulatedDistanceM = 0.56;     // m, III.A: "56 cm" in 7.5 s
inline constexpr double kBestSimulatedSpeedMPerMin = 4.48;  // m/min, III.A
inline constexpr double kPrototypeSpeedMPerMin = 2.3;       // m/min, III.B: measured maximum
inline constexpr double kPrototypeHopHeightM = 0.05;        // m, III.B: "lifting off ... up to 5cm"
inline constexpr int kPrototypeSinesPerMotor = 2;      // 1, III.B: "two superimposed sine waves"
inline constexpr double kDirectionSpacingDeg = 120.0;  // deg, III.B: permuted motors

// ---------------------------------------------------------------- III.C, Table III: power
// "Power consumption of prototype": average over a 20 s period from rest,
// current sampled at 1 kHz.
struct PowerRow {
  const char* gait;  // the gait's name in Table III ("1", "2", "3", "not moving")
  int sines;         // 1, superimposed sine waves per motor; 0 at rest
  double power_w;    // W, average power consumption
};
inline constexpr std::array<PowerRow, 4> kTableIII{
    {{"1", 10, 3.06}, {"2", 1, 2.86}, {"3", 25, 3.11}, {"not moving", 0, 0.77}}};
inline constexpr double kStandingPowerW = 0.77;   // W, Table III "not moving"
inline constexpr double kAveragePowerW = 3.00;    // W, III.C: "averaged for all measurements"
inline constexpr double kBatteryLifeH = 22.0;     // h, III.C: "theoretical duration of operation"
inline constexpr double kPowerAveragingS = 20.0;  // s, III.C: averaging period from rest
inline constexpr double kPowerSampleRateHz = 1000.0;  // Hz, III.C: current sampled at 1 kHz

// ---------------------------------------------------------------- III.D: rolling
inline constexpr double kTippingSpeedMPerS = 1.4;  // m/s, III.D: the sphere's speed that tips

}  // namespace tetrabot::paper
