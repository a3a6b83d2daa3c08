// Experiment kind "surfaces" (paper III.B: the gait moved "on a variety of
// surfaces including soft carpet and smooth tiled floor").
#include <cmath>

#include "kinds.h"
#include "tetrabot/io/number.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/sim/episode.h"
#include "tetrabot/sim/ode/contact.h"

namespace tetrabot::experiment {

records::SurfacesResult RunSurfaces(Context& c) {
  const Experiment& e = c.experiment;
  const std::vector<ControllerRef> refs = e.Controllers("controllers");
  const std::vector<double> mus = e.Numbers("mu", 0.01, 1000);
  const std::vector<double> cfms = e.Numbers("cfm", 1e-5, 10);
  const double erp = e.Number("erp", 0.01, 0.99);
  const double duration = EpisodeDuration(c, "duration", 0.5, 3600);
  // a surface as ODE's soft CFM and ERP at the spec's time step, turned into
  // the contact stiffness and damping the spec takes: dt kp + kd = 1 / CFM,
  // dt kp = ERP / CFM
  const model::RobotSpec base = c.model.spec;
  const double dt = base.simulation.dt;
  const auto surface = [&](double mu, double cfm) {
    model::RobotSpec spec = base;
    spec.contact.mu = spec.contact.mu2 = mu;
    const sim::ode::StiffnessDamping kd = sim::ode::ContactFromSoftness(erp, cfm, dt);
    spec.contact.stiffness = kd.stiffness;
    spec.contact.damping = kd.damping;
    return spec;
  };
  // every surface must make a valid robot (its contact within the ranges and
  // the time step's rule) before anything runs
  for (const double mu : mus) {
    for (const double cfm : cfms) {
      model::Validate(surface(mu, cfm), e.file + ": settings.mu " + io::Shortest(mu) + ", cfm " +
                                            io::Shortest(cfm));
    }
  }
  if (c.check_only) return {};
  std::vector<ResolvedController> controllers;
  for (const ControllerRef& r : refs) controllers.push_back(ResolveRef(c, r));
  const sim::ode::SoftContact nominal = sim::ode::ContactSoftness(base.contact, dt);
  struct Cell {
    int controller, mu, cfm;
    sim::EpisodeResult result;
  };
  std::vector<Cell> cells;
  for (int k = 0; k < static_cast<int>(controllers.size()); ++k) {
    for (int i = 0; i < static_cast<int>(mus.size()); ++i) {
      for (int j = 0; j < static_cast<int>(cfms.size()); ++j) cells.push_back({k, i, j, {}});
    }
  }
  c.board.Begin(e.name, static_cast<int>(cells.size()) + static_cast<int>(controllers.size()));
  std::vector<sim::EpisodeResult> nominal_runs(controllers.size());
  sim::EpisodeSettings s;
  s.engine = c.engine;
  s.duration = duration;
  std::atomic<int> done{0};
  const int total = static_cast<int>(cells.size() + controllers.size());
  ParallelFor(total, c.threads, [&](int t) {
    if (c.Interrupted()) return;
    if (t < static_cast<int>(controllers.size())) {
      nominal_runs[t] = sim::RunEpisode(c.model, controllers[t].controller, s);
    } else {
      Cell& cell = cells[t - controllers.size()];
      const model::Model m = model::Compile(surface(mus[cell.mu], cfms[cell.cfm]), e.file);
      cell.result = sim::RunEpisode(m, controllers[cell.controller].controller, s);
    }
    c.board.Set("episodes", std::to_string(done.fetch_add(1) + 1) + "/" + std::to_string(total));
  });
  if (c.Interrupted()) throw Interrupted{};
  c.board.Done("episodes");

  records::SurfacesResult out;
  for (size_t k = 0; k < controllers.size(); ++k) {
    records::SurfaceController sc;
    double worst = 1e300;
    int moving = 0;
    int cells_k = 0;
    for (const Cell& cell : cells) {
      if (cell.controller != static_cast<int>(k)) continue;
      const sim::EpisodeResult& r = cell.result;
      const double speed = r.healthy() ? r.speed_m_per_min : 0.0;
      const double relative =
          nominal_runs[k].speed_m_per_min > 0 ? speed / nominal_runs[k].speed_m_per_min : 0.0;
      worst = std::min(worst, relative);
      ++cells_k;
      if (relative >= 0.5) ++moving;
      const double cfm = cfms[cell.cfm];
      const sim::ode::StiffnessDamping kd = sim::ode::ContactFromSoftness(erp, cfm, dt);
      sc.grid.push_back({.mu = mus[cell.mu],
                         .cfm = cfm,
                         .stiffness_n_per_m = kd.stiffness,
                         .damping_ns_per_m = kd.damping,
                         .healthy = r.healthy(),
                         .reason = r.reason,
                         .distance_cm = r.healthy() ? r.distance_m * 100 : 0.0,
                         .speed_m_per_min = speed,
                         .relative_speed = relative,
                         .max_hop_cm = r.max_hop_m * 100});
    }
    sc.controller = controllers[k].ToRecord();
    sc.nominal_speed_m_per_min = nominal_runs[k].speed_m_per_min;
    sc.nominal_distance_cm = nominal_runs[k].distance_m * 100;
    sc.worst_relative_speed = worst;
    sc.share_at_least_half_speed = cells_k > 0 ? static_cast<double>(moving) / cells_k : 0.0;
    out.controllers.push_back(sc);
  }
  out.mu = mus;
  out.cfm = cfms;
  out.erp = erp;
  out.duration_s = duration;
  out.dt_s = dt;
  out.nominal_cfm = nominal.cfm;
  out.nominal_erp = nominal.erp;
  out.nominal_mu = base.contact.mu;
  return out;
}

}  // namespace tetrabot::experiment
