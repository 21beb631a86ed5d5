#pragma once
// Classical orbital elements from a Cartesian state and back (two-body,
// gravitational parameter mu), templated on the scalar so the terminal
// constraints of an optimisation are differentiable with jets.
//
//   h = r x v,  N = z x h = (-h_y, h_x, 0),  e_vec = (v x h)/mu - r/|r|
//   a = 1 / (2/|r| - |v|^2/mu)                   (vis-viva)
//   e = |e_vec|
//   i     = atan2(sqrt(h_x^2 + h_y^2), h_z)
//   Omega = atan2(h_x, -h_y)                     (direction of N)
//   omega = atan2(e_vec . (h x N) / |h|, e_vec . N)   (N to e_vec, in the orbit plane)
//   nu    = atan2(h . (e_vec x r) / |h|, e_vec . r)   (e_vec to r)
// Every angle is an atan2 of two smooth functions (never acos of a ratio,
// whose derivative is infinite where the ratio is +-1), computed by
// smooth_atan2 which avoids dividing by a component near zero; so the
// derivatives are finite wherever the element is defined: Omega and omega
// need a non-equatorial orbit (N != 0), omega and nu need e > 0, i needs
// h_x, h_y not both zero for its second derivative. Angles are in
// [0, 2 pi) (i in [0, pi]); a, e in the state's length unit.
#include <array>
#include <cmath>

#include "core/scalar.hpp"

namespace ascentopt::core {

template <class T>
using Vec3T = std::array<T, 3>;

template <class T>
T dot3(const Vec3T<T>& a, const Vec3T<T>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
template <class T>
Vec3T<T> cross3(const Vec3T<T>& a, const Vec3T<T>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// atan2(y, x) through atan of the smaller ratio: finite first and second
// derivatives everywhere but the origin, for double and for jets.
template <class T>
T smooth_atan2(const T& y, const T& x) {
  using std::atan;
  const double yv = value_of(y), xv = value_of(x);
  if (std::abs(yv) <= std::abs(xv)) {
    T r = atan(y / x);
    if (xv < 0.0) r = r + (yv >= 0.0 ? kPi : -kPi);
    return r;
  }
  return (yv >= 0.0 ? kPi / 2 : -kPi / 2) - atan(x / y);
}

// An angle moved by whole turns into [0, 2 pi) (derivatives unchanged).
template <class T>
T wrap_two_pi(const T& a) {
  const double v = value_of(a);
  const double turns = std::floor(v / (2.0 * kPi));
  return turns == 0.0 ? a : a - turns * 2.0 * kPi;
}

// a - b moved by whole turns into [-pi, pi): the error of an angle against a
// target, smooth across the 0 / 2 pi seam.
template <class T>
T angle_difference(const T& a, double b) {
  const double d = value_of(a) - b;
  const double turns = std::floor((d + kPi) / (2.0 * kPi));
  return a - b - turns * 2.0 * kPi;
}

template <class T>
struct OrbitalElements {
  T semi_major_axis{0.0};   // a (negative on a hyperbola)
  T eccentricity{0.0};      // e
  T inclination{0.0};       // i, rad
  T raan{0.0};              // Omega, right ascension of the ascending node, rad
  T argument_of_periapsis{0.0};  // omega, rad
  T true_anomaly{0.0};      // nu, rad
};

template <class T>
OrbitalElements<T> cartesian_to_elements(const Vec3T<T>& r, const Vec3T<T>& v, double mu) {
  using std::sqrt;
  const Vec3T<T> h = cross3(r, v);
  const T rn = sqrt(dot3(r, r));
  const T v2 = dot3(v, v);
  const Vec3T<T> vxh = cross3(v, h);
  const Vec3T<T> e{vxh[0] / mu - r[0] / rn, vxh[1] / mu - r[1] / rn, vxh[2] / mu - r[2] / rn};
  const Vec3T<T> node{-h[1], h[0], T(0.0)};
  const T hn = sqrt(dot3(h, h));
  OrbitalElements<T> el;
  el.semi_major_axis = 1.0 / (2.0 / rn - v2 / mu);
  el.eccentricity = sqrt(dot3(e, e));
  el.inclination = smooth_atan2(sqrt(h[0] * h[0] + h[1] * h[1]), h[2]);
  el.raan = wrap_two_pi(smooth_atan2(h[0], -h[1]));
  el.argument_of_periapsis = wrap_two_pi(smooth_atan2(dot3(e, cross3(h, node)) / hn, dot3(e, node)));
  el.true_anomaly = wrap_two_pi(smooth_atan2(dot3(h, cross3(e, r)) / hn, dot3(e, r)));
  return el;
}

struct CartesianState {
  Vec3T<double> position{}, velocity{};
};

// The state on the orbit at its true anomaly (perifocal frame rotated by
// Rz(Omega) Rx(i) Rz(omega)); needs e < 1 or a < 0 with e > 1.
inline CartesianState elements_to_cartesian(const OrbitalElements<double>& el, double mu) {
  const double a = el.semi_major_axis, e = el.eccentricity, nu = el.true_anomaly;
  const double p = a * (1.0 - e * e);
  const double r = p / (1.0 + e * std::cos(nu));
  const double px = r * std::cos(nu), py = r * std::sin(nu);
  const double k = std::sqrt(mu / p);
  const double vx = -k * std::sin(nu), vy = k * (e + std::cos(nu));
  const double cO = std::cos(el.raan), sO = std::sin(el.raan);
  const double ci = std::cos(el.inclination), si = std::sin(el.inclination);
  const double cw = std::cos(el.argument_of_periapsis), sw = std::sin(el.argument_of_periapsis);
  // Columns of the rotation: the periapsis direction P and the direction Q 90 deg ahead.
  const Vec3T<double> P{cO * cw - sO * sw * ci, sO * cw + cO * sw * ci, sw * si};
  const Vec3T<double> Q{-cO * sw - sO * cw * ci, -sO * sw + cO * cw * ci, cw * si};
  CartesianState s;
  for (int j = 0; j < 3; ++j) {
    s.position[j] = px * P[j] + py * Q[j];
    s.velocity[j] = vx * P[j] + vy * Q[j];
  }
  return s;
}

}  // namespace ascentopt::core
