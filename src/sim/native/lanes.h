// Lane types of the native kernel: `double` for one episode, or a GCC/Clang
// vector of K doubles for K episodes side by side (structure of arrays: each
// quantity is one vector, one lane per episode). The kernel is written once
// over these few operations, each of which gives in every lane exactly what
// it gives for a double: IEEE +, -, *, /, square root and comparisons, and a
// select instead of a branch. With floating-point contraction off (CMake sets
// -ffp-contract=off for these files) a lane's result is, bit for bit, the
// scalar episode's (a test over random genomes).
//
// Included only by the native engine's sources, once per instruction set:
// everything is in the namespace named by TETRABOT_NATIVE_ISA, so that code
// compiled for AVX2 is never linked in place of the portable code.
#pragma once

#include <cstdint>
#include <type_traits>

#ifndef TETRABOT_NATIVE_ISA
#define TETRABOT_NATIVE_ISA portable
#endif

namespace tetrabot::sim::native::TETRABOT_NATIVE_ISA {
// internal linkage: no file's copy is ever linked in place of another's,
// whatever flags each was built with
namespace {

template <int K>
struct VectorOf {
  typedef double type __attribute__((vector_size(8 * K)));
  typedef std::int64_t mask __attribute__((vector_size(8 * K)));
};


// ---- the operations (overloads for double; templates for vectors)
inline double Splat(double c, double) { return c; }
inline bool Any(bool m) { return m; }
inline bool Not(bool m) { return !m; }
inline bool And(bool a, bool b) { return a && b; }
inline bool Or(bool a, bool b) { return a || b; }
inline double Select(bool m, double a, double b) { return m ? a : b; }
inline double Sqrt(double x) { return __builtin_sqrt(x); }
inline double Get(double x, int) { return x; }
inline void Set(double& x, int, double v) { x = v; }
inline bool GetMask(bool m, int) { return m; }

template <class V>
concept Vector = requires(V v) { v[0] + 1.0; } && !std::is_arithmetic_v<V>;

template <Vector V>
inline V Splat(double c, V) {
  V v{};
  return v + c;
}
template <class M>
  requires(!std::is_arithmetic_v<M>)
inline bool Any(M m) {
  constexpr int k = sizeof(M) / sizeof(std::int64_t);
  std::int64_t acc = 0;
  for (int i = 0; i < k; ++i) acc |= m[i];
  return acc != 0;
}
template <class M>
  requires(!std::is_arithmetic_v<M>)
inline M Not(M m) {
  return ~m;
}
template <class M>
  requires(!std::is_arithmetic_v<M>)
inline M And(M a, M b) {
  return a & b;
}
template <class M>
  requires(!std::is_arithmetic_v<M>)
inline M Or(M a, M b) {
  return a | b;
}
template <Vector V, class M>
inline V Select(M m, V a, V b) {
  return m ? a : b;
}
template <Vector V>
inline V Sqrt(V x) {
  constexpr int k = sizeof(V) / sizeof(double);
  V r{};
  for (int i = 0; i < k; ++i) r[i] = __builtin_sqrt(x[i]);
  return r;
}
template <Vector V>
inline double Get(const V& x, int i) {
  return x[i];
}
template <Vector V>
inline void Set(V& x, int i, double v) {
  x[i] = v;
}
template <class M>
  requires(!std::is_arithmetic_v<M>)
inline bool GetMask(M m, int i) {
  return m[i] != 0;
}

// lanes of a type: 1 for double
template <class T>
constexpr int LanesOf() {
  if constexpr (std::is_same_v<T, double>) {
    return 1;
  } else {
    return sizeof(T) / sizeof(double);
  }
}

// the mask type of comparisons of T
template <class T>
using MaskOf = decltype(T{} < T{});

}  // namespace
}  // namespace tetrabot::sim::native::TETRABOT_NATIVE_ISA
