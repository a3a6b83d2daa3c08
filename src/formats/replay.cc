#include "tetrabot/formats/replay.h"

#include <charconv>
#include <cmath>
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

  std::string Text(const nlohmann::json& obj, const char* key, const std::string& path) const {
    const nlohmann::json& v = At(obj, key, path);
    if (!v.is_string()) Fail(path, "must be a string");
    return v.get<std::string>();
  }

  Vec3 Vector(const nlohmann::json& v, const std::string& path) const {
    if (!v.is_array() || v.size() != 3) Fail(path, "must be an array of 3 numbers");
    Vec3 out;
    for (int k = 0; k < 3; ++k) {
      if (!v[k].is_number()) Fail(path, "must be an array of 3 numbers");
      out[k] = v[k].get<double>();
    }
    return out;
  }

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
      if (!x.is_number_integer()) Fail(path, "must be an array of integers");
      out.push_back(x.get<long long>());
    }
    return out;
  }

 private:
  std::string source_;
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
  const Reader rd(source);
  nlohmann::json j;
  try {
    j = io::ParseJson(text, source);
  } catch (const nlohmann::json::parse_error&) {
    throw io::InputError(source + ": not a tetrabot replay (not JSON)");
  }
  if (!j.is_object() || !j.contains("format") || j["format"] != kReplayFormat) {
    throw io::InputError(source + ": not a tetrabot replay (format must be \"" +
                         std::string(kReplayFormat) + "\")");
  }
  const nlohmann::json& v = rd.At(j, "version", "version");
  if (!v.is_array() || v.size() != 2 || !v[0].is_number_integer() || !v[1].is_number_integer()) {
    rd.Fail("version", "must be [major, minor]");
  }
  Replay r;
  r.version = {v[0].get<int>(), v[1].get<int>()};
  if (r.version[0] != kReplayMajor) {
    rd.Fail("version",
            "replay version " + std::to_string(r.version[0]) + "." + std::to_string(r.version[1]) +
                " is not supported, this tetrabot reads " + std::to_string(kReplayMajor) + ".x");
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
  r.fps = rd.Positive(j, "fps", "fps");
  r.dt_s = rd.Positive(j, "dt", "dt");
  r.duration_s = rd.Number(j, "duration", "duration");
  r.status = rd.Text(j, "status", "status");
  if (!sim::kStatusNames.Parse(r.status)) {
    rd.Fail("status", "'" + r.status + "' is not a status, allowed " + sim::kStatusNames.List());
  }
  r.reason = rd.Text(j, "reason", "reason");
  const nlohmann::json& sum = rd.Object(j, "summary", "summary");
  r.distance_m = rd.Number(sum, "distance", "summary.distance");
  r.speed_m_per_min = rd.Number(sum, "speed", "summary.speed");
  r.heading_deg = rd.Number(sum, "heading", "summary.heading");
  r.yaw_deg = rd.Number(sum, "yaw", "summary.yaw");
  r.max_hop_m = rd.Number(sum, "max_hop", "summary.max_hop");
  r.frame_contact_fraction =
      rd.Number(sum, "frame_contact_fraction", "summary.frame_contact_fraction");
  r.airborne_fraction = rd.Number(sum, "airborne_fraction", "summary.airborne_fraction");

  // ---- geometry
  const nlohmann::json& geo = rd.Object(j, "geometry", "geometry");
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
  }
  g.vertex_radius = rd.Positive(geo, "vertex_radius", "geometry.vertex_radius");
  g.tube_radius = rd.Positive(geo, "tube_radius", "geometry.tube_radius");
  g.sphere_radius = rd.Positive(geo, "sphere_radius", "geometry.sphere_radius");
  g.spring_rest_length = rd.Positive(geo, "spring_rest_length", "geometry.spring_rest_length");
  g.spring_stiffness = rd.Positive(geo, "spring_stiffness", "geometry.spring_stiffness");
  const nlohmann::json& mounts = rd.At(geo, "mounts", "geometry.mounts");
  if (!mounts.is_array() || mounts.size() != model::kMotors) {
    rd.Fail("geometry.mounts", "must be 4 mounts");
  }
  for (int i = 0; i < model::kMotors; ++i) {
    const std::string path = "geometry.mounts[" + std::to_string(i) + "]";
    if (!mounts[i].is_object()) rd.Fail(path, "must be an object");
    g.mounts[i].centre = rd.Vector(rd.At(mounts[i], "centre", path + ".centre"), path + ".centre");
    g.mounts[i].u = rd.Vector(rd.At(mounts[i], "u", path + ".u"), path + ".u");
    g.mounts[i].w = rd.Vector(rd.At(mounts[i], "w", path + ".w"), path + ".w");
    g.mounts[i].radius = rd.Positive(mounts[i], "radius", path + ".radius");
  }

  // ---- scale and frames
  const nlohmann::json& sc = rd.Object(j, "scale", "scale");
  ReplayScale& s = r.scale;
  s.time = rd.Positive(sc, "time", "scale.time");
  s.position = rd.Positive(sc, "position", "scale.position");
  s.orientation = rd.Positive(sc, "orientation", "scale.orientation");
  s.angle = rd.Positive(sc, "angle", "scale.angle");
  s.force = rd.Positive(sc, "force", "scale.force");
  const nlohmann::json& fr = rd.Object(j, "frames", "frames");
  const nlohmann::json& count = rd.At(fr, "count", "frames.count");
  if (!count.is_number_integer() || count.get<long long>() < 1) {
    rd.Fail("frames.count", "must be an integer >= 1");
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
  r.frames.resize(n);
  for (size_t k = 0; k < n; ++k) {
    ReplayFrame& f = r.frames[k];
    f.t = t[k] * s.time;
    if (k > 0 && !(f.t > r.frames[k - 1].t)) rd.Fail("frames.t", "must increase");
    for (int c = 0; c < 3; ++c) {
      f.frame_position[c] = fp[3 * k + c] * s.position;
      f.sphere_position[c] = sp[3 * k + c] * s.position;
    }
    const auto quat = [&](const std::vector<long long>& q, const char* field) {
      Eigen::Quaterniond out(q[4 * k] * s.orientation, q[4 * k + 1] * s.orientation,
                             q[4 * k + 2] * s.orientation, q[4 * k + 3] * s.orientation);
      if (!(out.norm() > 0.5)) rd.Fail(std::string("frames.") + field, "not a unit quaternion");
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
    f.frame_contacts = static_cast<int>(fc[k]);
    f.sphere_contacts = static_cast<int>(spc[k]);
    f.vertex_contacts = static_cast<int>(vc[k]);
  }
  return r;
}

}  // namespace tetrabot::formats
