// Tests for core/dynamics.hpp: the planar point-mass equations (continuous
// form of thesis eqs 41-46):
//   dr = V sin g, dphi = V cos g / r (flat Earth: / Re),
//   dV = (T cos eps - D)/m - g sin g,
//   dg = (T sin eps + L)/(m V) - (g/V - V/r) cos g   (no V/r on a flat Earth),
//   dm = mass_rate.
#include "core/dynamics.hpp"

#include <gtest/gtest.h>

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
