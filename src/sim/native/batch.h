// The native engine's batch entry points, one per instruction set (batch.cc
// is compiled once for each, into its own namespace), and the choice among
// them at run time.
#pragma once

#include "params.h"
#include "tetrabot/sim/native/native.h"

namespace tetrabot::sim::native {

inline constexpr int kMaxLanes = 8;

// Runs `count` (<= lanes) episodes from `start` in lanes of `lanes` (1, 2, 4
// or 8) with the code built for `isa`, which must run here.
void DriveLanes(InstructionSet isa, int lanes, const Params& p, const DriveSpec& spec,
                const StartState& start, const LaneGenome* genomes, int count, LaneOutcome* out);

namespace portable {
void DriveLanes(int lanes, const Params& p, const DriveSpec& spec, const StartState& start,
                const LaneGenome* genomes, int count, LaneOutcome* out);
}
namespace avx2 {
void DriveLanes(int lanes, const Params& p, const DriveSpec& spec, const StartState& start,
                const LaneGenome* genomes, int count, LaneOutcome* out);
}
namespace avx512 {
void DriveLanes(int lanes, const Params& p, const DriveSpec& spec, const StartState& start,
                const LaneGenome* genomes, int count, LaneOutcome* out);
}

}  // namespace tetrabot::sim::native
