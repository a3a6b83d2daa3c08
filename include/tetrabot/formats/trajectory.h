// A recorded trajectory as CSV: one header line, one row per sample, plain
// numbers, readable by pandas.read_csv or gnuplot as it is.
//
// Columns: t (s); frame_x, frame_y, frame_z (m); frame_qw, frame_qx, frame_qy,
// frame_qz (body to world); frame_vx, frame_vy, frame_vz (m/s); sphere_x,
// sphere_y, sphere_z (m); sphere_qw..qz; motor{i}_angle, motor{i}_setpoint
// (rad); spring{i}_length (m), spring{i}_force (N); frame_contacts,
// sphere_contacts (contact points with the ground), for i = 0..3.
#pragma once

#include <string>
#include <vector>

#include "tetrabot/sim/episode.h"

namespace tetrabot::formats {

using sim::Sample;

std::string TrajectoryCsv(const std::vector<Sample>& samples);

}  // namespace tetrabot::formats
