#pragma once
// Published optimal-control benchmarks (docs/bench.md names the sources) as
// collocation models: the Goddard rocket (COPS 10), Bryson and Ho's
// maximum-radius orbit transfer (both dimensionless) and Longuski's flat-Earth
// single-stage-to-orbit minimum-time ascent (SI units).
#include <cmath>

#include "optim/collocation.hpp"

namespace ascentopt::problems {

// Goddard rocket: h' = v, v' = (T - D)/m - 1/h^2, m' = -T/c,
// D = 310 v^2 exp(-500 (h - 1)), c = 0.5, 0 <= T <= 3.5; maximise h(t_f) with
// m(t_f) = 0.6 and t_f free.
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

// Maximum-radius orbit transfer: r' = u, u' = v^2/r - 1/r^2 + A sin(phi)/m,
// v' = -u v / r + A cos(phi)/m, m' = -mdot, theta' = v / r (quadrature);
// A = 0.1405, mdot = 0.0749, t_f = 3.32; terminal u = 0, v = sqrt(1/r).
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

// Single-phase problem definitions (bounds, guesses, scaling).
optim::OcpSpec goddard_spec(int intervals, optim::Transcription transcription);
optim::OcpSpec goddard_spec(const GoddardModel& model, int intervals, optim::Transcription transcription);
void goddard_guess(int, double tau, double* z, double* u);
optim::OcpSpec orbit_raising_spec(int intervals, optim::Transcription transcription);
optim::OcpSpec orbit_raising_spec(const OrbitRaisingModel& model, int intervals, optim::Transcription transcription);
void orbit_raising_guess(int, double tau, double* z, double* u);
optim::OcpSpec ssto_spec(const SstoParameters& p, int intervals, optim::Transcription transcription);
// A straight climb to the target state over a guessed duration (what the
// guess's z[5] = t assumes), pitch falling linearly from 60 deg to 0.
double ssto_duration_guess(const SstoParameters& p);
optim::GuessFunction ssto_guess(const SstoParameters& p);

}  // namespace ascentopt::problems
