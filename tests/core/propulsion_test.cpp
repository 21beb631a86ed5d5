// Tests for core/propulsion.hpp: the rocket (thesis eq 53, T = mdot C, with the
// propellant energy rae C^2/2) and the air-breather (thesis eq 54,
// T = mdot_air (sqrt(2 cp Tt4) - V), mdot_air = rho V A_cap, with the burner
// balance mdot_f H = mdot_air cp (Tt4 - Tt0), Tt0 = T (1 + (g-1)/2 M^2)).
#include "core/propulsion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "tests/support/test_dual.hpp"

namespace {

using ascentopt::core::AirBreatherEngine;
using ascentopt::core::AtmosphereState;
using ascentopt::core::RocketEngine;

double rel_err(double got, double want) { return std::abs(got - want) / std::abs(want); }

using testdual::Dual;

// A scramjet-like engine at a hand-computed condition (see the test below).
AirBreatherEngine test_engine() {
  AirBreatherEngine e;
  e.capture_area = 2.0;               // m^2
  e.burner_exit_temperature = 2200.0;  // K
  e.cp = 1005.0;                      // J/(kg K)
  e.fuel_heating_value = 1.2e8;       // J/kg (hydrogen, ~120 MJ/kg)
  e.validate();
  return e;
}

// ---------------------------------------------------------------- rocket --

// eq 53 T = mdot C with exactly representable inputs: 250 kg/s * 3000 m/s =
// 750000 N; one multiplication of exact doubles, so compared exactly.
TEST(RocketEngine, ThrustIsMassFlowTimesExhaustSpeed) {
  RocketEngine r;
  r.exhaust_speed = 3000.0;
  r.mass_flow = 250.0;
  r.validate();
  EXPECT_EQ(r.thrust(), 750000.0);
}

// eq 53 at random (C, mdot): T / mdot recovers C to rel 1e-15 (one rounding
// in the product, one in the check's division).
TEST(RocketEngine, ThrustOverMassFlowRecoversExhaustSpeedAtRandomInputs) {
  std::mt19937 rng(53);
  std::uniform_real_distribution<double> c(1500.0, 4500.0), mdot(1.0, 15000.0);
  for (int i = 0; i < 100; ++i) {
    RocketEngine r;
    r.exhaust_speed = c(rng);
    r.mass_flow = mdot(rng);
    EXPECT_LT(rel_err(r.thrust() / r.mass_flow, r.exhaust_speed), 1e-15);
  }
}

// Heating value (core/propulsion.hpp): the second-law booking C^2 / (2 rae),
// rae = 0.5 and C = 3000 giving 9e6 J/kg, twice the jet's 4.5e6; the thesis
// code's rae C^2 / 2 gives 2.25e6 (Appendix A), less than the jet carries.
// All products exact in binary. At rae = 1 both are C^2/2.
TEST(RocketEngine, HeatingValueUnderBothBookings) {
  RocketEngine r;
  r.exhaust_speed = 3000.0;
  r.mass_flow = 1.0;
  r.accelerator_efficiency = 0.5;
  EXPECT_EQ(r.heating_value(), 9e6);  // the default: second_law
  r.accelerator_energy = ascentopt::core::AcceleratorEnergy::thesis_code;
  EXPECT_EQ(r.heating_value(), 2.25e6);
  r.accelerator_efficiency = 1.0;
  EXPECT_EQ(r.heating_value(), 4.5e6);
  r.accelerator_energy = ascentopt::core::AcceleratorEnergy::second_law;
  EXPECT_EQ(r.heating_value(), 4.5e6);
}

// Input checks: C > 0, mdot > 0, rae in (0, 1]; NaN must be refused too.
TEST(RocketEngine, ValidateRejectsNonPhysicalInputs) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto make = [](double c, double mdot, double rae) {
    RocketEngine r;
    r.exhaust_speed = c;
    r.mass_flow = mdot;
    r.accelerator_efficiency = rae;
    return r;
  };
  EXPECT_NO_THROW(make(3000.0, 10.0, 1.0).validate());
  EXPECT_THROW(make(0.0, 10.0, 1.0).validate(), std::invalid_argument);
  EXPECT_THROW(make(nan, 10.0, 1.0).validate(), std::invalid_argument);
  EXPECT_THROW(make(3000.0, -1.0, 1.0).validate(), std::invalid_argument);
  EXPECT_THROW(make(3000.0, nan, 1.0).validate(), std::invalid_argument);
  EXPECT_THROW(make(3000.0, 10.0, 0.0).validate(), std::invalid_argument);
  EXPECT_THROW(make(3000.0, 10.0, 1.0001).validate(), std::invalid_argument);
  EXPECT_THROW(make(3000.0, 10.0, nan).validate(), std::invalid_argument);
  RocketEngine throttled = make(3000.0, 10.0, 1.0);
  EXPECT_FALSE(throttled.throttleable());  // the thesis's rockets: fixed thrust
  throttled.min_throttle = 0.4;
  EXPECT_NO_THROW(throttled.validate());
  EXPECT_TRUE(throttled.throttleable());
  for (double bad : {0.0, -0.1, 1.0001, nan}) {
    throttled.min_throttle = bad;
    EXPECT_THROW(throttled.validate(), std::invalid_argument) << bad;
  }
}

// ---------------------------------------------------------- air-breather --

// eq 54 and the burner balance at a hand-computed point: T = 220 K,
// rho = 0.04 kg/m^3, V = 1500 m/s, M = 5, gamma = 1.4, A = 2 m^2, Tt4 = 2200 K,
// cp = 1005, H = 1.2e8:
//   mdot_air = 0.04 * 1500 * 2 = 120 kg/s
//   Tt0 = 220 (1 + 0.2 * 25) = 1320 K
//   sqrt(2 * 1005 * 2200) = sqrt(4422000) = 2102.855201862458 m/s
//   T = 120 (2102.855201862458 - 1500) = 72342.62422349499 N
//   mdot_f = 120 * 1005 * 880 / 1.2e8 = 0.8844 kg/s
// rel 1e-13: the hand values carry 16 digits and the code does ~6 roundings.
TEST(AirBreatherEngine, ThrustAndFuelFlowMatchHandComputedCondition) {
  const AirBreatherEngine e = test_engine();
  const AtmosphereState<double> atm{220.0, 2525.0, 0.04};
  const auto out = e.evaluate(atm, 1500.0, 5.0, 1.4);
  EXPECT_FALSE(out.burner_overheated);
  EXPECT_LT(rel_err(out.air_flow, 120.0), 1e-13);
  EXPECT_LT(rel_err(out.inlet_total_temperature, 1320.0), 1e-13);
  EXPECT_LT(rel_err(out.thrust, 72342.62422349499), 1e-13);
  EXPECT_LT(rel_err(out.fuel_flow, 0.8844), 1e-13);
}

// eq 54: the thrust vanishes when the flight speed equals the 'maximum
// possible' exit speed sqrt(2 cp Tt4) (here Tt0 < Tt4 because M is set
// low). Absolute 1e-9 N: the bracket cancels to within one ulp of ~2100 m/s
// (4.5e-13 m/s) times mdot_air ~ 170 kg/s, i.e. < 1e-10 N.
TEST(AirBreatherEngine, ThrustIsZeroAtMaximumExitSpeed) {
  const AirBreatherEngine e = test_engine();
  const double exit_speed = std::sqrt(2.0 * e.cp * e.burner_exit_temperature);
  const AtmosphereState<double> atm{220.0, 2525.0, 0.04};
  const auto out = e.evaluate(atm, exit_speed, 3.0, 1.4);
  ASSERT_FALSE(out.burner_overheated);
  EXPECT_GT(out.air_flow, 100.0);
  EXPECT_NEAR(out.thrust, 0.0, 1e-9);
  // Slightly slower flight gives positive thrust (sign of the bracket).
  EXPECT_GT(e.evaluate(atm, exit_speed - 1.0, 3.0, 1.4).thrust, 0.0);
}

// Burner energy balance (Appendix A): mdot_f H == mdot_air cp (Tt4 - Tt0) at
// random subsonic-to-hypersonic conditions below the burner limit, and the
// reported Tt0 is T (1 + (g-1)/2 M^2) for both gamma = 1.4 and 1.3 (the
// gamma argument must be used). rel 1e-13: a handful of roundings.
TEST(AirBreatherEngine, FuelFlowClosesBurnerEnergyBalanceAtRandomConditions) {
  const AirBreatherEngine e = test_engine();
  std::mt19937 rng(54);
  std::uniform_real_distribution<double> temp(190.0, 290.0), rho(1e-4, 1.2), mach(0.3, 6.0),
      speed_scale(280.0, 320.0);
  int checked = 0;
  for (int i = 0; i < 200; ++i) {
    for (double gamma : {1.4, 1.3}) {
      const AtmosphereState<double> atm{temp(rng), 1.0e4, rho(rng)};
      const double m = mach(rng);
      const double v = m * speed_scale(rng);
      const auto out = e.evaluate(atm, v, m, gamma);
      const double tt0 = atm.temperature * (1.0 + 0.5 * (gamma - 1.0) * m * m);
      EXPECT_LT(rel_err(out.inlet_total_temperature, tt0), 1e-14);
      EXPECT_LT(rel_err(out.air_flow, atm.density * v * e.capture_area), 1e-14);
      if (tt0 >= e.burner_exit_temperature) continue;
      ++checked;
      const double heat_in = out.fuel_flow * e.fuel_heating_value;
      const double heat_needed = out.air_flow * e.cp * (e.burner_exit_temperature - tt0);
      EXPECT_LT(rel_err(heat_in, heat_needed), 1e-13);
      EXPECT_LT(rel_err(out.thrust, out.air_flow * (std::sqrt(2.0 * e.cp * e.burner_exit_temperature) - v)),
                1e-13);
    }
  }
  EXPECT_GT(checked, 100);  // the sample must mostly exercise the burning branch
}

// Burner limit: Tt0 >= Tt4 sets burner_overheated and zero fuel and thrust;
// Tt0 below Tt4 burns a positive fuel flow. Tt4 = 2200 K; the equality case
// is built with M = 0 and T = Tt4 so that no rounding is involved (exact
// comparisons); the other cases are 40 K or more from the limit.
TEST(AirBreatherEngine, OverheatedFlagWhenInletTotalTemperatureReachesBurnerLimit) {
  const AirBreatherEngine e = test_engine();
  const AtmosphereState<double> atm{200.0, 1000.0, 0.01};

  // Just below: M^2 = 49 -> Tt0 = 2160 K.
  const auto below = e.evaluate(atm, 2000.0, 7.0, 1.4);
  EXPECT_FALSE(below.burner_overheated);
  EXPECT_GT(below.fuel_flow, 0.0);
  EXPECT_GT(below.thrust, 0.0);

  // Exact boundary with M = 0 (no rounding at all): T = Tt4.
  const AtmosphereState<double> hot{2200.0, 1000.0, 0.01};
  const auto boundary = e.evaluate(hot, 100.0, 0.0, 1.4);
  EXPECT_EQ(boundary.inlet_total_temperature, 2200.0);
  EXPECT_TRUE(boundary.burner_overheated);
  EXPECT_EQ(boundary.fuel_flow, 0.0);
  EXPECT_EQ(boundary.thrust, 0.0);

  // Well above: M = 8 -> Tt0 = 200 (1 + 12.8) = 2760 K.
  const auto above = e.evaluate(atm, 2400.0, 8.0, 1.4);
  EXPECT_TRUE(above.burner_overheated);
  EXPECT_EQ(above.fuel_flow, 0.0);
  EXPECT_EQ(above.thrust, 0.0);
  EXPECT_GT(above.air_flow, 0.0);  // air still flows; only heat addition stops
  EXPECT_LT(rel_err(above.inlet_total_temperature, 2760.0), 1e-15);
}

// Derivatives through the template (dual numbers) match the closed forms of
// eq 54: dT/dV = rho A (sqrt(2 cp Tt4) - 2 V) at fixed M, and
// d mdot_f / dM = -mdot_air cp T (g-1) M / H. rel 1e-13 (same arithmetic as
// the values, a few more roundings).
TEST(AirBreatherEngine, DualNumberDerivativesMatchClosedForm) {
  const AirBreatherEngine e = test_engine();
  const double rho = 0.04, temp = 220.0, v = 1500.0, m = 5.0, g = 1.4;
  const double ve = std::sqrt(2.0 * e.cp * e.burner_exit_temperature);
  const AtmosphereState<Dual> atm{Dual(temp), Dual(1.0e4), Dual(rho)};

  const auto by_speed = e.evaluate(atm, Dual(v, 1.0), Dual(m), g);
  EXPECT_LT(rel_err(by_speed.thrust.v, rho * v * e.capture_area * (ve - v)), 1e-13);
  EXPECT_LT(rel_err(by_speed.thrust.d, rho * e.capture_area * (ve - 2.0 * v)), 1e-13);

  const auto by_mach = e.evaluate(atm, Dual(v), Dual(m, 1.0), g);
  const double mdot_air = rho * v * e.capture_area;
  EXPECT_LT(rel_err(by_mach.fuel_flow.d, -mdot_air * e.cp * temp * (g - 1.0) * m / e.fuel_heating_value),
            1e-13);
  EXPECT_EQ(by_mach.thrust.d, 0.0);  // eq 54 has no Mach dependence
}

// Input checks: A > 0, Tt4 > 0, cp > 0, H > 0.
TEST(AirBreatherEngine, ValidateRejectsNonPhysicalInputs) {
  EXPECT_NO_THROW(test_engine().validate());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double bad : {0.0, -1.0, nan}) {
    SCOPED_TRACE(bad);
    AirBreatherEngine e = test_engine();
    e.capture_area = bad;
    EXPECT_THROW(e.validate(), std::invalid_argument);
    e = test_engine();
    e.burner_exit_temperature = bad;
    EXPECT_THROW(e.validate(), std::invalid_argument);
    e = test_engine();
    e.cp = bad;
    EXPECT_THROW(e.validate(), std::invalid_argument);
    e = test_engine();
    e.fuel_heating_value = bad;
    EXPECT_THROW(e.validate(), std::invalid_argument);
  }
}

}  // namespace
