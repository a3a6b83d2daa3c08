// Evaluations per second of the batch evaluator with 1 thread and with every
// core, on one batch of 32 random genomes of the paper's setting (n = 2,
// 7.5 s episodes with their 1 s settle), as `tetrabot evolve` evaluates them.
// Parallel efficiency = rate(T threads) / (T * rate(1 thread)).
#include <benchmark/benchmark.h>

#include <tbb/info.h>

#include "tetrabot/model/model.h"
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

void BM_EvaluateBatch(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  auto model = std::make_shared<const model::Model>(model::Compile(model::RobotSpec{}));
  const optimise::Problem problem(model, 2, 7.5);
  const auto batch = Batch(problem, 32);
  optimise::ThreadEvaluator ev(threads);
  for (auto _ : state) {
    auto out = ev.Evaluate(problem, batch);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["threads"] = threads;
  state.counters["evaluations_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * 32, benchmark::Counter::kIsRate);
}

BENCHMARK(BM_EvaluateBatch)
    ->Arg(1)
    ->Arg(tbb::info::default_concurrency())
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
