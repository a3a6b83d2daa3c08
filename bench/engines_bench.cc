// Episodes per second per core of every engine side by side, on the same 64
// random genomes of the paper's setting (n = 2 sines per motor, drawn in
// control::Bounds as the engines analysis draws them, 7.5 s episodes from a
// settled sim::Start: the settle is done once, outside the timing, as an
// evaluator does). One iteration runs all 64 episodes, so every engine pays
// for the same genomes, the ones that blow up and stop early included
// (counter `unhealthy`: how many of the 64 did, per engine). Single-threaded.
//
//   BM_EngineEpisodes/engine:0     ODE, RunEpisode from a Start, one at a time
//   BM_EngineEpisodes/engine:1     MuJoCo, the same (builds with MuJoCo only)
//   BM_EngineEpisodes/engine:2     native, RunEpisode: the scalar path (T = double)
//   BM_NativeBatch/lanes:K/isa:I   native::RunBatch in lanes of K = 1, 2, 4, 8 with
//                                  instruction set I (0 portable, 1 avx2, 2 avx512; the label
//                                  names it; skipped where the CPU lacks it)
//   BM_NativeDuration/ms:D         native batched (its default lanes, the best
//                                  instruction set: sim::RunEpisodes) at episode
//                                  lengths D = 1875, 3750, 7500, 15000 ms; the
//                                  counter s_per_step should be flat in D
//
// items_processed = episodes, so Google Benchmark prints episodes/s;
// steps_per_s and s_per_step count the steps the episodes took (an episode
// that blew up counts the steps it ran). All are rates of CPU time (the
// benchmarks are single-threaded: per core), which a shared machine disturbs
// less than wall time.
//
//   tetrabot_bench --benchmark_filter='BM_EngineEpisodes|BM_NativeBatch|BM_NativeDuration'
//       --benchmark_repetitions=5 --benchmark_min_time=0.5
//       --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <vector>

#include "tetrabot/control/controller.h"
#include "tetrabot/model/model.h"
#include "tetrabot/optimise/rng.h"
#include "tetrabot/sim/episode.h"
#include "tetrabot/sim/native/native.h"

namespace {

using namespace tetrabot;

constexpr int kGenomes = 64;
constexpr int kSines = 2;  // the paper's main setting

const model::Model& DefaultModel() {
  static const model::Model model = model::Compile(model::RobotSpec{});
  return model;
}

// the same genomes for every engine (seed fixed)
const std::vector<control::Controller>& Controllers() {
  static const std::vector<control::Controller> cs = [] {
    const control::GenomeBounds bounds = control::Bounds(DefaultModel().spec.genome, kSines);
    optimise::Rng rng(2024);
    std::vector<control::Controller> out(kGenomes);
    for (control::Controller& c : out) {
      c.sines_per_motor = kSines;
      c.genome.resize(bounds.lower.size());
      for (size_t i = 0; i < c.genome.size(); ++i) {
        c.genome[i] = rng.Uniform(bounds.lower[i], bounds.upper[i]);
      }
    }
    return out;
  }();
  return cs;
}

// one settled start per (engine, duration), made once and outside the timing
const sim::Start& StartOf(sim::EngineKind engine, double duration = 7.5) {
  static std::map<std::pair<int, double>, std::unique_ptr<sim::Start>> starts;
  auto& s = starts[{static_cast<int>(engine), duration}];
  if (!s) {
    sim::EpisodeSettings settings;  // the paper's: 1 s settle, then the episode
    settings.engine = engine;
    settings.duration = duration;
    s = std::make_unique<sim::Start>(DefaultModel(), settings);
  }
  return *s;
}

// counters from one iteration's results (the same every iteration: pure)
void SetCounters(benchmark::State& state, const std::vector<sim::EpisodeResult>& results) {
  double steps = 0;
  int unhealthy = 0;
  for (const sim::EpisodeResult& r : results) {
    steps += r.steps;
    unhealthy += r.healthy() ? 0 : 1;
  }
  const double iterations = static_cast<double>(state.iterations());
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) *
                          static_cast<int64_t>(results.size()));
  state.counters["steps_per_s"] = benchmark::Counter(iterations * steps, benchmark::Counter::kIsRate);
  state.counters["s_per_step"] = benchmark::Counter(
      iterations * steps, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["unhealthy"] = unhealthy;
}

void BM_EngineEpisodes(benchmark::State& state) {
  const auto engine = static_cast<sim::EngineKind>(state.range(0));
  state.SetLabel(sim::ToString(engine));
  const sim::Start& start = StartOf(engine);
  const std::vector<control::Controller>& cs = Controllers();
  std::vector<sim::EpisodeResult> results(cs.size());
  for (auto _ : state) {
    for (size_t i = 0; i < cs.size(); ++i) results[i] = sim::RunEpisode(start, cs[i]);
    benchmark::DoNotOptimize(results.data());
  }
  SetCounters(state, results);
}

void BM_NativeBatch(benchmark::State& state) {
  const int lanes = static_cast<int>(state.range(0));
  const auto isa = static_cast<sim::native::InstructionSet>(state.range(1));
  state.SetLabel(sim::native::kInstructionSetNames(isa));
  if (!sim::native::InstructionSetRuns(isa)) {
    state.SkipWithError("this build or CPU lacks the instruction set");
    return;
  }
  const sim::Start& start = StartOf(sim::EngineKind::kNative);
  const std::vector<control::Controller>& cs = Controllers();
  std::vector<sim::EpisodeResult> results;
  for (auto _ : state) {
    results = sim::native::RunBatch(start, cs, lanes, isa);
    benchmark::DoNotOptimize(results.data());
  }
  SetCounters(state, results);
}

void BM_NativeDuration(benchmark::State& state) {
  const double duration = static_cast<double>(state.range(0)) / 1000.0;
  const sim::Start& start = StartOf(sim::EngineKind::kNative, duration);
  state.SetLabel(std::string(sim::native::kInstructionSetNames(sim::native::BestInstructionSet())) +
                 ", lanes " + std::to_string(start.lanes()));
  const std::vector<control::Controller>& cs = Controllers();
  std::vector<sim::EpisodeResult> results;
  for (auto _ : state) {
    results = sim::RunEpisodes(start, cs);
    benchmark::DoNotOptimize(results.data());
  }
  SetCounters(state, results);
}

}  // namespace

BENCHMARK(BM_EngineEpisodes)
    ->ArgName("engine")
    ->Arg(static_cast<int>(tetrabot::sim::EngineKind::kOde))
#ifdef TETRABOT_HAVE_MUJOCO
    ->Arg(static_cast<int>(tetrabot::sim::EngineKind::kMujoco))
#endif
    ->Arg(static_cast<int>(tetrabot::sim::EngineKind::kNative))
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NativeBatch)
    ->ArgNames({"lanes", "isa"})
    ->ArgsProduct({{1, 2, 4, 8}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NativeDuration)
    ->ArgName("ms")
    ->Arg(1875)
    ->Arg(3750)
    ->Arg(7500)
    ->Arg(15000)
    ->Unit(benchmark::kMillisecond);
