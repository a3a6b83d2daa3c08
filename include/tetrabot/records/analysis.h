// Records of the analyses' results in files: power, gait phases, path shape,
// natural frequencies and the match of a frequency to them. One table each,
// used by the CLI's --json, the experiments' result.json and the report.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "tetrabot/analysis/gait.h"
#include "tetrabot/analysis/power.h"
#include "tetrabot/analysis/resonance.h"
#include "tetrabot/io/record.h"

namespace tetrabot::records {

// Power of an episode (analysis::PowerResult); the window series of the
// figure are left out.
const io::Table<analysis::PowerResult>& PowerFields();

// Shares of the gait phases (analysis::GaitShares).
const io::Table<analysis::GaitShares>& GaitFields();

// The path's shape (analysis::PathShape) with its direction in words.
struct PathShapeRecord {
  analysis::PathShape shape;
  // "left", "right" or "straight", from the sign of the curvature
  std::string Curves() const;
};
const io::Table<PathShapeRecord>& PathShapeFields();

// A path on the ground, relative to its start (m), for figures.
struct PathXY {
  std::vector<double> x_m;
  std::vector<double> y_m;
};
const io::Table<PathXY>& PathFields();

// A natural frequency (analysis::NaturalFrequency).
const io::Table<analysis::NaturalFrequency>& NaturalFields();

// A frequency and the natural frequency it is near, if any:
// frequency_hz = ratio * multiple * natural_hz.
struct FrequencyMatch {
  double frequency_hz = 0;             // Hz
  std::optional<std::string> natural;  // the mode's label; none when nothing matched
  int index = -1;                      // its place in the list of natural frequencies
  double natural_hz = 0;               // Hz
  double multiple = 1;                 // 0.5, 1 or 2
  double ratio = 0;                    // 1
};
// The match of f to `natural` by analysis::MatchNatural.
FrequencyMatch Match(double f, const std::vector<analysis::NaturalFrequency>& natural);
const io::Table<FrequencyMatch>& MatchFields();

}  // namespace tetrabot::records
