// Tests for core/orbit.hpp: circular speed sqrt(mu/r) and the impulsive
// circularisation of thesis eqs 77-79:
//   dV = V_circ - V (77), |dV|^2 = Vc^2 + V^2 - 2 Vc V cos(lambda) (78),
//   m_prop = m0 (1 - exp(-|dV|/C)) (79), lambda = flight-path angle gamma.
#include "core/orbit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/gravity.hpp"

namespace {

using ascentopt::core::circular_speed;
using ascentopt::core::circularise;
using ascentopt::core::GravityModel;

constexpr double kMu = 6.67e-11 * 5.97e24;  // thesis G * M_earth, m^3/s^2
constexpr double kRe = 6378137.0;           // m
constexpr double kPi = 3.14159265358979323846;

double rel_err(double got, double want) { return std::abs(got - want) / std::abs(want); }

// Vc = sqrt(mu/r) is the speed whose centripetal acceleration Vc^2/r equals
// eq 46 gravity g0 (Re/r)^2 when mu = g0 Re^2. rel 1e-14: independent
// arithmetic paths, a few roundings each.
TEST(CircularSpeed, CentripetalAccelerationEqualsInverseSquareGravity) {
  GravityModel g;
  g.validate();
  const double mu = g.g0 * g.earth_radius * g.earth_radius;
  for (double h : {0.0, 185000.0, 400000.0, 3.5786e7}) {
    SCOPED_TRACE(h);
    const double r = g.earth_radius + h;
    const double vc = circular_speed(mu, r);
    EXPECT_LT(rel_err(vc * vc / r, g.at(h)), 1e-14);
  }
  // Spot value: thesis mu at 185 km is 7.79 km/s to 3 digits (rel 1e-3).
  EXPECT_NEAR(circular_speed(kMu, kRe + 185000.0), 7790.0, 7.8);
}

// eq 78 at V = Vc, gamma = 0: no burn. The law of cosines then cancels
// exactly (vc*vc + vc*vc and 2*vc*vc round to the same double), so dV, the
// propellant and the mass change are exactly zero.
TEST(Circularise, NoBurnWhenAlreadyCircular) {
  const double r = kRe + 185000.0;
  const double vc = circular_speed(kMu, r);
  const auto burn = circularise(kMu, r, vc, 0.0, 5000.0, 4200.0);
  EXPECT_EQ(burn.circular_speed, vc);
  EXPECT_EQ(burn.delta_v, 0.0);
  EXPECT_EQ(burn.propellant, 0.0);
  EXPECT_EQ(burn.final_mass, 5000.0);
}

// eq 78 with lambda = 90 deg (vertical flight): the circular velocity is
// perpendicular, dV = sqrt(Vc^2 + V^2). rel 1e-15 relative to dV: cos(pi/2)
// rounds to 6e-17, contributing ~1e-16 relative.
TEST(Circularise, VerticalFlightNeedsPythagoreanDeltaV) {
  const double r = kRe + 300000.0;
  const double vc = circular_speed(kMu, r);
  for (double v : {0.0, 500.0, 3000.0, 7000.0}) {
    SCOPED_TRACE(v);
    const auto burn = circularise(kMu, r, v, kPi / 2.0, 1000.0, 3000.0);
    EXPECT_LT(rel_err(burn.delta_v, std::sqrt(vc * vc + v * v)), 1e-15);
  }
}

// eq 77 as a vector difference: with e_h horizontal and e_r up,
// dV = Vc e_h - V (cos g e_h + sin g e_r), so |dV| = hypot(Vc - V cos g, V sin g);
// random states, gamma in +-60 deg. rel 1e-9: the law-of-cosines form loses
// ~eps V^2 / dV^2 relative; dV >= 50 m/s here keeps that below 1e-10.
TEST(Circularise, DeltaVMatchesVectorDifferenceAtRandomStates) {
  std::mt19937 rng(78);
  std::uniform_real_distribution<double> alt(1.0e5, 5.0e5), speed(2000.0, 9000.0), gam(-kPi / 3, kPi / 3);
  int checked = 0;
  for (int i = 0; i < 500; ++i) {
    const double r = kRe + alt(rng), v = speed(rng), g = gam(rng);
    const double vc = circular_speed(kMu, r);
    const double want = std::hypot(vc - v * std::cos(g), v * std::sin(g));
    if (want < 50.0) continue;
    ++checked;
    const auto burn = circularise(kMu, r, v, g, 1.0e4, 3000.0);
    EXPECT_LT(rel_err(burn.delta_v, want), 1e-9) << "r=" << r << " v=" << v << " g=" << g;
  }
  EXPECT_GT(checked, 400);
}

// eq 78 is even in lambda and, at gamma = 0, gives |Vc - V| on either side of
// Vc (a retro burn when too fast). dV = 1 m/s checks the small-burn end:
// cancellation error ~4 eps Vc^2 / (2 dV) ~ 1.4e-8 m/s, so rel 1e-7.
TEST(Circularise, HorizontalFlightNeedsSpeedDifferenceEitherSide) {
  const double r = kRe + 200000.0;
  const double vc = circular_speed(kMu, r);
  for (double dv : {-1500.0, -1.0, 1.0, 250.0}) {
    SCOPED_TRACE(dv);
    EXPECT_LT(rel_err(circularise(kMu, r, vc + dv, 0.0, 1.0, 3000.0).delta_v, std::abs(dv)), 1e-7);
  }
  const auto up = circularise(kMu, r, 7000.0, 0.2, 1.0, 3000.0);
  const auto down = circularise(kMu, r, 7000.0, -0.2, 1.0, 3000.0);
  EXPECT_EQ(up.delta_v, down.delta_v);
}

// eq 79 (rocket equation): m_f = m0 exp(-dV/C), m_prop = m0 - m_f, hence
// C ln(m0/m_f) = dV (Tsiolkovsky) and m_prop + m_f = m0, for a ~390 m/s
// burn. rel 1e-12: ln of a ratio near 1.1 amplifies roundings ~10x.
TEST(Circularise, PropellantFollowsRocketEquation) {
  const double r = kRe + 185000.0;
  const double m0 = 140000.0, c = 4169.0;  // Saturn V S-IVB-like: J-2 Isp ~425 s
  const auto burn = circularise(kMu, r, 7400.0, 0.01, m0, c);
  ASSERT_GT(burn.delta_v, 300.0);
  EXPECT_LT(rel_err(burn.final_mass, m0 * std::exp(-burn.delta_v / c)), 1e-14);
  EXPECT_LT(rel_err(c * std::log(m0 / burn.final_mass), burn.delta_v), 1e-12);
  EXPECT_LT(rel_err(burn.propellant + burn.final_mass, m0), 1e-15);
  EXPECT_LT(rel_err(burn.propellant, m0 * (1.0 - std::exp(-burn.delta_v / c))), 1e-12);
  EXPECT_GT(burn.propellant, 0.0);
}

// Perigee and apogee from vis-viva and the angular momentum: a circular
// state gives its own altitude twice; states anywhere on an ellipse built
// from chosen apsides (radius r(nu) = p / (1 + e cos nu), speed from
// vis-viva, flight-path angle tan(gamma) = e sin nu / (1 + e cos nu)) give
// those apsides back. 1e-6 m: a few roundings on 7e6 m.
TEST(ApsisAltitudes, RecoverTheApsesOfAKnownEllipse) {
  using ascentopt::core::apsis_altitudes;
  const double r = kRe + 200000.0;
  const auto circ = apsis_altitudes(kMu, kRe, r, circular_speed(kMu, r), 0.0);
  EXPECT_NEAR(circ.perigee, 200000.0, 1e-6);
  EXPECT_NEAR(circ.apogee, 200000.0, 1e-6);
  const double rp = kRe + 171000.0, ra = kRe + 950000.0;
  const double a = (rp + ra) / 2, e = (ra - rp) / (ra + rp), p = a * (1 - e * e);
  for (double nu : {0.0, 0.7, 2.0, kPi, 4.5}) {
    const double rr = p / (1 + e * std::cos(nu));
    const double v = std::sqrt(kMu * (2 / rr - 1 / a));
    const double gamma = std::atan2(e * std::sin(nu), 1 + e * std::cos(nu));
    const auto ap = apsis_altitudes(kMu, kRe, rr, v, gamma);
    EXPECT_NEAR(ap.perigee, 171000.0, 1e-6) << nu;
    EXPECT_NEAR(ap.apogee, 950000.0, 1e-6) << nu;
  }
  EXPECT_TRUE(std::isinf(apsis_altitudes(kMu, kRe, r, 1.5 * std::sqrt(2 * kMu / r), 0.0).apogee));  // escape
}

}  // namespace
