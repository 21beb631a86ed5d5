#pragma once
// A minimal forward-mode dual number (value, one derivative): the core
// models' tests instantiate the templates with it to check that they compile
// and differentiate with a non-double scalar, as an AD type would (branches
// only on value_of).
#include <cmath>

namespace testdual {

struct Dual {
  double v = 0.0, d = 0.0;
  Dual() = default;
  Dual(double value) : v(value) {}  // NOLINT: implicit, like a real AD type
  Dual(double value, double deriv) : v(value), d(deriv) {}
};
inline double value_of(const Dual& x) { return x.v; }
inline Dual operator+(Dual a, Dual b) { return {a.v + b.v, a.d + b.d}; }
inline Dual operator-(Dual a, Dual b) { return {a.v - b.v, a.d - b.d}; }
inline Dual operator-(Dual a) { return {-a.v, -a.d}; }
inline Dual operator*(Dual a, Dual b) { return {a.v * b.v, a.d * b.v + a.v * b.d}; }
inline Dual operator/(Dual a, Dual b) { return {a.v / b.v, (a.d * b.v - a.v * b.d) / (b.v * b.v)}; }
inline Dual operator+(double a, Dual b) { return Dual(a) + b; }
inline Dual operator-(Dual a, double b) { return a - Dual(b); }
inline Dual operator-(double a, Dual b) { return Dual(a) - b; }
inline Dual operator*(Dual a, double b) { return a * Dual(b); }
inline Dual operator*(double a, Dual b) { return Dual(a) * b; }
inline Dual operator/(Dual a, double b) { return a / Dual(b); }
inline Dual operator/(double a, Dual b) { return Dual(a) / b; }
inline Dual exp(Dual a) {
  const double e = std::exp(a.v);
  return {e, e * a.d};
}
inline Dual log(Dual a) { return {std::log(a.v), a.d / a.v}; }
inline Dual sqrt(Dual a) {
  const double s = std::sqrt(a.v);
  return {s, a.d / (2.0 * s)};
}
inline Dual pow(Dual a, double n) { return {std::pow(a.v, n), n * std::pow(a.v, n - 1.0) * a.d}; }

}  // namespace testdual
