#pragma once
// Published optimal-control benchmarks (../shared/reference/benchmarks.md) as
// collocation models: the Goddard rocket (COPS 10) and Bryson and Ho's
// maximum-radius orbit transfer. Both are dimensionless.
#include <cmath>

#include "optim/collocation.hpp"

namespace ascentopt::problems {

// Goddard rocket: h' = v, v' = (T - D)/m - 1/h^2, m' = -T/c,
// D = 310 v^2 exp(-500 (h - 1)), c = 0.5, 0 <= T <= 3.5; maximise h(t_f) with
// m(t_f) = 0.6 and t_f free.
struct GoddardModel {
  static constexpr int NX = 3, NQ = 0, NU = 1, NC = 0, NT = 1;
  double drag_coefficient = 310.0, drag_scale = 500.0, exhaust_speed = 0.5, final_mass = 0.6;

  template <class T>
  void rates(int, const T* x, const T* u, T* dx, T*) const {
    using std::exp;
    const T& h = x[0];
    const T& v = x[1];
    const T& m = x[2];
    const T drag = drag_coefficient * v * v * exp(-drag_scale * (h - 1.0));
    dx[0] = v;
    dx[1] = (u[0] - drag) / m - 1.0 / (h * h);
    dx[2] = -u[0] / exhaust_speed;
  }
  template <class T>
  void path(int, const T*, const T*, T*) const {}
  template <class T>
  void terminal(const T* z, T* psi) const {
    psi[0] = z[2] - final_mass;
  }
  template <class T>
  T objective(const T* z) const {
    return z[0];
  }
};

// Maximum-radius orbit transfer: r' = u, u' = v^2/r - 1/r^2 + A sin(phi)/m,
// v' = -u v / r + A cos(phi)/m, m' = -mdot, theta' = v / r (quadrature);
// A = 0.1405, mdot = 0.0749, t_f = 3.32; terminal u = 0, v = sqrt(1/r).
struct OrbitRaisingModel {
  static constexpr int NX = 4, NQ = 1, NU = 1, NC = 0, NT = 2;
  double thrust = 0.1405, mass_rate = 0.0749;

  template <class T>
  void rates(int, const T* x, const T* u, T* dx, T* dq) const {
    using std::cos;
    using std::sin;
    const T& r = x[0];
    const T& ur = x[1];
    const T& vt = x[2];
    const T& m = x[3];
    dx[0] = ur;
    dx[1] = vt * vt / r - 1.0 / (r * r) + thrust * sin(u[0]) / m;
    dx[2] = -ur * vt / r + thrust * cos(u[0]) / m;
    dx[3] = T(-mass_rate);
    dq[0] = vt / r;
  }
  template <class T>
  void path(int, const T*, const T*, T*) const {}
  template <class T>
  void terminal(const T* z, T* psi) const {
    using std::sqrt;
    psi[0] = z[1];
    psi[1] = z[2] - sqrt(1.0 / z[0]);
  }
  template <class T>
  T objective(const T* z) const {
    return z[0];
  }
};

// Single-phase problem definitions (bounds, guesses, scaling).
optim::OcpSpec goddard_spec(int intervals, optim::Transcription transcription);
void goddard_guess(int, double tau, double* z, double* u);
optim::OcpSpec orbit_raising_spec(int intervals, optim::Transcription transcription);
void orbit_raising_guess(int, double tau, double* z, double* u);

}  // namespace ascentopt::problems
