// The second-law ledger and its closed forms (thesis section 3, eqs 5-34,
// and eq 81), checked against the thesis's own numbers and against the
// identities the ledger must satisfy.
#include "core/energy.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/dynamics.hpp"
#include "core/propulsion.hpp"
#include "tests/support/test_paths.hpp"

namespace {
using namespace ascentopt::core;
using ascentopt::testing::test_data_path;

YAML::Node thesis() { return YAML::LoadFile(test_data_path("thesis_data.yaml")); }

TEST(SstoLimit, MinimumPropellantFractionsOfSection34) {
  // Eqs 28-30 with lambda_P,LOSS = 0: thesis_data.yaml ssto_limit gives four
  // digits (0.7411 H2-O2, 0.2237 H2-air): tolerance half a unit in the last.
  const YAML::Node s = thesis()["ssto_limit"];
  for (const auto& c : s["cases"]) {
    const double lmin = ssto_minimum_propellant_fraction(c["H_prop"].as<double>(), s["h_f"].as<double>(),
                                                         s["V_f"].as<double>(), 9.81);
    EXPECT_NEAR(lmin, c["lambda_P_min"].as<double>(), 5e-5) << c["name"].as<std::string>();
    // At the minimum the loss share is zero by definition.
    EXPECT_NEAR(ssto_breakdown(lmin, c["H_prop"].as<double>(), s["h_f"].as<double>(), s["V_f"].as<double>(), 9.81).P_LOSS,
                0.0, 1e-14);
  }
}

TEST(SstoLimit, BreakdownCheckPointsOfFigure33) {
  // Eq 30 at lambda_P = 0.8 and 0.9 for H2-O2 (five digits in thesis_data.yaml).
  const YAML::Node s = thesis()["ssto_limit"];
  const double h = s["cases"][0]["H_prop"].as<double>();
  for (const auto& p : s["check_points"]) {
    const SstoBreakdown b = ssto_breakdown(p["lambda_P"].as<double>(), h, s["h_f"].as<double>(), s["V_f"].as<double>(), 9.81);
    EXPECT_NEAR(b.P_KE, p["KE"].as<double>(), 5e-6);
    EXPECT_NEAR(b.P_PE, p["PE"].as<double>(), 5e-6);
    EXPECT_NEAR(b.P_LOSS, p["LOSS"].as<double>(), 5e-6);
    EXPECT_NEAR(b.P_KE + b.P_PE + b.P_LOSS, b.P, 1e-15);
  }
}

TEST(Eq81, ReproducesTables53And54) {
  // Tables 5.3 and 5.4 (lost work per Apollo 11 stage from published stage
  // data); the tables print four digits, so rel 5e-4.
  for (const char* table : {"table_5_3", "table_5_4"}) {
    double total = 0.0, printed_total = 0.0;
    for (const auto& row : thesis()["lost_work_eq81"][table]) {
      if (row["total_LW"]) {
        printed_total = row["total_LW"].as<double>();
        continue;
      }
      const double lw = lost_work_eq81(row["H"].as<double>(), row["Vi"].as<double>(), row["Vf"].as<double>(),
                                       row["dm"].as<double>(), row["m_i"].as<double>(), row["hi"].as<double>(),
                                       row["hf"].as<double>(), 9.81);
      EXPECT_NEAR(lw, row["LW"].as<double>(), 5e-4 * row["LW"].as<double>()) << table;
      total += lw;
    }
    EXPECT_NEAR(total, printed_total, 5e-4 * printed_total) << table;
  }
}

std::vector<EngineFlow<double>> rocket(double mdot, double c, double rae = 1.0,
                                       AcceleratorEnergy booking = AcceleratorEnergy::second_law) {
  EngineFlow<double> f;
  f.mass_flow = mdot;
  f.thrust = mdot * c;
  f.exhaust_speed = c;
  f.heating_value = rocket_heating_value(c, rae, booking);
  return {f};
}

// An air-breather's flow: thrust without an exhaust speed, hydrogen's heating value.
EngineFlow<double> airbreather(double mdot, double thrust) {
  EngineFlow<double> f;
  f.rocket = false;
  f.mass_flow = mdot;
  f.thrust = thrust;
  f.heating_value = 1.2e8;
  return f;
}

TEST(LostWorkRate, RocketAlongTheVelocityIsWakePlusDrag) {
  // Eq 5 with H = C^2/2 and eps = 0: T_i dS/dt = mdot (C - V)^2/2 + D V exactly
  // (rel 1e-14, a handful of roundings).
  const double m = 1e5, v = 1800.0, c = 3000.0, mdot = 300.0, drag = 4e4;
  const auto e = energy_rates(m, v, 100.0, 5.0, 9.5, 0.0, drag, rocket(mdot, c));
  const double expected = mdot * (c - v) * (c - v) / 2.0 + drag * v;
  EXPECT_NEAR(e.lost_work_rate, expected, 1e-14 * expected);
  EXPECT_NEAR(e.exhaust + e.drag, expected, 1e-14 * expected);
  EXPECT_EQ(e.steering, 0.0);
  EXPECT_EQ(e.accelerator, 0.0);
  // A rocket whose exhaust is at rest in the Earth frame (V = C) wastes nothing.
  EXPECT_NEAR(energy_rates(m, c, 0.0, 0.0, 9.5, 0.0, 0.0, rocket(mdot, c)).lost_work_rate, 0.0, 1e-6);
}

TEST(LostWorkRate, MechanismsSumToTheTotal) {
  // No residual bucket: exhaust + accelerator + steering + drag + cycle equals
  // eq 5's total for random rockets (rae < 1, thrust angle) and air-breathers.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    std::vector<EngineFlow<double>> flows = rocket(10 + 500 * u(rng), 2000 + 2500 * u(rng), 0.5 + 0.5 * u(rng));
    flows.push_back(airbreather(20 * u(rng), 1e6 * u(rng)));
    const double v = 100 + 7000 * u(rng);
    const auto e = energy_rates(1e5, v, 200 * (u(rng) - 0.5), 10 * u(rng), 9.0, 0.3 * (u(rng) - 0.5), 1e5 * u(rng), flows);
    const double sum = e.exhaust + e.accelerator + e.steering + e.drag + e.airbreather_cycle;
    EXPECT_NEAR(sum, e.lost_work_rate, 1e-10 * std::abs(e.fuel_power));
  }
}

TEST(LostWorkRate, Eq14BalanceHoldsPointwise) {
  // d(m V^2/2)/dt + m g dh/dt + T_i dS/dt = sum mdot H at every instant, with
  // dV/dt and dm/dt from the planar equations of motion (eqs 1-14).
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const double c = 2500 + 2000 * u(rng), mdot = 50 + 800 * u(rng);
    const PlanarState<double> s{6.4e6 + 2e5 * u(rng), 0.1, 50 + 7000 * u(rng), 1.4 * (u(rng) - 0.5), 2e4 + 3e5 * u(rng)};
    const double eps = 0.4 * (u(rng) - 0.5), drag = 2e5 * u(rng), g = 9.2;
    const PlanarForces<double> f{mdot * c, eps, 1e5 * u(rng), drag, g, -mdot};
    const PlanarState<double> ds = planar_rhs(s, f, EarthShape::round, 6378137.0);
    const auto e = energy_rates(s.mass, s.speed, ds.radius, ds.speed, g, eps, drag, rocket(mdot, c));
    const double kinetic_rate = 0.5 * ds.mass * s.speed * s.speed + s.mass * s.speed * ds.speed;
    EXPECT_NEAR(kinetic_rate + e.potential_power + e.lost_work_rate, e.fuel_power, 1e-10 * e.fuel_power);
  }
}

TEST(PropellantAllocation, ThesisDifferentialsAreEnergyShares) {
  // Thesis Lost_Work: dm_KE = m d(V^2/2)/(H + V^2/2), dm_PE = m g dh/(H + V^2/2).
  const double m = 2e5, v = 1500, c = 3000, mdot = 700, hdot = 300, vdot = 12, g = 9.7;
  const auto e = energy_rates(m, v, hdot, vdot, g, 0.0, 0.0, rocket(mdot, c));
  const double denom = c * c / 2 + v * v / 2;
  EXPECT_NEAR(e.propellant_to_kinetic, m * v * vdot / denom, 1e-12);
  EXPECT_NEAR(e.propellant_to_potential, m * g * hdot / denom, 1e-12);
  // Coasting: no propellant, nothing allocated.
  EXPECT_EQ(energy_rates(m, v, hdot, vdot, g, 0.0, 0.0, std::vector<EngineFlow<double>>{}).propellant_to_kinetic, 0.0);
}

TEST(PropellantAllocation, LossShareIsTheLostWorkOverTheTotalEnthalpy) {
  // Eq 23 defines the loss share as the rest, dm_LOSS = mdot - dm_KE - dm_PE.
  // With dV/dt from the equations of motion, (T cos eps - D) V = m V dV/dt +
  // m g dh/dt, so eq 5 makes that rest the lost work over the total enthalpy
  // of the propellant, T_i dS/dt / (H + V^2/2) (H the flow-weighted heating
  // value), for rockets and air-breathers alike: an identity, not a model.
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    std::vector<EngineFlow<double>> flows = rocket(50 + 800 * u(rng), 2500 + 2000 * u(rng), 0.5 + 0.5 * u(rng));
    if (i % 2) flows.push_back(airbreather(20 * u(rng), 1e6 * u(rng)));
    double thrust = 0.0, mdot = 0.0;
    for (const auto& f : flows) {
      thrust += f.thrust;
      mdot += f.mass_flow;
    }
    const PlanarState<double> s{6.4e6 + 2e5 * u(rng), 0.1, 50 + 7000 * u(rng), 1.4 * (u(rng) - 0.5), 2e4 + 3e5 * u(rng)};
    const double eps = 0.4 * (u(rng) - 0.5), drag = 2e5 * u(rng), g = 9.2;
    const PlanarForces<double> f{thrust, eps, 1e5 * u(rng), drag, g, -mdot};
    const PlanarState<double> ds = planar_rhs(s, f, EarthShape::round, 6378137.0);
    const auto e = energy_rates(s.mass, s.speed, ds.radius, ds.speed, g, eps, drag, flows);
    const double loss_share = e.propellant_rate - e.propellant_to_kinetic - e.propellant_to_potential;
    const double total_enthalpy = e.fuel_power / e.propellant_rate + 0.5 * s.speed * s.speed;
    EXPECT_NEAR(loss_share, e.lost_work_rate / total_enthalpy, 1e-10 * e.propellant_rate);
  }
}

// A flight computed by hand: m0 = 1000 kg, 600 kg burned (200 kg to
// kinetic, 100 kg to potential energy), 50 kg unused, 250 kg of structure
// and 100 kg of payload.
MassBudget hand_computed_flight() {
  return {.liftoff = 1000.0, .propellant_burned = 600.0, .propellant_to_kinetic = 200.0,
          .propellant_to_potential = 100.0, .unused_propellant = 50.0, .structural = 250.0, .payload = 100.0};
}

TEST(LambdaBreakdown, FractionsOfAHandComputedFlight) {
  const LambdaBreakdown l = lambda_breakdown(hand_computed_flight());
  EXPECT_DOUBLE_EQ(l.P, 0.6);
  EXPECT_DOUBLE_EQ(l.P_KE, 0.2);
  EXPECT_DOUBLE_EQ(l.P_PE, 0.1);
  EXPECT_DOUBLE_EQ(l.P_LOSS, 0.3);  // eq 23: the rest of P
  EXPECT_DOUBLE_EQ(l.UP, 0.05);
  EXPECT_DOUBLE_EQ(l.D, 0.25);
  EXPECT_DOUBLE_EQ(l.PL, 0.1);
  EXPECT_NEAR(l.P + l.UP + l.D + l.PL, 1.0, 1e-15);
}

// The unused propellant is measured, not the remainder: a ledger that
// loses 10 kg (here, propellant dropped with a stage but left out of the
// unused) shows in the sum of the fractions, by exactly what it lost.
TEST(LambdaBreakdown, TheSumOfTheFractionsExposesMassTheBookkeepingLost) {
  MassBudget m = hand_computed_flight();
  m.unused_propellant -= 10.0;
  const LambdaBreakdown l = lambda_breakdown(m);
  EXPECT_NEAR(l.P + l.UP + l.D + l.PL, 1.0 - 10.0 / 1000.0, 1e-15);
}

TEST(Impulse, LedgerClosesAndCollinearBurnHasNoSteering) {
  // An impulsive burn (eqs 77-79) books fuel - change of kinetic energy as
  // lost work; its quadrature must match that identity (rel 1e-12) and a
  // burn along the velocity has no steering term.
  const double m = 5000, c = 2866.482;
  for (double gamma : {0.0, 0.05, 0.3, -0.2}) {
    const double v = 7400, vc = 7790;
    const ImpulseLedger imp = impulse_ledger(m, v, gamma, vc, c, c * c / 2.0);
    const double dke = 0.5 * imp.final_mass * vc * vc - 0.5 * m * v * v;
    EXPECT_NEAR(imp.lost_work, imp.fuel - dke, 1e-12 * imp.fuel) << gamma;
    EXPECT_NEAR(imp.exhaust + imp.steering + imp.accelerator, imp.lost_work, 1e-12 * imp.fuel);
    EXPECT_NEAR(imp.propellant, m * (1 - std::exp(-imp.ideal_delta_v / c)), 1e-9);  // eq 79
    if (gamma == 0.0) {
      EXPECT_NEAR(imp.steering, 0.0, 1e-9 * imp.fuel);
      EXPECT_NEAR(imp.steering_delta_v, 0.0, 1e-9);
    } else {
      EXPECT_GT(imp.steering, 0.0);
    }
  }
}

TEST(VelocityChange, Eq34TermsAndScaling) {
  // Eq 34 by hand for one stage: H = 4.4e6, Vi = 0, Vf = 2700, dh = 60 km.
  LambdaBreakdown e;
  e.P = 0.74;
  const double h = 4.4e6, vf = 2700, dh = 60000, g = 9.81, lw = 5.7e12, m0 = 2.887e6;
  const LambdaBreakdown vc = velocity_change_breakdown(e, h, 0.0, vf, 0.0, dh, g, lw, m0);
  const double d = h + vf * vf / 2, scale = 1 + g * dh / (2 * d);
  EXPECT_NEAR(vc.P_KE, vf * vf / 2 / d / scale, 1e-15);
  EXPECT_NEAR(vc.P_PE, g * dh / d / scale, 1e-15);
  EXPECT_NEAR(vc.P_LOSS, lw / (m0 * d) / scale, 1e-15);
  EXPECT_NEAR(vc.P, vc.P_KE + vc.P_PE + vc.P_LOSS, 1e-15);
}

TEST(Potential, SpecificPotentialIsTheIntegralOfGravity) {
  // Inverse-square: integral of g0 (Re/(Re+h))^2 dh = g0 Re^2 (1/(Re+h0) - 1/(Re+h)); check
  // against a 2000-point trapezoid (rel 1e-6) and the constant model exactly.
  GravityModel g;
  const double h0 = 0, h1 = 189000;
  double sum = 0.0;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const double a = h0 + (h1 - h0) * i / n, b = h0 + (h1 - h0) * (i + 1) / n;
    sum += 0.5 * (g.at(a) + g.at(b)) * (b - a);
  }
  EXPECT_NEAR(specific_potential(g, h1, h0), sum, 1e-6 * sum);
  g.kind = GravityModel::Kind::constant;
  EXPECT_DOUBLE_EQ(specific_potential(g, h1, h0), 9.81 * h1);
}

// The accelerator efficiency under the second-law booking (core/propulsion.hpp):
// H = C^2 / (2 rae), so the lost-work rate mdot (H + V^2/2) - (T cos eps - D) V
// >= mdot (C - V)^2 / 2 + D V >= 0 at every state, and the accelerator loss is
// exactly (1 - rae) mdot H. Under the thesis code's H = rae C^2 / 2 a rocket
// whose exhaust is at rest (V = C) has a negative lost-work rate,
// -(1 - rae) mdot C^2 / 2: the finding the booking fixes.
TEST(LostWorkRate, NeverNegativeForAnyAcceleratorEfficiencyUnderTheSecondLawBooking) {
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int negative_thesis = 0;
  for (int i = 0; i < 2000; ++i) {
    const double rae = i == 0 ? 1.0 : 0.01 + 0.99 * u(rng), c = 1500 + 3000 * u(rng), mdot = 1 + 1000 * u(rng);
    const double v = i % 4 == 0 ? c : 1 + 1.3 * c * u(rng);  // every fourth exactly at V = C
    const double eps = (u(rng) - 0.5) * 1.2, drag = i % 3 == 0 ? 0.0 : 1e5 * u(rng);
    const auto e = energy_rates(1e5, v, 100.0, 5.0, 9.5, eps, drag, rocket(mdot, c, rae));
    EXPECT_GE(e.lost_work_rate, 0.0) << "rae " << rae << " V " << v << " C " << c;
    EXPECT_GE(e.accelerator, 0.0);
    EXPECT_NEAR(e.accelerator, (1 - rae) * mdot * c * c / (2 * rae), 1e-12 * mdot * c * c / rae);
    EXPECT_NEAR(e.exhaust + e.steering + e.drag + e.accelerator, e.lost_work_rate, 1e-9 * std::abs(e.fuel_power));
    const auto t = energy_rates(1e5, v, 100.0, 5.0, 9.5, eps, drag, rocket(mdot, c, rae, AcceleratorEnergy::thesis_code));
    EXPECT_NEAR(t.accelerator, -(1 - rae) * mdot * c * c / 2, 1e-12 * mdot * c * c);
    if (t.lost_work_rate < 0.0) ++negative_thesis;
  }
  EXPECT_GT(negative_thesis, 100);  // the thesis code's booking does break the second law
}

}  // namespace
