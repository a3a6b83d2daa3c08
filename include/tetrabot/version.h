// The version of the library and the source commit it was built from (for
// the provenance of experiment results; "-dirty" when the tracked sources
// differed from that commit at build time).
#pragma once

namespace tetrabot {
const char* Version();
const char* SourceCommit();
}  // namespace tetrabot
