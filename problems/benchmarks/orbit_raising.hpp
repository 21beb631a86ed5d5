#pragma once
// Bryson and Ho's maximum-radius orbit transfer (docs/bench.md),
// dimensionless: r' = u, u' = v^2/r - 1/r^2 + A sin(phi)/m,
// v' = -u v / r + A cos(phi)/m, m' = -mdot, theta' = v / r (quadrature);
// A = 0.1405, mdot = 0.0749, t_f = 3.32; terminal u = 0, v = sqrt(1/r).
#include <cmath>

#include "optim/ocp.hpp"
#include "problems/benchmarks/benchmark.hpp"

namespace ascentopt::problems {

struct OrbitRaisingModel {
  static constexpr int NX = 4, NQ = 1, NU = 1, NC = 0, NT = 2;
  double thrust = 0.1405, mass_rate = 0.0749;
  double duration = 3.32;  // fixed t_f (the spec's duration)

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

optim::OcpSpec orbit_raising_spec(int intervals, optim::Transcription transcription, const OrbitRaisingModel& model = {});
void orbit_raising_guess(int, double tau, double* z, double* u);

// `kind: orbit_raising` (registered in registry.cpp).
const BenchmarkDefinition& orbit_raising_benchmark();

}  // namespace ascentopt::problems
