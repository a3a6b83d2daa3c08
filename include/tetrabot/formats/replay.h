// Replay files: what one episode did, frame by frame, for the 3D viewer
// (`tetrabot view`) and for anyone who wants to plot it. Written by the
// library from the recorded samples of sim::RunEpisode, read back by
// ParseReplay (the round-trip) and by the viewer's page.
//
// Format "tetrabot-replay", version [major, minor] = [1, 0]; a reader refuses
// a major it does not know; a minor version only adds fields, so a reader
// refuses a field it does not know in a version it knows and ignores it in a
// later minor. Every number is checked against its range. One JSON object:
//
//   format, version        "tetrabot-replay", [1, 0]
//   title, robot, controller   text, for people
//   fps                    frames per simulated second asked for
//   dt, duration           s, the episode's step and simulated time after t = 0
//   status, reason         sim::ToString(status), "" when healthy
//   summary                distance (m), speed (m/min), heading and yaw (deg),
//                          max_hop (m), frame_contact_fraction, airborne_fraction
//   geometry               once: vertices [4][3] (m, frame body frame, origin the
//                          frame's centre of mass), edges [6][2], vertex_radius,
//                          tube_radius, sphere_radius (m), mounts [4] {centre,
//                          u, w, radius} (sphere body frame, model::Mount),
//                          spring_rest_length (m), spring_stiffness (N/m)
//   scale                  the quantum of each kind of number in `frames`:
//                          time (s), position (m), orientation (1), angle (rad),
//                          force (N); a stored integer q means q * scale
//   frames                 columns of integers, frame-major, `count` frames:
//                          t [n], frame_position [3n], frame_orientation [4n]
//                          (w, x, y, z; body to world), sphere_position [3n],
//                          sphere_orientation [4n], spring_vertex [12n] and
//                          spring_mount [12n] (world ends of springs 0..3),
//                          spring_force [4n] (tension), motor_angle [4n],
//                          motor_setpoint [4n], and plain integers
//                          frame_contacts [n], sphere_contacts [n] (contact
//                          points with the ground) and vertex_contacts [n] (bit
//                          i set while vertex sphere i reaches the ground)
#pragma once

#include <array>
#include <string>
#include <vector>

#include "tetrabot/model/model.h"
#include "tetrabot/sim/episode.h"

namespace tetrabot::formats {

using model::Vec3;
using sim::EpisodeResult;
using sim::Sample;

inline constexpr const char* kReplayFormat = "tetrabot-replay";
inline constexpr int kReplayMajor = 1;
// 1.1: the engine ("engine"; a 1.0 file is ODE's, the only engine there was)
inline constexpr int kReplayMinor = 1;

// What to put into a replay besides the episode.
struct ReplayOptions {
  double fps = 60.0;       // frames per simulated second, (0, 1000]
  std::string title;       // shown by the viewer; "" for none
  std::string robot;       // the robot's name as the user gave it ("default", a file)
  std::string controller;  // the controller's name as the user gave it
  sim::EngineKind engine = sim::EngineKind::kOde;  // the engine that simulated it
};

// The quantum of each kind of number (the file's "scale"): positions to
// 0.1 mm and quaternions to 1e-5 keep a 60 s replay at 60 frames/s near 1 MB.
struct ReplayScale {
  double time = 1e-6;         // s
  double position = 1e-4;     // m
  double orientation = 1e-5;  // 1, quaternion components
  double angle = 1e-4;        // rad
  double force = 1e-3;        // N
};

// One frame, decoded (m, N, rad, world coordinates).
struct ReplayFrame {
  double t = 0.0;  // s
  Vec3 frame_position = Vec3::Zero();
  Eigen::Quaterniond frame_orientation = Eigen::Quaterniond::Identity();  // body to world
  Vec3 sphere_position = Vec3::Zero();
  Eigen::Quaterniond sphere_orientation = Eigen::Quaterniond::Identity();
  std::array<Vec3, model::kMotors> spring_vertex{};  // frame end of each spring
  std::array<Vec3, model::kMotors> spring_mount{};   // sphere end of each spring
  std::array<double, model::kMotors> spring_force{};
  std::array<double, model::kMotors> motor_angle{};
  std::array<double, model::kMotors> motor_setpoint{};
  int frame_contacts = 0;
  int sphere_contacts = 0;
  int vertex_contacts = 0;  // bit i: vertex sphere i reaches the ground
};

// The robot's shape, once per replay.
struct ReplayGeometry {
  std::array<Vec3, model::kMotors> vertices{};            // m, frame body frame
  std::array<std::array<int, 2>, model::kEdges> edges{};  // vertex indices of each tube
  double vertex_radius = 0.0;                             // m
  double tube_radius = 0.0;                               // m
  double sphere_radius = 0.0;                             // m
  std::array<model::Mount, model::kMotors> mounts{};      // sphere body frame
  double spring_rest_length = 0.0;                        // m
  double spring_stiffness = 0.0;                          // N/m
};

// A whole replay, decoded.
struct Replay {
  std::array<int, 2> version{kReplayMajor, kReplayMinor};
  std::string title, robot, controller;
  sim::EngineKind engine = sim::EngineKind::kOde;
  double fps = 60.0;
  double dt_s = 0.0;        // s
  double duration_s = 0.0;  // s
  std::string status;       // sim::ToString of the episode's status
  std::string reason;
  double distance_m = 0.0;       // m
  double speed_m_per_min = 0.0;  // m/min
  double heading_deg = 0.0;      // deg
  double yaw_deg = 0.0;          // deg
  double max_hop_m = 0.0;        // m
  double frame_contact_fraction = 0.0;
  double airborne_fraction = 0.0;
  ReplayGeometry geometry;
  ReplayScale scale;
  std::vector<ReplayFrame> frames;
};

// Builds the replay of an episode from its samples (recorded with any
// record_stride >= 1; stride 1 gives frames within dt/2 of the times k/fps):
// frame k is the sample nearest to k / fps, no sample is shown twice, and the
// last sample (the episode's final state) is always the last frame. Samples
// are what the simulation did, never interpolated. Stops at the first sample
// that is not finite. Throws std::invalid_argument for no samples or an fps
// out of (0, 1000] (the caller checks the user's input first).
Replay MakeReplay(const model::Model& model, const std::vector<Sample>& samples,
                  const EpisodeResult& result, const ReplayOptions& options);

// The replay as compact JSON text (the file's contents), quantised by its scale.
std::string ToJson(const Replay& replay);

// MakeReplay then ToJson.
std::string ReplayJson(const model::Model& model, const std::vector<Sample>& samples,
                       const EpisodeResult& result, const ReplayOptions& options);

// Reads a replay's text; `source` names it in messages. Throws io::InputError
// ("SOURCE: FIELD: what is wrong") for text that is not JSON, another format,
// a major version other than kReplayMajor, or a missing or malformed field.
Replay ParseReplay(const std::string& text, const std::string& source);

}  // namespace tetrabot::formats
