// Which instruction set's batch code runs: the widest this CPU has, among
// those built.
#include "batch.h"

namespace tetrabot::sim::native {

bool InstructionSetRuns(InstructionSet isa) {
  switch (isa) {
    case InstructionSet::kPortable:
      return true;
    case InstructionSet::kAvx2:
#if defined(TETRABOT_NATIVE_AVX2)
      return __builtin_cpu_supports("avx2");
#else
      return false;
#endif
  }
  return false;
}

InstructionSet BestInstructionSet() {
  static const InstructionSet best =
      InstructionSetRuns(InstructionSet::kAvx2) ? InstructionSet::kAvx2 : InstructionSet::kPortable;
  return best;
}

void DriveLanes(InstructionSet isa, int lanes, const Params& p, const DriveSpec& spec,
                const StartState& start, const LaneGenome* genomes, int count, LaneOutcome* out) {
#if defined(TETRABOT_NATIVE_AVX2)
  if (isa == InstructionSet::kAvx2) {
    avx2::DriveLanes(lanes, p, spec, start, genomes, count, out);
    return;
  }
#endif
  portable::DriveLanes(lanes, p, spec, start, genomes, count, out);
}

}  // namespace tetrabot::sim::native
