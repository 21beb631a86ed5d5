// Power-limited mission models (the note "Mission Analysis Models for
// Power-Limited Systems", eqs 1-6): the equations against
// their closed forms and derivations, the NLopt optimum against the closed
// forms, the reductions between modes, the YAML loader's errors, and the
// `powerlimited` command end to end.
#include "problems/power_limited/power_limited.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "problems/common/config_reader.hpp"
#include "tests/support/test_paths.hpp"

namespace {

using namespace ascentopt::problems;
using ascentopt::testing::binary_path;
using ascentopt::testing::source_path;

constexpr double kDay = 86400.0;

// A mission with constant J (the closed forms' setting): J_D + J_H + J_C =
// 5 + 3 + 2 = 10 m^2/s^3, constant eta.
PowerLimitedMission constant_mission(PowerLimitedMode mode, double alpha_w, double eta, double jd = 5.0,
                                     double jh = 3.0, double jc = 2.0) {
  PowerLimitedMission m;
  m.mode = mode;
  m.powerplant.specific_mass = alpha_w;
  m.thruster.efficiency.kind = EfficiencyLaw::Kind::constant;
  m.thruster.efficiency.value = eta;
  m.trajectory.trip_time = 400 * kDay;
  m.trajectory.departure.j = Requirement::number(jd);
  m.trajectory.departure.duration = 100 * kDay;
  m.trajectory.heliocentric.j = Requirement::number(jh);
  m.trajectory.capture.j = Requirement::number(jc);
  m.trajectory.capture.duration = 40 * kDay;
  m.high_thrust.delta_v = Requirement::number(0.0);
  if (mode == PowerLimitedMode::eq5) {
    m.powerplant.mass = 2000;
    m.powerplant.power = 2000 / alpha_w;
    m.initial_mass.fixed = 10000;
  }
  m.validate();
  return m;
}

// ---------------------------------------------------------------------------
// Eq 1 closed form

// Eq 1: mu_L(mu_W) at mu_W* = sqrt(k) - k equals (1 - sqrt(k))^2 and is a
// maximum (points either side are lower, and the derivative is zero). The
// identity is exact algebra, so 1e-15 is round-off only; the central
// difference with step h has truncation error h^2 f'''/6 = h^2/k at the
// optimum (f''' = 6k/(mu + k)^4 = 6/k there), allowed twice over plus
// round-off eps/h.
TEST(PowerLimitedEq1, ClosedFormIsTheMaximum) {
  for (double alpha_w : {0.002, 0.02, 0.06}) {
    for (double eta : {0.5, 0.7, 1.0}) {
      const double j = 10.0, k = alpha_w * j / (2 * eta);
      if (k >= 1) continue;
      const double mu = eq1_optimal_powerplant_fraction(k);
      const double at = eq1_net_fraction(mu, alpha_w, eta, j);
      EXPECT_NEAR(at, eq1_optimal_net_fraction(k), 1e-15) << "k " << k;
      const double h = 1e-5;
      const double up = eq1_net_fraction(mu + h, alpha_w, eta, j), down = eq1_net_fraction(mu - h, alpha_w, eta, j);
      EXPECT_LT(up, at);
      EXPECT_LT(down, at);
      EXPECT_NEAR((up - down) / (2 * h), 0.0, 2 * h * h / k + 1e-10);
    }
  }
  // alpha_W,max = 2 eta / J is where k = 1 and the optimum reaches zero.
  EXPECT_DOUBLE_EQ(eq1_alpha_w_max(0.7, 10.0), 0.14);
  EXPECT_NEAR(eq1_optimal_net_fraction(0.14 * 10.0 / (2 * 0.7)), 0.0, 1e-15);
}

// Eq 1 by NLopt (DIRECT-L + BOBYQA) against the closed form over a range of
// alpha_W and eta. Measured: |mu_W - mu_W*| <= 4e-9 and |mu_L - mu_L*| <=
// 2.3e-16. mu_L is flat at its maximum (error ~ f''/2 dmu^2), so mu_W is only
// determined to ~sqrt(round-off): 1e-7 on mu_W, 1e-13 on mu_L.
TEST(PowerLimitedEq1, OptimiserMatchesTheClosedForm) {
  for (double alpha_w : {0.005, 0.02, 0.05, 0.1}) {
    for (double eta : {0.5, 0.7, 1.0}) {
      const PowerLimitedMission m = constant_mission(PowerLimitedMode::eq1, alpha_w, eta);
      const double k = alpha_w * 10.0 / (2 * eta);
      if (k >= 1) continue;
      const PowerLimitedOptimum o = optimize(m, alpha_w, m.trajectory.trip_time);
      ASSERT_TRUE(o.point.feasible);
      EXPECT_NEAR(o.point.powerplant_fraction, eq1_optimal_powerplant_fraction(k), 1e-7) << "k " << k;
      EXPECT_NEAR(o.point.net_fraction, eq1_optimal_net_fraction(k), 1e-13) << "k " << k;
    }
  }
}

// alpha_W,max by bisection on the sign of the optimum. Eq 1's optimum
// touches zero tangentially ((1 - sqrt(k))^2), and with mu_W >= mu_min the
// last positive mu_L is at mu_W = mu_min, where mu_L > 0 iff k < 1 - mu_min:
// so the root found is (1 - mu_min) 2 eta/J exactly (measured relative error
// against 2 eta/J: 1.000e-6 = mu_min). Checked against that to 1e-9 (the
// bisection stops at 1e-11), and against 2 eta/J to 2e-6.
TEST(PowerLimitedEq1, AlphaWMaxIsTwoEtaOverJ) {
  for (double eta : {0.5, 0.7, 1.0}) {
    const PowerLimitedMission m = constant_mission(PowerLimitedMode::eq1, 0.02, eta);
    const std::optional<double> a = alpha_w_max(m, m.trajectory.trip_time);
    ASSERT_TRUE(a.has_value());
    const double closed = eq1_alpha_w_max(eta, 10.0);
    EXPECT_NEAR(*a / ((1 - m.search.min_powerplant_fraction) * closed), 1.0, 1e-9);
    EXPECT_NEAR(*a / closed, 1.0, 2e-6);
  }
}

// ---------------------------------------------------------------------------
// Eq 4 closed form

// Eq 4 with constant alpha_F: mu_W* = sqrt(A k/B) - k, mu_L* = 1 - 2 sqrt(ABk)
// + Bk, and mu_L* = 0 at alpha_W,max (header derivation). The identities are
// algebra (1e-14: a few round-offs); the stationarity check is a central
// difference, truncation h^2 f'''/6 = h^2 B^2/(A k) at the optimum, allowed
// twice over plus round-off.
TEST(PowerLimitedEq4, ClosedFormIsTheMaximum) {
  const double eta = 0.7, j = 10.0;
  for (double alpha_w : {0.005, 0.02}) {
    for (double sigma : {0.0, 0.05}) {
      for (double rho : {1.0, 0.9}) {
        for (double alpha_f : {0.0, 0.004}) {
          const double k = alpha_w * j / (2 * eta), a = (1 + sigma) / rho, b = (1 + sigma) * (1 + alpha_f / alpha_w);
          const double mu = eq4_optimal_powerplant_fraction(k, a, b);
          const auto f = [&](double x) {
            return eq4_net_fraction(x, gamma_squared(alpha_w, j), eta, sigma, rho, alpha_f, alpha_w);
          };
          EXPECT_NEAR(f(mu), eq4_optimal_net_fraction(k, a, b), 1e-14);
          const double h = 1e-5;
          EXPECT_NEAR((f(mu + h) - f(mu - h)) / (2 * h), 0.0, 2 * h * h * b * b / (a * k) + 1e-10);
          EXPECT_LT(f(mu + 1e-3), f(mu));
          EXPECT_LT(f(mu - 1e-3), f(mu));
          // At alpha_W,max the optimum is zero.
          const double amax = eq4_alpha_w_max(eta, j, sigma, rho, alpha_f);
          const double k0 = amax * j / (2 * eta), b0 = (1 + sigma) * (1 + alpha_f / amax);
          EXPECT_NEAR(eq4_optimal_net_fraction(k0, a, b0), 0.0, 1e-14);
        }
      }
    }
  }
  // With rho = 1, sigma = 0, alpha_F = 0 eq 4 is eq 1.
  EXPECT_NEAR(eq4_net_fraction(0.3, gamma_squared(0.02, 10.0), 0.7, 0.0, 1.0, 0.0, 0.02),
              eq1_net_fraction(0.3, 0.02, 0.7, 10.0), 1e-15);
}

// Eq 4 by NLopt against its closed form, and alpha_W,max against eq 4's
// formula. Measured: mu_W within 2.3e-9, mu_L within 2.3e-16; alpha_W,max
// within 4e-12 relative where A > 1 (a simple zero), and 1.06e-6 where
// A = 1 (the tangential case as in eq 1, limited by mu_min = 1e-6).
// Tolerances: 1e-7, 1e-13, and 1e-9 / 3e-6 for alpha_W,max.
TEST(PowerLimitedEq4, OptimiserMatchesTheClosedForm) {
  const double eta = 0.7, j = 10.0;
  for (double alpha_w : {0.005, 0.02, 0.05}) {
    for (double sigma : {0.0, 0.05}) {
      for (double rho : {1.0, 0.9}) {
        for (double alpha_f : {0.0, 0.004}) {
          PowerLimitedMission m = constant_mission(PowerLimitedMode::eq4, alpha_w, eta);
          m.structure.tank_fraction = rho;
          m.structure.structure_fraction = sigma;
          m.thruster.specific_mass.constant = alpha_f;
          m.validate();
          const double k = alpha_w * j / (2 * eta), a = (1 + sigma) / rho, b = (1 + sigma) * (1 + alpha_f / alpha_w);
          const PowerLimitedOptimum o = optimize(m, alpha_w, m.trajectory.trip_time);
          EXPECT_NEAR(o.point.powerplant_fraction, eq4_optimal_powerplant_fraction(k, a, b), 1e-7);
          EXPECT_NEAR(o.point.net_fraction, eq4_optimal_net_fraction(k, a, b), 1e-13);
          const std::optional<double> amax = alpha_w_max(m, m.trajectory.trip_time);
          ASSERT_TRUE(amax.has_value());
          EXPECT_NEAR(*amax / eq4_alpha_w_max(eta, j, sigma, rho, alpha_f), 1.0, a > 1.0 ? 1e-9 : 3e-6);
        }
      }
    }
  }
}

// ---------------------------------------------------------------------------
// Eq 2 / 3 / 5 / 6 derivations

// Eq 3: no impulse gives mu_Delta = 1 whatever beta; beta = 0 is the pure
// rocket equation exp(-dV/c); and a hand value. Exact algebra: 1e-15.
TEST(PowerLimitedEq3, HighThrustStageFraction) {
  EXPECT_NEAR(eq3_high_thrust_payload_fraction(0.0, 3000.0, 0.12), 1.0, 1e-15);
  EXPECT_NEAR(eq3_high_thrust_payload_fraction(1500.0, 3000.0, 0.0), std::exp(-0.5), 1e-15);
  // dV = c ln 2 (mass ratio 2), beta = 0.2: (1 - 0.4)/(0.8 * 2) = 0.375.
  EXPECT_NEAR(eq3_high_thrust_payload_fraction(3000.0 * std::log(2.0), 3000.0, 0.2), 0.375, 1e-15);
}

// Eq 2 reduces to eq 1 when the high-thrust stage vanishes (mu_Delta = 1,
// gamma_D = 0): then mu_WH = mu_W and the two are the same expression.
// More strongly, with mu_Delta = 1 but gamma_D > 0 eq 2 must equal eq 1 at
// mu_W = m_W/m_0 = mu_WH m_1/m_0 (the same constant-power flight, split in
// two phases). Both are algebraic identities: 1e-14.
TEST(PowerLimitedEq2, ReducesToEq1WithoutTheHighThrustStage) {
  const double eta = 0.7, alpha_w = 0.02, jd = 5.0, jh = 3.0, jc = 2.0;
  for (double mu : {0.05, 0.2, 0.4, 0.7}) {
    EXPECT_NEAR(eq2_net_fraction(mu, 1.0, 0.0, gamma_squared(alpha_w, jh), gamma_squared(alpha_w, jc), eta),
                eq1_net_fraction(mu, alpha_w, eta, jh + jc), 1e-14);
    const double g2d = gamma_squared(alpha_w, jd);
    const double mu_w = mu * eq2_departure_fraction(mu, 1.0, g2d, eta);
    if (mu_w <= 0) continue;
    EXPECT_NEAR(eq2_net_fraction(mu, 1.0, g2d, gamma_squared(alpha_w, jh), gamma_squared(alpha_w, jc), eta),
                eq1_net_fraction(mu_w, alpha_w, eta, jd + jh + jc), 1e-14)
        << "mu_WH " << mu;
  }
}

// The same reduction through the optimiser: an eq 2 mission with dV = 0 has
// the eq 1 optimum of the same mission, mu_L* = (1 - sqrt(k))^2, once with
// J_D = 0 (gamma_D = 0) and once with J_D > 0 (where only mu_L must agree,
// mu_WH differs from mu_W). Tolerance as the eq 1 optimiser test: 1e-13.
TEST(PowerLimitedEq2, OptimumEqualsEq1WithoutTheHighThrustStage) {
  for (double jd : {0.0, 5.0}) {
    const PowerLimitedMission m2 = constant_mission(PowerLimitedMode::eq2, 0.02, 0.7, jd, 3.0, 2.0);
    const PowerLimitedMission m1 = constant_mission(PowerLimitedMode::eq1, 0.02, 0.7, jd, 3.0, 2.0);
    const PowerLimitedOptimum o2 = optimize(m2, 0.02, m2.trajectory.trip_time);
    const PowerLimitedOptimum o1 = optimize(m1, 0.02, m1.trajectory.trip_time);
    const double k = 0.02 * (jd + 5.0) / (2 * 0.7);
    EXPECT_DOUBLE_EQ(o2.point.high_thrust_fraction, 1.0);
    EXPECT_NEAR(o2.point.net_fraction, eq1_optimal_net_fraction(k), 1e-13) << "J_D " << jd;
    EXPECT_NEAR(o2.point.net_fraction, o1.point.net_fraction, 1e-13) << "J_D " << jd;
    EXPECT_NEAR(o2.point.powerplant_fraction, o1.point.powerplant_fraction, 1e-6) << "J_D " << jd;
  }
}

// Eq 5 is eq 2 rewritten for fixed m_W: with mu_WH = (m_W/m_0 + gamma_D^2/
// eta)/mu_Delta, (m_L/m_W)(m_W/m_0) must equal eq 2's mu_L. Identity: 1e-14.
TEST(PowerLimitedEq5, ConsistentWithEq2) {
  const double eta = 0.7, alpha_w = 0.02;
  const double g2d = gamma_squared(alpha_w, 4.0), g2h = gamma_squared(alpha_w, 2.0), g2c = gamma_squared(alpha_w, 3.0);
  for (double mu_delta : {1.0, 0.6}) {
    for (double f : {0.05, 0.1, 0.3}) {
      const double mu_wh = (f + g2d / eta) / mu_delta;
      EXPECT_NEAR(eq5_net_to_powerplant(f, mu_delta, g2d, g2h, g2c, eta) * f,
                  eq2_net_fraction(mu_wh, mu_delta, g2d, g2h, g2c, eta), 1e-14);
    }
  }
}

// Eq 6 from its derivation: for a constant-thrust phase with exhaust speed C,
// a_0 = 2 eta mu_WH/(alpha_W C) and a_1 = a_0 m_2/m_f; eq 6 with either mean
// must give C back and a zero residual (exact algebra: 1e-12 relative).
TEST(PowerLimitedEq6, RecoversTheExhaustSpeedOfAConstantThrustPhase) {
  const double alpha_w = 0.02, eta = 0.7, mu_wh = 0.3, j = 2.5, c = 45000.0;
  const double g2 = gamma_squared(alpha_w, j);
  const double a0 = 2 * eta * mu_wh / (alpha_w * c);
  const double a1 = a0 / terminal_fraction(mu_wh, alpha_w, eta, j);
  for (MeanDefinition mean : {MeanDefinition::arithmetic, MeanDefinition::geometric}) {
    const double abar = eq6_mean_acceleration(a0, a1, mean);
    EXPECT_NEAR(eq6_exhaust_speed(abar, alpha_w, eta, mu_wh, g2, mean) / c, 1.0, 1e-12);
    EXPECT_NEAR(eq6_residual(c, abar, alpha_w, eta, mu_wh, g2, mean) / (abar * alpha_w * c), 0.0, 1e-12);
  }
  // The two means differ (AM >= GM), so a mix-up would be caught.
  EXPECT_GT(eq6_mean_acceleration(a0, a1, MeanDefinition::arithmetic),
            eq6_mean_acceleration(a0, a1, MeanDefinition::geometric) * (1 + 1e-4));
}

// Eq 6 with eta(C) = b/(1 + (d/C)^2) solved at each evaluation: the point's
// C and eta satisfy eq 6 with eq 1's mu_WH = mu_W + gamma_D^2/eta. The
// bisection stops at 1e-15 relative in C, so the scaled residual is ~1e-14.
TEST(PowerLimitedEq6, EvaluationSatisfiesTheConstraintWithEtaOfC) {
  for (MeanDefinition mean : {MeanDefinition::arithmetic, MeanDefinition::geometric}) {
    PowerLimitedMission m = constant_mission(PowerLimitedMode::eq1, 0.02, 0.7);
    m.thruster.efficiency = {EfficiencyLaw::Kind::rational, 0.0, 0.8, 12000.0};
    m.thruster.min_exhaust_speed = 3000;
    m.thruster.max_exhaust_speed = 3e5;
    m.eq6.enabled = true;
    m.eq6.mean = mean;
    m.eq6.initial_acceleration = Requirement::number(2.0e-4);
    m.eq6.final_acceleration = Requirement::number(2.6e-4);
    m.validate();
    const PowerLimitedPoint p = evaluate(m, 0.02, m.trajectory.trip_time, {0.3, 0.0, 0.0});
    ASSERT_TRUE(p.feasible);
    EXPECT_NEAR(p.eta, m.thruster.efficiency.at(p.exhaust_speed), 1e-15);
    EXPECT_NEAR(p.heliocentric_powerplant_fraction, 0.3 + gamma_squared(0.02, 5.0) / p.eta, 1e-15);
    const double abar = eq6_mean_acceleration(2.0e-4, 2.6e-4, mean);
    EXPECT_NEAR(eq6_residual(p.exhaust_speed, abar, 0.02, p.eta, p.heliocentric_powerplant_fraction,
                             gamma_squared(0.02, 3.0), mean) /
                    (abar * 0.02 * p.exhaust_speed),
                0.0, 1e-13);
    // eta(C) is below its constant stand-in, so mu_L must be below eq 1 at 0.8.
    EXPECT_LT(p.net_fraction, eq1_net_fraction(0.3, 0.02, 0.8, 10.0));
  }
}

// An exhaust speed that eq 6 puts outside the thruster's bracket is
// infeasible, and scores below every feasible point (-1 - violation).
TEST(PowerLimitedEq6, ExhaustSpeedOutsideTheBracketIsInfeasible) {
  PowerLimitedMission m = constant_mission(PowerLimitedMode::eq1, 0.02, 0.7);
  m.eq6.enabled = true;
  m.eq6.initial_acceleration = Requirement::number(2.0e-4);
  m.eq6.final_acceleration = Requirement::number(2.6e-4);
  m.thruster.max_exhaust_speed = 20000;  // eq 6 needs ~ (2 0.7 0.3 + 0.03)/(2.3e-4 0.02) ~ 1e5 m/s
  m.validate();
  const PowerLimitedPoint p = evaluate(m, 0.02, m.trajectory.trip_time, {0.3, 0.0, 0.0});
  EXPECT_FALSE(p.feasible);
  EXPECT_LT(p.objective, -1.0);
}

// Eq 2's departure factor must stay positive: a spiral needing more than the
// whole initial mass is infeasible even though the product of two negative
// factors in eq 2 is positive.
TEST(PowerLimitedEq2, NegativeDepartureFactorIsInfeasible) {
  const PowerLimitedMission m = constant_mission(PowerLimitedMode::eq2, 0.02, 0.7, 100.0, 30.0, 2.0);
  const double g2d = gamma_squared(0.02, 100.0), g2h = gamma_squared(0.02, 30.0), g2c = gamma_squared(0.02, 2.0);
  // gamma_D^2 = 1 > eta mu_WH = 0.63: the departure factor is negative, and
  // so is the bracket ((1 + 0.32/0.63)^-1 < 0.9): the bare product is > 0.
  EXPECT_LT(eq2_departure_fraction(0.9, 1.0, g2d, 0.7), 0.0);
  EXPECT_GT(eq2_net_fraction(0.9, 1.0, g2d, g2h, g2c, 0.7), 0.0);
  const PowerLimitedPoint p = evaluate(m, 0.02, m.trajectory.trip_time, {0.9, 0.0, 0.0});
  EXPECT_FALSE(p.feasible);
  EXPECT_LT(p.objective, -1.0);
}

// ---------------------------------------------------------------------------
// Tables

// Bilinear interpolation reproduces a bilinear function exactly (1e-12 for
// round-off) between nodes; outside the table it throws.
TEST(PowerLimitedTables, BilinearIsExactForBilinearData) {
  Requirement r;
  r.axes = Requirement::Axes::time_and_v_inf;
  r.times = {100.0, 200.0, 400.0};
  r.v_infs = {0.0, 1000.0, 3000.0};
  const auto f = [](double t, double v) { return 1.0 + 0.01 * t + 0.002 * v + 1e-5 * t * v; };
  for (double t : r.times)
    for (double v : r.v_infs) r.values.push_back(f(t, v));
  r.validate("test", 0.0);
  for (double t : {100.0, 150.0, 333.0, 400.0})
    for (double v : {0.0, 10.0, 1500.0, 3000.0}) EXPECT_NEAR(r.at(t, v), f(t, v), 1e-12) << t << " " << v;
  EXPECT_THROW(r.at(99.0, 0.0), std::out_of_range);
  EXPECT_THROW(r.at(200.0, 3001.0), std::out_of_range);
  Requirement one = r;
  one.axes = Requirement::Axes::time;
  one.values = {1.0, 3.0, 2.0};
  EXPECT_NEAR(one.at(150.0, 0.0), 2.0, 1e-15);
  EXPECT_NEAR(one.at(300.0, 0.0), 2.5, 1e-15);
}

TEST(PowerLimitedTables, ValidateRejectsBadTables) {
  Requirement r;
  r.axes = Requirement::Axes::time;
  r.times = {1.0, 1.0};
  r.values = {1.0, 2.0};
  EXPECT_THROW(r.validate("J", 0.0), std::invalid_argument);  // not increasing
  r.times = {1.0, 2.0};
  r.values = {1.0, -2.0};
  EXPECT_THROW(r.validate("J", 0.0), std::invalid_argument);  // negative J
  r.values = {1.0};
  EXPECT_THROW(r.validate("J", 0.0), std::invalid_argument);  // size
  EXPECT_THROW(Requirement::number(-1.0).validate("J", 0.0), std::invalid_argument);
}

// ---------------------------------------------------------------------------
// Parameter validation (programmatic)

TEST(PowerLimitedValidate, RejectsOutOfRangeParameters) {
  const auto throws_with = [](PowerLimitedMission m, const std::string& what) {
    try {
      m.validate();
      ADD_FAILURE() << "no error for " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  PowerLimitedMission m = constant_mission(PowerLimitedMode::eq1, 0.02, 0.7);
  m.thruster.efficiency.value = 1.2;
  throws_with(m, "efficiency");
  m = constant_mission(PowerLimitedMode::eq1, 0.02, 0.7);
  m.thruster.efficiency.value = 0.0;
  throws_with(m, "efficiency");
  m = constant_mission(PowerLimitedMode::eq1, 0.02, 0.7);
  m.trajectory.heliocentric.j = Requirement::number(-1.0);
  throws_with(m, "heliocentric J");
  m = constant_mission(PowerLimitedMode::eq1, 0.02, 0.7);
  m.search.max_powerplant_fraction = 1.0;
  throws_with(m, "powerplant fraction");
  m = constant_mission(PowerLimitedMode::eq5, 0.02, 0.7);
  m.powerplant.mass = 2000;
  m.powerplant.power = 1e5;
  m.initial_mass.fixed = 1500;  // m_W/m_0 > 1
  throws_with(m, "initial mass");
  m = constant_mission(PowerLimitedMode::eq1, 0.02, 0.7);
  m.thruster.efficiency = {EfficiencyLaw::Kind::rational, 0.0, 0.8, 12000.0};
  throws_with(m, "exhaust speed");  // eta(C) without any C
  m = constant_mission(PowerLimitedMode::eq1, 0.02, 0.7);
  m.trajectory.trip_time = 30 * kDay;  // shorter than departure + capture
  throws_with(m, "cannot be split");
}

// ---------------------------------------------------------------------------
// YAML

std::string write_temp(const std::string& name, const std::string& text) {
  const auto dir = ascentopt::testing::process_scratch_dir() / "configs";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

// The three-leg trajectory of the minimal missions: 400 days, J = 5, 3 and 2 m^2/s^3.
const std::string kTrajectory = R"(trajectory:
  trip_time_days: 400
  departure: {j_m2_s3: 5.0, duration_days: 100}
  heliocentric: {j_m2_s3: 3.0}
  capture: {j_m2_s3: 2.0, duration_days: 40}
)";

const std::string kMinimal = R"(kind: power_limited
mode: eq1
powerplant:
  specific_mass_kg_per_w: 0.02
thruster:
  efficiency: 0.7
)" + kTrajectory;

// The loaded minimal config is the constant mission: its optimum is eq 1's
// closed form (tolerance as the optimiser test).
TEST(PowerLimitedYaml, MinimalConfigLoads) {
  const LoadedPowerLimited l = load_power_limited(write_temp("minimal.yaml", kMinimal));
  EXPECT_EQ(l.mission.mode, PowerLimitedMode::eq1);
  EXPECT_DOUBLE_EQ(l.mission.trajectory.trip_time, 400 * kDay);
  EXPECT_DOUBLE_EQ(l.mission.trajectory.capture.duration, 40 * kDay);
  const PowerLimitedOptimum o = optimize(l.mission, 0.02, l.mission.trajectory.trip_time);
  EXPECT_NEAR(o.point.net_fraction, eq1_optimal_net_fraction(0.02 * 10.0 / 1.4), 1e-13);
}

// Replaces `from` by `to` in the minimal config and expects a ConfigError
// naming `key_path` at `line`.
void expect_error(const std::string& from, const std::string& to, const std::string& key_path, int line,
                  const std::string& message_part = "") {
  std::string text = kMinimal;
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  try {
    (void)load_power_limited(write_temp("bad.yaml", text));
    ADD_FAILURE() << "no error for " << key_path;
  } catch (const ConfigError& e) {
    bool found = false;
    for (const ConfigIssue& i : e.issues())
      if (i.key_path == key_path && (line == 0 || i.line == line) && i.message.find(message_part) != std::string::npos)
        found = true;
    EXPECT_TRUE(found) << e.what();
  }
}

TEST(PowerLimitedYaml, InvalidInputsNameTheKeyAndLine) {
  expect_error("efficiency: 0.7", "efficiency: 1.2", "thruster.efficiency", 6, "(0, 1]");
  expect_error("efficiency: 0.7", "efficiency: 0", "thruster.efficiency", 6, "(0, 1]");
  expect_error("heliocentric: {j_m2_s3: 3.0}", "heliocentric: {j_m2_s3: -3.0}", "trajectory.heliocentric.j_m2_s3", 10);
  expect_error("specific_mass_kg_per_w: 0.02", "specific_mass_kg_per_w: -0.02", "powerplant.specific_mass_kg_per_w", 4);
  expect_error("mode: eq1", "mode: eq3", "mode", 2);
  expect_error("kind: power_limited", "kind: ascent", "kind", 1);
  expect_error("thruster:\n", "thruster:\n  colour: red\n", "thruster.colour", 6, "unknown key");
  expect_error("trip_time_days: 400", "trip_time_days: 100", "trajectory.trip_time_days", 8, "cannot be split");
  // mu_W bounds must lie inside (0, 1).
  expect_error("capture: {j_m2_s3: 2.0, duration_days: 40}\n",
               "capture: {j_m2_s3: 2.0, duration_days: 40}\nsearch:\n  max_powerplant_fraction: 1.0\n",
               "search.max_powerplant_fraction", 13, "(0, 1)");
  // A section the mode does not use.
  expect_error("capture: {j_m2_s3: 2.0, duration_days: 40}\n",
               "capture: {j_m2_s3: 2.0, duration_days: 40}\nstructure: {tank_fraction: 0.9, structure_fraction: 0}\n",
               "structure", 12, "only used by mode eq4");
  // A table cell out of range names its index.
  expect_error("heliocentric: {j_m2_s3: 3.0}",
               "heliocentric:\n    j_m2_s3: {time_days: [100, 300], values: [3.0, -1.0]}",
               "trajectory.heliocentric.j_m2_s3.values[1]", 11);
  // An unsorted table axis.
  expect_error("heliocentric: {j_m2_s3: 3.0}",
               "heliocentric:\n    j_m2_s3: {time_days: [300, 100], values: [3.0, 1.0]}",
               "trajectory.heliocentric.j_m2_s3.time_days", 11, "increasing");
  // eta(C) with no exhaust speed to evaluate it at.
  expect_error("efficiency: 0.7", "efficiency: {law: rational, peak: 0.8, characteristic_speed_m_s: 12000}",
               "thruster.efficiency", 6, "depends on the exhaust speed");
}

TEST(PowerLimitedYaml, Eq5InitialMassBelowThePowerplantIsAnError) {
  const std::string text = R"(kind: power_limited
mode: eq5
powerplant: {mass_kg: 2000, power_w: 100000}
initial_mass: {fixed_kg: 1500}
thruster: {efficiency: 0.7}
high_thrust: {delta_v_m_s: 0, specific_impulse_s: 320, inert_fraction: 0.1}
)" + kTrajectory;
  try {
    (void)load_power_limited(write_temp("eq5.yaml", text));
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    ASSERT_FALSE(e.issues().empty());
    EXPECT_EQ(e.issues()[0].key_path, "initial_mass.fixed_kg") << e.what();
    EXPECT_EQ(e.issues()[0].line, 4) << e.what();
    EXPECT_NE(e.issues()[0].message.find("(0, 1)"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------
// The shipped configs

// Each shipped config loads, and its optimum is at least as good as the best
// point of a dense grid over the search box (the direct search must not stop
// at a local maximum or a table kink). Tolerance 1e-9: the grid points are
// not special, so the optimiser should beat them outright; 1e-9 only absorbs
// the case where a grid point coincides with the optimum.
double grid_best(const PowerLimitedMission& m, double alpha_w, double trip_time) {
  const SearchBox box = search_box(m, alpha_w, trip_time);
  const std::size_t n = box.names.size();
  const int per_axis = n == 1 ? 2000 : n == 2 ? 300 : 45;
  std::vector<int> index(n, 0);
  double best = -1e300;
  while (true) {
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = box.lower[i] + (box.upper[i] - box.lower[i]) * index[i] / (per_axis - 1);
    best = std::max(best, evaluate(m, alpha_w, trip_time, box.to_variables(x)).objective);
    std::size_t d = 0;
    while (d < n && ++index[d] == per_axis) index[d++] = 0;
    if (d == n) break;
  }
  return best;
}

TEST(PowerLimitedConfigs, OptimumBeatsADenseGrid) {
  for (const char* name :
       {"power_limited_eq1.yaml", "power_limited_eq2.yaml", "power_limited_eq4.yaml", "power_limited_eq5.yaml"}) {
    const LoadedPowerLimited l = load_power_limited(source_path(std::string("configs/") + name));
    const PowerLimitedMission& m = l.mission;
    const PowerLimitedOptimum o = optimize(m, m.powerplant.specific_mass, m.trajectory.trip_time);
    ASSERT_TRUE(o.point.feasible) << name;
    EXPECT_GT(o.point.objective, 0.0) << name;
    EXPECT_GE(o.point.objective, grid_best(m, m.powerplant.specific_mass, m.trajectory.trip_time) - 1e-9) << name;
  }
}

// The Fig. 2 sweep: for each trip time the optimum falls as alpha_W grows
// (a heavier powerplant can only cost net mass; 1e-12 allows round-off on
// the flat tail), and a longer trip time never does worse at the same
// alpha_W (the J tables fall with time, and every phase split of the shorter
// trip, given the extra time in the heliocentric phase, is a split of the
// longer one). alpha_W,max grows with trip time for the same reason.
TEST(PowerLimitedConfigs, SweepIsMonotone) {
  const LoadedPowerLimited l = load_power_limited(source_path("configs/power_limited_eq1.yaml"));
  PowerLimitedMission m = l.mission;
  m.sweep.points = 15;
  const PowerLimitedSweep s = sweep(m);
  ASSERT_EQ(s.trip_times.size(), 3u);
  ASSERT_EQ(s.rows.size(), 45u);
  for (std::size_t t = 0; t < 3; ++t) {
    for (std::size_t i = 1; i < 15; ++i) {
      EXPECT_LE(s.rows[t * 15 + i].optimum.point.objective, s.rows[t * 15 + i - 1].optimum.point.objective + 1e-12);
      if (t > 0) {
        EXPECT_GE(s.rows[t * 15 + i].optimum.point.objective, s.rows[(t - 1) * 15 + i].optimum.point.objective - 1e-12);
      }
    }
    ASSERT_TRUE(s.alpha_w_max[t].has_value());
    if (t > 0) {
      EXPECT_GT(*s.alpha_w_max[t], *s.alpha_w_max[t - 1]);
    }
  }
  // The grid runs to 1.05 x the largest alpha_W,max, so the last point of the
  // longest trip is past its zero.
  EXPECT_LE(s.rows.back().optimum.point.objective, 1e-9);
  const std::string csv = sweep_csv(s);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 46);
}

// Eq 5 with m_0 searched and no eq 6: m_L/m_W grows with m_0 at fixed power,
// so the optimum must sit on the m_0 upper bound (fraction lower bound).
TEST(PowerLimitedEq5, SearchedInitialMassGoesToItsUpperBound) {
  PowerLimitedMission m = constant_mission(PowerLimitedMode::eq5, 0.02, 0.7);
  m.powerplant.mass = 2000;
  m.powerplant.power = 1e5;
  m.initial_mass.fixed.reset();
  m.initial_mass.min = 3000;
  m.initial_mass.max = 30000;
  m.validate();
  const PowerLimitedOptimum o = optimize(m, 0.02, m.trajectory.trip_time);
  ASSERT_EQ(o.names.size(), 1u);
  EXPECT_TRUE(o.at_lower[0]);
  EXPECT_NEAR(o.point.initial_mass, 30000.0, 1e-3);
  // And it equals the closed expression at that m_0 (identity, 1e-14).
  const double f = 2000.0 / 30000.0, g = gamma_squared(0.02, 1.0);
  EXPECT_NEAR(o.point.objective, eq5_net_to_powerplant(f, 1.0, 5 * g, 3 * g, 2 * g, 0.7), 1e-12);
}

// ---------------------------------------------------------------------------
// CLI

using ascentopt::testing::CommandResult;
using ascentopt::testing::run;

std::string temp_dir(const std::string& tag) {
  const auto dir = ascentopt::testing::scratch_path("powerlimited_" + tag);
  return dir.string();
}

// End to end: exit 0, summary.json carries the same optimum as the library
// (JSON round-trips doubles: 1e-12), alpha_W,max, and the sweep CSV has one
// row per (trip time, alpha_W).
TEST(PowerLimitedCli, WritesSummaryAndSweep) {
  const std::string dir = temp_dir("ok");
  const std::string config = source_path("configs/power_limited_eq1.yaml");
  const CommandResult r = run("powerlimited " + config + " --out " + dir);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("optimum mu_L"), std::string::npos) << r.output;
  std::ifstream in(dir + "/summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["mode"], "eq1");
  const LoadedPowerLimited l = load_power_limited(config);
  const PowerLimitedOptimum o = optimize(l.mission, l.mission.powerplant.specific_mass, l.mission.trajectory.trip_time);
  EXPECT_NEAR(j["optimum"]["net_fraction"].get<double>(), o.point.net_fraction, 1e-12);
  EXPECT_GT(j["alpha_w_max_kg_per_w"].get<double>(), l.mission.powerplant.specific_mass);
  EXPECT_EQ(j["sweep"]["trip_times"].size(), 3u);
  std::ifstream csv(dir + "/sweep.csv");
  std::string line;
  int lines = 0;
  while (std::getline(csv, line)) ++lines;
  EXPECT_EQ(lines, 1 + 3 * 41);
  EXPECT_TRUE(std::filesystem::exists(dir + "/sweep.gp"));
  std::filesystem::remove_all(dir);
}

// Closed form in the summary: a constant-J eq 1 mission reports its closed
// form next to the optimum, and they agree (tolerance as the optimiser test).
TEST(PowerLimitedCli, SummaryCarriesTheClosedForm) {
  const std::string dir = temp_dir("closed");
  const CommandResult r = run("powerlimited " + write_temp("minimal_cli.yaml", kMinimal) + " --out " + dir);
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(dir + "/summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_TRUE(j["closed_form"].is_object()) << j.dump(2);
  EXPECT_NEAR(j["optimum"]["net_fraction"].get<double>(), j["closed_form"]["net_fraction"].get<double>(), 1e-13);
  EXPECT_NEAR(j["alpha_w_max_kg_per_w"].get<double>() / j["closed_form"]["alpha_w_max_kg_per_w"].get<double>(), 1.0,
              2e-6);
  std::filesystem::remove_all(dir);
}

TEST(PowerLimitedCli, BadConfigExitsTwoWithKeyPath) {
  const std::string dir = temp_dir("bad");
  std::string text = kMinimal;
  text.replace(text.find("efficiency: 0.7"), 15, "efficiency: 1.5");
  const CommandResult r = run("powerlimited " + write_temp("bad_cli.yaml", text) + " --out " + dir);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("thruster.efficiency"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(":6:"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/summary.json"));
}

// A mission whose best design carries no net mass exits 1 (mission failure).
TEST(PowerLimitedCli, NoNetMassExitsOne) {
  std::string text = kMinimal;
  text.replace(text.find("specific_mass_kg_per_w: 0.02"), 28, "specific_mass_kg_per_w: 0.5");  // > 2 eta/J = 0.14
  const CommandResult r = run("powerlimited " + write_temp("heavy_cli.yaml", text));
  EXPECT_EQ(r.code, 1) << r.output;
}

}  // namespace
