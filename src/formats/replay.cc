#include "tetrabot/formats/replay.h"

#include <charconv>
#include <cmath>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "tetrabot/io/error.h"
#include "tetrabot/io/json.h"
#include "tetrabot/io/number.h"

namespace tetrabot::formats {
namespace {

using model::Mat3;

// a vertex sphere "reaches the ground" when its lowest point is this close to z = 0 (m)
constexpr double kVertexContactGap = 0.5e-3;

bool Finite(const Sample& s) {
  double sum = s.frame.position.sum() + s.frame.orientation.coeffs().sum() +
               s.sphere.position.sum() + s.sphere.orientation.coeffs().sum();
  for (int i = 0; i < model::kMotors; ++i) {
    sum += s.motor_angle[i] + s.motor_setpoint[i] + s.spring_force[i];
  }
  return std::isfinite(sum);
}

ReplayFrame FrameOf(const model::Model& m, const Sample& s) {
  ReplayFrame f;
  f.t = s.t;
  f.frame_position = s.frame.position;
  f.frame_orientation = s.frame.orientation.normalized();
  f.sphere_position = s.sphere.position;
  f.sphere_orientation = s.sphere.orientation.normalized();
  const Mat3 rf = f.frame_orientation.toRotationMatrix();
  const Mat3 rs = f.sphere_orientation.toRotationMatrix();
  for (int i = 0; i < model::kMotors; ++i) {
    const model::SpringEnds e =
        model::SpringEndsAt(m, i, f.frame_position, rf, f.sphere_position, rs, s.motor_angle[i]);
    f.spring_vertex[i] = e.vertex;
    f.spring_mount[i] = e.mount;
    f.spring_force[i] = s.spring_force[i];
    f.motor_angle[i] = s.motor_angle[i];
    f.motor_setpoint[i] = s.motor_setpoint[i];
    if (e.vertex.z() - m.spec.frame.vertex_radius < kVertexContactGap) f.vertex_contacts |= 1 << i;
  }
  f.frame_contacts = s.frame_contacts;
  f.sphere_contacts = s.sphere_contacts;
  return f;
}

// ---- writing: compact JSON built by hand (a replay is mostly integers)

void AppendInt(std::string& out, long long q) {
  char buf[24];
  const auto res = std::to_chars(buf, buf + sizeof buf, q);
  out.append(buf, res.ptr);
}

void AppendQuantised(std::string& out, double x, double quantum) {
  AppendInt(out, std::llround(x / quantum));
}

void AppendVec(std::string& out, const Vec3& v) {
  out += '[';
  for (int k = 0; k < 3; ++k) {
    if (k > 0) out += ',';
    io::AppendShortest(out, v[k]);
  }
  out += ']';
}

void AppendString(std::string& out, const std::string& s) { out += nlohmann::json(s).dump(); }

void AppendKey(std::string& out, const char* key) {
  out += '"';
  out += key;
  out += "\":";
}

void AppendNumberField(std::string& out, const char* key, double x) {
  AppendKey(out, key);
  io::AppendShortest(out, x);
  out += ',';
}

// one column of `frames`: `per` numbers per frame taken by `get(frame, j)`
template <class Get>
void AppendColumn(std::string& out, const char* key, const std::vector<ReplayFrame>& frames,
                  int per, double quantum, Get get) {
  AppendKey(out, key);
  out += '[';
  bool first = true;
  for (const ReplayFrame& f : frames) {
    for (int j = 0; j < per; ++j) {
      if (!first) out += ',';
      first = false;
      if (quantum > 0) {
        AppendQuantised(out, get(f, j), quantum);
      } else {
        AppendInt(out, static_cast<long long>(get(f, j)));
      }
    }
  }
  out += "],";
}

double QuatAt(const Eigen::Quaterniond& q, int j) {
  return j == 0 ? q.w() : j == 1 ? q.x() : j == 2 ? q.y() : q.z();
}

// ---- reading: every field checked, the message names it

class Reader {
 public:
  explicit Reader(const std::string& source) : source_(source) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    throw io::InputError(source_ + ": " + field + ": " + what);
  }

  const nlohmann::json& At(const nlohmann::json& obj, const char* key,
                           const std::string& path) const {
    const auto it = obj.find(key);
    if (it == obj.end()) Fail(path, "missing");
    return *it;
  }

  const nlohmann::json& Object(const nlohmann::json& obj, const char* key,
                               const std::string& path) const {
    const nlohmann::json& v = At(obj, key, path);
    if (!v.is_object()) Fail(path, "must be an object");
    return v;
  }

  double Number(const nlohmann::json& obj, const char* key, const std::string& path) const {
    const nlohmann::json& v = At(obj, key, path);
    if (!v.is_number()) Fail(path, "must be a number");
    return v.get<double>();
  }

  double Positive(const nlohmann::json& obj, const char* key, const std::string& path) const {
    const double x = Number(obj, key, path);
    if (!(x > 0.0)) Fail(path, "must be > 0, is " + io::Shortest(x));
    return x;
  }

  // a number in [lo, hi], or (lo, hi] when `open_below`
  double InRange(const nlohmann::json& obj, const char* key, const std::string& path, double lo,
                 double hi, bool open_below = false) const {
    const double x = Number(obj, key, path);
    if (open_below ? !(x > lo && x <= hi) : !(x >= lo && x <= hi)) {
      Fail(path, "must be in " + std::string(open_below ? "(" : "[") + io::Shortest(lo) + ", " +
                     io::Shortest(hi) + "], is " + io::Shortest(x));
    }
    return x;
  }

  // the keys of a version this reader knows are all known: an unknown one is
  // a mistake (a later minor version may add fields, and is not checked)
  void Keys(const nlohmann::json& obj, std::initializer_list<const char*> allowed,
            const std::string& path) const {
    if (!check_keys_) return;
    for (const auto& [key, value] : obj.items()) {
      bool known = false;
      for (const char* a : allowed) known = known || key == a;
      if (!known) {
        std::string list;
        for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
        Fail(path.empty() ? key : path + "." + key, "unknown field, allowed " + list);
      }
    }
  }
  void CheckKeys(bool on) { check_keys_ = on; }

  std::string Text(const nlohmann::json& obj, const char* key, const std::string& path) const {
    const nlohmann::json& v = At(obj, key, path);
    if (!v.is_string()) Fail(path, "must be a string");
    return v.get<std::string>();
  }

  // a point or direction of the robot's geometry, in m (or 1): within 100
  Vec3 Vector(const nlohmann::json& v, const std::string& path) const {
    if (!v.is_array() || v.size() != 3) Fail(path, "must be an array of 3 numbers");
    Vec3 out;
    for (int k = 0; k < 3; ++k) {
      if (!v[k].is_number()) Fail(path, "must be an array of 3 numbers");
      out[k] = v[k].get<double>();
      if (!(std::fabs(out[k]) <= kLargestSize)) {
        Fail(path, "must be within ±" + io::Shortest(kLargestSize) + ", is " + v[k].dump());
      }
    }
    return out;
  }

  static constexpr double kLargestSize = 100.0;  // m: no part of the robot is larger

  // column `key` of `frames`: exactly per * count integers
  std::vector<long long> Column(const nlohmann::json& frames, const char* key, int per,
                                size_t count) const {
    const std::string path = std::string("frames.") + key;
    const nlohmann::json& v = At(frames, key, path);
    if (!v.is_array()) Fail(path, "must be an array of integers");
    if (v.size() != per * count) {
      Fail(path, "has " + std::to_string(v.size()) + " numbers, expected " +
                     std::to_string(per * count) + " (" + std::to_string(per) + " per frame, " +
                     std::to_string(count) + " frames)");
    }
    std::vector<long long> out;
    out.reserve(v.size());
    for (const nlohmann::json& x : v) {
      if (!x.is_number_integer() ||
          (x.is_number_unsigned() && x.get<unsigned long long>() > kLargestStored)) {
        Fail(path, "must be an array of integers of at most " + std::to_string(kLargestStored) +
                       " in magnitude");
      }
      out.push_back(x.get<long long>());
    }
    return out;
  }

  // a stored integer times its scale stays finite and exact enough: 2^53
  static constexpr unsigned long long kLargestStored = 1ULL << 53;

 private:
  std::string source_;
  bool check_keys_ = true;
};

}  // namespace

Replay MakeReplay(const model::Model& model, const std::vector<Sample>& samples,
                  const EpisodeResult& result, const ReplayOptions& options) {
  if (samples.empty()) throw std::invalid_argument("MakeReplay: no samples");
  if (!(options.fps > 0.0 && options.fps <= 1000.0)) {
    throw std::invalid_argument("MakeReplay: fps must be in (0, 1000]");
  }
  Replay r;
  r.title = options.title;
  r.robot = options.robot;
  r.controller = options.controller;
  r.engine = options.engine;
  r.fps = options.fps;
  r.dt_s = result.dt_s;
  r.duration_s = result.duration_s;
  r.status = sim::ToString(result.status);
  r.reason = result.reason;
  r.distance_m = result.distance_m;
  r.speed_m_per_min = result.speed_m_per_min;
  r.heading_deg = result.heading_deg;
  r.yaw_deg = result.yaw_deg;
  r.max_hop_m = result.max_hop_m;
  r.frame_contact_fraction = result.frame_contact_fraction;
  r.airborne_fraction = result.airborne_fraction;

  ReplayGeometry& g = r.geometry;
  g.vertices = model.vertices;
  g.edges = model.edges;
  g.vertex_radius = model.spec.frame.vertex_radius;
  g.tube_radius = model.spec.frame.tube_radius;
  g.sphere_radius = model.spec.sphere.radius;
  g.mounts = model.mounts;
  g.spring_rest_length = model.spring_rest_length;
  g.spring_stiffness = model.spring_stiffness;

  // the finite samples (a run that blew up may end in a bad state)
  size_t n = 0;
  while (n < samples.size() && Finite(samples[n])) ++n;
  if (n == 0) throw std::invalid_argument("MakeReplay: the first sample is not finite");

  // frame k: the sample nearest to k / fps (samples are in time order)
  const double t0 = samples[0].t;
  size_t j = 0;
  long last = -1;
  for (long k = 0;; ++k) {
    const double t = t0 + k / options.fps;
    if (t > samples[n - 1].t) break;
    while (j + 1 < n && std::fabs(samples[j + 1].t - t) <= std::fabs(samples[j].t - t)) ++j;
    if (static_cast<long>(j) == last) continue;  // a sample is shown once
    r.frames.push_back(FrameOf(model, samples[j]));
    last = static_cast<long>(j);
  }
  if (last != static_cast<long>(n - 1)) r.frames.push_back(FrameOf(model, samples[n - 1]));
  return r;
}

std::string ToJson(const Replay& r) {
  std::string out;
  out.reserve(160 * r.frames.size() + 4096);
  out += "{\"format\":\"";
  out += kReplayFormat;
  out += "\",\"version\":[";
  AppendInt(out, r.version[0]);
  out += ',';
  AppendInt(out, r.version[1]);
  out += "],";
  AppendKey(out, "title");
  AppendString(out, r.title);
  out += ',';
  AppendKey(out, "robot");
  AppendString(out, r.robot);
  out += ',';
  AppendKey(out, "controller");
  AppendString(out, r.controller);
  out += ',';
  AppendKey(out, "engine");
  AppendString(out, sim::ToString(r.engine));
  out += ',';
  AppendNumberField(out, "fps", r.fps);
  AppendNumberField(out, "dt", r.dt_s);
  AppendNumberField(out, "duration", r.duration_s);
  AppendKey(out, "status");
  AppendString(out, r.status);
  out += ',';
  AppendKey(out, "reason");
  AppendString(out, r.reason);
  out += ",\"summary\":{";
  AppendNumberField(out, "distance", r.distance_m);
  AppendNumberField(out, "speed", r.speed_m_per_min);
  AppendNumberField(out, "heading", r.heading_deg);
  AppendNumberField(out, "yaw", r.yaw_deg);
  AppendNumberField(out, "max_hop", r.max_hop_m);
  AppendNumberField(out, "frame_contact_fraction", r.frame_contact_fraction);
  AppendNumberField(out, "airborne_fraction", r.airborne_fraction);
  out.back() = '}';

  // ---- geometry, once
  const ReplayGeometry& g = r.geometry;
  out += ",\"geometry\":{\"vertices\":[";
  for (int i = 0; i < model::kMotors; ++i) {
    if (i > 0) out += ',';
    AppendVec(out, g.vertices[i]);
  }
  out += "],\"edges\":[";
  for (int e = 0; e < model::kEdges; ++e) {
    if (e > 0) out += ',';
    out += '[';
    AppendInt(out, g.edges[e][0]);
    out += ',';
    AppendInt(out, g.edges[e][1]);
    out += ']';
  }
  out += "],";
  AppendNumberField(out, "vertex_radius", g.vertex_radius);
  AppendNumberField(out, "tube_radius", g.tube_radius);
  AppendNumberField(out, "sphere_radius", g.sphere_radius);
  AppendNumberField(out, "spring_rest_length", g.spring_rest_length);
  AppendNumberField(out, "spring_stiffness", g.spring_stiffness);
  out += "\"mounts\":[";
  for (int i = 0; i < model::kMotors; ++i) {
    if (i > 0) out += ',';
    out += "{\"centre\":";
    AppendVec(out, g.mounts[i].centre);
    out += ",\"u\":";
    AppendVec(out, g.mounts[i].u);
    out += ",\"w\":";
    AppendVec(out, g.mounts[i].w);
    out += ",\"radius\":";
    io::AppendShortest(out, g.mounts[i].radius);
    out += '}';
  }
  out += "]},\"scale\":{";
  const ReplayScale& s = r.scale;
  AppendNumberField(out, "time", s.time);
  AppendNumberField(out, "position", s.position);
  AppendNumberField(out, "orientation", s.orientation);
  AppendNumberField(out, "angle", s.angle);
  AppendNumberField(out, "force", s.force);
  out.back() = '}';

  // ---- frames, column by column
  const auto& f = r.frames;
  out += ",\"frames\":{\"count\":";
  AppendInt(out, static_cast<long long>(f.size()));
  out += ',';
  using F = const ReplayFrame&;
  AppendColumn(out, "t", f, 1, s.time, [](F x, int) { return x.t; });
  AppendColumn(out, "frame_position", f, 3, s.position,
               [](F x, int j) { return x.frame_position[j]; });
  AppendColumn(out, "frame_orientation", f, 4, s.orientation,
               [](F x, int j) { return QuatAt(x.frame_orientation, j); });
  AppendColumn(out, "sphere_position", f, 3, s.position,
               [](F x, int j) { return x.sphere_position[j]; });
  AppendColumn(out, "sphere_orientation", f, 4, s.orientation,
               [](F x, int j) { return QuatAt(x.sphere_orientation, j); });
  AppendColumn(out, "spring_vertex", f, 12, s.position,
               [](F x, int j) { return x.spring_vertex[j / 3][j % 3]; });
  AppendColumn(out, "spring_mount", f, 12, s.position,
               [](F x, int j) { return x.spring_mount[j / 3][j % 3]; });
  AppendColumn(out, "spring_force", f, 4, s.force, [](F x, int j) { return x.spring_force[j]; });
  AppendColumn(out, "motor_angle", f, 4, s.angle, [](F x, int j) { return x.motor_angle[j]; });
  AppendColumn(out, "motor_setpoint", f, 4, s.angle,
               [](F x, int j) { return x.motor_setpoint[j]; });
  AppendColumn(out, "frame_contacts", f, 1, 0, [](F x, int) { return x.frame_contacts; });
  AppendColumn(out, "sphere_contacts", f, 1, 0, [](F x, int) { return x.sphere_contacts; });
  AppendColumn(out, "vertex_contacts", f, 1, 0, [](F x, int) { return x.vertex_contacts; });
  out.back() = '}';
  out += "}\n";
  return out;
}

std::string ReplayJson(const model::Model& model, const std::vector<Sample>& samples,
                       const EpisodeResult& result, const ReplayOptions& options) {
  return ToJson(MakeReplay(model, samples, result, options));
}

Replay ParseReplay(const std::string& text, const std::string& source) {
  Reader rd(source);
  nlohmann::json j;
  try {
    j = io::ParseJson(text, source);
  } catch (const nlohmann::json::parse_error&) {
    throw io::InputError(source + ": not a tetrabot replay (not JSON)");
  } catch (const nlohmann::json::exception& e) {
    // a number beyond a double's range (1e400): out_of_range
    const std::string what = e.what();
    const auto at = what.find(']');
    throw io::InputError(source + ": malformed JSON: " +
                         (at == std::string::npos ? what : what.substr(at + 2)));
  }
  if (!j.is_object() || !j.contains("format") || j["format"] != kReplayFormat) {
    throw io::InputError(source + ": not a tetrabot replay (format must be \"" +
                         std::string(kReplayFormat) + "\")");
  }
  const nlohmann::json& v = rd.At(j, "version", "version");
  if (!v.is_array() || v.size() != 2 || !v[0].is_number_integer() || !v[1].is_number_integer()) {
    rd.Fail("version", "must be [major, minor]");
  }
  if (v[0].get<long long>() != kReplayMajor) {
    rd.Fail("version", "replay version " + v[0].dump() + "." + v[1].dump() +
                           " is not supported, this tetrabot reads " +
                           std::to_string(kReplayMajor) + ".x");
  }
  if (v[1].get<long long>() < 0 || v[1].get<long long>() > 1000000) {
    rd.Fail("version", "the minor version must be in [0, 1000000], is " + v[1].dump());
  }
  Replay r;
  r.version = {v[0].get<int>(), v[1].get<int>()};
  rd.CheckKeys(r.version[1] <= kReplayMinor);
  if (r.version[1] >= 1) {
    rd.Keys(j, {"format", "version", "title", "robot", "controller", "engine", "fps", "dt",
                "duration", "status", "reason", "summary", "geometry", "scale", "frames"}, "");
  } else {
    rd.Keys(j, {"format", "version", "title", "robot", "controller", "fps", "dt", "duration",
                "status", "reason", "summary", "geometry", "scale", "frames"}, "");
  }
  r.title = rd.Text(j, "title", "title");
  r.robot = rd.Text(j, "robot", "robot");
  r.controller = rd.Text(j, "controller", "controller");
  if (r.version[1] >= 1) {
    const std::string engine = rd.Text(j, "engine", "engine");
    const auto e = sim::kEngineNames.Parse(engine);
    if (!e) rd.Fail("engine", "'" + engine + "' is not an engine, allowed " + sim::kEngineNames.List());
    r.engine = *e;
  }
  r.fps = rd.InRange(j, "fps", "fps", 0.0, 1000.0, true);  // as MakeReplay allows
  r.dt_s = rd.InRange(j, "dt", "dt", 0.0, 1.0, true);
  r.duration_s = rd.InRange(j, "duration", "duration", 0.0, 1e6);
  r.status = rd.Text(j, "status", "status");
  if (!sim::kStatusNames.Parse(r.status)) {
    rd.Fail("status", "'" + r.status + "' is not a status, allowed " + sim::kStatusNames.List());
  }
  r.reason = rd.Text(j, "reason", "reason");
  const nlohmann::json& sum = rd.Object(j, "summary", "summary");
  rd.Keys(sum, {"distance", "speed", "heading", "yaw", "max_hop", "frame_contact_fraction",
                "airborne_fraction"}, "summary");
  constexpr double kHuge = 1e9;  // no episode goes 10^9 m or turns 10^9 degrees
  r.distance_m = rd.InRange(sum, "distance", "summary.distance", 0.0, kHuge);
  r.speed_m_per_min = rd.InRange(sum, "speed", "summary.speed", 0.0, kHuge);
  r.heading_deg = rd.InRange(sum, "heading", "summary.heading", -360.0, 360.0);
  r.yaw_deg = rd.InRange(sum, "yaw", "summary.yaw", -kHuge, kHuge);
  r.max_hop_m = rd.InRange(sum, "max_hop", "summary.max_hop", 0.0, kHuge);
  r.frame_contact_fraction =
      rd.InRange(sum, "frame_contact_fraction", "summary.frame_contact_fraction", 0.0, 1.0);
  r.airborne_fraction = rd.InRange(sum, "airborne_fraction", "summary.airborne_fraction", 0.0, 1.0);

  // ---- geometry
  const nlohmann::json& geo = rd.Object(j, "geometry", "geometry");
  rd.Keys(geo, {"vertices", "edges", "vertex_radius", "tube_radius", "sphere_radius",
                "spring_rest_length", "spring_stiffness", "mounts"}, "geometry");
  ReplayGeometry& g = r.geometry;
  const nlohmann::json& verts = rd.At(geo, "vertices", "geometry.vertices");
  if (!verts.is_array() || verts.size() != model::kMotors) {
    rd.Fail("geometry.vertices", "must be 4 points");
  }
  for (int i = 0; i < model::kMotors; ++i) g.vertices[i] = rd.Vector(verts[i], "geometry.vertices");
  const nlohmann::json& edges = rd.At(geo, "edges", "geometry.edges");
  if (!edges.is_array() || edges.size() != model::kEdges)
    rd.Fail("geometry.edges", "must be 6 pairs");
  for (int e = 0; e < model::kEdges; ++e) {
    const nlohmann::json& p = edges[e];
    for (int k = 0; k < 2; ++k) {
      if (!p.is_array() || p.size() != 2 || !p[k].is_number_integer() || p[k].get<int>() < 0 ||
          p[k].get<int>() >= model::kMotors) {
        rd.Fail("geometry.edges", "must be 6 pairs of vertex indices 0..3");
      }
      g.edges[e][k] = p[k].get<int>();
    }
    if (g.edges[e][0] == g.edges[e][1]) {
      rd.Fail("geometry.edges", "edge " + std::to_string(e) + " joins vertex " +
                                    std::to_string(g.edges[e][0]) + " to itself");
    }
  }
  const double size = Reader::kLargestSize;
  g.vertex_radius = rd.InRange(geo, "vertex_radius", "geometry.vertex_radius", 0, size, true);
  g.tube_radius = rd.InRange(geo, "tube_radius", "geometry.tube_radius", 0, size, true);
  g.sphere_radius = rd.InRange(geo, "sphere_radius", "geometry.sphere_radius", 0, size, true);
  g.spring_rest_length =
      rd.InRange(geo, "spring_rest_length", "geometry.spring_rest_length", 0, size, true);
  g.spring_stiffness =
      rd.InRange(geo, "spring_stiffness", "geometry.spring_stiffness", 0, 1e9, true);  // N/m
  const nlohmann::json& mounts = rd.At(geo, "mounts", "geometry.mounts");
  if (!mounts.is_array() || mounts.size() != model::kMotors) {
    rd.Fail("geometry.mounts", "must be 4 mounts");
  }
  for (int i = 0; i < model::kMotors; ++i) {
    const std::string path = "geometry.mounts[" + std::to_string(i) + "]";
    if (!mounts[i].is_object()) rd.Fail(path, "must be an object");
    rd.Keys(mounts[i], {"centre", "u", "w", "radius"}, path);
    g.mounts[i].centre = rd.Vector(rd.At(mounts[i], "centre", path + ".centre"), path + ".centre");
    g.mounts[i].u = rd.Vector(rd.At(mounts[i], "u", path + ".u"), path + ".u");
    g.mounts[i].w = rd.Vector(rd.At(mounts[i], "w", path + ".w"), path + ".w");
    g.mounts[i].radius = rd.InRange(mounts[i], "radius", path + ".radius", 0, size, true);
  }

  // ---- scale and frames
  const nlohmann::json& sc = rd.Object(j, "scale", "scale");
  rd.Keys(sc, {"time", "position", "orientation", "angle", "force"}, "scale");
  ReplayScale& s = r.scale;
  // a quantum is a small step of its unit (a quaternion's above 0.01 could not be one)
  s.time = rd.InRange(sc, "time", "scale.time", 0.0, 1.0, true);
  s.position = rd.InRange(sc, "position", "scale.position", 0.0, 1.0, true);
  s.orientation = rd.InRange(sc, "orientation", "scale.orientation", 0.0, 0.01, true);
  s.angle = rd.InRange(sc, "angle", "scale.angle", 0.0, 1.0, true);
  s.force = rd.InRange(sc, "force", "scale.force", 0.0, 1.0, true);
  const nlohmann::json& fr = rd.Object(j, "frames", "frames");
  rd.Keys(fr, {"count", "t", "frame_position", "frame_orientation", "sphere_position",
               "sphere_orientation", "spring_vertex", "spring_mount", "spring_force",
               "motor_angle", "motor_setpoint", "frame_contacts", "sphere_contacts",
               "vertex_contacts"}, "frames");
  const nlohmann::json& count = rd.At(fr, "count", "frames.count");
  if (!count.is_number_integer() || count.get<long long>() < 1 ||
      count.get<long long>() > 100000000) {
    rd.Fail("frames.count", "must be an integer in [1, 100000000], is " + count.dump());
  }
  const size_t n = count.get<size_t>();
  const auto t = rd.Column(fr, "t", 1, n);
  const auto fp = rd.Column(fr, "frame_position", 3, n);
  const auto fo = rd.Column(fr, "frame_orientation", 4, n);
  const auto sp = rd.Column(fr, "sphere_position", 3, n);
  const auto so = rd.Column(fr, "sphere_orientation", 4, n);
  const auto sv = rd.Column(fr, "spring_vertex", 12, n);
  const auto sm = rd.Column(fr, "spring_mount", 12, n);
  const auto sf = rd.Column(fr, "spring_force", 4, n);
  const auto ma = rd.Column(fr, "motor_angle", 4, n);
  const auto ms = rd.Column(fr, "motor_setpoint", 4, n);
  const auto fc = rd.Column(fr, "frame_contacts", 1, n);
  const auto spc = rd.Column(fr, "sphere_contacts", 1, n);
  const auto vc = rd.Column(fr, "vertex_contacts", 1, n);
  // every decoded number within what an episode can reach (a larger stored
  // integer or scale is a damaged file)
  const auto bound = [&](const std::vector<long long>& q, double scale, double limit,
                         const char* field, const char* unit) {
    for (size_t i = 0; i < q.size(); ++i) {
      if (!(std::fabs(q[i] * scale) <= limit)) {
        rd.Fail(std::string("frames.") + field,
                "value " + std::to_string(i) + " is " + io::Shortest(q[i] * scale) + " " + unit +
                    ", allowed within ±" + io::Shortest(limit));
      }
    }
  };
  constexpr double kFar = 1e6;  // m, rad, N
  bound(fp, s.position, kFar, "frame_position", "m");
  bound(sp, s.position, kFar, "sphere_position", "m");
  bound(sv, s.position, kFar, "spring_vertex", "m");
  bound(sm, s.position, kFar, "spring_mount", "m");
  bound(sf, s.force, kFar, "spring_force", "N");
  bound(ma, s.angle, kFar, "motor_angle", "rad");
  bound(ms, s.angle, kFar, "motor_setpoint", "rad");
  r.frames.resize(n);
  for (size_t k = 0; k < n; ++k) {
    ReplayFrame& f = r.frames[k];
    f.t = t[k] * s.time;
    if (k > 0 && !(f.t > r.frames[k - 1].t)) rd.Fail("frames.t", "must increase");
    // the frames lie in the episode: from t = 0 to its duration (to a step)
    if (f.t < -s.time || f.t > r.duration_s + r.dt_s + s.time) {
      rd.Fail("frames.t", "frame " + std::to_string(k) + " at " + io::Shortest(f.t) +
                              " s is outside the episode, allowed [0, duration " +
                              io::Shortest(r.duration_s) + " s]");
    }
    for (int c = 0; c < 3; ++c) {
      f.frame_position[c] = fp[3 * k + c] * s.position;
      f.sphere_position[c] = sp[3 * k + c] * s.position;
    }
    const auto quat = [&](const std::vector<long long>& q, const char* field) {
      Eigen::Quaterniond out(q[4 * k] * s.orientation, q[4 * k + 1] * s.orientation,
                             q[4 * k + 2] * s.orientation, q[4 * k + 3] * s.orientation);
      // each component is rounded to the quantum, so the norm is 1 to a few of them
      const double tolerance = 1e-3 + 4 * s.orientation;
      if (!(std::fabs(out.norm() - 1.0) <= tolerance)) {
        rd.Fail(std::string("frames.") + field,
                "frame " + std::to_string(k) + " is not a unit quaternion (norm " +
                    io::Shortest(out.norm()) + ", allowed 1 ± " + io::Shortest(tolerance) + ")");
      }
      return out.normalized();
    };
    f.frame_orientation = quat(fo, "frame_orientation");
    f.sphere_orientation = quat(so, "sphere_orientation");
    for (int i = 0; i < model::kMotors; ++i) {
      for (int c = 0; c < 3; ++c) {
        f.spring_vertex[i][c] = sv[12 * k + 3 * i + c] * s.position;
        f.spring_mount[i][c] = sm[12 * k + 3 * i + c] * s.position;
      }
      f.spring_force[i] = sf[4 * k + i] * s.force;
      f.motor_angle[i] = ma[4 * k + i] * s.angle;
      f.motor_setpoint[i] = ms[4 * k + i] * s.angle;
    }
    const auto contacts = [&](const std::vector<long long>& c, const char* field, long long hi) {
      if (c[k] < 0 || c[k] > hi) {
        rd.Fail(std::string("frames.") + field, "frame " + std::to_string(k) + ": " +
                                                    std::to_string(c[k]) + ", allowed [0, " +
                                                    std::to_string(hi) + "]");
      }
      return static_cast<int>(c[k]);
    };
    f.frame_contacts = contacts(fc, "frame_contacts", 1000);
    f.sphere_contacts = contacts(spc, "sphere_contacts", 1000);
    f.vertex_contacts = contacts(vc, "vertex_contacts", 15);  // bits 0..3
  }
  return r;
}

}  // namespace tetrabot::formats
