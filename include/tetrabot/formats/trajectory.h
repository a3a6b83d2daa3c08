// A recorded trajectory (sim::Sample, one a recorded step) as channels: one
// table that names each recorded quantity once, with its unit, its meaning
// and its width (values a sample), and drives both the CSV below and the
// Python module's NumPy arrays (python/).
//
// The CSV: one header line, one row per sample, plain numbers, readable by
// pandas.read_csv or gnuplot as it is. Columns: t (s); frame_x, frame_y,
// frame_z (m); frame_qw, frame_qx, frame_qy, frame_qz (body to world);
// frame_vx, frame_vy, frame_vz (m/s); sphere_x, sphere_y, sphere_z (m);
// sphere_qw..qz; motor{i}_angle, motor{i}_setpoint (rad); spring{i}_length
// (m), spring{i}_force (N); frame_contacts, sphere_contacts (contact points
// with the ground), for i = 0..3. The channels without CSV columns (the
// bodies' other velocities, the servos' torque, speed, voltage and current)
// are in the table only.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "tetrabot/sim/episode.h"

namespace tetrabot::formats {

using sim::Sample;

// One recorded quantity of a sample.
struct Channel {
  std::string name;     // e.g. "frame_position"
  std::string unit;     // "m", "rad", "1" (a count), "" (a unit quaternion)
  std::string meaning;  // one line
  int width = 1;        // values a sample (3 for a vector, 4 for a quaternion or the motors)
  // its CSV columns, `width` of them; empty: not in the CSV
  std::vector<std::string> columns;
  // writes the sample's `width` values to out[0 .. width-1]
  std::function<void(const Sample&, double* out)> get;
};

// Every recorded quantity, the CSV's in its column order first.
const std::vector<Channel>& TrajectoryChannels();

std::string TrajectoryCsv(const std::vector<Sample>& samples);

}  // namespace tetrabot::formats
