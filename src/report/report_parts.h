// The parts of `tetrabot report`, internal to src/report/.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "document.h"
#include "tetrabot/records/experiments.h"
#include "tetrabot/report/report.h"

namespace tetrabot::report {

using Json = io::Json;
// result.json of each experiment, by experiment name
using Results = std::map<std::string, records::ExperimentResult>;

std::string Fmt(double x, int decimals);
std::string Signed(double x, int decimals);
std::string MeanSd(const records::Stats& stats, int decimals);  // mean ± sd (sd when n > 1)
std::string Range(const records::Stats& stats, int decimals);   // min–max
std::string PValue(double p);   // 3 decimals, "< 0.001" below
std::string PEquals(double p);  // "p = 0.016", "p < 0.001"

// DIR/*/result.json, or DIR/result.json when DIR is one experiment's directory
Results LoadResults(const std::string& dir);
Document ExperimentReport(const std::string& dir, const Results& results);
// one row per quantitative claim of the paper, whatever the results hold
std::vector<Claim> Claims(const Results& results);

bool IsRunDirectory(const std::string& dir);
Document RunReport(const std::string& dir);

}  // namespace tetrabot::report
