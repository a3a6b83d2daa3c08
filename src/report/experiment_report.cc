// The report of an experiment directory: provenance, the comparison with the
// paper, and a section per experiment with its tables and figures.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "document.h"
#include "report_parts.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
#include "tetrabot/io/svg.h"

namespace tetrabot::report {

namespace fs = std::filesystem;

std::string Fmt(double x, int decimals) {
  if (!std::isfinite(x)) return std::isnan(x) ? "n/a" : (x > 0 ? "inf" : "-inf");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  return buf;
}

std::string Signed(double x, int decimals) { return (x >= 0 ? "+" : "") + Fmt(x, decimals); }

std::string MeanSd(const Json& s, int decimals) {
  std::string out = Fmt(s.at("mean").get<double>(), decimals);
  if (s.at("n").get<int>() > 1) out += " ± " + Fmt(s.at("sd").get<double>(), decimals);
  return out;
}

std::string Range(const Json& s, int decimals) {
  return Fmt(s.at("min").get<double>(), decimals) + "–" + Fmt(s.at("max").get<double>(), decimals);
}

namespace {

const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};

// ---------------------------------------------------------------- sections

void Optimisers(Document& d, const Json& j) {
  const Json& s = j.at("settings");
  d.Paragraph("Settings: population " + std::to_string(s.at("population").get<int>()) +
              ", survivors " + std::to_string(s.at("survivors").get<int>()) + ", mutation " +
              Fmt(100 * s.at("mutation_rate").get<double>(), 0) + " % per gene, converged at " +
              Fmt(100 * s.at("convergence_share").get<double>(), 0) + " % per gene, at most " +
              std::to_string(s.at("max_generations").get<int>()) +
              " generations; hill climber patience " + std::to_string(s.at("patience").get<int>()) +
              " tries; fitness = distance in " + Fmt(s.at("duration_s").get<double>(), 1) +
              " s. Each hill climber is given the simulations of the GA run with the same seed "
              "and number of sines, and is also read at its first local maximum.");
  std::vector<std::vector<std::string>> rows;
  for (const Json& x : j.at("summary")) {
    rows.push_back({std::to_string(x.at("sines").get<int>()),
                    MeanSd(x.at("ga_best_cm"), 1) + " (" + Range(x.at("ga_best_cm"), 1) + ")",
                    MeanSd(x.at("ga_final_mean_cm"), 1), MeanSd(x.at("ga_generations"), 0),
                    MeanSd(x.at("ga_simulations"), 0),
                    MeanSd(x.at("hc_best_cm"), 1) + " (" + Range(x.at("hc_best_cm"), 1) + ")",
                    MeanSd(x.at("hc_first_local_maximum_cm"), 1),
                    MeanSd(x.at("hc_first_local_maximum_simulations"), 0),
                    Signed(x.at("gap_cm").get<double>(), 1)});
  }
  d.Table({"sines", "GA best (cm)", "GA final population mean (cm)", "GA generations",
           "GA simulations", "HC best at the same budget (cm)", "HC at first local maximum (cm)",
           "HC simulations to it", "GA − HC (cm)"},
          rows);
  d.Paragraph(
      "Mean ± sample standard deviation over the seeds (range in brackets). "
      "Simulations are episodes actually run (cache hits excluded).");
  std::vector<std::vector<std::string>> runs;
  for (const Json& r : j.at("runs")) {
    std::string local = "";
    if (r.contains("first_local_maximum")) {
      const Json& l = r.at("first_local_maximum");
      local = l.is_null() ? "none within budget"
                          : Fmt(l.at("best_cm").get<double>(), 1) + " cm at " +
                                std::to_string(l.at("simulations").get<long long>()) + " sims";
    }
    runs.push_back(
        {r.at("id").get<std::string>(), r.at("algorithm").get<std::string>(),
         std::to_string(r.at("sines").get<int>()), std::to_string(r.at("seed").get<long long>()),
         r.at("reason").get<std::string>(), std::to_string(r.at("generations").get<int>()),
         std::to_string(r.at("simulations").get<long long>()),
         Fmt(r.at("best_cm").get<double>(), 2), local});
  }
  d.Heading(3, "Every run");
  d.Table({"run", "algorithm", "sines", "seed", "stopped", "generations / steps", "simulations",
           "best (cm)", "first local maximum"},
          runs);
  // best against simulations, one figure per number of sines
  for (const Json& x : j.at("summary")) {
    const int n = x.at("sines").get<int>();
    io::Plot p;
    p.title = "Best fitness against simulations, " + std::to_string(n) + " sines per motor";
    p.x_label = "simulations";
    p.y_label = "best distance in 7.5 s (cm)";
    int ga_k = 0;
    int hc_k = 0;
    for (const Json& r : j.at("runs")) {
      if (r.at("sines").get<int>() != n) continue;
      io::PlotSeries ser;
      const bool ga = r.at("algorithm") == "ga";
      ser.label = (ga ? "GA seed " : "HC seed ") + std::to_string(r.at("seed").get<long long>());
      static const char* kGa[] = {"#1f77b4", "#2ca02c", "#9467bd"};
      static const char* kHc[] = {"#d62728", "#ff7f0e", "#8c564b"};
      ser.color = ga ? kGa[ga_k++ % 3] : kHc[hc_k++ % 3];
      const Json& cx = r.at("curve").at("simulations");
      const Json& cy = r.at("curve").at("best_cm");
      // a step function: best holds until the next improvement
      for (size_t i = 0; i < cx.size(); ++i) {
        if (i > 0) {
          ser.x.push_back(cx[i].get<double>());
          ser.y.push_back(cy[i - 1].get<double>());
        }
        ser.x.push_back(cx[i].get<double>());
        ser.y.push_back(cy[i].get<double>());
      }
      p.series.push_back(ser);
    }
    d.Figure("figures/optimisers-n" + std::to_string(n) + ".svg", io::ToSvg(p),
             "Best fitness against simulations, " + std::to_string(n) +
                 " sines (GA: blue/green/purple, hill climber: red/orange/brown)");
  }
}

void PathFigure(Document& d, const std::string& file, const std::string& title,
                const std::vector<std::pair<std::string, Json>>& paths,
                const std::string& caption) {
  io::Plot p;
  p.title = title;
  p.x_label = "x (m)";
  p.y_label = "y (m)";
  p.equal_axes = true;
  int k = 0;
  for (const auto& [label, path] : paths) {
    io::PlotSeries s;
    s.label = label;
    s.color = kColors[k++ % 6];
    for (const auto& v : path.at("x_m")) s.x.push_back(v.get<double>());
    for (const auto& v : path.at("y_m")) s.y.push_back(v.get<double>());
    p.series.push_back(s);
  }
  d.Figure(file, io::ToSvg(p), caption);
}

std::string Pct(double share) { return Fmt(100 * share, 1) + " %"; }

void ControllerLine(Document& d, const Json& c) {
  d.Paragraph("Controller: " + c.at("label").get<std::string>() + " — `" +
              c.at("source").get<std::string>() + "`, " +
              std::to_string(c.at("sines_per_motor").get<int>()) + " sines per motor.");
}

void BestGait(Document& d, const Json& j) {
  ControllerLine(d, j.at("controller"));
  const Json& e = j.at("episode");
  const Json& g = j.at("gait");
  d.Table({"quantity", "value"},
          {{"healthy",
            e.at("healthy").get<bool>() ? "yes" : "no: " + e.at("reason").get<std::string>()},
           {"distance in " + Fmt(e.at("duration_s").get<double>(), 1) + " s",
            Fmt(e.at("distance_cm").get<double>(), 2) + " cm"},
           {"speed", Fmt(e.at("speed_m_per_min").get<double>(), 2) + " m/min"},
           {"heading (direction of travel)", Fmt(e.at("heading_deg").get<double>(), 1) + " deg"},
           {"highest hop (lowest vertex above the ground)",
            Fmt(e.at("max_hop_cm").get<double>(), 2) + " cm"},
           {"gait", g.at("label").get<std::string>()},
           {"time airborne (no vertex on the ground)", Pct(g.at("airborne").get<double>())},
           {"time sliding (a touching vertex moving > 1 cm/s)", Pct(g.at("sliding").get<double>())},
           {"time resting on the ground", Pct(g.at("resting").get<double>())},
           {"time rolling (tilted past 54.7 deg)", Pct(g.at("rolling").get<double>())}});
  const Json& res = j.at("resonance");
  std::vector<std::vector<std::string>> nat;
  for (const Json& n : res.at("natural")) {
    nat.push_back({n.at("label").get<std::string>(), Fmt(n.at("frequency_hz").get<double>(), 3),
                   n.at("source").get<std::string>()});
  }
  d.Heading(3, "Drive frequency against the natural frequencies");
  d.Table({"natural mode", "Hz", "from"}, nat);
  auto match = [](const Json& m) {
    std::string s = Fmt(m.at("frequency_hz").get<double>(), 3) + " Hz";
    if (!m.at("natural").is_null()) {
      const double mult = m.at("multiple").get<double>();
      s += " = " + Fmt(m.at("ratio").get<double>(), 3) + " × " +
           (mult == 1.0 ? "" : Fmt(mult, 1) + " × ") + m.at("natural").get<std::string>() + " (" +
           Fmt(m.at("natural_hz").get<double>(), 3) + " Hz)";
    }
    return s;
  };
  std::vector<std::vector<std::string>> drive;
  for (const Json& m : res.at("motors")) {
    drive.push_back({"motor " + std::to_string(m.at("motor").get<int>()), match(m.at("genes")),
                     match(m.at("angle")), match(m.at("spring_length"))});
  }
  drive.push_back({"sphere relative to the frame", "", "", match(res.at("sphere"))});
  d.Table({"signal", "genes (largest term)", "simulated motor angle", "simulated spring length"},
          drive);
  d.Paragraph(std::string("Resonance (") + res.at("rule").get<std::string>() +
              "): " + (res.at("resonant").get<bool>() ? "yes." : "no."));
  const Json& pw = j.at("power");
  d.Paragraph("Power over " + Fmt(pw.at("duration_s").get<double>(), 0) +
              " s: " + Fmt(pw.at("mean_power_w").get<double>(), 2) + " W mean (standing " +
              Fmt(pw.at("standing_power_w").get<double>(), 2) + " W), battery life " +
              Fmt(pw.at("battery_life_h").get<double>(), 1) + " h (DC motor model, see README).");
  PathFigure(d, "figures/best-gait-path.svg", "Path of the fittest gait (top view)",
             {{"frame centre", j.at("path")}},
             "Top view of the frame centre's path, from the start");
}

void PrototypeGait(Document& d, const Json& j) {
  ControllerLine(d, j.at("controller"));
  std::string freqs;
  for (const Json& motor : j.at("original_frequencies")) {
    for (const Json& t : motor)
      freqs += (freqs.empty() ? "" : ", ") + Fmt(t.at("frequency_hz").get<double>(), 3);
  }
  std::string cands;
  for (const Json& k : j.at("candidates")) {
    cands += (cands.empty() ? "" : ", ") + Fmt(k.at("frequency_hz").get<double>(), 2) +
             " Hz: " + Fmt(k.at("distance_7_5s_cm").get<double>(), 1) + " cm";
  }
  d.Paragraph("Term frequencies of the controller (Hz): " + freqs + "; amplitude-weighted mean " +
              Fmt(j.at("weighted_mean_hz").get<double>(), 3) + " Hz, spread " +
              Fmt(j.at("weighted_spread_hz").get<double>(), 3) +
              " Hz. Every term set to one of them, rounded (distance in 7.5 s): " + cands +
              ". The farthest, " + Fmt(j.at("common_frequency_hz").get<double>(), 2) +
              " Hz, is the prototype gait.");
  const Json& a = j.at("original_7_5s");
  const Json& b = j.at("rounded_7_5s");
  const Json& e = j.at("episode");
  const Json& ps = j.at("path_shape");
  d.Table({"quantity", "value"},
          {{"distance in 7.5 s, as evolved", Fmt(a.at("distance_cm").get<double>(), 2) + " cm"},
           {"distance in 7.5 s, frequencies rounded",
            Fmt(b.at("distance_cm").get<double>(), 2) + " cm"},
           {"speed over " + Fmt(e.at("duration_s").get<double>(), 0) + " s",
            Fmt(e.at("speed_m_per_min").get<double>(), 2) + " m/min"},
           {"net heading", Fmt(ps.at("net_heading_deg").get<double>(), 1) + " deg"},
           {"heading turned (first to last window)",
            Signed(ps.at("turn_deg").get<double>(), 1) + " deg"},
           {"path curvature", Signed(ps.at("curvature_per_m").get<double>(), 3) + " 1/m (" +
                                  ps.at("curves").get<std::string>() + ")"},
           {"spread of the window headings",
            Fmt(ps.at("heading_spread_deg").get<double>(), 1) + " deg"},
           {"gait", j.at("gait").at("label").get<std::string>() + " (airborne " +
                        Pct(j.at("gait").at("airborne").get<double>()) + ", sliding " +
                        Pct(j.at("gait").at("sliding").get<double>()) + ")"},
           {"highest hop", Fmt(e.at("max_hop_cm").get<double>(), 2) + " cm"},
           {"mean power", Fmt(j.at("power").at("mean_power_w").get<double>(), 2) + " W"}});
  std::vector<std::vector<std::string>> perms;
  std::vector<std::pair<std::string, Json>> paths;
  const Json& gaps = j.at("gaps_deg");
  size_t i = 0;
  for (const Json& p : j.at("permutations")) {
    std::string perm;
    for (const Json& v : p.at("permutation")) perm += std::to_string(v.get<int>());
    perms.push_back({perm, Fmt(p.at("distance_cm").get<double>(), 1),
                     Fmt(p.at("speed_m_per_min").get<double>(), 2),
                     Fmt(p.at("heading_deg").get<double>(), 1),
                     i < gaps.size() ? Signed(gaps[i].get<double>(), 1) : ""});
    paths.emplace_back("motors " + perm, p.at("path"));
    ++i;
  }
  d.Heading(3, "The three rotations of the base motors");
  d.Table(
      {"permutation", "distance (cm)", "speed (m/min)", "heading (deg)", "gap to the next (deg)"},
      perms);
  PathFigure(d, "figures/prototype-gait-paths.svg",
             "Paths of the prototype gait and its motor permutations (top view)", paths,
             "Top view of the three permutations' paths over the long run");
}

void Surfaces(Document& d, const Json& j) {
  const Json& s = j.at("settings");
  d.Paragraph("Each surface: Coulomb friction mu (both directions) and ODE's soft CFM at dt = " +
              Fmt(1e3 * s.at("dt_s").get<double>(), 1) + " ms with ERP " +
              Fmt(s.at("erp").get<double>(), 2) + " (the default ground: mu " +
              Fmt(s.at("nominal_mu").get<double>(), 1) + ", CFM " +
              Fmt(s.at("nominal_cfm").get<double>(), 3) + "); larger CFM is softer. Speed over " +
              Fmt(s.at("duration_s").get<double>(), 1) + " s, relative to the default ground.");
  for (const Json& c : j.at("controllers")) {
    d.Heading(3, c.at("controller").at("label").get<std::string>());
    ControllerLine(d, c.at("controller"));
    std::vector<double> cfms;
    for (const Json& v : s.at("cfm")) cfms.push_back(v.get<double>());
    std::vector<std::string> header{"mu \\ CFM"};
    for (double v : cfms) header.push_back(Fmt(v, 3));
    std::vector<std::vector<std::string>> rows;
    std::map<double, std::vector<std::string>> by_mu;
    for (const Json& g : c.at("grid")) {
      std::string cell = g.at("healthy").get<bool>()
                             ? Fmt(g.at("speed_m_per_min").get<double>(), 2) + " (" +
                                   Fmt(100 * g.at("relative_speed").get<double>(), 0) + " %)"
                             : "unhealthy";
      by_mu[g.at("mu").get<double>()].push_back(cell);
    }
    for (const auto& [mu, cells] : by_mu) {
      std::vector<std::string> r{Fmt(mu, 2)};
      r.insert(r.end(), cells.begin(), cells.end());
      rows.push_back(r);
    }
    d.Table(header, rows);
    d.Paragraph("Default ground: " + Fmt(c.at("nominal_speed_m_per_min").get<double>(), 2) +
                " m/min. At least half that speed on " +
                Pct(c.at("share_at_least_half_speed").get<double>()) +
                " of the surfaces; the slowest keeps " +
                Fmt(100 * c.at("worst_relative_speed").get<double>(), 0) + " %.");
  }
}

void Robot(Document& d, const Json& j) {
  std::vector<std::vector<std::string>> rows;
  rows.push_back(
      {"eq. (4) sphere / frame", Fmt(j.at("eq4").at("sphere_hz").get<double>(), 3) + " / " +
                                     Fmt(j.at("eq4").at("frame_hz").get<double>(), 3) + " Hz"});
  for (const Json& n : j.at("natural")) {
    rows.push_back({n.at("label").get<std::string>(), Fmt(n.at("frequency_hz").get<double>(), 3) +
                                                          " Hz (" +
                                                          n.at("source").get<std::string>() + ")"});
  }
  const Json& r = j.at("rolling");
  rows.push_back({"sphere speed that tips the frame over an edge",
                  Fmt(r.at("threshold_m_per_s").get<double>(), 2) + " m/s at " +
                      Fmt(r.at("direction_deg").get<double>(), 0) +
                      " deg above the outward horizontal (half step: " +
                      Fmt(r.at("threshold_half_dt_m_per_s").get<double>(), 2) + ")"});
  rows.push_back({"energy bounds (frame centroid / both bodies lifted)",
                  Fmt(r.at("energy_bound_frame_m_per_s").get<double>(), 2) + " / " +
                      Fmt(r.at("energy_bound_both_m_per_s").get<double>(), 2) + " m/s"});
  rows.push_back({"edge reaction at the threshold",
                  "least normal force " + Fmt(r.at("edge_min_normal_n").get<double>(), 1) +
                      " N, friction needed " + Fmt(r.at("edge_max_friction").get<double>(), 1)});
  rows.push_back({"power at rest", Fmt(j.at("rest").at("mean_power_w").get<double>(), 3) + " W"});
  rows.push_back({"battery energy", Fmt(j.at("battery").at("energy_wh").get<double>(), 1) + " Wh"});
  rows.push_back({"battery life at the paper's " +
                      Fmt(j.at("settings").at("paper_gait_power_w").get<double>(), 2) + " W",
                  Fmt(j.at("battery").at("life_at_paper_gait_power_h").get<double>(), 1) + " h"});
  d.Table({"quantity", "value"}, rows);
}

}  // namespace

Results LoadResults(const std::string& dir) {
  Results r;
  auto load = [&](const fs::path& p) {
    Json j;
    try {
      j = Json::parse(io::ReadTextFile(p.string()));
    } catch (const nlohmann::json::exception& e) {
      throw io::InputError(p.string() + ": malformed result: " + std::string(e.what()));
    }
    if (j.value("format", "") != "tetrabot-experiment-result") {
      throw io::InputError(p.string() + ": format: expected 'tetrabot-experiment-result'");
    }
    r[j.at("experiment").get<std::string>()] = j;
  };
  if (fs::exists(fs::path(dir) / "result.json") && fs::exists(fs::path(dir) / "experiment.yaml")) {
    load(fs::path(dir) / "result.json");
    return r;
  }
  std::vector<fs::path> subs;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_directory() && fs::exists(e.path() / "result.json")) subs.push_back(e.path());
  }
  std::sort(subs.begin(), subs.end());
  for (const auto& s : subs) load(s / "result.json");
  return r;
}

namespace {

// The wall time of timing.json: the sum over its sessions (a first run and
// each resume), a lower bound where a session was killed and its time lost.
std::string Duration(double s) {
  if (s < 60) return Fmt(s, 1) + " s";
  if (s < 3600) return Fmt(s / 60, 1) + " min";
  const int m = static_cast<int>(std::lround(s / 60));
  return std::to_string(m / 60) + " h " + std::to_string(m % 60) + " min";
}

std::string WallTime(const Json& t) {
  if (t.is_null()) return "";
  const std::string total = Duration(t.value("wall_s", 0.0));
  const Json sessions = t.value("sessions", Json::array());
  if (sessions.size() <= 1) {
    return total + " on " + std::to_string(t.value("threads", 0)) + " threads";
  }
  std::string each;
  int killed = 0;
  for (const Json& s : sessions) {
    if (!s.contains("wall_s")) {
      ++killed;
      continue;
    }
    each += (each.empty() ? "" : ", ") + Duration(s.at("wall_s").get<double>()) + " on " +
            std::to_string(s.value("threads", 0)) + " threads (" + s.value("end", "") + ")";
  }
  std::string text = (killed > 0 ? "at least " : "") + total + " in " +
                     std::to_string(sessions.size()) + " sessions: " + each;
  if (killed > 0) {
    text += "; " + std::to_string(killed) + " killed, time not known";
  }
  return text;
}

}  // namespace

Document ExperimentReport(const std::string& dir, const Results& results) {
  Document d("Tetrabot experiments: the paper's claims against this implementation");
  // provenance
  std::vector<std::vector<std::string>> prov;
  std::vector<std::string> notes;
  for (const auto& [name, j] : results) {
    fs::path base = fs::path(dir) / name;
    if (!fs::exists(base / "provenance.json")) base = fs::path(dir);
    Json p;
    Json t;
    try {
      p = Json::parse(io::ReadTextFile((base / "provenance.json").string()));
      if (fs::exists(base / "timing.json"))
        t = Json::parse(io::ReadTextFile((base / "timing.json").string()));
      // what an operator added to the record by hand (a moved directory, a
      // session reconstructed from file times), printed so no reader misses it
      for (const Json& n : p.value("notes", Json::array()))
        notes.push_back(name + ": " + n.get<std::string>());
    } catch (const nlohmann::json::exception& e) {
      throw io::InputError((base / "provenance.json").string() + ": malformed: " + e.what());
    }
    std::string commit = p.value("source_commit", "");
    if (p.contains("resumed")) {
      for (const Json& r : p.at("resumed")) {
        const std::string c = r.value("source_commit", "");
        commit += "; resumed " + r.value("utc", "") +
                  (c == p.value("source_commit", "") ? "" : " at " + c);
      }
    }
    prov.push_back({name, j.value("scale", ""), "`" + p.value("command", "") + "`", commit,
                    p.value("started_utc", ""), WallTime(t)});
  }
  d.Paragraph(
      "Made by `tetrabot report` from the result files of `tetrabot experiment`; "
      "nothing in it is edited by hand (notes added to a record are printed "
      "under the table). Every experiment reruns from its file in "
      "experiments/ with the command below, at the commit given.");
  d.Table({"experiment", "scale", "command", "source commit", "started (UTC)", "wall time"}, prov);
  for (const std::string& n : notes) d.Paragraph("Note on the record of " + n);

  d.Heading(2, "Paper versus this implementation");
  std::vector<std::vector<std::string>> rows;
  for (const Claim& c : Claims(results)) rows.push_back({c.claim, c.paper, c.ours, c.verdict});
  d.Table({"Claim (paper section)", "Paper", "Ours", "Verdict"}, rows);
  d.Paragraph(
      "Verdicts: reproduced — within the stated tolerance or the same qualitative "
      "outcome; differs — the same kind of result with another value; not reproduced — "
      "the claim does not hold here; not run — the experiment is not in this directory.");

  const std::vector<std::pair<std::string, void (*)(Document&, const Json&)>> sections{
      {"optimisers", Optimisers},
      {"best-gait", BestGait},
      {"prototype-gait", PrototypeGait},
      {"surfaces", Surfaces},
      {"robot", Robot}};
  for (const auto& [kind, section] : sections) {
    for (const auto& [name, j] : results) {
      if (j.value("kind", "") != kind) continue;
      d.Heading(2, j.value("title", name) + " — `" + name + "`");
      if (!j.value("description", "").empty()) d.Paragraph(j.value("description", ""));
      section(d, j);
    }
  }
  return d;
}

}  // namespace tetrabot::report
