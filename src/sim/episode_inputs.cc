#include "tetrabot/sim/episode_inputs.h"

#include <cstdio>
#include <filesystem>

#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
#include "tetrabot/io/json.h"
#include "tetrabot/io/record.h"

namespace tetrabot::sim {

EngineChoice ChooseEngine(const std::optional<std::string>& option,
                          const std::string& controller, const std::string& option_name) {
  std::string name = ToString(EngineKind::kOde);
  std::string from = option_name;
  if (option) {
    name = *option;
  } else if (std::filesystem::is_regular_file(controller)) {
    const io::Json file = io::ParseJson<io::Json>(io::ReadTextFile(controller), controller);
    if (file.is_object() && file.contains("episode") && file["episode"].is_object() &&
        file["episode"].contains("engine") && file["episode"]["engine"].is_string()) {
      name = file["episode"]["engine"].get<std::string>();
      from = controller + ": field 'episode.engine'";
    }
  }
  return {ParseEngine(name, from), name};
}

void CheckEpisodeInputs(const model::RobotSpec& spec, const control::Controller& controller,
                        const EpisodeSettings& settings, const EpisodeInputNames& names) {
  const double duration = settings.duration;
  if (!(duration > 0.0 && duration <= kMaxEpisodeDuration)) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "%s: %g is out of range, allowed (0, %g] s",
                  names.duration.c_str(), duration, kMaxEpisodeDuration);
    throw io::InputError(buf);
  }
  if (settings.dt) model::CheckTimeStep(spec, *settings.dt, names.dt);
  const double dt = settings.dt.value_or(spec.simulation.dt);
  model::CheckEpisodeSteps(duration, dt, names.duration);
  control::CheckResolvedAt(controller, dt, names.controller);
}

}  // namespace tetrabot::sim
