// Controller files (JSON). Format:
//   { "format": "tetrabot-controller", "version": 1, "type": "sine-sum",
//     "motors": 4, "sines_per_motor": n,
//     "terms": [ [ {"offset": A, "amplitude": B, "frequency": C, "phase": D}, ... n ], ... 4 ],
//     "permutation": [0, 1, 2, 3] }            (optional)
// or, instead of "terms", the raw genome: "genome": [ L doubles ] in the
// order of control/controller.h. Units: rad, rad, rad/s, rad; "units", when
// given, must say so. Besides these, only the notes evolve writes into
// best.json ("fitness_cm", "healthy", "generation", "episode") and a
// built-in's "source" may appear: any other field is refused (a typo would
// silently leave a parameter out). Numbers must be finite; they may lie
// outside the robot's genome bounds (those bound the search, not a file).
#pragma once

#include <string>

#include "tetrabot/control/controller.h"

namespace tetrabot::control {

inline constexpr const char* kControllerFormat = "tetrabot-controller";
inline constexpr int kControllerFormatVersion = 1;

// Parses and validates; `source` names the file in errors (io::InputError).
Controller ParseController(const std::string& json_text, const std::string& source);
Controller LoadController(const std::string& path);

// A built-in controller by name (scenarios/NAME.controller.json, e.g. "demo"),
// or a file path otherwise.
Controller ResolveController(const std::string& name_or_path);

// The controller as JSON in the named-terms form (round-trips exactly).
std::string ToJson(const Controller& c);

}  // namespace tetrabot::control
