// Firmware export: a controller as code for the robot's own microcontroller
// (`tetrabot export`). Three targets:
//  - c: tetrabot_gait.h and tetrabot_gait.c, C99 that evaluates equation (5)
//    with the permutation applied and clamps to the servo's set-point limits
//    (actuator.angle_min, angle_max, as sim::StepServo does), at a fixed
//    update rate; no allocation, nothing from libm but sin. The header records
//    the format version, the genome's hash, the robot spec's hash, the source
//    commit, the engine and the simulator's distance in the paper's 7.5 s.
//  - arduino-dynamixel: an Arduino sketch folder NAME/ with NAME.ino (built on
//    the Dynamixel2Arduino library: a config block, micros() scheduling at the
//    rate, a 2 s soft start) and the same tetrabot_gait.h and .c, byte for byte.
//  - csv: the set points at the rate for a given duration, one row an instant.
// The text is a pure function of the inputs and the source commit (no dates),
// so an export can be compared and reproduced.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "tetrabot/common/names.h"
#include "tetrabot/control/controller.h"
#include "tetrabot/control/servo_link.h"
#include "tetrabot/model/model.h"
#include "tetrabot/model/paper.h"
#include "tetrabot/sim/engine.h"

namespace tetrabot::firmware {

enum class Target { kC, kArduinoDynamixel, kCsv };
inline constexpr NameTable<Target, 3> kTargetNames{{"c", "arduino-dynamixel", "csv"}};

// TETRABOT_GAIT_FORMAT_VERSION of the generated C (the API and the macros)
inline constexpr int kFormatVersion = 1;
inline constexpr double kMaxRate = 1000.0;         // Hz, the fastest update rate
inline constexpr double kDefaultRate = 100.0;      // Hz
inline constexpr double kMaxCsvDuration = 3600.0;  // s, the longest CSV (3.6 M rows at 1 kHz)
// the update rate must sample every sine this many times a period at the least
inline constexpr double kSamplesPerPeriod = 8.0;

// The sketch's configuration block: its defaults are the paper's robot (four
// DX-117 servos, protocol 1.0, IDs 1 to 4, the servo's centre, 150 degrees, as
// the motor angle 0). The user edits the block in the sketch; these only set
// what it says first.
struct DynamixelConfig {
  std::array<int, model::kMotors> ids{1, 2, 3, 4};
  double protocol = 1.0;                                  // 1.0: DX, AX, RX series; 2.0: X series
  std::array<int, model::kMotors> direction{1, 1, 1, 1};  // +1 or -1
  std::array<double, model::kMotors> zero_offset_deg{150.0, 150.0, 150.0, 150.0};
  // 1 Mbps: at the DX-117's factory 57600 (57142) bps, four goal writes and
  // their status packets take about 12 ms, longer than a 100 Hz period
  long baud = 1000000;
  double soft_start_s = 2.0;  // s, the set points ramp in from 0 over this
};

struct ExportOptions {
  Target target = Target::kC;
  double rate = kDefaultRate;                  // Hz, the update rate
  double duration = paper::kEpisodeDurationS;  // s, the csv's
  // the engine of the expected distance (c and arduino-dynamixel)
  sim::EngineKind engine = sim::EngineKind::kOde;
  // the servos' goal positions and latency of the expected distance at the
  // rate (a controller file's episode.link: the firmware it was evolved
  // for); its rate is replaced by `rate`
  control::ServoLink link{};
  std::string name = "tetrabot";  // the sketch's (folder and .ino); a C identifier
  DynamixelConfig dynamixel;
};

// file name (relative, '/' between folders) -> contents
using Files = std::map<std::string, std::string>;

// Throws io::InputError naming `option` ("--rate") unless the rate is in
// (0, kMaxRate] Hz and samples every sine of `c` kSamplesPerPeriod times a
// period at the least.
void CheckRate(double rate, const control::Controller& c, const std::string& option = "--rate");
// Throws io::InputError naming `option` unless the duration is in
// (0, kMaxCsvDuration] s.
void CheckCsvDuration(double duration, const std::string& option = "--duration");
// Throws io::InputError naming `option` unless `name` is a C identifier of
// at most 63 characters (a sketch's folder, file and Arduino's rule).
void CheckSketchName(const std::string& name, const std::string& option = "--sketch");

// FNV-1a 64 of the genes' IEEE-754 bits, each 8 bytes least significant
// first, in the genome's order (control/controller.h); the permutation is
// not in it (the header records it apart).
std::uint64_t GenomeHash(const control::Controller& c);
// FNV-1a 64 of model::ToYaml(spec): the complete spec, as `tetrabot robot`
// prints it.
std::uint64_t SpecHash(const model::RobotSpec& spec);
// "fnv1a64:" and 16 lower-case hex digits
std::string HashText(std::uint64_t h);

// The names of the files Export writes for `options` (its target and sketch
// name), as Files' keys, without simulating anything: for checking where
// they go before the export.
std::vector<std::string> FileNames(const ExportOptions& options);

// The files of `options.target` for `controller` on `model` (the keys are
// FileNames(options)). The c and
// arduino-dynamixel targets run one episode (sim::RunEpisode, default
// settings, options.engine) for the expected distance. Checks as the Check
// functions above (io::InputError), before simulating anything; throws what
// RunEpisode throws.
Files Export(const model::Model& model, const control::Controller& controller,
             const ExportOptions& options);

// The set points as CSV: "t,motor0,...,motor3" and one row for each
// t = k / rate, k = 0 .. floor(duration rate + 1e-9), clamped to the servo's
// limits, %.17g. Checks as CheckRate and CheckCsvDuration.
std::string SetPointsCsv(const model::Model& model, const control::Controller& controller,
                         double rate, double duration);

}  // namespace tetrabot::firmware
