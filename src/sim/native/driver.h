// The native episode loop over lanes: set points, servos, springs, a
// physics step, health and the episode's tallies, for K episodes at once
// (T a vector of K doubles) or one (T = double: the scalar path, which also
// records). Lanes never interact: a lane's numbers are, bit for bit, those
// of the same genome alone. A lane that fails its health check is stopped
// by a mask (its outcome kept, its state no longer tallied); the loop ends
// early once every lane has stopped.
//
// Included only by the native engine's sources (see lanes.h).
#pragma once

#include <algorithm>
#include <cmath>

#include "kernel.h"

namespace tetrabot::sim::native::TETRABOT_NATIVE_ISA {
namespace {


// A lane's genes, motor by motor and term by term (A, B, C, D each), for
// the sines the batch has, with each term's sine and cosine at the current
// step and its rotation per step: on the heap, sized to them (kept off the
// stack, whose first kilobytes the step's working set needs in the L1
// cache).
template <class T>
struct Genes {
  // params 0-3: A, B, C, D; 4, 5: sin and cos of C t + D at this step;
  // 6, 7: sin and cos of C dt
  static constexpr int kSlots = 8;
  explicit Genes(int sines) : n(sines), data(new T[kSlots * kVertices * sines]) {}
  ~Genes() { delete[] data; }
  Genes(const Genes&) = delete;
  Genes& operator=(const Genes&) = delete;
  T& at(int slot, int motor, int term) { return data[(slot * kVertices + motor) * n + term]; }
  T* row(int slot, int motor) { return data + (slot * kVertices + motor) * n; }
  int n;
  T* data;
};

// Steps between exact evaluations of the set points' sines: between them
// each term's sine and cosine advance by their rotation per step (angle
// addition, 6 operations instead of a sine's 40), whose rounding grows
// about 1e-16 a step: under 3e-14 rad of set point before the next exact
// one.
inline constexpr int kSineAnchorSteps = 256;

// The set point of every motor at step k (time t = k dt), equation (5),
// and the terms advanced to step k + 1.
template <class T>
inline void SetPoints(Genes<T>& g, int k, double t, double dt, T* out) {
  const T tt = Splat(t, T{});
  for (int m = 0; m < kVertices; ++m) {
    const T *a = g.row(0, m), *b = g.row(1, m), *c = g.row(2, m), *d = g.row(3, m);
    T *sn = g.row(4, m), *cs = g.row(5, m), *sd = g.row(6, m), *cd = g.row(7, m);
    if (k % kSineAnchorSteps == 0) {
      for (int j = 0; j < g.n; ++j) {
        SinCos(c[j] * tt + d[j], sn[j], cs[j]);
        SinCos(c[j] * Splat(dt, T{}), sd[j], cd[j]);
      }
    }
    T x = Splat(0.0, T{});
    for (int j = 0; j < g.n; ++j) {
      x = x + (a[j] + b[j] * sn[j]);
      const T s1 = sn[j] * cd[j] + cs[j] * sd[j];
      const T c1 = cs[j] * cd[j] - sn[j] * sd[j];
      sn[j] = s1;
      cs[j] = c1;
    }
    out[m] = x;
  }
}

// The set points through the firmware's link (control/servo_link.h, whose
// GoalIndex, GoalTime and Quantise these lines repeat: code inline in two
// instruction sets' objects must not be shared): at step time t, the goal
// sampled at the latest t_j = j / rate with t_j + latency <= t, each lane's
// set point at t_j as Controller::SetPoint computes it (std::sin, term by
// term), rounded to the goal positions; 0 before the first goal arrives.
// Recomputed only when the goal changes (`held`, the goal's index).
template <class T>
inline void LinkGoals(const DriveSpec& spec, const LaneGenome* genomes, int count, double t,
                      long& held, T* out) {
  constexpr int K = LanesOf<T>();
  const double since = t - spec.link_latency_s;
  long goal;
  double goal_t;
  if (spec.link_rate_hz > 0) {
    const double j = std::floor(since * spec.link_rate_hz + 1e-9);
    goal = j < 0.0 ? -1 : static_cast<long>(j);
    goal_t = static_cast<double>(goal) / spec.link_rate_hz;
  } else {
    goal = since < -1e-12 ? -1 : std::max(held, -1L) + 1;  // every step its own goal, from 0
    goal_t = std::fmax(0.0, since);
  }
  if (goal == held) return;
  held = goal;
  const int n = spec.sines_per_motor;
  for (int m = 0; m < kVertices; ++m) {
    T x = Splat(0.0, T{});
    for (int lane = 0; lane < K; ++lane) {
      const LaneGenome& g = genomes[lane < count ? lane : 0];
      double v = 0.0;
      if (goal >= 0) {
        const double* term = g.genes + g.permutation[m] * n * 4;
        for (int j = 0; j < n; ++j, term += 4) {
          v += term[0] + term[1] * std::sin(term[2] * goal_t + term[3]);
        }
        if (spec.link_step_rad > 0) v = std::round(v / spec.link_step_rad) * spec.link_step_rad;
      }
      Set(x, lane, v);
    }
    out[m] = x;
  }
}

template <class T>
inline void Load(Body<T>& b, const BodyArray& a) {
  b.p = {Splat(a[0], T{}), Splat(a[1], T{}), Splat(a[2], T{})};
  b.qw = Splat(a[3], T{});
  b.qx = Splat(a[4], T{});
  b.qy = Splat(a[5], T{});
  b.qz = Splat(a[6], T{});
  b.v = {Splat(a[7], T{}), Splat(a[8], T{}), Splat(a[9], T{})};
  b.w = {Splat(a[10], T{}), Splat(a[11], T{}), Splat(a[12], T{})};
}

template <class T>
inline BodyArray LaneOf(const Body<T>& b, int i) {
  return {Get(b.p.x, i),  Get(b.p.y, i),  Get(b.p.z, i),  Get(b.qw, i),  Get(b.qx, i),
          Get(b.qy, i),   Get(b.qz, i),   Get(b.v.x, i),  Get(b.v.y, i), Get(b.v.z, i),
          Get(b.w.x, i),  Get(b.w.y, i),  Get(b.w.z, i)};
}

template <class T>
inline void LoadState(State<T>& s, const StartState& a) {
  Load(s.frame, a.frame);
  Load(s.sphere, a.sphere);
  for (int i = 0; i < kVertices; ++i) {
    s.angle[i] = Splat(a.angle[i], T{});
    s.speed[i] = Splat(a.speed[i], T{});
    s.setpoint[i] = Splat(a.setpoint[i], T{});
    s.load[i] = Splat(a.load[i], T{});
    s.voltage[i] = s.current[i] = Splat(0.0, T{});
  }
  for (int c = 0; c < kCandidates; ++c) {
    for (int i = 0; i < 3; ++i) s.lambda[c][i] = Splat(a.lambda[c][i], T{});
  }
}

// height of the lowest vertex sphere above the ground (m)
template <class T>
inline T LowestClearance(const Params& P, const State<T>& s, const R3<T>& rf) {
  T lowest = s.frame.p.z + (rf.m[6] * Splat(P.vertex[0][0], T{}) +
                            rf.m[7] * Splat(P.vertex[0][1], T{}) +
                            rf.m[8] * Splat(P.vertex[0][2], T{}));
  for (int i = 1; i < kVertices; ++i) {
    const T z = s.frame.p.z + (rf.m[6] * Splat(P.vertex[i][0], T{}) +
                               rf.m[7] * Splat(P.vertex[i][1], T{}) +
                               rf.m[8] * Splat(P.vertex[i][2], T{}));
    lowest = Select(z < lowest, z, lowest);
  }
  return lowest - Splat(P.vertex_radius, T{});
}

// a cheap test that flags every unhealthy lane (and perhaps a few healthy
// ones at a limit's edge, which the episode's own check then clears)
template <class T>
inline MaskOf<T> Suspect(const Health& h, const State<T>& s, const Stats<T>& stats) {
  const Body<T>* bodies[2] = {&s.frame, &s.sphere};
  T sum = Splat(0.0, T{});
  MaskOf<T> bad = sum != sum;  // all false
  const T ms2 = Splat(h.max_speed * h.max_speed * (1 - 1e-9), T{});
  const T mw2 = Splat(h.max_angular_speed * h.max_angular_speed * (1 - 1e-9), T{});
  for (const Body<T>* b : bodies) {
    sum = sum + (b->p.x + b->p.y + b->p.z + b->qw + b->qx + b->qy + b->qz + b->v.x + b->v.y +
                 b->v.z + b->w.x + b->w.y + b->w.z);
    bad = Or(bad, Dot(b->v, b->v) > ms2);
    bad = Or(bad, Dot(b->w, b->w) > mw2);
  }
  bad = Or(bad, Not((sum - sum) == Splat(0.0, T{})));
  bad = Or(bad, stats.max_depth > Splat(h.max_penetration * (1 - 1e-9), T{}));
  return bad;
}

template <class T>
inline void Record(const State<T>& s, const SpringOut<T>& springs, const Stats<T>& last, double t,
                   Recorder recorder, void* context) {
  Snapshot snap;
  snap.t = t;
  snap.frame = LaneOf(s.frame, 0);
  snap.sphere = LaneOf(s.sphere, 0);
  for (int i = 0; i < kVertices; ++i) {
    snap.angle[i] = Get(s.angle[i], 0);
    snap.setpoint[i] = Get(s.setpoint[i], 0);
    snap.length[i] = Get(springs.length[i], 0);
    snap.tension[i] = Get(springs.tension[i], 0);
    snap.torque[i] = Get(springs.torque[i], 0);
    snap.speed[i] = Get(s.speed[i], 0);
    snap.voltage[i] = Get(s.voltage[i], 0);
    snap.current[i] = Get(s.current[i], 0);
  }
  snap.frame_contacts = static_cast<int>(Get(last.frame_ground, 0));
  snap.sphere_contacts = static_cast<int>(Get(last.sphere_ground, 0));
  recorder(context, snap);
}

// The servos stepped toward s.setpoint by the law kDc names, then the
// springs' forces into the wrenches; `out` as Springs', and for the dc servo
// the springs' torques kept in s.load for the next step (so it always needs
// `out`).
template <bool kDc, class T>
inline void ServosAndSprings(const Params& P, State<T>& s, const R3<T>& rf, const R3<T>& rs,
                             Wrench<T>& frame, Wrench<T>& sphere, SpringOut<T>* out) {
  StepServos<kDc>(P, s);
  Springs(P, s, rf, rs, frame, sphere, out);
  if constexpr (kDc) {
    for (int m = 0; m < kVertices; ++m) s.load[m] = out->torque[m];
  }
}

// Runs `count` episodes (count <= lanes of T; spare lanes repeat lane 0's
// genome and are discarded) from `start`, healthy at t = 0, for spec.steps
// steps; out[i] for genomes[i]. `recorder` (T = double only) receives
// every record_stride-th instant and the last when it falls on the stride.
// kDc: the dc servo's law (P.dc_servo), chosen once for the whole loop.
template <class T, bool kDc>
inline void DriveWith(const Params& P, const DriveSpec& spec, const StartState& start,
                      const LaneGenome* genomes, int count, LaneOutcome* out, Recorder recorder,
                      void* context) {
  constexpr int K = LanesOf<T>();
  const int n = spec.sines_per_motor;
  Genes<T> genes(n);
  for (int m = 0; m < kVertices; ++m) {
    for (int j = 0; j < n; ++j) {
      for (int lane = 0; lane < K; ++lane) {
        const LaneGenome& g = genomes[lane < count ? lane : 0];
        const double* base = g.genes + (g.permutation[m] * n + j) * 4;
        for (int param = 0; param < 4; ++param) Set(genes.at(param, m, j), lane, base[param]);
      }
    }
  }
  State<T> s;
  LoadState(s, start);
  const T zero = Splat(0.0, T{}), one = Splat(1.0, T{});
  Stats<T> last{Splat(start.contacts[0], T{}), Splat(start.contacts[1], T{}),
                Splat(start.contacts[2], T{}), Splat(start.contacts[3], T{})};
  MaskOf<T> running = zero == zero;
  int stopped = 0;
  T frame_contact = zero, airborne = zero, sphere_ground = zero, sphere_frame = zero;
  R3<T> rf = Rotation(s.frame);  // the frame's rotation, kept from step to step
  T max_hop = LowestClearance(P, s, rf);
  const bool record = recorder != nullptr && spec.record_stride > 0;
  int k = 0;
  const bool linked = spec.linked();
  long held = -2;  // the link's goal in s.setpoint (none yet)
  for (; k < spec.steps && stopped < K; ++k) {
    const double t = k * P.dt;
    if (linked) {
      LinkGoals(spec, genomes, count, t, held, s.setpoint);
    } else {
      SetPoints(genes, k, t, P.dt, s.setpoint);
    }
    const R3<T> rs = Rotation(s.sphere);
    Wrench<T> wf{{zero, zero, zero}, {zero, zero, zero}}, ws = wf;
    SpringOut<T> springs;
    ServosAndSprings<kDc>(P, s, rf, rs, wf, ws, record || kDc ? &springs : nullptr);
    if (record && k % spec.record_stride == 0) Record(s, springs, last, t, recorder, context);
    PhysicsStep(P, s, rf, wf, ws, last);
    const MaskOf<T> suspect = And(running, Suspect(spec.health, s, last));
    if (Any(suspect)) {
      for (int lane = 0; lane < K; ++lane) {
        if (!GetMask(suspect, lane)) continue;
        LaneOutcome o;
        const BodyArray f = LaneOf(s.frame, lane), sp = LaneOf(s.sphere, lane);
        if (!CheckLane(spec.health, f, sp, Get(last.max_depth, lane), t + P.dt, o)) continue;
        if (lane < count) {
          o.steps = k + 1;
          o.frame = f;
          o.sphere = sp;
          out[lane] = o;
        }
        if constexpr (K == 1) {
          running = false;
        } else {
          running[lane] = 0;
        }
        ++stopped;
      }
    }
    frame_contact = Select(And(running, last.frame_ground > zero), frame_contact + one, frame_contact);
    airborne = Select(And(running, last.frame_ground == zero), airborne + one, airborne);
    sphere_ground = Select(And(running, last.sphere_ground > zero), sphere_ground + one, sphere_ground);
    sphere_frame = Select(And(running, last.sphere_frame > zero), sphere_frame + one, sphere_frame);
    rf = Rotation(s.frame);
    const T hop = LowestClearance(P, s, rf);
    max_hop = Select(And(running, hop > max_hop), hop, max_hop);
  }
  for (int lane = 0; lane < count; ++lane) {
    if (!GetMask(running, lane)) continue;
    LaneOutcome& o = out[lane];
    o = LaneOutcome{};
    o.steps = k;
    o.frame = LaneOf(s.frame, lane);
    o.sphere = LaneOf(s.sphere, lane);
    o.frame_contact_steps = Get(frame_contact, lane);
    o.airborne_steps = Get(airborne, lane);
    o.sphere_ground_steps = Get(sphere_ground, lane);
    o.sphere_frame_steps = Get(sphere_frame, lane);
    o.max_hop = Get(max_hop, lane);
  }
  // the final instant's motors and springs (never stepped), when it falls on the stride
  if (record && K == 1 && GetMask(running, 0) && k % spec.record_stride == 0) {
    if (linked) {
      LinkGoals(spec, genomes, count, k * P.dt, held, s.setpoint);
    } else {
      SetPoints(genes, k, k * P.dt, P.dt, s.setpoint);
    }
    const R3<T> rs = Rotation(s.sphere);
    Wrench<T> wf{{zero, zero, zero}, {zero, zero, zero}}, ws = wf;
    SpringOut<T> springs;
    ServosAndSprings<kDc>(P, s, rf, rs, wf, ws, &springs);
    Record(s, springs, last, k * P.dt, recorder, context);
  }
}

// DriveWith by the law of P.dc_servo.
template <class T>
inline void Drive(const Params& P, const DriveSpec& spec, const StartState& start,
                  const LaneGenome* genomes, int count, LaneOutcome* out, Recorder recorder,
                  void* context) {
  if (P.dc_servo) {
    DriveWith<T, true>(P, spec, start, genomes, count, out, recorder, context);
  } else {
    DriveWith<T, false>(P, spec, start, genomes, count, out, recorder, context);
  }
}

}  // namespace
}  // namespace tetrabot::sim::native::TETRABOT_NATIVE_ISA
