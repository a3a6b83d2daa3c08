// Which instruction set's batch code runs: the widest this CPU has, among
// those built.
#include "batch.h"

namespace tetrabot::sim::native {

bool InstructionSetRuns(InstructionSet isa) {
  switch (isa) {
    case InstructionSet::kPortable:
      return true;
    case InstructionSet::kAvx2:
#if defined(TETRABOT_NATIVE_X86)
      return __builtin_cpu_supports("avx2");
#else
      return false;
#endif
    case InstructionSet::kAvx512:
#if defined(TETRABOT_NATIVE_X86)
      return __builtin_cpu_supports("avx512f");
#else
      return false;
#endif
  }
  return false;
}

InstructionSet BestInstructionSet() {
  static const InstructionSet best = [] {
    for (InstructionSet isa : {InstructionSet::kAvx512, InstructionSet::kAvx2}) {
      if (InstructionSetRuns(isa)) return isa;
    }
    return InstructionSet::kPortable;
  }();
  return best;
}

int DefaultLanes(InstructionSet isa) {
  switch (isa) {
    case InstructionSet::kAvx2:
      return 4;
    case InstructionSet::kAvx512:
      return 8;
    case InstructionSet::kPortable:
      break;
  }
  return 2;
}

void DriveLanes(InstructionSet isa, int lanes, const Params& p, const DriveSpec& spec,
                const StartState& start, const LaneGenome* genomes, int count, LaneOutcome* out) {
#if defined(TETRABOT_NATIVE_X86)
  if (isa == InstructionSet::kAvx2) {
    avx2::DriveLanes(lanes, p, spec, start, genomes, count, out);
    return;
  }
  if (isa == InstructionSet::kAvx512) {
    avx512::DriveLanes(lanes, p, spec, start, genomes, count, out);
    return;
  }
#endif
  portable::DriveLanes(lanes, p, spec, start, genomes, count, out);
}

}  // namespace tetrabot::sim::native
