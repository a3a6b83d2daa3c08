#include "tetrabot/analysis/engines.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numeric>
#include <stdexcept>

#include "tetrabot/analysis/modes.h"
#include "tetrabot/common/parallel.h"
#include "tetrabot/io/error.h"
#include "tetrabot/optimise/rng.h"
#include "tetrabot/sim/episode.h"

namespace tetrabot::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Num(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

EngineStatics MeasureStatics(const model::Model& model, sim::EngineKind engine) {
  EngineStatics st;
  st.engine = engine;
  st.model_sag_m = model.equilibrium.sag;

  // as the ODE test Episode.SagMatchesTheStaticSolution: heavy damping (the
  // statics do not depend on it), frame held, the sphere started at the centroid
  model::RobotSpec spec = model.spec;
  // (at most 0.6 of critical damping, which the spec allows: springs softer
  // than the default's can take less than kSagDamping)
  spec.spring.damping = std::min(kSagDamping, 0.6 * model::CriticalSpringDamping(spec));
  const model::Model damped = model::Compile(spec);
  sim::EpisodeSettings s;
  s.engine = engine;
  s.settle = false;
  s.frame_fixed = true;
  s.duration = kSagDuration;
  s.sphere_offset = -damped.equilibrium.sphere_offset;
  const sim::EpisodeResult r = sim::RunEpisode(damped, control::ZeroController(1), s);
  st.sag_healthy = r.healthy();
  st.sag_reason = r.reason;
  if (r.healthy()) {
    st.sag_m = r.frame_final.position.z() - r.sphere_final.position.z();
    st.sag_residual_speed_m_per_s = r.sphere_final.linear_velocity.norm();
  } else {
    st.sag_m = st.sag_residual_speed_m_per_s = kNaN;
  }
  st.sag_difference_m = st.sag_m - st.model_sag_m;

  ModesOptions mo;
  mo.engine = engine;
  const ModesResult modes = AnalyzeModes(model, mo);
  const MeasuredMode& vertical = modes.measured.at(0);  // frame fixed, along z
  st.vertical_hz = vertical.frequency_hz > 0 ? vertical.frequency_hz : kNaN;
  // the linearised mode that is the sphere's vertical translation (not merely the
  // nearest to the measurement, which an engine far off could make another mode)
  st.linearised_hz = kNaN;
  for (const Mode& mode : modes.fixed_frame) {
    if (!mode.parts.empty() && mode.parts.front().motion == Motion::kSphereTranslation &&
        mode.parts.front().axes == "z") {
      st.linearised_hz = mode.frequency_hz;
      break;
    }
  }
  if (std::isnan(st.linearised_hz) && vertical.predicted_hz > 0) {
    st.linearised_hz = vertical.predicted_hz;  // no pure vertical mode: the nearest one
  }
  st.vertical_note = vertical.excitation;
  return st;
}

EngineGait Gait(const sim::EpisodeResult& r) {
  EngineGait g;
  g.healthy = r.healthy();
  g.reason = r.reason;
  g.distance_m = r.distance_m;
  g.heading_deg = r.heading_deg;
  g.airborne_fraction = r.airborne_fraction;
  g.max_hop_m = r.max_hop_m;
  return g;
}

GaitPair Between(const EngineGait& a, const EngineGait& b) {
  GaitPair p;
  if (!a.healthy || !b.healthy) {
    p.distance_ratio = p.hop_ratio = p.heading_difference_deg = kNaN;
    return p;
  }
  p.distance_ratio = b.distance_m / a.distance_m;
  p.hop_ratio = b.max_hop_m / a.max_hop_m;
  p.heading_difference_deg = FoldDegrees(b.heading_deg - a.heading_deg);
  return p;
}

}  // namespace

// ---------------------------------------------------------------- statistics

double Percentile(std::vector<double> x, double p) {
  if (!(p >= 0 && p <= 1))
    throw std::invalid_argument("Percentile: p " + Num(p) + " not in [0, 1]");
  for (double v : x) {
    if (!std::isfinite(v)) throw std::invalid_argument("Percentile: a value is not finite");
  }
  if (x.empty()) return kNaN;
  std::sort(x.begin(), x.end());
  const double h = static_cast<double>(x.size() - 1) * p;
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, x.size() - 1);
  return x[lo] + (h - static_cast<double>(lo)) * (x[hi] - x[lo]);
}

double FoldDegrees(double deg) {
  if (!std::isfinite(deg)) return kNaN;
  double d = std::fmod(deg, 360.0);  // (-360, 360)
  if (d <= -180.0) d += 360.0;
  if (d > 180.0) d -= 360.0;
  return d;
}

// ---------------------------------------------------------------- the comparison

std::vector<sim::EngineKind> BuiltEngines() {
  std::vector<sim::EngineKind> v;
  for (int i = 0; i < static_cast<int>(sim::kEngineNames.size()); ++i) {
    const auto kind = static_cast<sim::EngineKind>(i);
    if (sim::EngineBuilt(kind)) v.push_back(kind);
  }
  return v;
}

void CheckEnginesOptions(const EnginesOptions& o) {
  if (o.random < 0 || o.random > kMaxEnginesRandom) {
    throw io::InputError("--random: " + std::to_string(o.random) +
                         " is out of range, allowed [0, " + std::to_string(kMaxEnginesRandom) +
                         "]");
  }
  if (!(o.duration > 0 && o.duration <= kMaxEnginesDuration)) {
    throw io::InputError("--duration: " + Num(o.duration) + " is out of range, allowed (0, " +
                         Num(kMaxEnginesDuration) + "] s");
  }
  if (o.sines_per_motor < 1 || o.sines_per_motor > kMaxEnginesSines) {
    throw io::InputError("--sines: " + std::to_string(o.sines_per_motor) +
                         " is out of range, allowed [1, " + std::to_string(kMaxEnginesSines) + "]");
  }
  if (o.threads < 0) {
    throw io::InputError("--threads: " + std::to_string(o.threads) +
                         " is out of range, allowed >= 0 (0: one per core)");
  }
  for (sim::EngineKind e : o.engines) {
    if (!sim::EngineBuilt(e)) {
      throw io::InputError(std::string("--engines: '") + sim::ToString(e) +
                           "' is not built: " + sim::EngineHint(e));
    }
  }
}

EnginesResult CompareEngines(const model::Model& model, const std::vector<EnginesInput>& inputs,
                             const EnginesOptions& o) {
  EnginesResult r;
  r.engines = o.engines.empty() ? BuiltEngines() : o.engines;
  r.sines_per_motor = o.sines_per_motor;
  r.duration_s = o.duration;
  r.seed = o.seed;
  const int ne = static_cast<int>(r.engines.size());
  for (int a = 0; a < ne; ++a) {
    for (int b = a + 1; b < ne; ++b) r.pairs.emplace_back(a, b);
  }
  for (sim::EngineKind e : r.engines) {
    if (!sim::EngineBuilt(e)) {
      throw sim::EngineUnavailable(std::string("engine '") + sim::ToString(e) +
                                   "' is not built: " + sim::EngineHint(e));
    }
  }
  Workers workers(o.threads);

  // each engine's settled start, shared by every gait episode in it
  std::vector<std::unique_ptr<sim::Start>> starts(ne);
  r.statics.resize(ne);
  workers.For(2 * ne, [&](int k) {
    const int e = k / 2;
    if (k % 2 == 0) {
      sim::EpisodeSettings s;
      s.engine = r.engines[e];
      s.duration = o.duration;
      starts[e] = std::make_unique<sim::Start>(model, s);
    } else {
      r.statics[e] = MeasureStatics(model, r.engines[e]);
    }
  });

  // the given controllers
  const int nc = static_cast<int>(inputs.size());
  r.controllers.resize(nc);
  for (int c = 0; c < nc; ++c) {
    r.controllers[c].label = inputs[c].label;
    r.controllers[c].sines_per_motor = inputs[c].controller.sines_per_motor;
    r.controllers[c].gaits.resize(ne);
  }
  workers.For(nc * ne, [&](int k) {
    const int c = k / ne, e = k % ne;
    r.controllers[c].gaits[e] = Gait(sim::RunEpisode(*starts[e], inputs[c].controller));
  });
  for (ControllerAcrossEngines& c : r.controllers) {
    for (const EngineGait& g : c.gaits) r.controllers_healthy = r.controllers_healthy && g.healthy;
    for (const auto& [a, b] : r.pairs) c.pairs.push_back(Between(c.gaits[a], c.gaits[b]));
  }

  // the random genomes: drawn in order here, so that they do not depend on threads
  const control::GenomeBounds bounds = control::Bounds(model.spec.genome, o.sines_per_motor);
  optimise::Rng rng(o.seed);
  r.genomes.resize(o.random);
  for (std::vector<double>& g : r.genomes) {
    g.resize(bounds.lower.size());
    for (size_t i = 0; i < g.size(); ++i) g[i] = rng.Uniform(bounds.lower[i], bounds.upper[i]);
  }
  r.random_distance_m.assign(ne, std::vector<double>(o.random, kNaN));
  workers.For(o.random * ne, [&](int k) {
    const int g = k / ne, e = k % ne;
    control::Controller ctrl;
    ctrl.sines_per_motor = o.sines_per_motor;
    ctrl.genome = r.genomes[g];
    const sim::EpisodeResult ep = sim::RunEpisode(*starts[e], ctrl);
    r.random_distance_m[e][g] = ep.healthy() ? ep.distance_m : kNaN;
  });
  r.random_unhealthy.assign(ne, 0);
  for (int e = 0; e < ne; ++e) {
    for (double d : r.random_distance_m[e]) r.random_unhealthy[e] += std::isnan(d) ? 1 : 0;
  }
  for (const auto& [a, b] : r.pairs) {
    std::vector<double> da, db, diff;
    for (int g = 0; g < o.random; ++g) {
      const double x = r.random_distance_m[a][g], y = r.random_distance_m[b][g];
      if (std::isnan(x) || std::isnan(y)) continue;
      da.push_back(x);
      db.push_back(y);
      diff.push_back(std::abs(x - y));
    }
    RandomPair p;
    p.healthy_both = static_cast<int>(da.size());
    p.spearman = Spearman(da, db);
    p.median_abs_difference_m = Percentile(diff, 0.5);
    p.p90_abs_difference_m = Percentile(diff, 0.9);
    r.random_pairs.push_back(p);
  }
  return r;
}

}  // namespace tetrabot::analysis
