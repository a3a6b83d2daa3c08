// Memory per episode of the native engine's batches, two ways (counters of
// one-iteration benchmarks; nothing here is timed):
//
//   BM_NativeMemory/lanes:K   sizeof-based: the per-lane working set of
//     Drive<T> (src/sim/native/driver.h) and PhysicsStep (kernel.h) for T a
//     vector of K doubles (K = 1: double), from the kernel's own types:
//       state_B       State<T>: both bodies, servos, friction warm starts
//       contacts_B    Contacts<T>: the step's contact list (PhysicsStep)
//       genes_B       Drive's Genes<T> (on the heap): A, B, C, D and the
//                     sines' state of 4 motors for the paper's 2 sines per motor
//       locals_B      the sum of those and Drive's and the step's other named
//                     locals (Stats, R3 x2, Wrench x2, SpringOut, tallies,
//                     SolveFriction's lambda, Collide's vertices): a lower
//                     bound of the stack frame of one batch
//     each per batch and divided by K (`_per_episode`).
//   BM_NativeStackPeak/lanes:K/isa:I   measured: the deepest stack that
//     native::RunBatch of K episodes with instruction set I reaches, on a
//     thread whose stack was painted beforehand (the bytes it overwrote, less
//     those of an empty call on the same kind of thread), per batch and / K.
//
// The types come from including the kernel's headers (bench/CMakeLists.txt
// compiles this file with the kernel's flags); they are put in a namespace
// of their own (TETRABOT_NATIVE_ISA = bench_sizeof), so nothing here can be
// linked in place of the engine's code: only sizeof is taken.
#define TETRABOT_NATIVE_ISA bench_sizeof
#include "../src/sim/native/driver.h"

#include <benchmark/benchmark.h>
#include <pthread.h>

#include <cstdint>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <vector>

#include "tetrabot/control/controller.h"
#include "tetrabot/model/model.h"
#include "tetrabot/optimise/rng.h"
#include "tetrabot/sim/episode.h"
#include "tetrabot/sim/native/native.h"

namespace {

namespace k = tetrabot::sim::native::bench_sizeof;
using namespace tetrabot;

template <class T>
void SizeCounters(benchmark::State& state) {
  constexpr int K = k::LanesOf<T>();
  constexpr double state_b = sizeof(k::State<T>);
  constexpr double contacts_b = sizeof(k::Contacts<T>);
  constexpr double genes_b =
      double(k::Genes<T>::kSlots) * tetrabot::sim::native::kVertices * 2 * sizeof(T);
  constexpr double others_b =
      sizeof(k::Stats<T>) + 2 * sizeof(k::R3<T>) + 2 * sizeof(k::Wrench<T>) +
      sizeof(k::SpringOut<T>) + 6 * sizeof(T) /* tallies, max_hop, zero, one */ +
      sizeof(k::MaskOf<T>) + sizeof(T[tetrabot::sim::native::kCandidates][2]) /* SolveFriction's lambda */ +
      sizeof(k::V3<T>[tetrabot::sim::native::kVertices]) /* Collide's vertices */;
  const double locals_b = state_b + contacts_b + genes_b + others_b;
  state.counters["state_B"] = state_b;
  state.counters["contacts_B"] = contacts_b;
  state.counters["genes_B"] = genes_b;
  state.counters["locals_B"] = locals_b;
  state.counters["state_B_per_episode"] = state_b / K;
  state.counters["contacts_B_per_episode"] = contacts_b / K;
  state.counters["locals_B_per_episode"] = locals_b / K;
}

void BM_NativeMemory(benchmark::State& state) {
  for (auto _ : state) {
  }
  switch (state.range(0)) {
    case 1:
      SizeCounters<double>(state);
      break;
    case 2:
      SizeCounters<k::VectorOf<2>::type>(state);
      break;
    case 4:
      SizeCounters<k::VectorOf<4>::type>(state);
      break;
    default:
      SizeCounters<k::VectorOf<8>::type>(state);
      break;
  }
}

// ---- measured stack depth
constexpr std::size_t kStackBytes = 4 << 20;
constexpr unsigned char kPaint = 0xA5;

// runs `f` on a fresh thread whose stack is painted with kPaint; the bytes
// of that stack it overwrote (from the top down to the deepest touched)
std::size_t StackUsed(const std::function<void()>& f) {
  std::vector<unsigned char> stack(kStackBytes, kPaint);
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setstack(&attr, stack.data(), stack.size());
  pthread_t thread;
  auto run = [](void* arg) -> void* {
    (*static_cast<const std::function<void()>*>(arg))();
    return nullptr;
  };
  if (pthread_create(&thread, &attr, run, const_cast<std::function<void()>*>(&f)) != 0) {
    throw std::runtime_error("pthread_create failed");
  }
  pthread_join(thread, nullptr);
  pthread_attr_destroy(&attr);
  std::size_t low = 0;  // the stack grows down: the first touched byte from the bottom
  while (low < stack.size() && stack[low] == kPaint) ++low;
  return stack.size() - low;
}

const model::Model& DefaultModel() {
  static const model::Model model = model::Compile(model::RobotSpec{});
  return model;
}

void BM_NativeStackPeak(benchmark::State& state) {
  const int lanes = static_cast<int>(state.range(0));
  const auto isa = static_cast<sim::native::InstructionSet>(state.range(1));
  state.SetLabel(sim::native::kInstructionSetNames(isa));
  if (!sim::native::InstructionSetRuns(isa)) {
    state.SkipWithError("this build or CPU lacks the instruction set");
    return;
  }
  sim::EpisodeSettings settings;
  settings.engine = sim::EngineKind::kNative;
  settings.duration = 0.1;  // depth, not length, matters
  const sim::Start start(DefaultModel(), settings);
  const control::GenomeBounds bounds = control::Bounds(DefaultModel().spec.genome, 2);
  optimise::Rng rng(2024);
  std::vector<control::Controller> cs(static_cast<size_t>(lanes));
  for (control::Controller& c : cs) {
    c.sines_per_motor = 2;
    c.genome.resize(bounds.lower.size());
    for (size_t i = 0; i < c.genome.size(); ++i) {
      c.genome[i] = rng.Uniform(bounds.lower[i], bounds.upper[i]);
    }
  }
  std::size_t used = 0, empty = 0;
  for (auto _ : state) {
    empty = StackUsed([] {});
    used = StackUsed([&] {
      auto r = sim::native::RunBatch(start, cs, lanes, isa);
      benchmark::DoNotOptimize(r.data());
    });
  }
  const double batch = static_cast<double>(used - empty);
  state.counters["stack_B"] = batch;
  state.counters["stack_B_per_episode"] = batch / lanes;
}

}  // namespace

BENCHMARK(BM_NativeMemory)->ArgName("lanes")->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Iterations(1);
BENCHMARK(BM_NativeStackPeak)
    ->ArgNames({"lanes", "isa"})
    ->ArgsProduct({{1, 2, 4, 8}, {0, 1, 2}})
    ->Iterations(1);
