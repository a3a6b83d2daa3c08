// tetrabot analyze power (in progress)
#include "analyze_common.h"

namespace tetrabot::cli {

void AddAnalyzePower(CLI::App*, Action&) {}

}  // namespace tetrabot::cli
