// Evaluations per second of the batch evaluator with 1 thread and with every
// core, on one batch of random genomes of the paper's setting (n = 2,
// 7.5 s episodes with their 1 s settle), as `tetrabot evolve` evaluates them.
// Parallel efficiency = rate(T threads) / (T * rate(1 thread)).
// BM_EvaluateBatch/threads:T/engine:E/genomes:N: E is the engine (0 ODE,
// 2 native: `--engine native`, whose Problem hands each thread batches of its
// lanes), N the batch: 32 (this benchmark's first batch, ODE) or 100 (a
// generation, both engines).
// BM_EvaluateBatchSettleEach is the same batch with every episode settling
// the robot itself, as before the settled start was shared (sim::Start): the
// ratio of the two is what settling once gains.
#include <benchmark/benchmark.h>

#include <tbb/info.h>

#include "tetrabot/model/model.h"
#include "tetrabot/optimise/config.h"
#include "tetrabot/optimise/evaluator.h"
#include "tetrabot/optimise/rng.h"

namespace {

using namespace tetrabot;

std::vector<optimise::Genome> Batch(const optimise::Problem& p, int n) {
  optimise::Rng rng(2024);
  std::vector<optimise::Genome> batch(n, optimise::Genome(p.dimension()));
  for (auto& g : batch) {
    for (size_t i = 0; i < g.size(); ++i) g[i] = rng.Uniform(p.bounds().lower[i], p.bounds().upper[i]);
  }
  return batch;
}

void Evaluate(benchmark::State& state, const optimise::Problem& problem, int genomes = 32) {
  const int threads = static_cast<int>(state.range(0));
  const auto batch = Batch(problem, genomes);
  optimise::ThreadEvaluator ev(threads);
  for (auto _ : state) {
    auto out = ev.Evaluate(problem, batch);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["threads"] = threads;
  state.counters["evaluations_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * genomes, benchmark::Counter::kIsRate);
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * genomes);
}

const sim::EpisodeSettings kSettings = optimise::EpisodeSettingsOf(optimise::EvolveConfig{});

void BM_EvaluateBatch(benchmark::State& state) {
  auto model = std::make_shared<const model::Model>(model::Compile(model::RobotSpec{}));
  sim::EpisodeSettings settings = kSettings;
  settings.engine = static_cast<sim::EngineKind>(state.range(1));
  state.SetLabel(sim::ToString(settings.engine));
  Evaluate(state, optimise::Problem(model, 2, settings), static_cast<int>(state.range(2)));
}

void BM_EvaluateBatchSettleEach(benchmark::State& state) {
  const model::Model model = model::Compile(model::RobotSpec{});
  Evaluate(state, optimise::Problem(model.spec.genome, 2, [&model](const optimise::Genome& g) {
             const sim::EpisodeResult r =
                 sim::RunEpisode(model, control::Controller{2, g}, kSettings);
             return optimise::Evaluation{r.healthy() ? r.distance_m : optimise::kUnhealthyFitness,
                                         r.healthy()};
           }));
}

BENCHMARK(BM_EvaluateBatch)
    ->ArgNames({"threads", "engine", "genomes"})
    ->ArgsProduct({{1, tbb::info::default_concurrency()},
                   {static_cast<int>(sim::EngineKind::kOde)},
                   {32, 100}})
    ->ArgsProduct({{1, tbb::info::default_concurrency()},
                   {static_cast<int>(sim::EngineKind::kNative)},
                   {100}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_EvaluateBatchSettleEach)
    ->Arg(1)
    ->Arg(tbb::info::default_concurrency())
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
