#pragma once
// Forward-mode automatic differentiation: a Jet carries a value, its gradient
// and (Second, the default) its Hessian with respect to N independent inputs.
// One evaluation of a templated model with Jet<N> inputs gives exact first
// and second derivatives of every output (the node blocks of the collocation
// NLP are small, N <= ~10, so the O(N^2) cost per operation is cheap);
// Jet<N, false> carries the gradient alone, for the first-order
// sensitivities of multiple shooting, at a fraction of the cost.
#include <Eigen/Core>
#include <cmath>
#include <type_traits>

#include "core/scalar.hpp"

namespace ascentopt::optim {

// What a first-order jet keeps in place of the Hessian: nothing.
struct NoHessian {};

template <int N, bool Second = true>
struct Jet {
  using Vec = Eigen::Matrix<double, N, 1>;
  using Mat = std::conditional_t<Second, Eigen::Matrix<double, N, N>, NoHessian>;
  double v = 0.0;
  Vec g = Vec::Zero();
  [[no_unique_address]] Mat h = zero_hessian();

  static Mat zero_hessian() {
    if constexpr (Second) return Mat::Zero();
    else return Mat{};
  }

  Jet() = default;
  Jet(double value) : v(value) {}  // NOLINT: constants promote implicitly, as doubles do
  static Jet variable(double value, int index) {
    Jet j(value);
    j.g[index] = 1.0;
    return j;
  }

  Jet& operator+=(const Jet& o) {
    v += o.v;
    g += o.g;
    if constexpr (Second) h += o.h;
    return *this;
  }
  Jet& operator-=(const Jet& o) {
    v -= o.v;
    g -= o.g;
    if constexpr (Second) h -= o.h;
    return *this;
  }
  Jet& operator*=(const Jet& o) { *this = *this * o; return *this; }
  Jet& operator/=(const Jet& o) { *this = *this / o; return *this; }
  Jet operator-() const {
    Jet r;
    r.v = -v;
    r.g = -g;
    if constexpr (Second) r.h = -h;
    return r;
  }

  friend Jet operator+(Jet a, const Jet& b) { return a += b; }
  friend Jet operator-(Jet a, const Jet& b) { return a -= b; }
  friend Jet operator+(Jet a, double b) { a.v += b; return a; }
  friend Jet operator+(double b, Jet a) { a.v += b; return a; }
  friend Jet operator-(Jet a, double b) { a.v -= b; return a; }
  friend Jet operator-(double b, const Jet& a) { Jet r = -a; r.v += b; return r; }
  friend Jet operator*(const Jet& a, const Jet& b) {
    Jet r;
    r.v = a.v * b.v;
    r.g = a.g * b.v + b.g * a.v;
    if constexpr (Second) r.h = a.h * b.v + b.h * a.v + a.g * b.g.transpose() + b.g * a.g.transpose();
    return r;
  }
  friend Jet operator*(Jet a, double b) {
    a.v *= b;
    a.g *= b;
    if constexpr (Second) a.h *= b;
    return a;
  }
  friend Jet operator*(double b, Jet a) { return a * b; }
  friend Jet operator/(const Jet& a, const Jet& b) { return a * reciprocal(b); }
  friend Jet operator/(Jet a, double b) { return a * (1.0 / b); }
  friend Jet operator/(double a, const Jet& b) { return reciprocal(b) * a; }

  // f(x) with f' and f'' at x: the chain rule to second order.
  static Jet chain(const Jet& x, double f, double df, double d2f) {
    Jet r;
    r.v = f;
    r.g = df * x.g;
    if constexpr (Second) r.h = df * x.h + d2f * (x.g * x.g.transpose());
    return r;
  }
  friend Jet reciprocal(const Jet& x) {
    const double inv = 1.0 / x.v;
    return chain(x, inv, -inv * inv, 2.0 * inv * inv * inv);
  }

  friend bool operator<(const Jet& a, const Jet& b) { return a.v < b.v; }
  friend bool operator>(const Jet& a, const Jet& b) { return a.v > b.v; }
};

template <int N, bool S>
Jet<N, S> sqrt(const Jet<N, S>& x) {
  const double s = std::sqrt(x.v);
  return Jet<N, S>::chain(x, s, 0.5 / s, -0.25 / (s * x.v));
}
template <int N, bool S>
Jet<N, S> exp(const Jet<N, S>& x) {
  const double e = std::exp(x.v);
  return Jet<N, S>::chain(x, e, e, e);
}
template <int N, bool S>
Jet<N, S> log(const Jet<N, S>& x) {
  return Jet<N, S>::chain(x, std::log(x.v), 1.0 / x.v, -1.0 / (x.v * x.v));
}
template <int N, bool S>
Jet<N, S> pow(const Jet<N, S>& x, double p) {
  const double f = std::pow(x.v, p);
  return Jet<N, S>::chain(x, f, p * std::pow(x.v, p - 1.0), p * (p - 1.0) * std::pow(x.v, p - 2.0));
}
template <int N, bool S>
Jet<N, S> pow(const Jet<N, S>& x, const Jet<N, S>& p) {
  return exp(p * log(x));
}
template <int N, bool S>
Jet<N, S> sin(const Jet<N, S>& x) {
  const double s = std::sin(x.v), c = std::cos(x.v);
  return Jet<N, S>::chain(x, s, c, -s);
}
template <int N, bool S>
Jet<N, S> cos(const Jet<N, S>& x) {
  const double s = std::sin(x.v), c = std::cos(x.v);
  return Jet<N, S>::chain(x, c, -s, -c);
}
template <int N, bool S>
Jet<N, S> tan(const Jet<N, S>& x) {
  const double t = std::tan(x.v), sec2 = 1.0 + t * t;
  return Jet<N, S>::chain(x, t, sec2, 2.0 * t * sec2);
}
template <int N, bool S>
Jet<N, S> atan(const Jet<N, S>& x) {
  const double d = 1.0 / (1.0 + x.v * x.v);
  return Jet<N, S>::chain(x, std::atan(x.v), d, -2.0 * x.v * d * d);
}
template <int N, bool S>
Jet<N, S> asin(const Jet<N, S>& x) {
  const double d = 1.0 / std::sqrt(1.0 - x.v * x.v);
  return Jet<N, S>::chain(x, std::asin(x.v), d, x.v * d * d * d);
}
template <int N, bool S>
Jet<N, S> acos(const Jet<N, S>& x) {
  const double d = 1.0 / std::sqrt(1.0 - x.v * x.v);
  return Jet<N, S>::chain(x, std::acos(x.v), -d, -x.v * d * d * d);
}
template <int N, bool S>
Jet<N, S> abs(const Jet<N, S>& x) {
  return x.v < 0.0 ? -x : x;
}
template <int N, bool S>
Jet<N, S> atan2(const Jet<N, S>& y, const Jet<N, S>& x) {
  // theta(y, x) by the chain rule of two arguments, with its own partials
  // (theta_y = x / r^2, theta_x = -y / r^2), so it is smooth on the y axis
  // where atan(y / x) would divide by zero; undefined only at the origin.
  const double r2 = x.v * x.v + y.v * y.v, r4 = r2 * r2;
  const double ty = x.v / r2, tx = -y.v / r2;
  const double tyy = -2.0 * x.v * y.v / r4, txx = 2.0 * x.v * y.v / r4, txy = (y.v * y.v - x.v * x.v) / r4;
  Jet<N, S> r;
  r.v = std::atan2(y.v, x.v);
  r.g = ty * y.g + tx * x.g;
  if constexpr (S)
    r.h = ty * y.h + tx * x.h + tyy * y.g * y.g.transpose() + txx * x.g * x.g.transpose() +
          txy * (y.g * x.g.transpose() + x.g * y.g.transpose());
  return r;
}

// Found by argument-dependent lookup from the templated models' branches.
template <int N, bool S>
inline double value_of(const Jet<N, S>& x) {
  return x.v;
}

}  // namespace ascentopt::optim
