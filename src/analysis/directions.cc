#include "tetrabot/analysis/directions.h"

#include <algorithm>
#include <cmath>

#include "tetrabot/io/error.h"
#include "tetrabot/sim/episode.h"

namespace tetrabot::analysis {

double AngleDifference(double a, double b) {
  double d = std::fmod(a - b, 360.0);
  if (d <= -180.0) d += 360.0;
  if (d > 180.0) d -= 360.0;
  return d;
}

void CheckDirectionsDuration(double duration) {
  if (!(duration > 0 && duration <= kMaxDirectionsDuration)) {
    throw io::InputError("--duration: out of range, allowed (0, 3600] s");
  }
}

DirectionsResult AnalyzeDirections(const model::Model& model, const control::Controller& c,
                                   double duration, bool all, sim::EngineKind engine) {
  std::vector<control::Permutation> perms{{0, 1, 2, 3}, {0, 2, 3, 1}, {0, 3, 1, 2}};
  if (all) {
    control::Permutation p{0, 1, 2, 3};
    do {
      if (std::find(perms.begin(), perms.end(), p) == perms.end()) perms.push_back(p);
    } while (std::next_permutation(p.begin(), p.end()));
  }
  DirectionsResult r;
  sim::EpisodeSettings s;
  s.engine = engine;
  s.duration = duration;
  s.record_stride = 50;
  for (const control::Permutation& p : perms) {
    control::Controller pc = c;
    // compose: the controller's own permutation first, then the analysed one
    for (int i = 0; i < model::kMotors; ++i) pc.permutation[i] = c.permutation[p[i]];
    std::vector<sim::Sample> traj;
    const sim::EpisodeResult e = sim::RunEpisode(model, pc, s, &traj);
    DirectionRun run;
    run.permutation = p;
    run.healthy = e.healthy();
    run.distance_m = e.distance_m;
    run.heading_deg = e.heading_deg;
    run.yaw_deg = e.yaw_deg;
    for (const sim::Sample& smp : traj) {
      run.path_x.push_back(smp.frame.position.x() - e.start_position.x());
      run.path_y.push_back(smp.frame.position.y() - e.start_position.y());
    }
    r.runs.push_back(std::move(run));
  }
  for (int k = 0; k < 3; ++k) {
    r.gaps_deg.push_back(AngleDifference(r.runs[(k + 1) % 3].heading_deg, r.runs[k].heading_deg));
  }
  return r;
}

}  // namespace tetrabot::analysis
