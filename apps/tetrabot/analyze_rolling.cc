// tetrabot analyze rolling (in progress)
#include "analyze_common.h"

namespace tetrabot::cli {

void AddAnalyzeRolling(CLI::App*, Action&) {}

}  // namespace tetrabot::cli
