// `tetrabot report DIR`: a report of an experiment directory (the output of
// `tetrabot experiment`, see experiment/experiment.h) or of one evolve run
// directory (optimise/run.h), as report.md and a self-contained report.html,
// with the SVG figures beside them in DIR/figures/. Reads only what the
// runs wrote; the numbers in a report are the numbers in those files.
#pragma once
#include <string>
#include <vector>

namespace tetrabot::report {

struct Written {
  std::string kind;                // "experiments" or "evolve run"
  std::vector<std::string> files;  // paths written
};

// Throws io::InputError when `dir` is neither (naming what is missing).
Written WriteReport(const std::string& dir);

// One row of the comparison with the paper.
struct Claim {
  std::string claim;    // what the paper says, with its section
  std::string paper;    // the paper's value
  std::string ours;     // ours, or "not run"
  std::string verdict;  // reproduced | not reproduced | differs | not run, then the reason
};

}  // namespace tetrabot::report
