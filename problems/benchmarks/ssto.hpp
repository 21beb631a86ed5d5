#pragma once
// Longuski's flat-Earth single-stage-to-orbit minimum-time ascent (SI
// units; docs/bench.md).
#include <cmath>

#include "optim/ocp.hpp"
#include "problems/benchmarks/benchmark.hpp"

namespace ascentopt::problems {

// Flat-Earth single-stage-to-orbit, minimum time (Longuski et al. 2014,
// pp. 222-226): x' = vx, y' = vy, vx' = (F cos(theta) - D_x)/m,
// vy' = (F sin(theta) - D_y)/m - g, m' = -F/(Isp g0), with the reference
// statement's per-component drag D_x = 0.5 C_D S rho vx^2,
// D_y = 0.5 C_D S rho vy^2, rho = rho0 exp(-y/H). The elapsed time t is a
// quadrature (t' = 1) so the Mayer objective can minimise it.
// z = (x, y, vx, vy, m, t), u = (theta); psi = (y - y_f, vx - vx_f, vy).
struct SstoParameters {
  double initial_mass = 117000.0;     // kg
  double thrust = 2.1e6;              // N
  double isp = 265.2;                 // s
  double g0 = 9.80665;                // m/s^2, gravity and the Isp conversion
  double drag_coefficient = 0.5;
  double reference_area = 7.069;      // m^2
  double sea_level_density = 1.225;   // kg/m^3
  double scale_height = 8440.0;       // m
  double target_altitude = 185000.0;  // m
  double target_speed = 7796.6961;    // m/s, horizontal
  bool vacuum = false;                // no drag: the linear-tangent law is exact
  double mass_flow() const { return thrust / (isp * g0); }
  // Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

struct SstoModel {
  static constexpr int NX = 5, NQ = 1, NU = 1, NC = 0, NT = 3;
  SstoParameters p;

  template <class T>
  void rates(int, const T* x, const T* u, T* dx, T* dq) const {
    using std::cos;
    using std::exp;
    using std::sin;
    const T& y = x[1];
    const T& vx = x[2];
    const T& vy = x[3];
    const T& m = x[4];
    T drag_x(0.0), drag_y(0.0);
    if (!p.vacuum) {
      const T k = 0.5 * p.drag_coefficient * p.reference_area * p.sea_level_density * exp(-y / p.scale_height);
      drag_x = k * vx * vx;
      drag_y = k * vy * vy;
    }
    dx[0] = vx;
    dx[1] = vy;
    dx[2] = (p.thrust * cos(u[0]) - drag_x) / m;
    dx[3] = (p.thrust * sin(u[0]) - drag_y) / m - p.g0;
    dx[4] = T(-p.mass_flow());
    dq[0] = T(1.0);
  }
  template <class T>
  void path(int, const T*, const T*, T*) const {}
  template <class T>
  void terminal(const T* z, T* psi) const {
    psi[0] = z[1] - p.target_altitude;
    psi[1] = z[2] - p.target_speed;
    psi[2] = z[3];
  }
  template <class T>
  T objective(const T* z) const {
    return z[5];
  }
};

optim::OcpSpec ssto_spec(const SstoParameters& p, int intervals, optim::Transcription transcription);
// A straight climb to the target state over a guessed duration (what the
// guess's z[5] = t assumes), pitch falling linearly from 60 deg to 0.
double ssto_duration_guess(const SstoParameters& p);
optim::GuessFunction ssto_guess(const SstoParameters& p);

// `kind: ssto` (registered in registry.cpp).
const BenchmarkDefinition& ssto_benchmark();

}  // namespace ascentopt::problems
