// Cartesian state <-> classical orbital elements (core/orbital_elements.hpp):
// a published worked example, orbits whose elements are known by
// construction, round trips, and the jet derivatives the terminal
// constraints of the 3-D launch NLP use, against central differences.
#include "core/orbital_elements.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "optim/jet.hpp"

namespace {
using namespace ascentopt;
using core::kDegToRad;
using core::OrbitalElements;
using core::Vec3T;

constexpr double kMuEarth = 3.986012e14;

TEST(OrbitalElements, ValladoExample2_5) {
  // Vallado, Fundamentals of Astrodynamics and Applications (4th ed.),
  // Example 2-5 (RV2COE): r = (6524.834, 6862.875, 6448.296) km,
  // v = (4.901327, 5.533756, -1.976341) km/s, mu = 398600.4418 km^3/s^2 give
  // a = 36127.343 km, e = 0.832853, i = 87.870, Omega = 227.898,
  // omega = 53.38, nu = 92.335 deg. Tolerances: half a unit of the last
  // printed digit, except a, which the input's rounding (1e-6 km/s on v)
  // moves by up to 2 a^2 |v| dv / mu = 0.04 km at e = 0.83, and i, taken to
  // the 0.01 deg the example's inclination resolves.
  const Vec3T<double> r{6524.834, 6862.875, 6448.296}, v{4.901327, 5.533756, -1.976341};
  const OrbitalElements<double> el = core::cartesian_to_elements(r, v, 398600.4418);
  EXPECT_NEAR(el.semi_major_axis, 36127.343, 0.05);
  EXPECT_NEAR(el.eccentricity, 0.832853, 5e-7);
  EXPECT_NEAR(el.inclination / kDegToRad, 87.87, 5e-3);
  EXPECT_NEAR(el.raan / kDegToRad, 227.898, 5e-4);
  EXPECT_NEAR(el.argument_of_periapsis / kDegToRad, 53.38, 5e-3);
  EXPECT_NEAR(el.true_anomaly / kDegToRad, 92.335, 5e-4);
}

TEST(OrbitalElements, OrbitsKnownByConstruction) {
  // Circular equatorial at 7000 km: a = r, e = 0, i = 0 (round-off 1e-15).
  {
    const double r0 = 7.0e6, vc = std::sqrt(kMuEarth / r0);
    const OrbitalElements<double> el = core::cartesian_to_elements<double>({r0, 0, 0}, {0, vc, 0}, kMuEarth);
    EXPECT_NEAR(el.semi_major_axis / r0, 1.0, 1e-14);
    EXPECT_LT(el.eccentricity, 1e-14);
    EXPECT_NEAR(el.inclination, 0.0, 1e-15);
  }
  // Polar, retrograde equatorial, and the perigee of Betts' Delta III target
  // (r_p = a (1 - e), v_p = sqrt(mu (1 + e) / r_p), vis-viva).
  {
    const double r0 = 7.0e6, vc = std::sqrt(kMuEarth / r0);
    const OrbitalElements<double> polar = core::cartesian_to_elements<double>({r0, 0, 0}, {0, 0, vc}, kMuEarth);
    EXPECT_NEAR(polar.inclination, core::kPi / 2, 1e-14);
    EXPECT_NEAR(polar.raan, 0.0, 1e-14);  // the node is where it crosses the equator northward: +x
    const OrbitalElements<double> retro = core::cartesian_to_elements<double>({r0, 0, 0}, {0, -vc, 0}, kMuEarth);
    EXPECT_NEAR(retro.inclination, core::kPi, 1e-14);
  }
  {
    const double a = 24361140.0, e = 0.7308, rp = a * (1 - e), vp = std::sqrt(kMuEarth * (1 + e) / rp);
    // In the x-y plane, perigee on +x, prograde: i = 0 is degenerate for the
    // node, so tilt about x by 28.5 deg: the node is +x (Omega = 0), the
    // periapsis at the node (omega = 0), nu = 0.
    const double ci = std::cos(28.5 * kDegToRad), si = std::sin(28.5 * kDegToRad);
    const OrbitalElements<double> el = core::cartesian_to_elements<double>({rp, 0, 0}, {0, vp * ci, vp * si}, kMuEarth);
    EXPECT_NEAR(el.semi_major_axis / a, 1.0, 1e-13);
    EXPECT_NEAR(el.eccentricity, e, 1e-13);
    EXPECT_NEAR(el.inclination, 28.5 * kDegToRad, 1e-13);
    EXPECT_NEAR(std::remainder(el.raan, 2 * core::kPi), 0.0, 1e-13);
    EXPECT_NEAR(std::remainder(el.argument_of_periapsis, 2 * core::kPi), 0.0, 1e-12);
    EXPECT_NEAR(std::remainder(el.true_anomaly, 2 * core::kPi), 0.0, 1e-12);
  }
}

TEST(OrbitalElements, RoundTrip) {
  // Elements -> state -> elements for orbits in every quadrant of the angles
  // (including the Delta III target) and an e near 0 and near 1; the
  // tolerances are a few hundred ulps of the state magnitudes.
  const std::vector<OrbitalElements<double>> cases = {
      {24361140.0, 0.7308, 28.5 * kDegToRad, 269.8 * kDegToRad, 130.5 * kDegToRad, 0.3},
      {7.0e6, 0.001, 51.6 * kDegToRad, 10.0 * kDegToRad, 200.0 * kDegToRad, 4.0},
      {4.2164e7, 0.2, 98.0 * kDegToRad, 350.0 * kDegToRad, 300.0 * kDegToRad, 2.5},
      {2.6e7, 0.95, 120.0 * kDegToRad, 170.0 * kDegToRad, 5.0 * kDegToRad, 6.0},
  };
  for (const auto& in : cases) {
    const core::CartesianState s = core::elements_to_cartesian(in, kMuEarth);
    const OrbitalElements<double> out = core::cartesian_to_elements(s.position, s.velocity, kMuEarth);
    EXPECT_NEAR(out.semi_major_axis / in.semi_major_axis, 1.0, 1e-12);
    EXPECT_NEAR(out.eccentricity, in.eccentricity, 1e-12);
    EXPECT_NEAR(out.inclination, in.inclination, 1e-12);
    EXPECT_NEAR(core::angle_difference(out.raan, in.raan), 0.0, 1e-12);
    // omega and nu are each as good as the eccentricity vector's direction:
    // round-off / e (1e-9 for e = 0.001).
    EXPECT_NEAR(core::angle_difference(out.argument_of_periapsis, in.argument_of_periapsis), 0.0, 1e-12 / in.eccentricity);
    EXPECT_NEAR(core::angle_difference(out.true_anomaly, in.true_anomaly), 0.0, 1e-12 / in.eccentricity);
  }
}

TEST(OrbitalElements, AngleDifferenceWrapsAcrossTheSeam) {
  EXPECT_NEAR(core::angle_difference(0.01, 2 * core::kPi - 0.01), 0.02, 1e-15);
  EXPECT_NEAR(core::angle_difference(2 * core::kPi - 0.01, 0.01), -0.02, 1e-15);
  EXPECT_NEAR(core::wrap_two_pi(-0.5), 2 * core::kPi - 0.5, 1e-15);
  // smooth_atan2 is atan2 in all four quadrants and on both sides of |y| = |x|.
  for (double y : {-2.0, -0.5, 0.0, 0.5, 2.0})
    for (double x : {-2.0, -0.5, 0.5, 2.0}) EXPECT_NEAR(core::smooth_atan2(y, x), std::atan2(y, x), 1e-15);
}

TEST(OrbitalElements, JetDerivativesMatchCentralDifferences) {
  // Gradient and Hessian of every element with respect to (r, v) at a point
  // of the Delta III target orbit (canonical units, mu = 1). Steps of 1e-5:
  // central-difference truncation ~1e-10 relative on these O(1) functions,
  // round-off ~1e-11; tolerance 1e-7 on the gradient and 1e-5 on the Hessian
  // (differences of the exact jet gradient).
  using J = optim::Jet<6>;
  OrbitalElements<double> target{24361140.0 / 6378145.0, 0.7308, 28.5 * kDegToRad, 269.8 * kDegToRad,
                                 130.5 * kDegToRad, 0.4};
  const core::CartesianState s = core::elements_to_cartesian(target, 1.0);
  double x[6] = {s.position[0], s.position[1], s.position[2], s.velocity[0], s.velocity[1], s.velocity[2]};
  auto values = [](const double* y) {
    const OrbitalElements<double> el =
        core::cartesian_to_elements<double>({y[0], y[1], y[2]}, {y[3], y[4], y[5]}, 1.0);
    return std::array<double, 6>{el.semi_major_axis, el.eccentricity, el.inclination, el.raan, el.argument_of_periapsis,
                                 el.true_anomaly};
  };
  auto jets = [](const double* y) {
    std::array<J, 6> v;
    for (int i = 0; i < 6; ++i) v[i] = J::variable(y[i], i);
    const OrbitalElements<J> el = core::cartesian_to_elements<J>({v[0], v[1], v[2]}, {v[3], v[4], v[5]}, 1.0);
    return std::array<J, 6>{el.semi_major_axis, el.eccentricity, el.inclination, el.raan, el.argument_of_periapsis,
                            el.true_anomaly};
  };
  const std::array<J, 6> exact = jets(x);
  const std::array<double, 6> v0 = values(x);
  const double h = 1e-5;
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(exact[k].v, v0[k], 1e-14 * (1 + std::abs(v0[k])));
  for (int i = 0; i < 6; ++i) {
    double xp[6], xm[6];
    std::copy(x, x + 6, xp);
    std::copy(x, x + 6, xm);
    xp[i] += h;
    xm[i] -= h;
    const std::array<double, 6> fp = values(xp), fm = values(xm);
    const std::array<J, 6> jp = jets(xp), jm = jets(xm);
    for (int k = 0; k < 6; ++k) {
      const double fd = core::angle_difference(fp[k], fm[k]) / (2 * h);
      EXPECT_NEAR(exact[k].g[i], fd, 1e-7 * (1.0 + std::abs(fd))) << "element " << k << " d/dx" << i;
      for (int j = 0; j < 6; ++j) {
        const double hd = (jp[k].g[j] - jm[k].g[j]) / (2 * h);
        EXPECT_NEAR(exact[k].h(i, j), hd, 1e-5 * (1.0 + std::abs(hd))) << "element " << k << " d2/dx" << i << "dx" << j;
      }
    }
  }
}

}  // namespace
