#pragma once
// Forward-mode automatic differentiation: a Jet carries a value, its gradient
// and (Second, the default) its Hessian with respect to N independent inputs.
// One evaluation of a templated model with Jet<N> inputs gives exact first
// and second derivatives of every output (the node blocks of the collocation
// NLP are small, N <= ~10, so the O(N^2) cost per operation is cheap);
// Jet<N, false> carries the gradient alone, for the first-order
// sensitivities of multiple shooting, at a fraction of the cost.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>
#include <type_traits>

#include "core/scalar.hpp"

namespace ascentopt::optim {

// A jet's Hessian: symmetric, so its lower triangle alone, row by row
// (entry (a, b), b <= a, at a (a + 1) / 2 + b), read as h(a, b) either way
// round. Every operation computes each stored entry with the arithmetic and
// the order of the full Eigen matrix's lower triangle, which is what the NLP
// reads, so the values are the same to the bit (checked operation by
// operation against the full-matrix jets when this was written); the work
// per operation is N (N + 1) / 2 entries instead of N^2.
template <int N>
struct SymmetricHessian {
  static constexpr int K = N * (N + 1) / 2;
  std::array<double, K> e{};
  static constexpr int index(int a, int b) { return a >= b ? a * (a + 1) / 2 + b : b * (b + 1) / 2 + a; }
  double operator()(int a, int b) const { return e[static_cast<std::size_t>(index(a, b))]; }
  double& operator()(int a, int b) { return e[static_cast<std::size_t>(index(a, b))]; }
  // Row a as a vector (every column, through the symmetry).
  Eigen::Matrix<double, N, 1> row(int a) const {
    Eigen::Matrix<double, N, 1> r;
    for (int b = 0; b < N; ++b) r[b] = (*this)(a, b);
    return r;
  }
};

// What a first-order jet keeps in place of the Hessian: nothing.
struct NoHessian {};

template <int N, bool Second = true>
struct Jet {
  using Vec = Eigen::Matrix<double, N, 1>;
  using Mat = std::conditional_t<Second, SymmetricHessian<N>, NoHessian>;
  static constexpr int K = N * (N + 1) / 2;
  double v = 0.0;
  Vec g = Vec::Zero();
  [[no_unique_address]] Mat h{};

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
    if constexpr (Second)
      for (int k = 0; k < K; ++k) h.e[k] += o.h.e[k];
    return *this;
  }
  Jet& operator-=(const Jet& o) {
    v -= o.v;
    g -= o.g;
    if constexpr (Second)
      for (int k = 0; k < K; ++k) h.e[k] -= o.h.e[k];
    return *this;
  }
  Jet& operator*=(const Jet& o) { *this = *this * o; return *this; }
  Jet& operator/=(const Jet& o) { *this = *this / o; return *this; }
  Jet operator-() const {
    Jet r;
    r.v = -v;
    r.g = -g;
    if constexpr (Second)
      for (int k = 0; k < K; ++k) r.h.e[k] = -h.e[k];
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
    if constexpr (Second) {
      int k = 0;
      for (int i = 0; i < N; ++i)
        for (int j = 0; j <= i; ++j, ++k)
          r.h.e[k] = a.h.e[k] * b.v + b.h.e[k] * a.v + a.g[i] * b.g[j] + b.g[i] * a.g[j];
    }
    return r;
  }
  friend Jet operator*(Jet a, double b) {
    a.v *= b;
    a.g *= b;
    if constexpr (Second)
      for (int k = 0; k < K; ++k) a.h.e[k] *= b;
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
    if constexpr (Second) {
      int k = 0;
      for (int i = 0; i < N; ++i)
        for (int j = 0; j <= i; ++j, ++k) r.h.e[k] = df * x.h.e[k] + d2f * x.g[i] * x.g[j];
    }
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
  if constexpr (S) {
    int k = 0;
    for (int i = 0; i < N; ++i)
      for (int j = 0; j <= i; ++j, ++k)
        r.h.e[k] = ty * y.h.e[k] + tx * x.h.e[k] + tyy * y.g[i] * y.g[j] + txx * x.g[i] * x.g[j] +
                   txy * (y.g[i] * x.g[j] + x.g[i] * y.g[j]);
  }
  return r;
}

// Found by argument-dependent lookup from the templated models' branches.
template <int N, bool S>
inline double value_of(const Jet<N, S>& x) {
  return x.v;
}

}  // namespace ascentopt::optim
