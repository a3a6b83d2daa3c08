// What a front end (the CLI's simulate and robustness, the Python module)
// decides and checks about the inputs of an episode before running one, so
// that each front end makes the same choice and refuses the same input with
// the same one-line message (io::InputError), naming the input as that
// front end calls it.
#pragma once

#include <optional>
#include <string>

#include "tetrabot/control/controller.h"
#include "tetrabot/model/spec.h"
#include "tetrabot/sim/engine.h"
#include "tetrabot/sim/episode.h"

namespace tetrabot::sim {

// ---------------------------------------------------------------- the engine
struct EngineChoice {
  EngineKind engine = EngineKind::kOde;
  std::string name;  // as given
};

// The engine of a command that runs a controller: `option` when given, else
// the controller file's (an evolve run's best.json says the engine its
// fitness came from: field 'episode.engine'), else ODE. `controller` is the
// controller's name or path, already read whole and checked by
// control::ResolveController (a built-in's name is no file). Throws
// io::InputError naming `option_name` (e.g. "--engine") or the file's field
// for an unknown or unbuilt engine.
EngineChoice ChooseEngine(const std::optional<std::string>& option,
                          const std::string& controller,
                          const std::string& option_name = "--engine");

// ---------------------------------------------------------------- the episode
// The longest episode a front end runs (s): a day of robot time.
inline constexpr double kMaxEpisodeDuration = 86400.0;

// How a front end names the inputs CheckEpisodeInputs checks.
struct EpisodeInputNames {
  std::string duration = "--duration";
  std::string dt = "--dt";
  std::string controller;  // the controller's file or name, or where its genes came from
};

// Throws io::InputError naming the input unless one episode of `controller`
// on `spec` for settings.duration at settings.dt (else the spec's
// simulation.dt) can run: the duration in (0, kMaxEpisodeDuration] s, the
// step suited to the spec (model::CheckTimeStep), 1 to
// model::kMaxEpisodeSteps steps, and every sine of the controller resolved
// at the step (control::CheckResolvedAt). In that order, so that the first
// bad input is the one named.
void CheckEpisodeInputs(const model::RobotSpec& spec, const control::Controller& controller,
                        const EpisodeSettings& settings, const EpisodeInputNames& names);

// ---------------------------------------------------------------- the servo link
// The firmware's link (control/servo_link.h) as a front end's options give
// it: each given value checked against its range (an update rate in
// (0, 1000] Hz, position steps in [2, 2^20], a position range in (0, 360]
// degrees, a latency in [0, 1000] ms), the rest the perfect link's. Throws
// io::InputError naming the option and the allowed range.
struct ServoLinkOptions {
  std::optional<double> update_rate_hz = std::nullopt;
  std::optional<int> position_steps = std::nullopt;
  std::optional<double> position_range_deg = std::nullopt;
  std::optional<double> latency_ms = std::nullopt;
  bool given() const {
    return update_rate_hz || position_steps || position_range_deg || latency_ms;
  }
};
struct ServoLinkNames {
  std::string update_rate = "--update-rate";
  std::string position_steps = "--position-resolution";
  std::string position_range = "--position-range";
  std::string latency = "--latency";
};
control::ServoLink MakeServoLink(const ServoLinkOptions& options, const ServoLinkNames& names = {});

// The link of a command that runs a controller: the controller file's (an
// evolve run's best.json records the firmware its fitness came through:
// field 'episode.link'), each field that an option gives replaced by the
// option's value (`--latency 10` adds a latency to the run's rate and goal
// positions), the perfect link's values for the fields neither gives. Throws io::InputError naming the option (as `names` call them) or
// the file's field. A `controller` that is no file (a built-in's name, or
// "") has no link of its own.
control::ServoLink ChooseLink(const ServoLinkOptions& options, const std::string& controller,
                              const ServoLinkNames& names = {});

}  // namespace tetrabot::sim
