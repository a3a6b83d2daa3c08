// tetrabot analyze rolling: the tipping threshold of the simplified model of
// section III.D, its energy bounds, and the check in the full simulation.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>

#include "analyze_common.h"
#include "tetrabot/analysis/rolling.h"
#include "tetrabot/io/record.h"
#include "tetrabot/io/svg.h"
#include "tetrabot/model/spec_io.h"

namespace tetrabot::cli {
namespace {

struct RollingArgs {
  Common common;
  int directions = 72;
  double dt = 2e-4;
};

int Rolling(const RollingArgs& a) {
  const Common& c = a.common;
  CheckOut(c.out);
  analysis::RollingOptions o;
  o.directions = a.directions;
  o.dt = a.dt;
  analysis::CheckRollingOptions(o);
  const sim::EngineKind engine = EngineOf(c);
  const model::Model m = model::Compile(model::ResolveRobotSpec(c.robot), c.robot);
  const analysis::RollingResult r = analysis::AnalyzeRolling(m, o);
  const std::vector<analysis::RollingCheckAt> ode = analysis::CheckThresholdsSimulated(m, r, engine);

  if (c.json) {
    nlohmann::ordered_json j;
    j["robot"] = c.robot;
    j["engine"] = c.engine;
    j["tip_angle_deg"] = r.tip_angle_deg;
    j["min_threshold_m_per_s"] = io::detail::ToJsonValue(r.min_threshold);
    j["min_direction_deg"] = r.min_psi_deg;
    j["min_threshold_half_dt_m_per_s"] = io::detail::ToJsonValue(r.min_threshold_half_dt);
    j["energy_bound_frame_m_per_s"] = r.energy_bound_frame;
    j["energy_bound_both_m_per_s"] = r.energy_bound_both;
    j["paper_m_per_s"] = r.paper_threshold;
    j["edge_min_normal_reaction_N"] = r.edge.min_normal;
    j["edge_friction_needed"] = r.edge.max_friction;
    nlohmann::ordered_json curve = nlohmann::ordered_json::array();
    for (size_t i = 0; i < r.psi_deg.size(); ++i) {
      curve.push_back({{"direction_deg", r.psi_deg[i]},
                       {"threshold_m_per_s", io::detail::ToJsonValue(r.threshold[i])}});
    }
    j["curve"] = curve;
    nlohmann::ordered_json jode = nlohmann::ordered_json::array();
    for (const analysis::RollingCheckAt& x : ode) {
      const analysis::RollingCheck& k = x.check;
      jode.push_back({{"direction_deg", x.psi_deg},
                      {"speed_m_per_s", k.speed},
                      {"mu", k.mu},
                      {"outcome", k.outcome},
                      {"max_tilt_deg", k.max_tilt_deg},
                      {"airborne_s", k.airborne_s},
                      {"edge_slide_m", k.edge_slip},
                      {"healthy", k.healthy}});
    }
    j["ode_check"] = jode;
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("rolling over an edge: the simplified model of section III.D (robot %s)\n\n",
                m.spec.name.c_str());
    std::printf(
        "  the frame tips about a base edge (eta), the sphere moves in the plane normal "
        "to it; RK4, dt = %.3g ms\n",
        o.dt * 1e3);
    std::printf("  tipping angle (centroid above the edge)   %.2f deg\n", r.tip_angle_deg);
    std::printf(
        "  minimum initial sphere speed that tips    %.3f m/s, at %.0f deg above the "
        "outward horizontal\n",
        r.min_threshold, r.min_psi_deg);
    std::printf("  the same with dt / 2 (error control)      %.3f m/s\n", r.min_threshold_half_dt);
    std::printf("  the paper (Matlab, Lagrange multipliers)  %.1f m/s\n", r.paper_threshold);
    std::printf("  energy bound, the frame's centroid lifted %.3f m/s\n", r.energy_bound_frame);
    std::printf("  energy bound, both bodies lifted rigidly  %.3f m/s\n", r.energy_bound_both);
    std::printf("  what the fixed edge must supply at that threshold (Lagrange multipliers):\n");
    std::printf("    smallest normal reaction                %+.1f N%s\n", r.edge.min_normal,
                r.edge.min_normal < 0
                    ? "  (negative: it must pull the frame down; the robot lifts off)"
                    : "");
    std::printf(
        "    friction coefficient needed             %.1f (the paper's contact: mu = %.1f)\n\n",
        r.edge.max_friction, m.spec.contact.mu);
    std::printf("  the full %s simulation, the sphere launched at that speed from rest:\n",
                c.engine.c_str());
    std::printf("    direction    speed      mu    outcome   max tilt   airborne   edge slides\n");
    for (const analysis::RollingCheckAt& x : ode) {
      const analysis::RollingCheck& k = x.check;
      std::printf("    %+6.0f deg  %5.2f m/s  %6.0f  %-8s  %6.1f deg   %5.3f s   %6.3f m\n",
                  x.psi_deg, k.speed, k.mu, k.outcome.c_str(), k.max_tilt_deg, k.airborne_s,
                  k.edge_slip);
    }
    std::printf(
        "  the paper: the robot slides before it rolls (the friction the edge needs is "
        "not there)\n");
  }
  if (!c.out.empty()) {
    std::string csv = "direction_deg,threshold_m_per_s\n";
    for (size_t i = 0; i < r.psi_deg.size(); ++i) {
      csv += std::to_string(r.psi_deg[i]) + "," +
             (std::isfinite(r.threshold[i]) ? std::to_string(r.threshold[i]) : std::string("inf")) +
             "\n";
    }
    WriteOut(c.out, "rolling.csv", csv);
    io::Plot p;
    p.title = "Sphere speed that tips the frame over an edge, against its direction";
    p.x_label = "direction of the sphere's initial velocity (deg above the outward horizontal)";
    p.y_label = "threshold speed (m/s)";
    io::PlotSeries s{"simplified model (RK4)", r.psi_deg, r.threshold};
    for (double& y : s.y) {
      if (!std::isfinite(y)) y = std::numeric_limits<double>::quiet_NaN();  // a gap
    }
    p.series.push_back(s);
    p.series.push_back({"paper: 1.4 m/s",
                        {r.psi_deg.front(), r.psi_deg.back()},
                        {r.paper_threshold, r.paper_threshold},
                        "#d62728"});
    p.series.push_back({"energy bound (both bodies)",
                        {r.psi_deg.front(), r.psi_deg.back()},
                        {r.energy_bound_both, r.energy_bound_both},
                        "#888888"});
    WriteOut(c.out, "rolling.svg", io::ToSvg(p));
  }
  return kExitOk;
}

}  // namespace

void AddAnalyzeRolling(CLI::App* analyze, Action& action) {
  auto a = std::make_shared<RollingArgs>();
  CLI::App* sub = analyze->add_subcommand(
      "rolling", "speed of the sphere that tips the frame over an edge (paper III.D)");
  AddCommon(sub, a->common);
  sub->add_option("--directions", a->directions, "directions over the full circle")
      ->capture_default_str();
  sub->add_option("--dt", a->dt, "RK4 step, s")->capture_default_str();
  sub->callback([a, &action] { action = [a] { return Rolling(*a); }; });
}

}  // namespace tetrabot::cli
