// tetrabot analyze resonance (in progress)
#include "analyze_common.h"

namespace tetrabot::cli {

void AddAnalyzeResonance(CLI::App*, Action&) {}

}  // namespace tetrabot::cli
