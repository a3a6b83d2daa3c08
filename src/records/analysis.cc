#include "tetrabot/records/analysis.h"

namespace tetrabot::records {

using io::Json;

const io::Table<analysis::PowerResult>& PowerFields() {
  using R = analysis::PowerResult;
  static const io::Table<R> t{
      io::Member("healthy", "", "the episode stayed numerically healthy", &R::healthy),
      io::Optional(
          io::Member("reason", "", "why the episode stopped (only when unhealthy)", &R::reason),
          [](const R& r) { return !r.healthy; }),
      io::Member("duration_s", "s", "simulated time after t = 0", &R::duration_s),
      io::Member("sample_rate_hz", "Hz", "power samples per second (every step)",
                 &R::sample_rate_hz),
      io::Member("mean_power_w", "W", "mean electrical power: standing + motors", &R::mean_power_w),
      io::Member("standing_power_w", "W", "electronics (the spec's standing power)",
                 &R::standing_power_w),
      io::Member("motor_mean_power_w", "W", "mean electrical power of each motor",
                 &R::motor_mean_power_w),
      io::Member("motor_peak_power_w", "W", "highest power sample of each motor",
                 &R::motor_peak_power_w),
      io::Member("peak_power_w", "W", "highest total power sample", &R::peak_power_w),
      io::Member("mean_mechanical_power_w", "W", "mean power delivered to the disks",
                 &R::mean_mechanical_power_w),
      io::Member("voltage_limited_fraction", "1",
                 "share of samples with a motor needing more than the supply voltage",
                 &R::voltage_limited_fraction),
      io::Member("energy_j", "J", "mean power times duration", &R::energy_j),
      io::Member("distance_m", "m", "horizontal distance of the frame centre", &R::distance_m),
      io::Member("speed_m_per_min", "m/min", "distance over the duration", &R::speed_m_per_min),
      io::Member("weight_n", "N", "weight of the whole robot", &R::weight_n),
      io::MemberOrInfinite<R>(
          "cost_of_transport", "1",
          "energy / (distance * weight), standing power included; null: does not move",
          &R::cost_of_transport),
      io::MemberOrInfinite<R>("motor_cost_of_transport", "1",
                              "the same for the motors alone; null: does not move",
                              &R::motor_cost_of_transport),
      io::Member("battery_energy_wh", "W*h", "energy of the battery packs", &R::battery_energy_wh),
      io::MemberOrInfinite<R>("battery_life_h", "h", "battery life at the mean power",
                              &R::battery_life_h),
  };
  return t;
}

const io::Table<analysis::GaitShares>& GaitFields() {
  using R = analysis::GaitShares;
  static const io::Table<R> t{
      io::Member("label", "", "rolling, mixed, hopping, sliding or stationary", &R::label),
      io::Member("airborne", "1", "share of samples with no vertex on the ground", &R::airborne),
      io::Member("sliding", "1", "share of samples with a touching vertex sliding", &R::sliding),
      io::Member("resting", "1", "share of samples resting on the ground", &R::resting),
      io::Member("rolling", "1", "share of samples tilted past the tipping angle", &R::rolling),
      io::Member("samples", "1", "recorded samples classified", &R::samples),
  };
  return t;
}

std::string PathShapeRecord::Curves() const {
  return shape.curvature_per_m > 0 ? "left" : shape.curvature_per_m < 0 ? "right" : "straight";
}

const io::Table<PathShapeRecord>& PathShapeFields() {
  using R = PathShapeRecord;
  auto member = [](const char* name, const char* unit, const char* meaning,
                   double analysis::PathShape::*m) {
    return io::Custom<R>(
        name, unit, meaning, [m](const R& r) { return io::detail::ToJsonValue(r.shape.*m); },
        [m](R& r, const Json& j, const io::Where& w) {
          r.shape.*m = io::detail::FromJsonValue<double>(j, w);
        });
  };
  static const io::Table<R> t{
      member("length_m", "m", "summed window displacements", &analysis::PathShape::length_m),
      member("net_heading_deg", "deg", "heading of the whole displacement, from +x",
             &analysis::PathShape::net_heading_deg),
      member("curvature_per_m", "1/m", "heading turned over length; > 0 curves left",
             &analysis::PathShape::curvature_per_m),
      member("turn_deg", "deg", "heading of the last window minus the first, unwrapped",
             &analysis::PathShape::turn_deg),
      member("heading_spread_deg", "deg", "standard deviation of the window headings",
             &analysis::PathShape::heading_spread_deg),
      io::Derived<R>("curves", "", "left, right or straight",
                     [](const R& r) { return Json(r.Curves()); }),
      io::Custom<R>(
          "window_heading_deg", "deg", "heading of each window's displacement",
          [](const R& r) { return Json(r.shape.window_heading_deg); },
          [](R& r, const Json& j, const io::Where& w) {
            r.shape.window_heading_deg = io::detail::FromJsonValue<std::vector<double>>(j, w);
          },
          false),
  };
  return t;
}

const io::Table<PathXY>& PathFields() {
  static const io::Table<PathXY> t{
      io::Member("x_m", "m", "x of the frame centre, from the start", &PathXY::x_m),
      io::Checked<PathXY>(
          io::Member("y_m", "m", "y of the frame centre, from the start", &PathXY::y_m),
          [](const PathXY& p, const io::Where& w) {
            if (p.y_m.size() != p.x_m.size()) {
              w.Fail("has " + std::to_string(p.y_m.size()) + " values for " +
                     std::to_string(p.x_m.size()) + " of x_m, allowed one each");
            }
          }),
  };
  return t;
}

const io::Table<analysis::NaturalFrequency>& NaturalFields() {
  using R = analysis::NaturalFrequency;
  static const io::Table<R> t{
      io::Custom<R>(
          "label", "", "the mode (its kind in words; \"mode N\" for another)",
          [](const R& r) { return Json(r.label); },
          [](R& r, const Json& j, const io::Where& w) {
            r.label = io::detail::FromJsonValue<std::string>(j, w);
            r.kind =
                analysis::NaturalKindFromLabel(r.label).value_or(analysis::NaturalKind::kOther);
          }),
      io::Member("source", "", "how it was found (linearised, or measured in a scene)", &R::source),
      io::Member("frequency_hz", "Hz", "natural frequency", &R::frequency_hz),
  };
  return t;
}

FrequencyMatch Match(double f, const std::vector<analysis::NaturalFrequency>& natural) {
  FrequencyMatch m;
  m.frequency_hz = f;
  const analysis::NaturalMatch n = analysis::MatchNatural(f, natural);
  if (n.index < 0) return m;
  m.natural = natural[n.index].label;
  m.index = n.index;
  m.natural_hz = natural[n.index].frequency_hz;
  m.multiple = n.multiple;
  m.ratio = n.ratio;
  return m;
}

const io::Table<FrequencyMatch>& MatchFields() {
  using R = FrequencyMatch;
  const auto matched = [](const R& r) { return r.natural.has_value(); };
  static const io::Table<R> t{
      io::Member("frequency_hz", "Hz", "the frequency", &R::frequency_hz),
      io::Custom<R>(
          "natural", "", "the natural mode it is near; null: none",
          [](const R& r) { return r.natural ? Json(*r.natural) : Json(nullptr); },
          [](R& r, const Json& j, const io::Where& w) {
            if (j.is_null()) {
              r.natural.reset();
            } else {
              r.natural = io::detail::FromJsonValue<std::string>(j, w);
            }
          }),
      io::Optional(
          io::Member("index", "1", "its place among the natural frequencies, from 0", &R::index),
          matched),
      io::Optional(io::Member("natural_hz", "Hz", "that mode's frequency", &R::natural_hz),
                   matched),
      io::Optional(io::Member("multiple", "1", "0.5, 1 or 2 times the mode", &R::multiple),
                   matched),
      io::Optional(io::Member("ratio", "1", "frequency / (multiple * natural_hz)", &R::ratio),
                   matched),
  };
  return t;
}

}  // namespace tetrabot::records
