#pragma once
// The Goddard rocket (COPS 10; docs/bench.md), dimensionless:
// h' = v, v' = (T - D)/m - 1/h^2, m' = -T/c, D = 310 v^2 exp(-500 (h - 1)),
// c = 0.5, 0 <= T <= 3.5; maximise h(t_f) with m(t_f) = 0.6 and t_f free.
#include <cmath>

#include "optim/ocp.hpp"
#include "problems/benchmarks/benchmark.hpp"

namespace ascentopt::problems {

struct GoddardModel {
  static constexpr int NX = 3, NQ = 0, NU = 1, NC = 0, NT = 1;
  double drag_coefficient = 310.0, drag_scale = 500.0, exhaust_speed = 0.5, final_mass = 0.6;
  double max_thrust = 3.5;  // bound on the control (the spec's u_hi)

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

optim::OcpSpec goddard_spec(int intervals, optim::Transcription transcription, const GoddardModel& model = {});
void goddard_guess(int, double tau, double* z, double* u);

// `kind: goddard` (registered in registry.cpp).
const BenchmarkDefinition& goddard_benchmark();

}  // namespace ascentopt::problems
