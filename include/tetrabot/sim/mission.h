// A mission: one continuous simulation driven by a sequence of controllers.
// The robot is settled once (as an episode is), then each Run continues the
// same world from where the last stopped, so a robot that switches gaits is
// simulated as it would move: no reset, no teleport. Time runs on across
// segments, and so does every controller's clock: a controller's set points
// are those of the mission time t (not of the time since its switch), so a
// switch between two permutations of one gait keeps every sine's phase and
// only exchanges the channels of the motors. With one controller throughout,
// segments are one long episode bit for bit (a test). Through a firmware
// link (settings.link) a switch reaches the servos as firmware's would: the
// goals sampled before it (and still delayed by the latency) are the old
// controller's, the first sampled at or after it the new one's (a test).
//
// It runs the generic loop (every engine's World, the native engine's too,
// not the native engine's SIMD lane kernel). Deterministic: a pure function
// of (model, settings, the controllers and durations given).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tetrabot/control/controller.h"
#include "tetrabot/model/model.h"
#include "tetrabot/sim/episode.h"

namespace tetrabot::sim {

namespace detail {
class Stepper;
}  // namespace detail

// A controller of a mission and the mission time (s) it took over at.
struct ScheduledController {
  double from_s = 0.0;
  control::Controller controller;
};

// The frame's pose on the ground plane.
struct Pose {
  double x = 0.0;    // m, world, the frame's centre
  double y = 0.0;    // m
  double yaw = 0.0;  // rad, the frame's heading about the vertical (x axis of its body frame)
};

// What one Run did.
struct Segment {
  double start_s = 0.0;  // s, mission time at its start
  double end_s = 0.0;    // s, at its end (the failure's when unhealthy)
  Pose start;
  Pose end;
  Status status = Status::kOk;
  std::string reason;  // empty when healthy
  bool healthy() const { return status == Status::kOk; }
};

class Mission {
 public:
  // Builds the engine's world and settles the robot as RunEpisode does
  // (settings.settle, the sphere's perturbation, start_yaw); the settings'
  // duration is not used. Throws what RunEpisode throws for the settings.
  Mission(const model::Model& model, const EpisodeSettings& settings);
  ~Mission();
  Mission(const Mission&) = delete;
  Mission& operator=(const Mission&) = delete;

  // Drives `controller` for `duration` s (rounded to whole steps) from the
  // current state, its clock the mission time. Appends to `trajectory` the
  // samples at every settings.record_stride-th step of the mission (counted
  // from t = 0, so segments record on one grid). Once unhealthy, a mission
  // stays so: later Runs do nothing and return the status. Throws
  // std::invalid_argument for a controller whose genome does not match or
  // a negative or non-finite duration.
  Segment Run(const control::Controller& controller, double duration,
              std::vector<Sample>* trajectory = nullptr);

  double time() const;  // s since t = 0
  long steps() const;   // steps taken since t = 0
  double dt() const;
  Pose pose() const;         // the frame's pose now
  BodyState frame() const;   // the frame's state now
  BodyState sphere() const;  // the sphere's state now
  Status status() const;
  const std::string& reason() const;
  bool healthy() const { return status() == Status::kOk; }

 private:
  const model::Model& model_;
  EpisodeSettings settings_;
  std::unique_ptr<const Engine> engine_;
  std::unique_ptr<detail::Stepper> stepper_;
  // the controllers a goal under way may still be of (firmware in the loop)
  std::vector<ScheduledController> schedule_;
  long steps_ = 0;
};

}  // namespace tetrabot::sim
