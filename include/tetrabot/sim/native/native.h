// The native engine's own entry points, beyond the engine interface: for
// tests and benchmarks of its parts (any gravity, a chosen batch width and
// instruction set, its sine). The engine itself is `--engine native`
// (sim::MakeEngine(EngineKind::kNative, ...)).
#pragma once

#include <memory>
#include <vector>

#include "tetrabot/common/names.h"
#include "tetrabot/sim/episode.h"

namespace tetrabot::sim::native {

// The instruction sets the batch code is built for: portable (the
// compiler's baseline, SSE2 on x86-64) always; AVX2 and AVX-512 on x86-64,
// chosen at run time where the CPU has them. Each gives the same bits.
enum class InstructionSet : int { kPortable = 0, kAvx2 = 1, kAvx512 = 2 };
inline constexpr NameTable<InstructionSet, 3> kInstructionSetNames{
    {"portable", "avx2", "avx512"}};
// whether this build has `isa` and this CPU runs it
bool InstructionSetRuns(InstructionSet isa);
// the widest that runs here (what batches use)
InstructionSet BestInstructionSet();
// the lanes a batch of `isa` runs: one register of doubles (2 for SSE2's
// 128 bits, 4 for AVX2, 8 for AVX-512); wider batches spill registers
// and run slower (bench/engines_bench.cc measures each)
int DefaultLanes(InstructionSet isa);

// A world of the native engine for `model` and `scene` with gravity along
// `gravity` (m/s^2, world) instead of the scene's: a slope is gravity
// turned. `model` must outlive it.
std::unique_ptr<World> MakeWorld(const model::Model& model, const Scene& scene,
                                 const Vec3& gravity);

// RunEpisodes of a native `start` in lanes of `lanes` (1, 2, 4 or 8) with
// `isa`. Throws std::invalid_argument for another engine's start, other
// lanes, an instruction set this CPU lacks, or controllers of different
// genome layouts.
std::vector<EpisodeResult> RunBatch(const Start& start,
                                    const std::vector<control::Controller>& controllers,
                                    int lanes, InstructionSet isa);

// The kernel's sine and cosine (fdlibm's polynomials, the same operations
// in every lane), as the controller's set points and the servo disks use.
double Sin(double x);
double Cos(double x);

}  // namespace tetrabot::sim::native
