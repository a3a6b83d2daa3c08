// The batch loop for one instruction set: CMake compiles this file once per
// set (TETRABOT_NATIVE_ISA names it: portable, avx2, avx512), each into its own
// namespace, so that no code built for one is ever linked in place of
// another's. It includes nothing with inline functions shared with other
// files beyond the kernel's own headers.
#include "driver.h"

namespace tetrabot::sim::native::TETRABOT_NATIVE_ISA {

// declared in batch.h, which this file does not include (see above)
void DriveLanes(int lanes, const Params& p, const DriveSpec& spec, const StartState& start,
                const LaneGenome* genomes, int count, LaneOutcome* out);

void DriveLanes(int lanes, const Params& p, const DriveSpec& spec, const StartState& start,
                const LaneGenome* genomes, int count, LaneOutcome* out) {
  switch (lanes) {
    case 1:
      Drive<double>(p, spec, start, genomes, count, out, nullptr, nullptr);
      break;
    case 2:
      Drive<VectorOf<2>::type>(p, spec, start, genomes, count, out, nullptr, nullptr);
      break;
    case 4:
      Drive<VectorOf<4>::type>(p, spec, start, genomes, count, out, nullptr, nullptr);
      break;
    default:
      Drive<VectorOf<8>::type>(p, spec, start, genomes, count, out, nullptr, nullptr);
      break;
  }
}

}  // namespace tetrabot::sim::native::TETRABOT_NATIVE_ISA
