// Tests for core/dynamics.hpp: the planar point-mass equations (continuous
// form of thesis eqs 41-46):
//   dr = V sin g, dphi = V cos g / r (flat Earth: / Re),
//   dV = (T cos eps - D)/m - g sin g,
//   dg = (T sin eps + L)/(m V) - (g/V - V/r) cos g   (no V/r on a flat Earth),
//   dm = mass_rate.
#include "core/dynamics.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

namespace {

using ascentopt::core::EarthShape;
using ascentopt::core::planar_rhs;
using ascentopt::core::PlanarForces;
using ascentopt::core::PlanarState;

constexpr double kRe = 6378137.0;  // m, thesis Earth radius
constexpr double kG0 = 9.81;       // m/s^2, thesis g0
constexpr double kPi = 3.14159265358979323846;

double gravity_at(double r) { return kG0 * (kRe / r) * (kRe / r); }  // eq 46

// Vertical flight (gamma = 90 deg, eps = 0): dV = (T - D)/m - g, dr = V, and
// no turning or downrange motion. rel 1e-15 on dV (three roundings);
// dgamma and dphi are cos(pi/2) = 6.1e-17 times g/V ~ 0.065 and V/r, so
// abs 1e-17 (a genuine turn term would be ~0.065 rad/s).
TEST(PlanarRhs, VerticalFlightAcceleratesByThrustMinusDragOverMassMinusG) {
  const PlanarState<double> s{kRe + 1000.0, 0.0, 150.0, kPi / 2.0, 5.0e5};
  const double g = gravity_at(s.radius);
  const PlanarForces<double> f{7.0e6, 0.0, 0.0, 2.0e5, g, -2500.0};
  for (EarthShape shape : {EarthShape::round, EarthShape::flat}) {
    const auto d = planar_rhs(s, f, shape, kRe);
    const double want = (7.0e6 - 2.0e5) / 5.0e5 - g;
    EXPECT_LT(std::abs(d.speed - want) / want, 1e-15);
    EXPECT_DOUBLE_EQ(d.radius, 150.0);
    EXPECT_NEAR(d.flight_path_angle, 0.0, 1e-17);
    EXPECT_NEAR(d.range_angle, 0.0, 1e-17);
    EXPECT_EQ(d.mass, -2500.0);
  }
}

// A circular orbit (V = sqrt(g r), gamma = 0, no thrust/aero) is an
// equilibrium: dV = 0, dgamma = g/V - V/r = 0, dr = 0, and it sweeps
// dphi = V/r. Tolerance on dgamma: abs 1e-18 rad/s, a few ulps of
// g/V ~ 1.3e-3 (2e-19 each); dV is exactly -g sin(0) = 0.
TEST(PlanarRhs, CircularOrbitHasZeroSpeedAndPathAngleRates) {
  for (double h : {185000.0, 400000.0, 2.0e6}) {
    SCOPED_TRACE(h);
    const double r = kRe + h;
    const double g = gravity_at(r);
    const PlanarState<double> s{r, 0.3, std::sqrt(g * r), 0.0, 1000.0};
    const PlanarForces<double> f{0.0, 0.0, 0.0, 0.0, g, 0.0};
    const auto d = planar_rhs(s, f, EarthShape::round, kRe);
    EXPECT_EQ(d.speed, 0.0);
    EXPECT_NEAR(d.flight_path_angle, 0.0, 1e-18);
    EXPECT_EQ(d.radius, 0.0);
    EXPECT_LT(std::abs(d.range_angle - s.speed / r) / (s.speed / r), 1e-15);
    EXPECT_EQ(d.mass, 0.0);
  }
}

// Flat Earth: no V/r turn and downrange rate V cos g / Re at any altitude, so
// at orbital speed the path still bends down at g/V. The round-minus-flat
// difference in dgamma is exactly V cos g / r (rel 1e-12: a difference of
// ~1e-3 terms), and dphi scales by r/Re. Other rates are shape independent.
TEST(PlanarRhs, FlatEarthOmitsCentripetalTermAndUsesEarthRadiusForRange) {
  const double r = kRe + 400000.0;
  const double g = gravity_at(r);
  const double v = std::sqrt(g * r);
  const PlanarState<double> s{r, 0.0, v, 0.1, 2000.0};
  const PlanarForces<double> f{1.0e4, 0.05, 3.0e3, 1.0e3, g, -3.0};
  const auto round = planar_rhs(s, f, EarthShape::round, kRe);
  const auto flat = planar_rhs(s, f, EarthShape::flat, kRe);
  const double cg = std::cos(0.1);
  EXPECT_LT(std::abs((round.flight_path_angle - flat.flight_path_angle) - v * cg / r) / (v * cg / r), 1e-12);
  EXPECT_LT(std::abs(flat.range_angle - v * cg / kRe) / (v * cg / kRe), 1e-15);
  EXPECT_LT(std::abs(flat.range_angle / round.range_angle - r / kRe), 1e-14);
  EXPECT_EQ(round.radius, flat.radius);
  EXPECT_EQ(round.speed, flat.speed);
  EXPECT_EQ(round.mass, flat.mass);
  // Force-free flat-Earth flight at orbital speed still turns down at g/V.
  const PlanarState<double> level{r, 0.0, v, 0.0, 2000.0};
  const PlanarForces<double> coast{0.0, 0.0, 0.0, 0.0, g, 0.0};
  const auto d = planar_rhs(level, coast, EarthShape::flat, kRe);
  EXPECT_LT(std::abs(d.flight_path_angle + g / v) / (g / v), 1e-15);
}

// Independent Cartesian reference: position r (cos phi, sin phi), velocity
// V (cos g e_phi + sin g e_r); thrust at eps from the velocity toward the lift
// normal n (the velocity turned towards increasing gamma), drag against the
// velocity, gravity toward the centre. Then dr = v.e_r, dphi = v.e_phi / r,
// dV = a.v/V and dgamma = dphi - (v x a)_z / V^2 (gamma is measured from the
// rotating local horizontal). 1000 random states incl. thrust vectoring and
// negative lift; rel 1e-10 of each rate's scale (the Cartesian route
// cancels terms of size |a| to get the small rates).
TEST(PlanarRhs, MatchesCartesianProjectionOfForcesAtRandomStates) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> alt(0.0, 3.0e5), phi(-1.0, 1.0), speed(50.0, 8000.0),
      gam(-1.5, 1.5), mass(1.0e3, 3.0e6), eps(-0.3, 0.3), unit(0.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const double m = mass(rng);
    const PlanarState<double> s{kRe + alt(rng), phi(rng), speed(rng), gam(rng), m};
    const PlanarForces<double> f{m * 30.0 * unit(rng), eps(rng), m * 10.0 * (unit(rng) - 0.5),
                                 m * 5.0 * unit(rng), gravity_at(s.radius), -1.0e3 * unit(rng)};
    const auto d = planar_rhs(s, f, EarthShape::round, kRe);

    const double cp = std::cos(s.range_angle), sp = std::sin(s.range_angle);
    const double er[2] = {cp, sp}, ephi[2] = {-sp, cp};
    const double cg = std::cos(s.flight_path_angle), sg = std::sin(s.flight_path_angle);
    double v[2], vh[2], n[2], a[2];
    for (int k = 0; k < 2; ++k) v[k] = s.speed * (cg * ephi[k] + sg * er[k]);
    for (int k = 0; k < 2; ++k) vh[k] = v[k] / s.speed;
    n[0] = vh[1];  // v turned clockwise by 90 deg: toward increasing gamma
    n[1] = -vh[0];
    const double ce = std::cos(f.thrust_angle), se = std::sin(f.thrust_angle);
    for (int k = 0; k < 2; ++k) {
      a[k] = (f.thrust * (ce * vh[k] + se * n[k]) + f.lift * n[k] - f.drag * vh[k]) / m - f.gravity * er[k];
    }
    const double dr = v[0] * er[0] + v[1] * er[1];
    const double dphi = (v[0] * ephi[0] + v[1] * ephi[1]) / s.radius;
    const double dv = a[0] * vh[0] + a[1] * vh[1];
    const double dgam = dphi - (v[0] * a[1] - v[1] * a[0]) / (s.speed * s.speed);

    const double acc_scale = std::hypot(a[0], a[1]);
    EXPECT_NEAR(d.radius, dr, 1e-10 * s.speed) << i;
    EXPECT_NEAR(d.range_angle, dphi, 1e-10 * s.speed / s.radius) << i;
    EXPECT_NEAR(d.speed, dv, 1e-10 * acc_scale) << i;
    EXPECT_NEAR(d.flight_path_angle, dgam, 1e-10 * (acc_scale / s.speed + s.speed / s.radius)) << i;
    EXPECT_EQ(d.mass, f.mass_rate) << i;
  }
}

// Thrust vectoring alone (no gravity, lift, drag) at eps: the thrust splits
// into T cos eps along the path and T sin eps / (m V) of turn rate, so
// dV^2 + (V dgamma)^2 = (T/m)^2 on a flat Earth. rel 1e-14.
TEST(PlanarRhs, VectoredThrustSplitsIntoAlongAndNormalComponents) {
  const PlanarState<double> s{kRe + 5.0e4, 0.0, 1200.0, 0.4, 8.0e4};
  for (double e : {-0.2, 0.0, 0.1, 0.5}) {
    SCOPED_TRACE(e);
    const PlanarForces<double> f{1.6e6, e, 0.0, 0.0, 0.0, -400.0};
    const auto d = planar_rhs(s, f, EarthShape::flat, kRe);
    const double tm = 1.6e6 / 8.0e4;
    EXPECT_LT(std::abs(d.speed - tm * std::cos(e)) / tm, 1e-15);
    EXPECT_LT(std::abs(s.speed * d.flight_path_angle - tm * std::sin(e)) / tm, 1e-14);
    EXPECT_LT(std::abs(std::hypot(d.speed, s.speed * d.flight_path_angle) - tm) / tm, 1e-14);
  }
}

}  // namespace

// The globe model (globe_rates, Vinh et al. eqs 2.16-2.21) against Newton's
// law written in Cartesian axes of the Earth-fixed frame:
//   dp/dt = v,   dv/dt = F/m - g e_r - 2 w x v - w x (w x p),
// with p and v rebuilt from (r, latitude, longitude, V, gamma, heading) and
// their rates. The rotating frame's acceleration is the central difference
// of v along the state's own rate vector (h = 1e-3 s: truncation ~1e-9,
// round-off ~V 1e-16 / h ~ 1e-9 m/s^2), so bound 1e-6 m/s^2 plus 1e-7 of
// the acceleration (the truncation grows with it: 4e-8 of 240 m/s^2 at the
// worst of 300 states); the position's round-off is r 1e-16 / h ~ 4e-7 m/s, so
// 1e-5 m/s on the velocity. A sign error in any Coriolis or centrifugal
// term is 1e-3 to 1 m/s^2.
namespace globe_check {
using ascentopt::core::globe_rates;
using ascentopt::core::GlobeState;
using ascentopt::core::plane_holding_side_force;
using V3 = std::array<double, 3>;
V3 add(V3 a, V3 b, double k = 1.0) { return {a[0] + k * b[0], a[1] + k * b[1], a[2] + k * b[2]}; }
V3 cross(V3 a, V3 b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
struct Frame {
  V3 up, east, north;
};
Frame frame(double lat, double lon) {
  return {{std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat)},
          {-std::sin(lon), std::cos(lon), 0.0},
          {-std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon), std::cos(lat)}};
}
// x = (r, lat, lon, V, gamma, heading)
using X = std::array<double, 6>;
V3 position(const X& x) {
  const Frame f = frame(x[1], x[2]);
  return {x[0] * f.up[0], x[0] * f.up[1], x[0] * f.up[2]};
}
V3 velocity(const X& x) {
  const Frame f = frame(x[1], x[2]);
  const double V = x[3], cg = std::cos(x[4]), sg = std::sin(x[4]), ch = std::cos(x[5]), sh = std::sin(x[5]);
  V3 v{0, 0, 0};
  v = add(v, f.up, V * sg);
  v = add(v, f.east, V * cg * ch);
  v = add(v, f.north, V * cg * sh);
  return v;
}
}  // namespace globe_check

TEST(GlobeRates, MatchCartesianNewtonInTheRotatingFrameAtRandomStates) {
  using namespace globe_check;
  std::mt19937 rng(20261217);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double omega = 7.292115e-5;
  for (int trial = 0; trial < 300; ++trial) {
    const double r = kRe + 2e5 * u(rng), lat = (u(rng) - 0.5) * 2.8, lon = (u(rng) - 0.5) * 6.0;
    const double V = 50.0 + 8000.0 * u(rng), gamma = (u(rng) - 0.5) * 2.8, heading = (u(rng) - 0.5) * 6.2;
    const double m = 1e4 + 1e6 * u(rng), thrust = 1e7 * u(rng), eps = (u(rng) - 0.5) * 0.6;
    const double lift = 1e6 * (u(rng) - 0.5), drag = 5e5 * u(rng), side = 2e5 * (u(rng) - 0.5);
    const double g = gravity_at(r);
    const PlanarState<double> s{r, 0.0, V, gamma, m};
    const GlobeState<double> site{lat, lon, heading};
    PlanarState<double> ds = planar_rhs(s, PlanarForces<double>{thrust, eps, lift, drag, g, 0.0}, EarthShape::round, kRe);
    const auto gr = globe_rates(s, site, side, false, omega);
    const X x{r, lat, lon, V, gamma, heading};
    const X xdot{ds.radius, gr.latitude, gr.longitude, ds.speed + gr.speed_rotation, ds.flight_path_angle + gr.path_rotation,
                 gr.heading};
    const double h = 1e-3;
    X xp = x, xm = x;
    for (int i = 0; i < 6; ++i) xp[i] += h * xdot[i], xm[i] -= h * xdot[i];
    const V3 p_rate = add(position(xp), position(xm), -1.0);
    const V3 a_rate = add(velocity(xp), velocity(xm), -1.0);
    const V3 v = velocity(x), p = position(x);
    const Frame f = frame(lat, lon);
    const double cg = std::cos(gamma), sg = std::sin(gamma), ch = std::cos(heading), sh = std::sin(heading);
    const V3 e_v = v[0] == 0 && v[1] == 0 && v[2] == 0 ? v : V3{v[0] / V, v[1] / V, v[2] / V};
    V3 e_n{0, 0, 0};
    e_n = add(add(add(e_n, f.up, cg), f.east, -sg * ch), f.north, -sg * sh);
    V3 e_l{0, 0, 0};
    e_l = add(add(e_l, f.east, -sh), f.north, ch);
    const V3 w{0, 0, omega};
    V3 a{0, 0, 0};
    a = add(a, e_v, (thrust * std::cos(eps) - drag) / m);
    a = add(a, e_n, (thrust * std::sin(eps) + lift) / m);
    a = add(a, e_l, side / m);
    a = add(a, f.up, -g);
    a = add(a, cross(w, v), -2.0);
    a = add(a, cross(w, cross(w, p)), -1.0);
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(p_rate[j] / (2 * h), v[j], 1e-5) << "trial " << trial;
      EXPECT_NEAR(a_rate[j] / (2 * h), a[j], 1e-6 + 1e-7 * std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]))
          << "trial " << trial << " axis " << j;
    }
    // The plane-holding side force cancels the rotation's turn: the heading
    // then turns as the Earth-fixed great circle does, on either path.
    const double hold = plane_holding_side_force(s, site, omega);
    const auto held = globe_rates(s, site, hold, true, omega);
    const auto free = globe_rates(s, site, hold, false, omega);
    EXPECT_NEAR(held.heading, free.heading, 1e-12 * (1.0 + 1.0 / std::abs(cg))) << "trial " << trial;
    EXPECT_NEAR(held.heading, globe_rates(s, site, 0.0, false, 0.0).heading, 1e-15) << "trial " << trial;
    EXPECT_LE(std::abs(hold), m * (2.0 * omega * V + omega * omega * r) * (1.0 + 1e-12));
  }
}

// With no rotation, a due-east heading on the equator stays there: no
// latitude or heading rate, and the longitude advances as planar_rhs's
// range angle (bit for bit: the same product, times cos 0 = 1).
TEST(GlobeRates, EquatorialEastboundFlightWithoutRotationIsThePlanarModel) {
  using ascentopt::core::globe_rates;
  using ascentopt::core::GlobeState;
  const PlanarState<double> s{kRe + 5e4, 0.1, 2500.0, 0.3, 2e5};
  const auto ds = planar_rhs(s, PlanarForces<double>{3e6, 0.05, 1e5, 2e4, gravity_at(s.radius), -700.0}, EarthShape::round, kRe);
  const auto g = globe_rates(s, GlobeState<double>{0.0, 0.0, 0.0}, 0.0, true, 0.0);
  EXPECT_EQ(g.latitude, 0.0);
  EXPECT_EQ(g.heading, 0.0);
  EXPECT_EQ(g.speed_rotation, 0.0);
  EXPECT_EQ(g.path_rotation, 0.0);
  EXPECT_EQ(g.longitude, ds.range_angle);
}
