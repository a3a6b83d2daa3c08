#include "tetrabot/records/episode.h"

namespace tetrabot::records {

using io::Json;
using sim::EpisodeResult;

namespace {

Json Xyz(const model::Vec3& v) { return Json::array({v.x(), v.y(), v.z()}); }

model::Vec3 ReadXyz(const Json& j, const io::Where& w) {
  const auto a = io::detail::FromJsonValue<std::array<double, 3>>(j, w);
  return {a[0], a[1], a[2]};
}

}  // namespace

sim::Status ParseStatus(const std::string& name, const io::Where& where) {
  const std::optional<sim::Status> s = sim::kStatusNames.Parse(name);
  if (!s) {
    where.Fail("'" + name + "' is not a status of an episode, allowed " + sim::kStatusNames.List());
  }
  return *s;
}

const io::Table<EpisodeResult>& EpisodeFields() {
  using R = EpisodeResult;
  static const io::Table<R> t{
      io::Member("duration_s", "s", "simulated time after t = 0", &R::duration_s),
      io::Member("dt_s", "s", "time step", &R::dt_s),
      io::Member("steps", "1", "steps taken after t = 0", &R::steps),
      io::Derived<R>("healthy", "", "the episode ran to its end without a health check failing",
                     [](const R& r) { return Json(r.healthy()); }),
      io::Custom<R>(
          "status", "", "ok, or the health check that stopped the episode",
          [](const R& r) { return Json(sim::ToString(r.status)); },
          [](R& r, const Json& j, const io::Where& w) {
            r.status = ParseStatus(io::detail::FromJsonValue<std::string>(j, w), w);
          }),
      io::Member("reason", "", "why the episode stopped early; empty when healthy", &R::reason),
      io::Member("solver_warnings", "1", "recoverable warnings of the physics engine",
                 &R::solver_warnings),
      io::Scaled<R>("distance_cm", "cm", "horizontal distance of the frame centre, start to end",
                    &R::distance_m, 100.0),
      io::Member("speed_m_per_min", "m/min", "distance over the duration", &R::speed_m_per_min),
      io::Member("heading_deg", "deg", "direction of travel, world, from +x", &R::heading_deg),
      io::Member("yaw_deg", "deg", "change of the frame's heading", &R::yaw_deg),
      io::Scaled<R>("max_hop_cm", "cm", "highest rise of the lowest vertex above the ground",
                    &R::max_hop_m, 100.0),
      io::Member("frame_contact_fraction", "1", "share of steps with the frame on the ground",
                 &R::frame_contact_fraction),
      io::Member("airborne_fraction", "1", "share of steps with no vertex on the ground",
                 &R::airborne_fraction),
      io::Member("sphere_ground_fraction", "1", "share of steps with the sphere on the ground",
                 &R::sphere_ground_fraction),
      io::Member("sphere_frame_fraction", "1", "share of steps with the sphere touching the frame",
                 &R::sphere_frame_fraction),
      io::Custom<R>(
          "start_position_m", "m", "frame centre at t = 0 (x, y, z)",
          [](const R& r) { return Xyz(r.start_position); },
          [](R& r, const Json& j, const io::Where& w) { r.start_position = ReadXyz(j, w); }, false),
      io::Custom<R>(
          "end_position_m", "m", "frame centre at the end (x, y, z)",
          [](const R& r) { return Xyz(r.frame_final.position); },
          [](R& r, const Json& j, const io::Where& w) { r.frame_final.position = ReadXyz(j, w); },
          false),
  };
  return t;
}

}  // namespace tetrabot::records
