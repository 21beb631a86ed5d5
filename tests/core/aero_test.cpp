// Tests of core/aero.hpp against the thesis equations (section 4.2.5, eqs
// 55-75; Appendix A MPMF/PMF/Btbm; Appendix B) and standard gas-dynamics
// tables (NACA 1135 values for gamma = 1.4).
#include "core/aero.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace aerotest {

// Minimal forward-mode dual number: proves the models instantiate for a
// non-double scalar and that the implicit-solve derivatives are right.
struct Dual {
  double v = 0.0;
  double d = 0.0;
  Dual() = default;
  Dual(double value, double deriv = 0.0) : v(value), d(deriv) {}  // NOLINT: implicit on purpose
};
inline double value_of(const Dual& x) { return x.v; }
inline Dual operator-(const Dual& a) { return {-a.v, -a.d}; }
inline Dual operator+(const Dual& a, const Dual& b) { return {a.v + b.v, a.d + b.d}; }
inline Dual operator-(const Dual& a, const Dual& b) { return {a.v - b.v, a.d - b.d}; }
inline Dual operator*(const Dual& a, const Dual& b) { return {a.v * b.v, a.d * b.v + a.v * b.d}; }
inline Dual operator/(const Dual& a, const Dual& b) { return {a.v / b.v, (a.d * b.v - a.v * b.d) / (b.v * b.v)}; }
inline Dual sqrt(const Dual& a) { const double s = std::sqrt(a.v); return {s, a.d / (2.0 * s)}; }
inline Dual sin(const Dual& a) { return {std::sin(a.v), a.d * std::cos(a.v)}; }
inline Dual cos(const Dual& a) { return {std::cos(a.v), -a.d * std::sin(a.v)}; }
inline Dual tan(const Dual& a) { const double t = std::tan(a.v); return {t, a.d * (1.0 + t * t)}; }
inline Dual atan(const Dual& a) { return {std::atan(a.v), a.d / (1.0 + a.v * a.v)}; }
inline Dual asin(const Dual& a) { return {std::asin(a.v), a.d / std::sqrt(1.0 - a.v * a.v)}; }
inline Dual pow(const Dual& a, double e) { return {std::pow(a.v, e), a.d * e * std::pow(a.v, e - 1.0)}; }

}  // namespace aerotest

namespace {

using namespace ascentopt::core;
using aerotest::Dual;

constexpr double kGamma = 1.4;

AeroOptions linearised() {
  AeroOptions o;
  o.wing = WingModel::linearised;
  return o;
}

AeroOptions shock_expansion(PrandtlMeyerInverse inv = PrandtlMeyerInverse::exact) {
  AeroOptions o;
  o.wing = WingModel::shock_expansion;
  o.pm_inverse = inv;
  return o;
}

// Eq 66 at M = 2: the tabulated value is 26.38 deg (NACA 1135). Tolerance
// 0.005 deg: the table is rounded to 0.01 deg.
TEST(PrandtlMeyer, MachTwoMatchesTable) {
  EXPECT_NEAR(prandtl_meyer(2.0, kGamma) * kRadToDeg, 26.38, 0.005);
  EXPECT_DOUBLE_EQ(prandtl_meyer(1.0, kGamma), 0.0);
}

// Eq 66 domain: M >= 1; NaN rejected. No tolerance (exception test).
TEST(PrandtlMeyer, RejectsSubsonicAndNaN) {
  EXPECT_THROW(prandtl_meyer(0.99, kGamma), ModelDomainError);
  EXPECT_THROW(prandtl_meyer(std::nan(""), kGamma), ModelDomainError);
}

// Inverse of eq 66 round-trips M -> nu -> M over 1.01..30 to 1e-10 relative,
// and the nu residual is below 1e-13 rad (the solver's contract). Double
// rounding in eq 66 is ~1e-16 rad, so these leave a wide margin while still
// catching a sloppy iteration.
TEST(InversePrandtlMeyer, RoundTripsOverFlightRange) {
  for (int i = 0; i <= 400; ++i) {
    const double mach = 1.01 * std::pow(30.0 / 1.01, i / 400.0);
    const double nu = prandtl_meyer(mach, kGamma);
    const double back = inverse_prandtl_meyer(nu, kGamma);
    EXPECT_NEAR(back, mach, 1e-10 * mach) << "M=" << mach;
    EXPECT_LT(std::fabs(prandtl_meyer(back, kGamma) - nu), 1e-13) << "M=" << mach;
  }
  // Far tail, up to nu just short of nu_max, and M near 1.
  for (const double mach : {1.0001, 1.001, 50.0, 200.0, 1000.0}) {
    EXPECT_NEAR(inverse_prandtl_meyer(prandtl_meyer(mach, kGamma), kGamma), mach, 1e-9 * mach) << mach;
  }
  EXPECT_DOUBLE_EQ(inverse_prandtl_meyer(0.0, kGamma), 1.0);
}

// The same contract for gases other than air (the test above is gamma
// 1.4 alone), from a near-monatomic 1.67 to a hot 1.1.
TEST(InversePrandtlMeyer, RoundTripsForOtherGases) {
  for (const double gamma : {1.1, 1.25, 1.3, 1.4, 1.67}) {
    for (int i = 0; i <= 200; ++i) {
      const double mach = 1.01 * std::pow(30.0 / 1.01, i / 200.0);
      const double nu = prandtl_meyer(mach, gamma);
      const double back = inverse_prandtl_meyer(nu, gamma);
      EXPECT_NEAR(back, mach, 1e-10 * mach) << "gamma " << gamma << " M=" << mach;
      EXPECT_LT(std::fabs(prandtl_meyer(back, gamma) - nu), 1e-13) << "gamma " << gamma << " M=" << mach;
    }
  }
}

// Inverse domain: 0 <= nu < nu_max = (sqrt((g+1)/(g-1)) - 1) pi/2
// (130.454 deg for gamma 1.4). Exception test.
TEST(InversePrandtlMeyer, RejectsOutsideRange) {
  const double nu_max = (std::sqrt((kGamma + 1.0) / (kGamma - 1.0)) - 1.0) * kPi / 2.0;
  EXPECT_NEAR(nu_max * kRadToDeg, 130.454, 1e-3);
  EXPECT_THROW(inverse_prandtl_meyer(-1e-6, kGamma), ModelDomainError);
  EXPECT_THROW(inverse_prandtl_meyer(nu_max, kGamma), ModelDomainError);
  EXPECT_THROW(inverse_prandtl_meyer(nu_max + 1e-9, kGamma), ModelDomainError);
  EXPECT_THROW(inverse_prandtl_meyer(std::nan(""), kGamma), ModelDomainError);
}

// Eq 69 weak root at M = 2, theta = 10 deg: 39.31 deg in the oblique-shock
// charts/tables. Tolerance 0.01 deg: table rounding. Also the eq 69 residual
// in tan(theta) meets the 1e-13 contract.
TEST(ObliqueShockTest, WeakRootMachTwoTenDegrees) {
  const double theta = 10.0 * kDegToRad;
  const ObliqueShock<double> s = weak_oblique_shock(2.0, theta, kGamma);
  EXPECT_FALSE(s.detached);
  EXPECT_NEAR(s.beta * kRadToDeg, 39.31, 0.01);
  const double m2 = 4.0;
  const double rhs = 2.0 / std::tan(s.beta) * (m2 * std::sin(s.beta) * std::sin(s.beta) - 1.0) /
                     (m2 * (kGamma + std::cos(2.0 * s.beta)) + 2.0);
  EXPECT_LT(std::fabs(rhs - std::tan(theta)), 1e-13);
}

// Eq 69 residual < 1e-13 over a grid of Mach and theta up to 99.9% of
// theta_max (near theta_max the root is ill-conditioned, so this exercises
// the bracketed fallback). theta = 0 gives the Mach angle asin(1/M) to
// rounding (1e-15).
TEST(ObliqueShockTest, ResidualSmallEverywhereAttached) {
  for (const double mach : {1.05, 1.3, 2.0, 5.0, 10.0, 30.0}) {
    const double tmax = max_deflection_angle(mach, kGamma);
    for (const double frac : {1e-6, 0.01, 0.3, 0.7, 0.95, 0.999}) {
      const double theta = frac * tmax;
      const ObliqueShock<double> s = weak_oblique_shock(mach, theta, kGamma);
      ASSERT_FALSE(s.detached);
      const double m2 = mach * mach;
      const double rhs = 2.0 / std::tan(s.beta) * (m2 * std::sin(s.beta) * std::sin(s.beta) - 1.0) /
                         (m2 * (kGamma + std::cos(2.0 * s.beta)) + 2.0);
      EXPECT_LT(std::fabs(rhs - std::tan(theta)), 1e-13) << mach << " " << frac;
      EXPECT_GT(s.beta, std::asin(1.0 / mach));
    }
    EXPECT_NEAR(weak_oblique_shock(mach, 0.0, kGamma).beta, std::asin(1.0 / mach), 1e-15);
  }
}

// Appendix B closed form: theta_max(M = 2) = 22.97 deg (tables). Tolerance
// 0.01 deg: table rounding. It is a maximum of eq 69: nearby beta give less.
TEST(ObliqueShockTest, MaxDeflectionMachTwo) {
  EXPECT_NEAR(max_deflection_angle(2.0, kGamma) * kRadToDeg, 22.97, 0.01);
  // Detachment angle is tiny near M = 1 and tends to 45.58 deg as M -> inf.
  EXPECT_NEAR(max_deflection_angle(1.0, kGamma), 0.0, 1e-7);
  EXPECT_NEAR(max_deflection_angle(1e4, kGamma) * kRadToDeg, 45.58, 0.01);
  const double tmax = max_deflection_angle(2.0, kGamma);
  const ObliqueShock<double> at_max = weak_oblique_shock(2.0, tmax, kGamma);
  for (const double db : {-1e-3, 1e-3}) {
    const double b = at_max.beta + db;
    const double rhs = 2.0 / std::tan(b) * (4.0 * std::sin(b) * std::sin(b) - 1.0) /
                       (4.0 * (kGamma + std::cos(2.0 * b)) + 2.0);
    EXPECT_LT(std::atan(rhs), tmax);
  }
}

// Btbm: theta >= theta_max flags a detached shock and pins beta to beta at
// theta_max (64.67 deg at M = 2). Tolerance 0.01 deg: table rounding.
TEST(ObliqueShockTest, DetachmentFlagged) {
  const ObliqueShock<double> s = weak_oblique_shock(2.0, 25.0 * kDegToRad, kGamma);
  EXPECT_TRUE(s.detached);
  EXPECT_NEAR(s.beta * kRadToDeg, 64.67, 0.01);
  EXPECT_THROW(weak_oblique_shock(2.0, -0.1, kGamma), ModelDomainError);
}

// MPMF vs the exact inverse of eq 66. The thesis claims errors below 1%;
// measured (dense sweep in nu, gamma 1.4) the claim holds only in patches:
//   worst over M in [1.3, 30]   : 3.94% (M ~ 1.85, segment 1) -> bound 4.0%
//   worst over M in [1.01, 1.3] : 15.8% at M = 1.01 (the first exponential
//                                 gives 1.169 at nu = 0)      -> bound 16%
//   just above each breakpoint the fit jumps: -3.8% at M = 5+
//   below 1% e.g. for M in [25.0, 30] and [10.24, 14.84].
// Bounds are the measured worst plus rounding of the report, so a change in
// the fit coefficients shows up.
TEST(ThesisFit, ErrorAgainstExactInverse) {
  auto worst_relative_error = [](double m_lo, double m_hi) {
    const double nu_lo = prandtl_meyer(m_lo, kGamma);
    const double nu_hi = prandtl_meyer(m_hi, kGamma);
    double worst = 0.0;
    for (int i = 0; i <= 20000; ++i) {
      const double nu = nu_lo + (nu_hi - nu_lo) * i / 20000.0;
      const double exact = inverse_prandtl_meyer(nu, kGamma);
      worst = std::fmax(worst, std::fabs(inverse_prandtl_meyer_thesis_fit(nu) - exact) / exact);
    }
    return worst;
  };
  const double worst_flight = worst_relative_error(1.3, 30.0);
  EXPECT_GT(worst_flight, 0.01) << "thesis '<1%' claim unexpectedly holds";
  EXPECT_LT(worst_flight, 0.040);
  EXPECT_LT(worst_relative_error(1.01, 1.3), 0.160);
  EXPECT_LT(worst_relative_error(25.01, 29.98), 0.01);
  EXPECT_LT(worst_relative_error(10.24, 14.84), 0.01);
  // Breakpoint discontinuity at nu(M = 5) = 76.9202 deg.
  const double below = inverse_prandtl_meyer_thesis_fit(76.9202 * kDegToRad);
  const double above = inverse_prandtl_meyer_thesis_fit(76.9203 * kDegToRad);
  EXPECT_NEAR(below, 5.0, 0.01);
  EXPECT_NEAR((above - below) / below, -0.038, 0.001);
}

// MPMF domain: the thesis STOPs for nu < 0 or nu > 130.45 deg.
TEST(ThesisFit, RejectsOutsideRange) {
  EXPECT_THROW(inverse_prandtl_meyer_thesis_fit(-1e-9), ModelDomainError);
  EXPECT_THROW(inverse_prandtl_meyer_thesis_fit(130.46 * kDegToRad), ModelDomainError);
  EXPECT_NO_THROW(inverse_prandtl_meyer_thesis_fit(130.44 * kDegToRad));
}

// Eqs 55-62 and the transonic interpolation, linearised model, against the
// closed forms written out here. Tolerance 1e-12 relative: same arithmetic,
// different order.
TEST(WingLinearised, ClosedFormsInEachRegime) {
  const double a = 3.0 * kDegToRad;
  const double ad = 3.0;
  const AeroOptions o = linearised();
  auto near = [](double got, double want) { EXPECT_NEAR(got, want, 1e-12 * (1.0 + std::fabs(want))); };

  WingCoefficients<double> c = wing_coefficients(0.2, a, o);  // eqs 55, 59
  near(c.lift, 0.11 * ad);
  near(c.drag, 0.008 * ad);

  c = wing_coefficients(0.5, a, o);  // eqs 56, 60
  near(c.lift, 0.11 * ad / std::sqrt(1.0 - 0.25));
  near(c.drag, 0.008 * ad);

  const double cl07 = 0.11 * ad / std::sqrt(1.0 - 0.49);
  c = wing_coefficients(0.85, a, o);  // halfway 0.7 -> 1.0
  near(c.lift, 0.5 * cl07);
  near(c.drag, 0.5 * 0.008 * ad + 0.5 * 0.2);

  c = wing_coefficients(1.0, a, o);  // eqs 57, 61
  near(c.lift, 0.0);
  near(c.drag, 0.2);

  const double r13 = std::sqrt(1.3 * 1.3 - 1.0);
  c = wing_coefficients(1.15, a, o);  // halfway 1.0 -> 1.3
  near(c.lift, 0.5 * 4.0 * a / r13);
  near(c.drag, 0.5 * 0.2 + 0.5 * 4.0 * a * a / r13);

  for (const double mach : {1.3, 3.0, 8.0}) {  // eqs 58, 62
    c = wing_coefficients(mach, a, o);
    near(c.lift, 4.0 * a / std::sqrt(mach * mach - 1.0));
    near(c.drag, 4.0 * a * a / std::sqrt(mach * mach - 1.0));
    EXPECT_FALSE(c.shock_detached);
  }
}

// Zero-incidence rule of Drag_Model: Cdw = 0 for |alpha| < 1e-5 rad in every
// regime, including the sonic 0.2 (eq 61); just above the threshold the 0.2
// applies. Exact comparisons (assigned constants).
TEST(WingLinearised, ZeroIncidenceHasNoWingDrag) {
  for (const AeroOptions& o : {linearised(), shock_expansion()}) {
    for (const double mach : {0.1, 0.5, 0.8, 1.0, 1.2, 2.0, 6.0}) {
      EXPECT_EQ(wing_coefficients(mach, 0.0, o).drag, 0.0) << mach;
      EXPECT_EQ(wing_coefficients(mach, 0.9e-5, o).drag, 0.0) << mach;
    }
    EXPECT_DOUBLE_EQ(wing_coefficients(1.0, 2e-5, o).drag, 0.2);
    EXPECT_DOUBLE_EQ(wing_coefficients(1.0, 0.0, o).lift, 0.0);
  }
}

// Eqs 66-75 tend to eqs 58/62 for small alpha (Ackeret limit). Tolerance 2%
// as specified for the comparison; measured 0.03% at M = 5, alpha = 0.5 deg
// (the second-order Busemann terms of the two surfaces cancel on a flat
// plate, so the gap is third order).
TEST(WingShockExpansion, TendsToLinearisedAtSmallAlpha) {
  const double mach = 5.0;
  const double a = 0.5 * kDegToRad;
  const WingCoefficients<double> c = wing_coefficients(mach, a, shock_expansion());
  const double root = std::sqrt(mach * mach - 1.0);
  EXPECT_NEAR(c.lift / (4.0 * a / root), 1.0, 0.02);
  EXPECT_NEAR(c.drag / (4.0 * a * a / root), 1.0, 0.02);
  EXPECT_FALSE(c.shock_detached);
}

// Shock-expansion at M = 3, alpha = 10 deg against an independent
// bisection-based evaluation of eqs 66-75 (Python, double): region 2
// nu = 49.757 + 10 deg -> M2 = 3.57829, p2/p1 = 0.431148; region 3
// beta = 27.3827 deg, Mn = 1.379795, p3/p1 = 2.054472; Cl = 0.253756,
// Cd = 0.0447440 (tables: M2 ~ 3.58, p3/p1 ~ 2.05). Tolerance 1e-5
// relative: the reference is quoted to 6 digits.
TEST(WingShockExpansion, MachThreeTenDegrees) {
  const WingCoefficients<double> c = wing_coefficients(3.0, 10.0 * kDegToRad, shock_expansion());
  EXPECT_NEAR(c.lift, 0.253756, 1e-5 * 0.253756);
  EXPECT_NEAR(c.drag, 0.0447440, 1e-5 * 0.0447440);
}

// Detachment propagates from weak_oblique_shock (Btbm) to the wing result.
TEST(WingShockExpansion, DetachmentReported) {
  EXPECT_TRUE(wing_coefficients(2.0, 25.0 * kDegToRad, shock_expansion()).shock_detached);
  EXPECT_TRUE(wing_coefficients(2.0, -25.0 * kDegToRad, shock_expansion()).shock_detached);
  EXPECT_FALSE(wing_coefficients(2.0, 20.0 * kDegToRad, shock_expansion()).shock_detached);
  // Linearised theory has no shock to detach.
  EXPECT_FALSE(wing_coefficients(2.0, 25.0 * kDegToRad, linearised()).shock_detached);
}

// Symmetric flat plate: lift odd, drag even in alpha, in every regime and
// both wing models. Exact (sign is restored after evaluating at |alpha|).
TEST(WingSymmetry, LiftOddDragEven) {
  for (const AeroOptions& o : {linearised(), shock_expansion(), shock_expansion(PrandtlMeyerInverse::thesis_fit)}) {
    for (const double mach : {0.2, 0.5, 0.85, 1.0, 1.15, 1.5, 3.0, 8.0}) {
      for (const double deg : {0.5, 3.0, 8.0}) {
        const double a = deg * kDegToRad;
        const WingCoefficients<double> p = wing_coefficients(mach, a, o);
        const WingCoefficients<double> n = wing_coefficients(mach, -a, o);
        EXPECT_EQ(n.lift, -p.lift) << mach << " " << deg;
        EXPECT_EQ(n.drag, p.drag) << mach << " " << deg;
      }
    }
  }
}

// Transonic interpolation joins its neighbours: continuous at M = 0.7, 1.0
// and 1.3 for both wing models. Tolerance 1e-6 for a +-1e-9 step in Mach:
// the slopes are O(1) so a continuous curve moves ~1e-9; a jump would be
// O(0.01) or more.
TEST(WingTransonic, ContinuousAtBandEdges) {
  const double a = 3.0 * kDegToRad;
  for (const AeroOptions& o : {linearised(), shock_expansion()}) {
    for (const double edge : {0.7, 1.0, 1.3}) {
      const WingCoefficients<double> lo = wing_coefficients(edge - 1e-9, a, o);
      const WingCoefficients<double> at = wing_coefficients(edge, a, o);
      const WingCoefficients<double> hi = wing_coefficients(edge + 1e-9, a, o);
      EXPECT_NEAR(lo.lift, at.lift, 1e-6) << edge;
      EXPECT_NEAR(hi.lift, at.lift, 1e-6) << edge;
      EXPECT_NEAR(lo.drag, at.drag, 1e-6) << edge;
      EXPECT_NEAR(hi.drag, at.drag, 1e-6) << edge;
    }
  }
}

// Eq 63 below Mach 4 (cd_low_mach, 0.34 for the thesis rocket) and eq 64 at
// and above: at M = 4, beta = 27.625 deg, Cdb = 0.343455 (independent
// evaluation, 6 digits) -> tolerance 1e-6.
TEST(BodyDrag, LowMachConstantAndWedgeFit) {
  EXPECT_DOUBLE_EQ(body_drag_coefficient(0.0, 0.34, kGamma), 0.34);
  EXPECT_DOUBLE_EQ(body_drag_coefficient(3.999, 0.34, kGamma), 0.34);
  EXPECT_DOUBLE_EQ(body_drag_coefficient(2.0, 0.5, kGamma), 0.5);
  EXPECT_NEAR(body_drag_coefficient(4.0, 0.34, kGamma), 0.343455, 1e-6);
  // The wedge fit ignores cd_low_mach and decays toward its Newtonian limit.
  EXPECT_DOUBLE_EQ(body_drag_coefficient(4.0, 0.9, kGamma), body_drag_coefficient(4.0, 0.34, kGamma));
  EXPECT_LT(body_drag_coefficient(10.0, 0.34, kGamma), body_drag_coefficient(4.0, 0.34, kGamma));
  EXPECT_THROW(body_drag_coefficient(-0.1, 0.34, kGamma), ModelDomainError);
}

// q = rho V^2 / 2, L = q Clw Sw, D = q (Cdw Sw + F_ab Cdb Ac), M = V/sqrt(gRT)
// (eqs 55-65 applied in Lift_Model/Drag_Model). Tolerance 1e-12 relative.
TEST(AeroForcesTest, AssemblesCoefficients) {
  const AtmosphereState<double> atm{220.0, 5000.0, 0.08};
  const AeroGeometry geo{20.0, 3.0, 0.34};
  const double speed = 900.0;
  const double a = 4.0 * kDegToRad;
  const AeroOptions o = shock_expansion();
  const AeroForces<double> f = aero_forces(atm, speed, a, geo, 0.4, o);
  const double mach = speed / std::sqrt(1.4 * 287.0 * 220.0);
  const double q = 0.5 * 0.08 * speed * speed;
  const WingCoefficients<double> w = wing_coefficients(mach, a, o);
  EXPECT_NEAR(f.mach, mach, 1e-12 * mach);
  EXPECT_NEAR(f.dynamic_pressure, q, 1e-12 * q);
  EXPECT_NEAR(f.lift, q * w.lift * 20.0, 1e-12 * f.lift);
  EXPECT_NEAR(f.drag, q * (w.drag * 20.0 + 0.4 * 0.34 * 3.0), 1e-12 * f.drag);
}

// Above the atmosphere (density 0) there are no forces and no coefficient
// evaluation (here a Mach ~24 / 60 deg case that would otherwise detach).
// Mach stays defined from the held temperature. Exact zeros.
TEST(AeroForcesTest, ZeroDensityGivesZeroForces) {
  const AtmosphereState<double> vacuum{220.0, 0.0, 0.0};
  const AeroGeometry geo{20.0, 3.0, 0.34};
  const AeroForces<double> f = aero_forces(vacuum, 7000.0, 60.0 * kDegToRad, geo, 1.0, shock_expansion());
  EXPECT_EQ(f.lift, 0.0);
  EXPECT_EQ(f.drag, 0.0);
  EXPECT_EQ(f.dynamic_pressure, 0.0);
  EXPECT_FALSE(f.shock_detached);
  EXPECT_NEAR(f.mach, 7000.0 / std::sqrt(1.4 * 287.0 * 220.0), 1e-12);
}

// Domain errors: negative speed (negative Mach; the thesis STOPs), NaN speed
// or alpha, F_ab outside [0, 1] (eq 65).
TEST(AeroForcesTest, RejectsBadInput) {
  const AtmosphereState<double> atm{220.0, 5000.0, 0.08};
  const AeroGeometry geo{20.0, 3.0, 0.34};
  const AeroOptions o;
  EXPECT_THROW(aero_forces(atm, -1.0, 0.0, geo, 1.0, o), ModelDomainError);
  EXPECT_THROW(aero_forces(atm, std::nan(""), 0.0, geo, 1.0, o), ModelDomainError);
  EXPECT_THROW(aero_forces(atm, 100.0, std::nan(""), geo, 1.0, o), ModelDomainError);
  EXPECT_THROW(aero_forces(atm, 100.0, 0.0, geo, 1.5, o), ModelDomainError);
  EXPECT_THROW(wing_coefficients(-0.5, 0.0, o), ModelDomainError);
  EXPECT_THROW(wing_coefficients(std::nan(""), 0.0, o), ModelDomainError);
}

// Within a regime the forces are smooth in speed: central differences with
// steps h and h/2 agree (Richardson check) and the left and right one-sided
// slopes agree to O(h). In the incompressible band D = q Cd S exactly, so
// dD/dV = 2 D / V. Step h = 2e-4 V. Tolerances, relative: 1e-6 for the two
// central differences (truncation ~ (h/V)^2 ~ 4e-8 for the cubic-in-V
// transonic forces, rounding ~ 1e-11), 2e-3 for the one-sided slopes
// (truncation ~ h f''/f' ~ 2 h/V = 4e-4).
TEST(AeroForcesTest, DifferentiableInSpeedWithinRegime) {
  const AtmosphereState<double> atm{220.0, 5000.0, 0.08};
  const AeroGeometry geo{20.0, 3.0, 0.34};
  const double a = 4.0 * kDegToRad;
  const double sound = std::sqrt(1.4 * 287.0 * 220.0);
  for (const AeroOptions& o : {linearised(), shock_expansion()}) {
    for (const double mach : {0.15, 0.5, 0.85, 1.15, 2.5, 6.0}) {
      const double v = mach * sound;
      const double h = 2e-4 * v;
      auto drag = [&](double s) { return aero_forces(atm, s, a, geo, 1.0, o).drag; };
      auto lift = [&](double s) { return aero_forces(atm, s, a, geo, 1.0, o).lift; };
      for (const auto& f : {std::function<double(double)>(drag), std::function<double(double)>(lift)}) {
        const double c1 = (f(v + h) - f(v - h)) / (2.0 * h);
        const double c2 = (f(v + 0.5 * h) - f(v - 0.5 * h)) / h;
        const double right = (f(v + h) - f(v)) / h;
        const double left = (f(v) - f(v - h)) / h;
        EXPECT_NEAR(c1, c2, 1e-6 * std::fabs(c2)) << mach;
        EXPECT_NEAR(left, right, 2e-3 * std::fabs(c2)) << mach;
      }
    }
  }
  const double v = 0.15 * sound;
  const double h = 2e-4 * v;
  auto d = [&](double s) { return aero_forces(atm, s, a, geo, 1.0, shock_expansion()).drag; };
  EXPECT_NEAR((d(v + h) - d(v - h)) / (2.0 * h), 2.0 * d(v) / v, 1e-6 * d(v) / v);
}

// Generic scalar: a dual number flows through every model. Derivatives are
// checked against analytic values (eq 66 slope) or central differences of
// the double path. Tolerance 1e-6 relative: the finite differences' own
// truncation/rounding error.
TEST(DualScalar, DerivativesThroughImplicitSolves) {
  auto fd = [](auto f, double x) {
    const double h = 1e-6 * std::fmax(1.0, std::fabs(x));
    return (f(x + h) - f(x - h)) / (2.0 * h);
  };
  // d(nu)/dM = sqrt(M^2-1) / (M (1 + (g-1)/2 M^2)).
  const Dual nu = prandtl_meyer(Dual(2.0, 1.0), kGamma);
  EXPECT_NEAR(nu.d, std::sqrt(3.0) / (2.0 * 1.8), 1e-14);
  const Dual m = inverse_prandtl_meyer(Dual(nu.v, 1.0), kGamma);
  EXPECT_NEAR(m.v, 2.0, 1e-12);
  EXPECT_NEAR(m.d, 2.0 * 1.8 / std::sqrt(3.0), 1e-10);

  const double theta = 10.0 * kDegToRad;
  const ObliqueShock<Dual> s_theta = weak_oblique_shock(Dual(2.0), Dual(theta, 1.0), kGamma);
  const double want_theta = fd([](double t) { return weak_oblique_shock(2.0, t, kGamma).beta; }, theta);
  EXPECT_NEAR(s_theta.beta.d, want_theta, 1e-6 * std::fabs(want_theta));
  const ObliqueShock<Dual> s_mach = weak_oblique_shock(Dual(2.0, 1.0), Dual(theta), kGamma);
  const double want_mach = fd([&](double mm) { return weak_oblique_shock(mm, theta, kGamma).beta; }, 2.0);
  EXPECT_NEAR(s_mach.beta.d, want_mach, 1e-6 * std::fabs(want_mach));

  const AtmosphereState<Dual> atm{Dual(220.0), Dual(5000.0), Dual(0.08)};
  const AeroGeometry geo{20.0, 3.0, 0.34};
  const double a = 4.0 * kDegToRad;
  for (const double speed : {100.0, 250.0, 700.0, 2000.0}) {
    const AeroForces<Dual> f = aero_forces(atm, Dual(speed, 1.0), Dual(a), geo, 1.0, shock_expansion());
    const AtmosphereState<double> atm_d{220.0, 5000.0, 0.08};
    const double want_drag = fd(
        [&](double v) { return aero_forces(atm_d, v, a, geo, 1.0, shock_expansion()).drag; }, speed);
    const double want_lift = fd(
        [&](double v) { return aero_forces(atm_d, v, a, geo, 1.0, shock_expansion()).lift; }, speed);
    EXPECT_NEAR(f.drag.d, want_drag, 1e-6 * std::fabs(want_drag)) << speed;
    EXPECT_NEAR(f.lift.d, want_lift, 1e-6 * std::fabs(want_lift)) << speed;
  }
  // Lift slope at zero incidence is the linear-theory one (not killed by the
  // zero-incidence drag rule): 4/sqrt(M^2-1) to within the 2% Ackeret bound.
  const WingCoefficients<Dual> w = wing_coefficients(Dual(5.0), Dual(0.0, 1.0), shock_expansion());
  EXPECT_NEAR(w.lift.d / (4.0 / std::sqrt(24.0)), 1.0, 0.02);
  EXPECT_EQ(w.drag.v, 0.0);
}

// Found while writing the model: with the thesis MPMF fit, eq 68 compares the
// exact upstream Mach with a fitted downstream Mach, so the fit error (3.8%
// at M = 2) shows up as a spurious pressure jump even at tiny alpha. At
// M = 2 and alpha = 0.5 deg the lift comes out negative, while the exact
// inverse gives the linear-theory value 4 alpha / sqrt(3) within 2%. This
// pins the reproduced thesis behaviour; it is not a physical result.
TEST(ThesisFit, BiasesSmallIncidenceLift) {
  const double a = 0.5 * kDegToRad;
  const double exact = wing_coefficients(2.0, a, shock_expansion()).lift;
  const double fit = wing_coefficients(2.0, a, shock_expansion(PrandtlMeyerInverse::thesis_fit)).lift;
  EXPECT_NEAR(exact / (4.0 * a / std::sqrt(3.0)), 1.0, 0.02);
  EXPECT_LT(fit, 0.0);
}

// The optimiser's blended variant (AeroOptions::regime_blend): C1 across
// every wing band edge, including the eq 55 -> 56 jump at Mach 0.3 (4.8 % of
// the lift), and the thesis model itself outside the blend windows.
TEST(WingBlend, ContinuousSlopesAcrossBandEdgesAndExactOutside) {
  AeroOptions blended = shock_expansion();
  blended.regime_blend = 0.1;
  const double a = 4.0 * kDegToRad;
  auto lift = [&](double m) { return wing_coefficients(m, a, blended).lift; };
  auto drag = [&](double m) { return wing_coefficients(m, a, blended).drag; };
  // Window ends: below, at and above each edge (1.3's window lies above it).
  for (double edge : {0.2, 0.3, 0.4, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.3, 1.5}) {
    const double e = 1e-7, h = 1e-4;
    // Continuous: values either side of a window end agree to the slope times
    // the gap (~1e-7) plus round-off.
    EXPECT_NEAR(lift(edge - e), lift(edge + e), 1e-5) << edge;
    EXPECT_NEAR(drag(edge - e), drag(edge + e), 1e-5) << edge;
    // Slopes either side of a window end agree (C1): one-sided differences
    // over h = 1e-4 differ by about h times the curvature, well under 1e-2.
    const double left = (lift(edge - e) - lift(edge - e - h)) / h;
    const double right = (lift(edge + e + h) - lift(edge + e)) / h;
    EXPECT_NEAR(left, right, 1e-2 * std::max(1.0, std::fabs(left))) << edge;
  }
  // The thesis jump is there without the blend.
  EXPECT_GT(std::fabs(wing_coefficients(0.3 + 1e-9, a, shock_expansion()).lift -
                      wing_coefficients(0.3 - 1e-9, a, shock_expansion()).lift),
            0.04 * wing_coefficients(0.3 - 1e-9, a, shock_expansion()).lift);
  // Outside the windows the blended model is the thesis model exactly, but
  // for the subsonic drag, which is the thesis's at the smoothed incidence.
  for (double m : {0.1, 0.5, 0.95 - 0.1, 1.6, 2.0, 6.0}) {
    EXPECT_EQ(lift(m), wing_coefficients(m, a, shock_expansion()).lift) << m;
    const double incidence = m < 1.1 ? detail::smoothed_incidence(a) : a;  // faded out over 1.1-1.3
    EXPECT_EQ(drag(m), wing_coefficients(m, incidence, shock_expansion()).drag) << m;
  }
  EXPECT_NEAR(detail::smoothed_incidence(a), a, detail::kIncidenceSmoothing);
  // Through zero incidence the subsonic drag is smooth and even (eq 59's kink
  // rounded off): zero at 0 with zero slope, and within 0.008 per degree
  // times the smoothing of the thesis value at 1 deg.
  const double d = 1e-6;
  EXPECT_EQ(wing_coefficients(0.5, 0.0, blended).drag, 0.0);
  EXPECT_NEAR(wing_coefficients(0.5, d, blended).drag - wing_coefficients(0.5, -d, blended).drag, 0.0, 1e-15);
  EXPECT_NEAR(wing_coefficients(0.5, kDegToRad, blended).drag, wing_coefficients(0.5, kDegToRad, shock_expansion()).drag,
              0.008 * detail::kIncidenceSmoothing / kDegToRad + 1e-15);
  // No zero-incidence rule: the sonic drag (eq 61) is charged at any
  // incidence, as the exact model charges it to any flown control but 0.
  EXPECT_DOUBLE_EQ(wing_coefficients(1.0, 0.0, blended).drag, 0.2);
  EXPECT_EQ(wing_coefficients(1.0, 0.0, shock_expansion()).drag, 0.0);
  EXPECT_DOUBLE_EQ(wing_coefficients(1.0, 1e-4, shock_expansion()).drag, 0.2);
}

}  // namespace
