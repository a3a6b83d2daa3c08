// A program of someone else's, built against an installed Tetrabot
// (find_package(tetrabot), tests/install/install_test.sh): one short episode
// of the demo controller on the embedded default robot, through the public
// API only. Exit 0 only if the episode is healthy and its distance finite,
// and the optional parts the package config names are those the library has.
#include <cmath>
#include <cstdio>
#include <exception>

#include "tetrabot/control/controller_io.h"
#include "tetrabot/model/model.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/sim/engine.h"
#include "tetrabot/sim/episode.h"
#include "tetrabot/version.h"

namespace {

// The package config's tetrabot_HAVE_MUJOCO (CONFIG_HAS_MUJOCO, from this
// project's CMakeLists.txt), the library target's compile definition and the
// library itself must agree.
bool MujocoAgrees() {
#ifdef TETRABOT_HAVE_MUJOCO
  const bool defined = true;
#else
  const bool defined = false;
#endif
  const bool config = CONFIG_HAS_MUJOCO;
  const bool built = tetrabot::sim::EngineBuilt(tetrabot::sim::EngineKind::kMujoco);
  std::printf("mujoco      config %d, definition %d, library %d\n", config, defined, built);
  return config == defined && defined == built;
}

}  // namespace

int main() {
  using namespace tetrabot;
  try {
    std::printf("tetrabot    %s (%s)\n", Version(), SourceCommit());
    const model::Model model = model::Compile(model::ResolveRobotSpec("default"), "default");
    const control::Controller controller = control::ResolveController("demo");
    sim::EpisodeSettings settings;
    settings.duration = 0.5;  // s
    const sim::EpisodeResult r = sim::RunEpisode(model, controller, settings);
    std::printf("status      %s %s\n", sim::ToString(r.status), r.reason.c_str());
    std::printf("steps       %d\n", r.steps);
    std::printf("distance    %.6f m\n", r.distance_m);
    const bool ok = r.healthy() && std::isfinite(r.distance_m) && r.steps > 0;
    return MujocoAgrees() && ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
