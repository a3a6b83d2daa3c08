// Experiment kind "engines": how much the results depend on the physics
// engine. The fittest gait of every run of an optimisers experiment is
// re-evaluated, on its robot and in its runs' episode, in every engine; the
// evolving engine's episode must give the recorded fitness exactly (a check
// of the record), and each other engine is compared with it.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>

#include "kinds.h"
#include "tetrabot/analysis/engines.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/sim/episode.h"

namespace tetrabot::experiment {

namespace fs = std::filesystem;

records::EnginesResult RunEngines(Context& c) {
  const Experiment& e = c.experiment;
  const ControllerRef ref = e.Controller("run_controllers");
  if (ref.best_of.empty() || ref.sines != 0) {
    throw io::InputError(e.file + ": settings.run_controllers: expected {best_of: EXPERIMENT}, the "
                         "optimisers experiment whose every run's fittest gait is re-evaluated");
  }
  // every engine, built: the record is the same in every build that runs it
  for (std::size_t k = 0; k < sim::kEngineNames.size(); ++k) {
    const auto kind = static_cast<sim::EngineKind>(k);
    if (!sim::EngineBuilt(kind)) {
      throw io::InputError(e.file + ": kind engines needs every engine; '" +
                           sim::ToString(kind) + "': " + sim::EngineHint(kind));
    }
  }
  if (c.check_only) return {};

  const fs::path source = fs::path(c.out) / ref.best_of;
  const std::string result_file = (source / "result.json").string();
  const records::ExperimentResult opt =
      records::ParseExperimentResult(io::ReadTextFile(result_file), result_file);
  if (opt.kind != Kind::kOptimisers) {
    throw io::InputError(e.file + ": settings.run_controllers: '" + ref.best_of +
                         "' is not an optimisers experiment (" + result_file + ")");
  }
  const std::string prov_file = (source / "provenance.json").string();
  const sim::EngineKind evolved =
      records::ParseProvenance(io::ReadTextFile(prov_file), prov_file).engine;

  records::EnginesResult out;
  out.duration_s = opt.optimisers->settings.duration_s;
  out.evolved_in = sim::ToString(evolved);
  std::vector<sim::EngineKind> engines{evolved};
  for (std::size_t k = 0; k < sim::kEngineNames.size(); ++k) {
    if (static_cast<sim::EngineKind>(k) != evolved) engines.push_back(static_cast<sim::EngineKind>(k));
  }
  for (sim::EngineKind k : engines) out.engines.push_back(sim::ToString(k));

  // the optimisers' robot and each run's fittest controller
  const model::Model robot =
      model::Compile(model::ResolveRobotSpec(opt.robot), result_file + ": robot " + opt.robot);
  const std::vector<records::OptimiserRun>& runs = opt.optimisers->runs;
  std::vector<control::Controller> gaits;
  for (const records::OptimiserRun& r : runs) {
    gaits.push_back(control::LoadController((source / r.best).string()));
  }
  const int n = static_cast<int>(gaits.size());
  const int m = static_cast<int>(engines.size());
  c.board.Begin(e.name, 1);
  std::atomic<int> done{0};
  std::vector<sim::EpisodeResult> episodes(static_cast<std::size_t>(n * m));
  ParallelFor(n * m, c.threads, [&](int t) {
    if (c.Interrupted()) return;
    sim::EpisodeSettings s;
    s.engine = engines[t % m];
    s.duration = out.duration_s;
    episodes[t] = sim::RunEpisode(robot, gaits[t / m], s);
    c.board.Set("episodes", std::to_string(done.fetch_add(1) + 1) + "/" + std::to_string(n * m));
  });
  c.board.Done("episodes");
  if (c.Interrupted()) throw Interrupted{};

  out.reproduces_records = true;
  for (int g = 0; g < n; ++g) {
    records::EngineGait gait{runs[g].id, runs[g].sines, runs[g].best_cm, {}};
    for (int k = 0; k < m; ++k) {
      const sim::EpisodeResult& r = episodes[g * m + k];
      gait.engines.push_back({r.healthy(), r.distance_m * 100, r.heading_deg, r.airborne_fraction,
                              r.max_hop_m * 100});
    }
    // the evolving engine's episode is the run's fitness, to the bit
    if (gait.engines[0].distance_cm != runs[g].best_cm) out.reproduces_records = false;
    out.gaits.push_back(std::move(gait));
  }
  for (int k = 1; k < m; ++k) {
    records::EngineAgreement a;
    a.engine = out.engines[k];
    std::vector<double> ref_d, other_d, ratio;
    for (const records::EngineGait& g : out.gaits) {
      if (!g.engines[0].healthy || !g.engines[k].healthy) continue;
      ref_d.push_back(g.engines[0].distance_cm);
      other_d.push_back(g.engines[k].distance_cm);
      if (g.engines[0].distance_cm > 0) {
        ratio.push_back(g.engines[k].distance_cm / g.engines[0].distance_cm);
      }
    }
    a.healthy = static_cast<int>(ref_d.size());
    // undefined (fewer than two gaits, or one engine's distances all equal): absent
    const double rho = analysis::Spearman(ref_d, other_d);
    if (std::isfinite(rho)) a.spearman = rho;
    if (!ratio.empty()) {
      a.median_ratio = analysis::Percentile(ratio, 0.5);
      a.min_ratio = *std::min_element(ratio.begin(), ratio.end());
      a.max_ratio = *std::max_element(ratio.begin(), ratio.end());
      a.share_at_least_half =
          static_cast<double>(std::count_if(ratio.begin(), ratio.end(),
                                            [](double x) { return x >= 0.5; })) /
          static_cast<double>(ratio.size());
    }
    out.agreement.push_back(a);
  }
  return out;
}

}  // namespace tetrabot::experiment
