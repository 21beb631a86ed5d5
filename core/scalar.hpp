#pragma once
// Scalar-type helpers so every model can be written once as a template and
// evaluated with double, with dual numbers (derivatives) and inside the
// integrator. Branches (Mach regimes, layer selection) compare value_of(x).
#include <cmath>
#include <type_traits>

namespace ascentopt::core {

inline double value_of(double x) { return x; }

template <typename T>
inline T clamp_scalar(const T& x, double lo, double hi) {
  if (value_of(x) < lo) return T(lo);
  if (value_of(x) > hi) return T(hi);
  return x;
}

// C1 step from 0 (x <= 0) to 1 (x >= 1); used for the smooth model variants.
template <typename T>
inline T smoothstep01(const T& x) {
  if (value_of(x) <= 0.0) return T(0.0);
  if (value_of(x) >= 1.0) return T(1.0);
  return x * x * (3.0 - 2.0 * x);
}

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kRadToDeg = 180.0 / kPi;

}  // namespace ascentopt::core
