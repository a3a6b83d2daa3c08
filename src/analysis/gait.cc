#include "tetrabot/analysis/gait.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tetrabot::analysis {

namespace {}

const char* ToString(GaitPhase p) {
  switch (p) {
    case GaitPhase::kAirborne:
      return "airborne";
    case GaitPhase::kSliding:
      return "sliding";
    case GaitPhase::kResting:
      return "resting";
    case GaitPhase::kRolling:
      return "rolling";
  }
  return "?";
}

GaitPhase PhaseOf(const model::Model& model, const sim::Sample& s) {
  const Eigen::Matrix3d r = s.frame.orientation.toRotationMatrix();
  const double up = std::clamp(r(2, 2), -1.0, 1.0);  // body z against world z
  if (std::acos(up) * 180.0 / std::numbers::pi >= kTipTiltDeg) return GaitPhase::kRolling;
  if (s.frame_contacts == 0) return GaitPhase::kAirborne;
  const double radius = model.spec.frame.vertex_radius;
  for (const model::Vec3& v : model.vertices) {
    const model::Vec3 arm = r * v;
    const model::Vec3 p = s.frame.position + arm;
    if (p.z() - radius > 0.0) continue;  // not touching
    const model::Vec3 vel = s.frame.linear_velocity + s.frame.angular_velocity.cross(arm);
    if (std::hypot(vel.x(), vel.y()) > kSlideSpeed) return GaitPhase::kSliding;
  }
  return GaitPhase::kResting;
}

GaitShares ClassifyGait(const model::Model& model, const std::vector<sim::Sample>& samples) {
  GaitShares g;
  g.samples = static_cast<int>(samples.size());
  if (samples.empty()) {
    g.label = "stationary";
    return g;
  }
  int count[4] = {0, 0, 0, 0};
  for (const sim::Sample& s : samples) ++count[static_cast<int>(PhaseOf(model, s))];
  const double n = static_cast<double>(samples.size());
  g.airborne = count[static_cast<int>(GaitPhase::kAirborne)] / n;
  g.sliding = count[static_cast<int>(GaitPhase::kSliding)] / n;
  g.resting = count[static_cast<int>(GaitPhase::kResting)] / n;
  g.rolling = count[static_cast<int>(GaitPhase::kRolling)] / n;
  if (g.rolling > 0.01) {
    g.label = "rolling";
  } else if (g.airborne > 0.05 && g.sliding > 0.05) {
    g.label = "mixed";
  } else if (g.airborne > 0.05) {
    g.label = "hopping";
  } else if (g.sliding > 0.05) {
    g.label = "sliding";
  } else {
    g.label = "stationary";
  }
  return g;
}

PathShape AnalyzePath(const std::vector<sim::Sample>& samples, double window_s) {
  PathShape p;
  if (samples.size() < 2 || window_s <= 0) return p;
  // window end points: the first sample at or after each multiple of window_s
  std::vector<const sim::Sample*> marks{&samples.front()};
  double next = samples.front().t + window_s;
  for (const sim::Sample& s : samples) {
    if (s.t >= next - 1e-9) {
      marks.push_back(&s);
      next += window_s;
    }
  }
  const auto& first = samples.front().frame.position;
  const auto& last = samples.back().frame.position;
  p.net_heading_deg =
      std::atan2(last.y() - first.y(), last.x() - first.x()) * 180.0 / std::numbers::pi;
  double prev = 0.0;
  double unwrapped = 0.0;
  double sum = 0.0;
  double sum2 = 0.0;
  for (size_t i = 1; i < marks.size(); ++i) {
    const double dx = marks[i]->frame.position.x() - marks[i - 1]->frame.position.x();
    const double dy = marks[i]->frame.position.y() - marks[i - 1]->frame.position.y();
    p.length_m += std::hypot(dx, dy);
    const double h = std::atan2(dy, dx) * 180.0 / std::numbers::pi;
    if (i == 1) {
      unwrapped = h;
    } else {
      double d = std::fmod(h - prev, 360.0);
      if (d > 180.0) d -= 360.0;
      if (d <= -180.0) d += 360.0;
      unwrapped += d;
    }
    prev = h;
    p.window_heading_deg.push_back(unwrapped);
    sum += unwrapped;
    sum2 += unwrapped * unwrapped;
  }
  const size_t n = p.window_heading_deg.size();
  if (n >= 2) {
    p.turn_deg = p.window_heading_deg.back() - p.window_heading_deg.front();
    const double mean = sum / static_cast<double>(n);
    p.heading_spread_deg = std::sqrt(std::max(0.0, sum2 / static_cast<double>(n) - mean * mean));
    // the turn happens between the first and the last window's midpoints:
    // over the length of all windows but half the first and half the last
    const double first_len =
        std::hypot(marks[1]->frame.position.x() - marks[0]->frame.position.x(),
                   marks[1]->frame.position.y() - marks[0]->frame.position.y());
    const double last_len =
        std::hypot(marks[n]->frame.position.x() - marks[n - 1]->frame.position.x(),
                   marks[n]->frame.position.y() - marks[n - 1]->frame.position.y());
    const double span = p.length_m - 0.5 * (first_len + last_len);
    if (span > 0) p.curvature_per_m = p.turn_deg * std::numbers::pi / 180.0 / span;
  }
  return p;
}

}  // namespace tetrabot::analysis
