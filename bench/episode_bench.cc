// Episode benchmarks: the project's episode loop against the same episode
// written as a bare ODE loop (bare_ode_episode.cc) and, where the build has
// MuJoCo, as a bare MuJoCo loop (bare_mujoco_episode.cc).
//
//   BM_ProjectEpisode            RunEpisode, settle = false: 7500 steps from t = 0
//   BM_BareOdeEpisode            the same 7500 steps, plain ODE C API
//   BM_ProjectEpisodeWithSettle  RunEpisode with default settings (1 s settle + 7.5 s)
//   BM_ProjectMujocoEpisode      RunEpisode, settle = false, engine MuJoCo
//   BM_BareMujocoEpisode         the same 7500 steps, plain MuJoCo C API
//
// All include building and destroying the ODE world or the MuJoCo model and
// data, as RunEpisode does.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "tetrabot/control/controller_io.h"
#include "tetrabot/model/model.h"
#include "tetrabot/sim/episode.h"

// bare_ode_episode.cc: the default episode with settle = false, without project
// code; the frame's horizontal distance (m), or -1 if the state blew up.
double BareOdeEpisodeDistance(const tetrabot::model::Model& model,
                              const tetrabot::control::Controller& controller);
#ifdef TETRABOT_HAVE_MUJOCO
// bare_mujoco_episode.cc: the same with MuJoCo
double BareMujocoEpisodeDistance(const tetrabot::model::Model& model,
                                 const tetrabot::control::Controller& controller);
#endif

namespace {

const tetrabot::model::Model& DefaultModel() {
  static const tetrabot::model::Model model =
      tetrabot::model::Compile(tetrabot::model::RobotSpec{});
  return model;
}

const tetrabot::control::Controller& Demo() {
  static const tetrabot::control::Controller c = tetrabot::control::ResolveController("demo");
  return c;
}

tetrabot::sim::EpisodeSettings NoSettle() {
  tetrabot::sim::EpisodeSettings s;
  s.settle = false;
  return s;
}

void SetCounters(benchmark::State& state, double steps_per_episode, double distance) {
  const double episodes = static_cast<double>(state.iterations());
  state.SetItemsProcessed(static_cast<int64_t>(episodes * steps_per_episode));
  state.counters["steps_per_s"] =
      benchmark::Counter(episodes * steps_per_episode, benchmark::Counter::kIsRate);
  state.counters["episodes_per_s"] = benchmark::Counter(episodes, benchmark::Counter::kIsRate);
  state.counters["distance_m"] = distance;
}

void RunProject(benchmark::State& state, const tetrabot::sim::EpisodeSettings& settings) {
  const tetrabot::model::Model& model = DefaultModel();
  const tetrabot::control::Controller& controller = Demo();
  const int settle_steps = settings.settle
                               ? static_cast<int>(std::llround(model.spec.simulation.settle_time /
                                                               model.spec.simulation.dt))
                               : 0;
  double steps = 0, distance = 0;
  for (auto _ : state) {
    const tetrabot::sim::EpisodeResult r = tetrabot::sim::RunEpisode(model, controller, settings);
    if (!r.healthy() || !(r.distance_m > 0.0)) {
      state.SkipWithError(r.healthy() ? "episode distance is not > 0" : r.reason.c_str());
      break;
    }
    steps = r.steps + settle_steps;
    distance = r.distance_m;
    benchmark::DoNotOptimize(distance);
  }
  SetCounters(state, steps, distance);
}

void BM_ProjectEpisode(benchmark::State& state) { RunProject(state, NoSettle()); }

void BM_ProjectEpisodeWithSettle(benchmark::State& state) {
  RunProject(state, tetrabot::sim::EpisodeSettings{});
}

using BareEpisode = double (*)(const tetrabot::model::Model&, const tetrabot::control::Controller&);

// Times `bare` after checking once that it walks the project's walk with
// `engine` (bit-identical, or the benchmark fails).
void RunBare(benchmark::State& state, BareEpisode bare_episode, tetrabot::sim::EngineKind engine,
             const char* name, bool& compared, bool& agree) {
  const tetrabot::model::Model& model = DefaultModel();
  const tetrabot::control::Controller& controller = Demo();
  tetrabot::sim::EpisodeSettings settings = NoSettle();
  settings.engine = engine;
  const double steps = std::llround(settings.duration / model.spec.simulation.dt);

  // once: the bare loop must walk the project's walk
  if (!compared) {
    compared = true;
    const double project = tetrabot::sim::RunEpisode(model, controller, settings).distance_m;
    const double bare = bare_episode(model, controller);
    const bool identical = std::memcmp(&project, &bare, sizeof(double)) == 0;
    // ODE: within 1e-6 m, as this check always allowed; MuJoCo: bit-identical
    agree =
        engine == tetrabot::sim::EngineKind::kOde ? std::abs(project - bare) <= 1e-6 : identical;
    std::fprintf(stderr, "distance: project %.17g m, bare %s %.17g m, difference %.3g m (%s)\n",
                 project, name, bare, bare - project,
                 identical ? "bit-identical" : (agree ? "within 1e-6 m" : "DIFFERENT"));
  }
  if (!agree) {
    state.SkipWithError("the bare loop's distance differs from the project's");
    return;
  }

  double distance = 0;
  for (auto _ : state) {
    distance = bare_episode(model, controller);
    if (!(distance > 0.0)) {
      state.SkipWithError("bare episode blew up or did not move");
      break;
    }
    benchmark::DoNotOptimize(distance);
  }
  SetCounters(state, steps, distance);
}

void BM_BareOdeEpisode(benchmark::State& state) {
  static bool compared = false, agree = false;
  RunBare(state, &BareOdeEpisodeDistance, tetrabot::sim::EngineKind::kOde, "ODE", compared, agree);
}

#ifdef TETRABOT_HAVE_MUJOCO
void BM_ProjectMujocoEpisode(benchmark::State& state) {
  tetrabot::sim::EpisodeSettings s = NoSettle();
  s.engine = tetrabot::sim::EngineKind::kMujoco;
  RunProject(state, s);
}

void BM_BareMujocoEpisode(benchmark::State& state) {
  static bool compared = false, agree = false;
  RunBare(state, &BareMujocoEpisodeDistance, tetrabot::sim::EngineKind::kMujoco, "MuJoCo", compared,
          agree);
}
#endif

}  // namespace

BENCHMARK(BM_ProjectEpisode)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BareOdeEpisode)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ProjectEpisodeWithSettle)->Unit(benchmark::kMillisecond);
#ifdef TETRABOT_HAVE_MUJOCO
BENCHMARK(BM_ProjectMujocoEpisode)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BareMujocoEpisode)->Unit(benchmark::kMillisecond);
#endif
