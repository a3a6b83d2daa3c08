#include "tetrabot/sim/episode_inputs.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
#include "tetrabot/io/json.h"
#include "tetrabot/io/record.h"

namespace tetrabot::sim {

EngineChoice ChooseEngine(const std::optional<std::string>& option, const std::string& controller,
                          const std::string& option_name) {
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

namespace {
void Refuse(const std::string& name, double x, const char* range, const char* unit) {
  char buf[240];
  std::snprintf(buf, sizeof buf, "%s: %g is out of range, allowed %s %s", name.c_str(), x, range,
                unit);
  throw io::InputError(buf);
}
}  // namespace

control::ServoLink MakeServoLink(const ServoLinkOptions& o, const ServoLinkNames& names) {
  control::ServoLink link;
  if (o.update_rate_hz) {
    const double f = *o.update_rate_hz;
    if (!(f > 0.0 && f <= control::kMaxUpdateRateHz))
      Refuse(names.update_rate, f, "(0, 1000]", "Hz");
    link.update_rate_hz = f;
  }
  if (o.position_steps) {
    const int n = *o.position_steps;
    if (n < control::kMinPositionSteps || n > control::kMaxPositionSteps) {
      Refuse(names.position_steps, n, "[2, 1048576]", "steps");
    }
    link.position_steps = n;
  }
  if (o.position_range_deg) {
    const double r = *o.position_range_deg;
    if (!(r > 0.0 && r <= 360.0)) Refuse(names.position_range, r, "(0, 360]", "degrees");
    link.position_range_deg = r;
  }
  if (o.latency_ms) {
    const double l = *o.latency_ms;
    if (!(l >= 0.0 && l <= control::kMaxLatencyS * 1e3))
      Refuse(names.latency, l, "[0, 1000]", "ms");
    link.latency_s = l * 1e-3;
  }
  return link;
}

control::ServoLink ChooseLink(const ServoLinkOptions& options, const std::string& controller,
                              const ServoLinkNames& option_names) {
  if (!std::filesystem::is_regular_file(controller)) return MakeServoLink(options, option_names);
  const io::Json file = io::ParseJson<io::Json>(io::ReadTextFile(controller), controller);
  if (!(file.is_object() && file.contains("episode") && file["episode"].is_object() &&
        file["episode"].contains("link"))) {
    return MakeServoLink(options, option_names);
  }
  const io::Json& link = file["episode"]["link"];
  const std::string field = controller + ": field 'episode.link";
  if (!link.is_object()) throw io::InputError(field + "': expected an object");
  ServoLinkOptions given;
  ServoLinkNames names;
  for (const auto& [key, value] : link.items()) {
    const std::string name = field + "." + key + "'";
    if (key != "position_steps" && !value.is_number()) {
      throw io::InputError(name + ": expected a number");
    }
    if (key == "update_rate_hz") {
      if (value.get<double>() != 0.0) given.update_rate_hz = value.get<double>();
      names.update_rate = name;
    } else if (key == "position_steps") {
      if (!value.is_number_integer()) throw io::InputError(name + ": expected an integer");
      const long long steps = value.get<long long>();
      if (steps != 0 &&
          (steps < control::kMinPositionSteps || steps > control::kMaxPositionSteps)) {
        throw io::InputError(name + ": " + std::to_string(steps) +
                             " is out of range, allowed [2, 1048576] steps");
      }
      if (steps != 0) given.position_steps = static_cast<int>(steps);
      names.position_steps = name;
    } else if (key == "position_range_deg") {
      given.position_range_deg = value.get<double>();
      names.position_range = name;
    } else if (key == "latency_ms") {
      given.latency_ms = value.get<double>();
      names.latency = name;
    } else {
      throw io::InputError(name +
                           ": unknown field, allowed latency_ms, position_range_deg, "
                           "position_steps, update_rate_hz");
    }
  }
  MakeServoLink(given, names);  // the file's link is checked whole, whatever replaces it
  // each option given replaces the file's value of that field alone
  auto replace = [](auto& field, const auto& option, std::string& name, const std::string& as) {
    if (option) {
      field = option;
      name = as;
    }
  };
  replace(given.update_rate_hz, options.update_rate_hz, names.update_rate,
          option_names.update_rate);
  replace(given.position_steps, options.position_steps, names.position_steps,
          option_names.position_steps);
  replace(given.position_range_deg, options.position_range_deg, names.position_range,
          option_names.position_range);
  replace(given.latency_ms, options.latency_ms, names.latency, option_names.latency);
  return MakeServoLink(given, names);
}

}  // namespace tetrabot::sim
