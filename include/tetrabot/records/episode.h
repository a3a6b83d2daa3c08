// The record of one episode (sim::EpisodeResult) in files: `simulate --json`,
// the episodes of experiment results, and the typed reader the report uses.
#pragma once

#include "tetrabot/io/record.h"
#include "tetrabot/sim/episode.h"

namespace tetrabot::records {

// duration_s, dt_s, steps, healthy, status, reason, solver_warnings,
// distance_cm, speed_m_per_min, heading_deg, yaw_deg, max_hop_cm, the contact
// shares, start_position_m and end_position_m (of the frame centre).
// `healthy` is derived from `status` and not read back.
const io::Table<sim::EpisodeResult>& EpisodeFields();

// The status by its name (sim::ToString); throws io::InputError at `where`
// for a name no status has.
sim::Status ParseStatus(const std::string& name, const io::Where& where);

}  // namespace tetrabot::records
