// tetrabot simulate: one episode from rest, its metrics and optionally its trajectory.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "commands.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/formats/replay.h"
#include "tetrabot/formats/trajectory.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
#include "tetrabot/io/json.h"
#include "tetrabot/io/number.h"
#include "tetrabot/model/paper.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/records/episode.h"
#include "tetrabot/sim/episode.h"
#include "tetrabot/sim/episode_inputs.h"

namespace tetrabot::cli {
namespace {

struct SimulateOptions {
  std::string robot = "default";
  std::string controller;
  std::optional<std::string> engine;           // else the controller file's (best.json), else ODE
  double duration = paper::kEpisodeDurationS;  // s
  std::optional<double> dt;                    // the spec's when not given
  std::string trajectory;
  int stride = 1;
  std::string permute;
  std::string replay;        // replay file for `tetrabot view`
  double replay_fps = 60.0;  // frames per simulated second in the replay
  bool json = false;
  sim::ServoLinkOptions link;  // firmware in the loop
};

void CheckRange(const char* option, double x, double lo, double hi, bool open_lo,
                const char* unit) {
  const bool ok = (open_lo ? x > lo : x >= lo) && x <= hi;
  if (!ok) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "%s: %g is out of range, allowed %s%g, %g] %s", option, x,
                  open_lo ? "(" : "[", lo, hi, unit);
    throw io::InputError(buf);
  }
}

// a replay is for watching: longer episodes would make files of gigabytes
constexpr double kMaxReplayDuration = 3600.0;  // s

void CheckWritable(const std::string& file) {
  const std::filesystem::path p(file);
  const auto dir = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(dir)) {
    throw io::InputError(file + ": cannot write: directory " + dir.string() + " does not exist");
  }
}

std::string PermutationText(const control::Permutation& p) {
  return std::to_string(p[0]) + "," + std::to_string(p[1]) + "," + std::to_string(p[2]) + "," +
         std::to_string(p[3]);
}

// the firmware's link in words, e.g. "goals at 50 Hz, 1024 steps over 300 deg, 10 ms late"
std::string LinkText(const control::ServoLink& l) {
  std::string text = l.update_rate_hz > 0 ? "goals at " + io::Shortest(l.update_rate_hz) + " Hz"
                                          : "a goal every step";
  if (l.position_steps > 0) {
    text += ", " + std::to_string(l.position_steps) + " steps over " +
            io::Shortest(l.position_range_deg) + " deg";
  }
  if (l.latency_s > 0) text += ", " + io::Shortest(l.latency_s * 1e3) + " ms late";
  return text;
}

int Run(const SimulateOptions& o) {
  // ---- check every input before simulating anything
  const model::RobotSpec spec = model::ResolveRobotSpec(o.robot);
  control::Controller controller = control::ResolveController(o.controller);
  if (!o.permute.empty())
    controller.permutation = control::ParsePermutation(o.permute, "--permute");
  sim::EpisodeSettings settings;
  settings.duration = o.duration;
  settings.dt = o.dt;
  settings.link = sim::ChooseLink(o.link, o.controller);
  sim::CheckEpisodeInputs(spec, controller, settings, {.controller = o.controller});
  if (o.stride < 1) throw io::InputError("--trajectory-stride: must be >= 1");
  if (!o.trajectory.empty()) CheckWritable(o.trajectory);
  if (!o.replay.empty()) {
    CheckRange("--replay-fps", o.replay_fps, 0.0, 1000.0, true, "frames/s");
    if (o.duration > kMaxReplayDuration) {
      throw io::InputError("--replay: --duration " + io::Shortest(o.duration) +
                           " s is too long for a replay, allowed up to " +
                           io::Shortest(kMaxReplayDuration) + " s");
    }
    CheckWritable(o.replay);
  }
  // a best.json says the engine its fitness came from: its replay uses that
  // engine unless --engine says otherwise (the text and JSON name it)
  const sim::EngineChoice chosen = sim::ChooseEngine(o.engine, o.controller);
  const sim::EngineKind engine = chosen.engine;
  const std::string& engine_name = chosen.name;
  const model::Model model = model::Compile(spec, o.robot);

  settings.engine = engine;
  // a replay picks its frames from every step; the CSV takes every stride-th of them
  const bool record = !o.trajectory.empty() || !o.replay.empty();
  settings.record_stride = !o.replay.empty() ? 1 : o.trajectory.empty() ? 0 : o.stride;
  std::vector<sim::Sample> samples;
  const sim::EpisodeResult r =
      sim::RunEpisode(model, controller, settings, record ? &samples : nullptr);
  size_t replay_frames = 0;
  if (!o.replay.empty() && !samples.empty()) {
    formats::ReplayOptions ro;
    ro.fps = o.replay_fps;
    ro.robot = o.robot;
    ro.controller = o.controller;
    ro.engine = engine;
    ro.title = o.controller + " on " + o.robot;
    if (engine != sim::EngineKind::kOde) ro.title += " in " + engine_name;
    if (controller.permutation != control::kIdentityPermutation) {
      ro.title += ", motors " + PermutationText(controller.permutation);
    }
    const formats::Replay replay = formats::MakeReplay(model, samples, r, ro);
    replay_frames = replay.frames.size();
    io::WriteFileAtomically(o.replay, formats::ToJson(replay));
  }
  if (!o.trajectory.empty()) {
    if (settings.record_stride != o.stride) {
      std::vector<sim::Sample> strided;
      for (size_t i = 0; i < samples.size(); i += o.stride) strided.push_back(samples[i]);
      samples.swap(strided);
    }
    io::WriteFileAtomically(o.trajectory, formats::TrajectoryCsv(samples));
  }

  if (o.json) {
    io::Json j;
    j["robot"] = o.robot;
    j["controller"] = o.controller;
    j["engine"] = engine_name;
    j["permutation"] = controller.permutation;
    j["sines_per_motor"] = controller.sines_per_motor;
    if (settings.link.active()) {
      const control::ServoLink& l = settings.link;
      j["link"] = {{"update_rate_hz", l.update_rate_hz},
                   {"position_steps", l.position_steps},
                   {"position_range_deg", l.position_range_deg},
                   {"latency_ms", l.latency_s * 1e3}};
    }
    j.update(io::Write(r, records::EpisodeFields()));
    if (!o.trajectory.empty()) j["trajectory"] = o.trajectory;
    if (!o.replay.empty()) {
      j["replay"] = o.replay;
      j["replay_frames"] = replay_frames;
    }
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("robot       %s (%s)\n", o.robot.c_str(), spec.name.c_str());
    std::printf("controller  %s, %d sines per motor, permutation %s\n", o.controller.c_str(),
                controller.sines_per_motor, PermutationText(controller.permutation).c_str());
    if (settings.link.active()) {
      std::printf("link        %s\n", LinkText(settings.link).c_str());
    }
    std::printf("episode     %.3f s from rest, dt = %.3g ms, %d steps, engine %s\n", r.duration_s,
                r.dt_s * 1e3, r.steps, engine_name.c_str());
    if (r.healthy()) {
      std::printf("status      healthy\n");
      std::printf("distance    %.2f cm\n", r.distance_m * 100.0);
      std::printf("speed       %.3f m/min\n", r.speed_m_per_min);
      std::printf("heading     %.1f deg (direction of travel), frame yaw %+.1f deg\n",
                  r.heading_deg, r.yaw_deg);
      std::printf(
          "contact     frame on ground %.1f %%, airborne %.1f %%, sphere on ground %.1f %%\n",
          100 * r.frame_contact_fraction, 100 * r.airborne_fraction,
          100 * r.sphere_ground_fraction);
      std::printf("max hop     %.2f cm\n", r.max_hop_m * 100.0);
      if (r.solver_warnings > 0) {
        std::printf("solver      %ld recoverable %s warnings (e.g. ODE's LCP internal error)\n",
                    r.solver_warnings, engine_name.c_str());
      }
    } else {
      std::printf("status      UNHEALTHY (%s): %s\n", sim::ToString(r.status), r.reason.c_str());
    }
    if (!o.trajectory.empty()) {
      std::printf("trajectory  %s (%zu rows)\n", o.trajectory.c_str(), samples.size());
    }
    if (!o.replay.empty() && replay_frames > 0) {
      std::printf("replay      %s (%zu frames; tetrabot view %s -o page.html)\n", o.replay.c_str(),
                  replay_frames, o.replay.c_str());
    } else if (!o.replay.empty()) {
      std::printf("replay      not written: the simulation failed before t = 0\n");
    }
  }
  return r.healthy() ? kExitOk : kExitUnhealthy;
}

}  // namespace

void AddSimulate(CLI::App& app, Action& action) {
  auto opts = std::make_shared<SimulateOptions>();
  CLI::App* sub = app.add_subcommand("simulate", "run one episode from rest and print its metrics");
  sub->add_option("--robot", opts->robot,
                  "robot spec: a YAML file or a built-in name (default, paper-literal-servo)")
      ->capture_default_str();
  sub->add_option("--controller", opts->controller,
                  "controller JSON file or a built-in name (demo)")
      ->required();
  sub->add_option("--duration", opts->duration, "simulated time after t = 0, s")
      ->capture_default_str();
  sub->add_option("--dt", opts->dt, "time step, s (default: the spec's simulation.dt)");
  sub->add_option("--engine", opts->engine,
                  std::string("physics engine: ") + sim::kEngineNames.List() +
                      "; default: the controller file's (an evolve run's best.json), else ode");
  sub->add_option("--trajectory", opts->trajectory, "write the trajectory as CSV to this file");
  sub->add_option("--trajectory-stride", opts->stride, "record every N-th step")
      ->capture_default_str();
  sub->add_option("--permute", opts->permute,
                  "motor i is driven by controller channel P[i], e.g. 0,2,3,1");
  AddLinkOptions(sub, opts->link);
  sub->add_option("--replay", opts->replay,
                  "write a replay (JSON) of the episode for `tetrabot view` to this file");
  sub->add_option("--replay-fps", opts->replay_fps, "frames per simulated second in the replay")
      ->capture_default_str();
  sub->add_flag("--json", opts->json, "print the result as JSON");
  sub->callback([opts, &action] { action = [opts] { return Run(*opts); }; });
}

}  // namespace tetrabot::cli
