// Firmware in the loop: how a gait's distance changes when its servos are
// commanded as firmware does (control/servo_link.h): sampled at an update
// rate, rounded to the servo's goal positions, delayed. One episode per
// link, from the same settled start, against the perfect link's.
#pragma once

#include <string>
#include <vector>

#include "tetrabot/control/controller.h"
#include "tetrabot/control/servo_link.h"
#include "tetrabot/model/model.h"
#include "tetrabot/sim/engine.h"

namespace tetrabot::analysis {

struct FirmwareOptions {
  std::vector<double> rates_hz{30, 50, 100};          // update rates, each in (0, 1000] Hz
  int position_steps = control::kDx117PositionSteps;  // 0: the rates alone
  double position_range_deg = control::kDx117PositionRangeDeg;
  double latency_s = 0.0;  // every link's
  double duration = 7.5;   // s
  sim::EngineKind engine = sim::EngineKind::kOde;
};

// Throws io::InputError naming the option (--rates, --position-resolution,
// --position-range, --latency, --duration) and its allowed range.
void CheckFirmwareOptions(const FirmwareOptions& o);

struct FirmwareRow {
  control::ServoLink link;  // the perfect link first
  bool healthy = true;
  double distance_m = 0.0;
  double heading_deg = 0.0;
  double change = 0.0;              // distance / the perfect link's - 1 (0 when that is 0)
  double max_goal_error_rad = 0.0;  // largest |goal - set point| over the episode's steps
};

struct FirmwareResult {
  std::vector<FirmwareRow> rows;  // perfect; then per rate: unrounded, rounded (if steps)
};

FirmwareResult AnalyzeFirmware(const model::Model& model, const control::Controller& c,
                               const FirmwareOptions& o);

}  // namespace tetrabot::analysis
