#include "tetrabot/records/robustness.h"

#include <cmath>
#include <limits>

#include "tetrabot/io/files.h"

namespace tetrabot::records {

using io::Json;
using io::Where;

namespace {

constexpr double kCm = 100.0;  // file value (cm) = struct value (m) * kCm

// a list of distances, m in the struct, cm in files, NaN <-> null (an
// episode that blew up)
template <class R>
io::Field<R> CmList(std::string name, std::string meaning, std::vector<double> R::*m) {
  return io::Custom<R>(
      std::move(name), "cm", std::move(meaning),
      [m](const R& r) {
        Json a = Json::array();
        for (const double d : r.*m) a.push_back(std::isnan(d) ? Json(nullptr) : Json(d * kCm));
        return a;
      },
      [m](R& r, const Json& j, const Where& w) {
        if (!j.is_array()) w.Fail("expected a list");
        (r.*m).clear();
        for (size_t i = 0; i < j.size(); ++i) {
          (r.*m).push_back(j[i].is_null() ? std::numeric_limits<double>::quiet_NaN()
                                          : io::detail::FromJsonValue<double>(j[i], w.At(i)) / kCm);
        }
      },
      false);
}

}  // namespace

const io::Table<robust::Spread>& SpreadFields() {
  using R = robust::Spread;
  static const io::Table<R> t{
      io::Member("count", "1", "healthy episodes the figures are of", &R::count),
      io::Member("unhealthy", "1", "episodes that blew up (left out of the figures)",
                 &R::unhealthy),
      io::Scaled("min_cm", "cm", "shortest distance", &R::min, kCm),
      io::Scaled("q10_cm", "cm", "10 % quantile of the distance", &R::q10, kCm),
      io::Scaled("q25_cm", "cm", "25 % quantile of the distance", &R::q25, kCm),
      io::Scaled("median_cm", "cm", "median distance", &R::median, kCm),
      io::Scaled("q75_cm", "cm", "75 % quantile of the distance", &R::q75, kCm),
      io::Scaled("q90_cm", "cm", "90 % quantile of the distance", &R::q90, kCm),
      io::Scaled("max_cm", "cm", "longest distance", &R::max, kCm),
      io::Scaled("mean_cm", "cm", "mean distance", &R::mean, kCm),
      io::Scaled("sd_cm", "cm", "sample standard deviation of the distance", &R::sd, kCm),
  };
  return t;
}

const io::Table<robust::HeldOutFigures>& HeldOutFields() {
  using R = robust::HeldOutFigures;
  static const io::Table<R> t{
      io::Scaled("nominal_cm", "cm", "distance of the nominal episode", &R::nominal_m, kCm),
      io::Nested<R, robust::Spread>("distance", "distance over the held-out conditions",
                                    &R::distance, SpreadFields),
      io::Member("keeps_half_share", "1",
                 "share of held-out conditions with at least half the nominal distance",
                 &R::keeps_half),
      CmList<R>("distances_cm", "distance in each held-out condition (null: blew up)",
                &R::distances),
  };
  return t;
}

const io::Table<robust::Sweep>& SweepFields() {
  using R = robust::Sweep;
  static const io::Table<R> t{
      io::Member("parameter", "", "the parameter swept, the others nominal", &R::parameter),
      io::Member("values", "", "its values, low to high, in its unit (engine: its number)",
                 &R::values),
      io::Checked<R>(CmList<R>("distances_cm", "distance at each value (null: blew up)",
                               &R::distances),
                     [](const R& r, const Where& w) {
                       if (r.distances.size() != r.values.size()) {
                         w.Fail("has " + std::to_string(r.distances.size()) + " distances for " +
                                std::to_string(r.values.size()) + " values, allowed one each");
                       }
                     }),
      io::Scaled("low_cm", "cm", "shortest healthy distance of the sweep", &R::low_m, kCm),
      io::Scaled("high_cm", "cm", "longest healthy distance of the sweep", &R::high_m, kCm),
  };
  return t;
}

const io::Table<robust::Jitter>& JitterFields() {
  using R = robust::Jitter;
  static const io::Table<R> t{
      io::Nested<R, robust::Spread>("phase", "distance with each phase jittered", &R::phase,
                                    SpreadFields),
      io::Nested<R, robust::Spread>("start_time", "distance with the start time jittered",
                                    &R::start_time, SpreadFields),
      io::Member("phase_spread_share", "1", "(max - min) / nominal distance, phase jitter",
                 &R::phase_spread),
      io::Member("start_time_spread_share", "1",
                 "(max - min) / nominal distance, start-time jitter", &R::start_time_spread),
  };
  return t;
}

const io::Table<robust::EngineDistance>& EngineDistanceFields() {
  using R = robust::EngineDistance;
  static const io::Table<R> t{
      io::NamedMember<R>("engine", "the physics engine", &R::engine, sim::kEngineNames),
      io::Scaled("distance_cm", "cm", "the nominal episode's distance (0: blew up)",
                 &R::distance_m, kCm),
      io::Member("healthy", "", "false when the episode blew up", &R::healthy),
  };
  return t;
}

const io::Table<robust::RobustnessReport>& RobustnessReportFields() {
  using R = robust::RobustnessReport;
  static const io::Table<R> t{
      io::NamedMember<R>("engine", "engine of the nominal, held-out and sweep episodes",
                         &R::engine, sim::kEngineNames),
      io::Nested<R, robust::HeldOutFigures>("held_out", "the gait over the held-out conditions",
                                            &R::held_out, HeldOutFields),
      io::List<R, robust::Sweep>("sweeps", "each varied parameter alone over its range",
                                 &R::sweeps, SweepFields),
      io::Nested<R, robust::Jitter>("jitter", "distance under phase and start-time jitter",
                                    &R::jitter, JitterFields),
      io::List<R, robust::EngineDistance>("engines", "the nominal episode in each engine",
                                          &R::engines, EngineDistanceFields),
  };
  return t;
}

const io::Table<RobustnessSetup>& RobustnessSetupFields() {
  using R = RobustnessSetup;
  static const io::Table<R> t{
      io::Member("controller", "", "the controller (built-in name or file)", &R::controller),
      io::Member("robot", "", "the robot spec (built-in name or file)", &R::robot),
      io::Custom<R>(
          "conditions", "", "the conditions measured over, as YAML",
          [](const R& r) { return Json(robust::ToYaml(r.conditions, "")); },
          [](R& r, const Json& j, const Where& w) {
            r.conditions = robust::ParseConditionsText(io::detail::FromJsonValue<std::string>(j, w),
                                                       w.file, w.path);
          }),
      io::Member("sweep_points", "1", "values per swept parameter", &R::sweep_points),
      io::Member("jitter_samples", "1", "episodes per jitter", &R::jitter_samples),
      io::Member("phase_jitter_rad", "rad", "each phase moved by up to this", &R::phase_jitter),
      io::Member("time_jitter_s", "s", "the start moved by up to this", &R::time_jitter),
      io::Member("jitter_seed", "1", "seed of the jitter draws", &R::jitter_seed),
  };
  return t;
}

std::string RobustnessJson(const robust::RobustnessReport& report, const RobustnessSetup& setup) {
  Json j = {{"format", kRobustnessFormat}, {"version", kRobustnessVersion}};
  j.update(io::Write(setup, RobustnessSetupFields()));
  j.update(io::Write(report, RobustnessReportFields()));
  return j.dump(1) + "\n";
}

RobustnessRecord ReadRobustness(const std::string& path) {
  return ParseRobustness(io::ReadTextFile(path), path);
}

RobustnessRecord ParseRobustness(const std::string& text, const std::string& path) {
  const Json j = io::ParseRecordFile(text, path, kRobustnessFormat);
  if (j.value("version", Json()) != kRobustnessVersion) {
    Where{path, "version"}.Fail("this program reads " + std::to_string(kRobustnessVersion));
  }
  RobustnessRecord r;
  r.setup = io::ReadFields<RobustnessSetup>(j, RobustnessSetupFields(), {path, ""});
  r.report = io::ReadFields<robust::RobustnessReport>(j, RobustnessReportFields(), {path, ""});
  std::vector<std::string> known{"format", "version"};
  io::AddNames(known, RobustnessSetupFields());
  io::AddNames(known, RobustnessReportFields());
  io::RefuseUnknownKeys(j, known, {path, ""});
  return r;
}

}  // namespace tetrabot::records
