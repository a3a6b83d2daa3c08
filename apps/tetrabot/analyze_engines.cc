// tetrabot analyze engines: the physics engines side by side (static sag,
// vertical vibration, given controllers, random genomes), so that a result's
// dependence on the engine is measured rather than assumed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "analyze_common.h"
#include "tetrabot/analysis/engines.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/svg.h"
#include "tetrabot/model/spec_io.h"

namespace tetrabot::cli {
namespace {

using nlohmann::ordered_json;

struct EnginesArgs {
  std::string robot = "default";
  std::vector<std::string> engines;  // empty: every built engine
  std::vector<std::string> controllers;
  int random = analysis::EnginesOptions{}.random;
  long long seed = static_cast<long long>(analysis::EnginesOptions{}.seed);
  int sines = analysis::EnginesOptions{}.sines_per_motor;
  int threads = 0;
  double duration = analysis::EnginesOptions{}.duration;
  bool json = false;
  std::string out;
};

ordered_json Number(double x) { return std::isfinite(x) ? ordered_json(x) : ordered_json(nullptr); }

// x in `format`, or "-" when it is not finite
std::string Num(double x, const char* format) {
  if (!std::isfinite(x)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

// a table row: a label, then one right-aligned cell per column
void Row(const std::string& label, const std::vector<std::string>& cells) {
  std::printf("  %-34s", label.c_str());
  for (const std::string& c : cells) std::printf(" %14s", c.c_str());
  std::printf("\n");
}

int Engines(const EnginesArgs& a) {
  // ---- every input checked before anything is simulated or written
  CheckOut(a.out);
  analysis::EnginesOptions o;
  o.random = a.random;
  if (a.seed < 0) {
    throw io::InputError("--seed: " + std::to_string(a.seed) +
                         " is out of range, allowed [0, 9223372036854775807]");
  }
  o.seed = static_cast<std::uint64_t>(a.seed);
  o.sines_per_motor = a.sines;
  o.threads = a.threads;
  o.duration = a.duration;
  std::set<std::string> seen;
  for (const std::string& name : a.engines) {
    const sim::EngineKind e = sim::ParseEngine(name, "--engines");
    if (!seen.insert(name).second) {
      throw io::InputError("--engines: '" + name + "' is given twice, allowed each of " +
                           sim::kEngineNames.List() + " once");
    }
    o.engines.push_back(e);
  }
  analysis::CheckEnginesOptions(o);
  const model::Model m = model::Compile(model::ResolveRobotSpec(a.robot), a.robot);
  model::CheckEpisodeSteps(a.duration, m.spec.simulation.dt, "--duration");
  std::vector<analysis::EnginesInput> inputs{{"demo", control::ResolveController("demo")}};
  for (const std::string& arg : a.controllers) {
    if (arg == "demo") continue;  // always the first
    try {
      inputs.push_back({arg, control::ResolveController(arg)});
    } catch (const io::InputError& e) {
      throw io::InputError(std::string("--controllers: ") + e.what() +
                           " (allowed: controller JSON files or built-in names)");
    }
  }

  const analysis::EnginesResult r = analysis::CompareEngines(m, inputs, o);
  const int ne = static_cast<int>(r.engines.size());
  std::vector<std::string> names;
  for (sim::EngineKind e : r.engines) names.push_back(sim::ToString(e));
  std::vector<std::string> pair_names;  // "b/a": the ratios' order
  for (const auto& [i, j] : r.pairs) pair_names.push_back(names[j] + "/" + names[i]);
  const int n_random = static_cast<int>(r.genomes.size());

  if (a.json) {
    ordered_json j;
    j["robot"] = a.robot;
    j["engines"] = names;
    ordered_json pairs = ordered_json::array();
    for (const auto& [i, k] : r.pairs) pairs.push_back({{"a", names[i]}, {"b", names[k]}});
    j["pairs"] = pairs;
    j["duration_s"] = r.duration_s;
    ordered_json st = ordered_json::array();
    for (const analysis::EngineStatics& s : r.statics) {
      st.push_back({{"engine", sim::ToString(s.engine)},
                    {"sag_healthy", s.sag_healthy},
                    {"sag_reason", s.sag_reason},
                    {"sag_m", Number(s.sag_m)},
                    {"model_sag_m", Number(s.model_sag_m)},
                    {"sag_difference_m", Number(s.sag_difference_m)},
                    {"sag_residual_speed_m_per_s", Number(s.sag_residual_speed_m_per_s)},
                    {"vertical_hz", Number(s.vertical_hz)},
                    {"linearised_hz", Number(s.linearised_hz)},
                    {"vertical_note", s.vertical_note}});
    }
    j["statics"] = st;
    ordered_json cs = ordered_json::array();
    for (const analysis::ControllerAcrossEngines& c : r.controllers) {
      ordered_json x;
      x["controller"] = c.label;
      x["sines_per_motor"] = c.sines_per_motor;
      ordered_json per = ordered_json::array();
      for (int e = 0; e < ne; ++e) {
        const analysis::EngineGait& g = c.gaits[e];
        per.push_back({{"engine", names[e]},
                       {"healthy", g.healthy},
                       {"reason", g.reason},
                       {"distance_m", Number(g.distance_m)},
                       {"heading_deg", Number(g.heading_deg)},
                       {"airborne_fraction", Number(g.airborne_fraction)},
                       {"max_hop_m", Number(g.max_hop_m)}});
      }
      x["engines"] = per;
      ordered_json ps = ordered_json::array();
      for (size_t p = 0; p < r.pairs.size(); ++p) {
        const analysis::GaitPair& q = c.pairs[p];
        ps.push_back({{"a", names[r.pairs[p].first]},
                      {"b", names[r.pairs[p].second]},
                      {"distance_ratio", Number(q.distance_ratio)},
                      {"hop_ratio", Number(q.hop_ratio)},
                      {"heading_difference_deg", Number(q.heading_difference_deg)}});
      }
      x["pairs"] = ps;
      cs.push_back(x);
    }
    j["controllers"] = cs;
    ordered_json rnd;
    rnd["count"] = n_random;
    rnd["seed"] = r.seed;
    rnd["sines_per_motor"] = r.sines_per_motor;
    ordered_json per = ordered_json::array();
    for (int e = 0; e < ne; ++e) {
      ordered_json d = ordered_json::array();
      for (double x : r.random_distance_m[e]) d.push_back(Number(x));
      per.push_back(
          {{"engine", names[e]}, {"unhealthy", r.random_unhealthy[e]}, {"distances_m", d}});
    }
    rnd["engines"] = per;
    ordered_json rp = ordered_json::array();
    for (size_t p = 0; p < r.pairs.size(); ++p) {
      const analysis::RandomPair& q = r.random_pairs[p];
      rp.push_back({{"a", names[r.pairs[p].first]},
                    {"b", names[r.pairs[p].second]},
                    {"healthy_both", q.healthy_both},
                    {"spearman", Number(q.spearman)},
                    {"median_abs_difference_m", Number(q.median_abs_difference_m)},
                    {"p90_abs_difference_m", Number(q.p90_abs_difference_m)}});
    }
    rnd["pairs"] = rp;
    j["random"] = rnd;
    std::cout << j.dump(2) << "\n";
  } else {
    std::vector<std::string> header = names;
    std::printf("physics engines side by side (robot %s): %d engine%s, %zu pair%s\n\n",
                m.spec.name.c_str(), ne, ne == 1 ? "" : "s", r.pairs.size(),
                r.pairs.size() == 1 ? "" : "s");

    std::printf(
        "static sag, frame fixed (sphere started at the centroid, springs damped %g "
        "N*s/m, %g s)\n",
        analysis::kSagDamping, analysis::kSagDuration);
    Row("", header);
    std::vector<std::string> sag, model_sag, diff, pct, speed;
    for (const analysis::EngineStatics& s : r.statics) {
      sag.push_back(s.sag_healthy ? Num(s.sag_m * 1e3, "%.3f") : "unhealthy");
      model_sag.push_back(Num(s.model_sag_m * 1e3, "%.3f"));
      diff.push_back(Num(s.sag_difference_m * 1e3, "%+.3f"));
      pct.push_back(Num(100 * s.sag_difference_m / s.model_sag_m, "%+.2f"));
      speed.push_back(Num(s.sag_residual_speed_m_per_s * 1e3, "%.3f"));
    }
    Row("sag (mm)", sag);
    Row("static solution of the model (mm)", model_sag);
    Row("difference (mm)", diff);
    Row("difference (%)", pct);
    Row("sphere's speed at the end (mm/s)", speed);

    std::printf("\nvertical free vibration of the sphere, frame fixed (as analyze modes)\n");
    Row("", header);
    std::vector<std::string> hz, lin, hpct;
    for (const analysis::EngineStatics& s : r.statics) {
      hz.push_back(Num(s.vertical_hz, "%.3f"));
      lin.push_back(Num(s.linearised_hz, "%.3f"));
      hpct.push_back(Num(100 * (s.vertical_hz / s.linearised_hz - 1), "%+.2f"));
    }
    Row("measured (Hz)", hz);
    Row("linearised model (Hz)", lin);
    Row("difference (%)", hpct);

    std::printf(
        "\ncontrollers, %g s from the settled rest (pairs b/a: ratio of b to a; "
        "heading: b - a)\n",
        r.duration_s);
    std::vector<std::string> ch = names;
    ch.insert(ch.end(), pair_names.begin(), pair_names.end());
    Row("", ch);
    for (const analysis::ControllerAcrossEngines& c : r.controllers) {
      std::vector<std::string> dist, head, air, hop;
      for (const analysis::EngineGait& g : c.gaits) {
        if (!g.healthy) {
          for (auto* v : {&dist, &head, &air, &hop}) v->push_back("unhealthy");
          continue;
        }
        dist.push_back(Num(g.distance_m, "%.3f"));
        head.push_back(Num(g.heading_deg, "%.1f"));
        air.push_back(Num(100 * g.airborne_fraction, "%.1f"));
        hop.push_back(Num(g.max_hop_m * 1e3, "%.1f"));
      }
      for (const analysis::GaitPair& q : c.pairs) {
        dist.push_back(Num(q.distance_ratio, "x %.3f"));
        head.push_back(Num(q.heading_difference_deg, "%+.1f"));
        air.push_back("");
        hop.push_back(Num(q.hop_ratio, "x %.3f"));
      }
      std::printf("  %s (%d sines per motor)\n", c.label.c_str(), c.sines_per_motor);
      Row("  distance (m)", dist);
      Row("  heading (deg)", head);
      Row("  airborne (%)", air);
      Row("  highest hop (mm)", hop);
      for (int e = 0; e < ne; ++e) {
        if (!c.gaits[e].healthy) {
          std::printf("    UNHEALTHY in %s: %s\n", names[e].c_str(), c.gaits[e].reason.c_str());
        }
      }
    }

    std::printf(
        "\n%d random genomes, %d sines per motor, uniform within the paper's gene "
        "bounds (seed %llu), %g s each\n",
        n_random, r.sines_per_motor, static_cast<unsigned long long>(r.seed), r.duration_s);
    Row("", header);
    std::vector<std::string> healthy, unhealthy, median, p90;
    for (int e = 0; e < ne; ++e) {
      std::vector<double> ok;
      for (double x : r.random_distance_m[e]) {
        if (std::isfinite(x)) ok.push_back(x);
      }
      healthy.push_back(std::to_string(ok.size()));
      unhealthy.push_back(std::to_string(r.random_unhealthy[e]));
      median.push_back(Num(1e3 * analysis::Percentile(ok, 0.5), "%.2f"));
      p90.push_back(Num(1e3 * analysis::Percentile(ok, 0.9), "%.2f"));
    }
    Row("healthy (1)", healthy);
    Row("unhealthy (1)", unhealthy);
    Row("median distance (mm)", median);
    Row("90th percentile of distance (mm)", p90);
    if (!r.pairs.empty()) {
      std::printf("  between engines, over the genomes healthy in both:\n");
      Row("", pair_names);
      std::vector<std::string> both, rho, md, pd;
      for (const analysis::RandomPair& q : r.random_pairs) {
        both.push_back(std::to_string(q.healthy_both));
        rho.push_back(Num(q.spearman, "%.3f"));
        md.push_back(Num(1e3 * q.median_abs_difference_m, "%.3f"));
        pd.push_back(Num(1e3 * q.p90_abs_difference_m, "%.3f"));
      }
      Row("healthy in both (1)", both);
      Row("Spearman rank correlation (1)", rho);
      Row("median |difference| (mm)", md);
      Row("90th percentile |difference| (mm)", pd);
    } else {
      std::printf("  (one engine: no pairs to compare)\n");
    }
  }

  if (!a.out.empty()) {
    std::string csv = "genome";
    for (const std::string& n : names) csv += "," + n + "_distance_m";
    const size_t genes = r.genomes.empty() ? 0 : r.genomes.front().size();
    for (size_t g = 0; g < genes; ++g) csv += ",gene" + std::to_string(g);
    csv += "\n";
    for (int g = 0; g < n_random; ++g) {
      csv += std::to_string(g);
      for (int e = 0; e < ne; ++e) {
        const double x = r.random_distance_m[e][g];
        csv += "," + (std::isfinite(x) ? Num(x, "%.9g") : std::string());  // empty: unhealthy
      }
      for (double x : r.genomes[g]) csv += "," + Num(x, "%.17g");
      csv += "\n";
    }
    WriteOut(a.out, "engines.csv", csv);

    for (size_t p = 0; p < r.pairs.size(); ++p) {
      const auto [i, k] = r.pairs[p];
      io::Plot plot;
      plot.title = "Random genomes' distance, " + names[k] + " against " + names[i] +
                   " (Spearman " + Num(r.random_pairs[p].spearman, "%.3f") + ")";
      plot.x_label = names[i] + " distance (m)";
      plot.y_label = names[k] + " distance (m)";
      plot.equal_axes = true;
      io::PlotSeries pts{
          "genomes healthy in both (" + std::to_string(r.random_pairs[p].healthy_both) + ")",
          {},
          {},
          "",
          true};
      double top = 0;
      for (int g = 0; g < n_random; ++g) {
        const double x = r.random_distance_m[i][g], y = r.random_distance_m[k][g];
        if (!std::isfinite(x) || !std::isfinite(y)) continue;
        pts.x.push_back(x);
        pts.y.push_back(y);
        top = std::max({top, x, y});
      }
      plot.series.push_back(pts);
      if (top <= 0) top = 1;
      plot.series.push_back({"y = x", {0.0, top}, {0.0, top}, "#7f7f7f"});
      WriteOut(a.out, "distance_" + names[k] + "_vs_" + names[i] + ".svg", io::ToSvg(plot));
    }

    io::Plot bars;
    std::string legend;
    for (size_t c = 0; c < r.controllers.size(); ++c) {
      legend += (c ? ", " : "") + std::to_string(c + 1) + " " + r.controllers[c].label;
    }
    bars.title = "Controllers' distance in " + Num(r.duration_s, "%g") + " s per engine";
    bars.x_label = "controller (" + legend + ")";
    bars.y_label = "distance (m)";
    for (int e = 0; e < ne; ++e) {
      io::PlotSeries s{names[e], {}, {}, "", true};
      for (size_t c = 0; c < r.controllers.size(); ++c) {
        const analysis::EngineGait& g = r.controllers[c].gaits[e];
        if (!g.healthy) continue;
        s.x.push_back(static_cast<double>(c + 1));
        s.y.push_back(g.distance_m);
      }
      bars.series.push_back(s);
    }
    WriteOut(a.out, "controllers.svg", io::ToSvg(bars));
  }
  return r.controllers_healthy ? kExitOk : kExitUnhealthy;
}

}  // namespace

void AddAnalyzeEngines(CLI::App* analyze, Action& action) {
  auto pa = std::make_shared<EnginesArgs>();
  EnginesArgs& a = *pa;
  CLI::App* sub = analyze->add_subcommand(
      "engines",
      "the physics engines side by side: sag, vibration, controllers and random genomes");
  sub->add_option("--robot", a.robot, "robot spec file or built-in name")->capture_default_str();
  sub->add_option("--engines", a.engines,
                  "engines to compare, comma-separated (default: every built one: " +
                      sim::kEngineNames.List() + ")")
      ->delimiter(',');
  sub->add_option("--controllers", a.controllers,
                  "controller JSON files or built-in names, comma-separated (demo always first)")
      ->delimiter(',');
  sub->add_option("--random", a.random,
                  "random genomes within the paper's gene bounds, [0, " +
                      std::to_string(analysis::kMaxEnginesRandom) + "]")
      ->capture_default_str();
  sub->add_option("--seed", a.seed, "seed of the random genomes")->capture_default_str();
  sub->add_option("--sines", a.sines, "sines per motor of the random genomes")
      ->capture_default_str();
  sub->add_option("--threads", a.threads,
                  "worker threads (0: one per core); results do not "
                  "depend on it")
      ->capture_default_str();
  sub->add_option("--duration", a.duration, "s of each gait episode, (0, 600]")
      ->capture_default_str();
  sub->add_flag("--json", a.json, "print the result as JSON");
  sub->add_option("--out", a.out, "write engines.csv and the figures (SVG) into this directory");
  sub->callback([pa, &action] { action = [pa] { return Engines(*pa); }; });
}

}  // namespace tetrabot::cli
