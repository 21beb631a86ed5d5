// Tests for core/engine_flows.hpp: the engines burning at one instant, as the
// simulator and the NLP both build them. Closed forms: a rocket group's
// thrust is count mdot C throttle (eq 53) and its propellant energy rae C^2/2;
// an air-breather group is count times core/propulsion.hpp's own eq 54; the
// totals and the tagged flows conserve the mass that leaves the vehicle.
#include "core/engine_flows.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <vector>

#include "optim/jet.hpp"

namespace {

using namespace ascentopt::core;
constexpr auto kCutOff = AirBreatherEngine::PastBurnerLimit::cut_off;
constexpr auto kExtend = AirBreatherEngine::PastBurnerLimit::extend;

AirBreatherEngine scramjet() {
  AirBreatherEngine e;
  e.capture_area = 2.0;
  e.burner_exit_temperature = 2200.0;
  e.cp = 1005.0;
  e.fuel_heating_value = 1.2e8;
  return e;
}

const AtmosphereState<double> kAir{220.0, 2525.0, 0.04};  // K, Pa, kg/m^3

// Three engines of 250 kg/s at C = 3000 m/s, throttled to half: every product
// is exact in binary, so the comparisons are exact.
TEST(EngineFlows, RocketThrustIsCountTimesMassFlowTimesExhaustSpeedTimesThrottle) {
  const std::vector<RocketBurn<double>> rockets{{3.0, 250.0, 3000.0, 0.5, 0.5, -1}};
  const auto f = engine_flows<4>(rockets, std::vector<AirBreatherBurn>{}, kAir, 1500.0, 5.0, 1.4, kCutOff);
  ASSERT_EQ(f.size, 1u);
  EXPECT_TRUE(f.flow[0].rocket);
  EXPECT_EQ(f.flow[0].mass_flow, 375.0);
  EXPECT_EQ(f.flow[0].thrust, 1125000.0);
  EXPECT_EQ(f.flow[0].thrust / f.flow[0].mass_flow, 3000.0);  // throttling keeps the exhaust speed
  EXPECT_EQ(f.flow[0].exhaust_speed, 3000.0);
  EXPECT_EQ(f.flow[0].heating_value, 3000.0 * 3000.0 / 2.0 / 0.5);  // C^2 / (2 rae), the second-law booking
  const std::vector<RocketBurn<double>> thesis{{3.0, 250.0, 3000.0, 0.5, 0.5, -1, AcceleratorEnergy::thesis_code}};
  EXPECT_EQ(engine_flows<4>(thesis, std::vector<AirBreatherBurn>{}, kAir, 1500.0, 5.0, 1.4, kCutOff).flow[0].heating_value,
            0.5 * 3000.0 * 3000.0 / 2.0);  // rae C^2 / 2, the thesis code's
  EXPECT_EQ(f.thrust, 1125000.0);
  EXPECT_EQ(f.mass_flow, 375.0);
  EXPECT_FALSE(f.air_breathing);
}

// The same group as RocketEngine describes it: count engines at full
// throttle give count times the engine's own thrust and heating value.
TEST(EngineFlows, FullThrottleRocketMatchesTheEngineModel) {
  std::mt19937 rng(53);
  std::uniform_real_distribution<double> c(1500.0, 4500.0), mdot(1.0, 5000.0), rae(0.3, 1.0);
  for (int i = 0; i < 100; ++i) {
    RocketEngine engine;
    engine.exhaust_speed = c(rng);
    engine.mass_flow = mdot(rng);
    engine.accelerator_efficiency = rae(rng);
    engine.accelerator_energy = i % 2 ? AcceleratorEnergy::thesis_code : AcceleratorEnergy::second_law;
    const int count = 1 + i % 9;
    const std::vector<RocketBurn<double>> rockets{{double(count), engine.mass_flow, engine.exhaust_speed,
                                                   engine.accelerator_efficiency, 1.0, -1, engine.accelerator_energy}};
    const auto f = engine_flows<1>(rockets, std::vector<AirBreatherBurn>{}, kAir, 100.0, 0.3, 1.4, kCutOff);
    EXPECT_EQ(f.flow[0].thrust, count * engine.thrust());
    EXPECT_EQ(f.flow[0].mass_flow, count * engine.mass_flow);
    EXPECT_EQ(f.flow[0].heating_value, engine.heating_value());
  }
}

// An air-breather group is count times AirBreatherEngine::evaluate at the
// same free stream, under either burner-limit rule; its burner state is reported.
TEST(EngineFlows, AirBreatherIsCountTimesTheEngineModel) {
  const AirBreatherEngine e = scramjet();
  for (auto limit : {kCutOff, kExtend}) {
    const std::vector<AirBreatherBurn> abs{{4, e, 0}};
    const auto f = engine_flows<2>(std::vector<RocketBurn<double>>{}, abs, kAir, 1500.0, 5.0, 1.4, limit);
    const auto one = e.evaluate(kAir, 1500.0, 5.0, 1.4, limit);
    ASSERT_EQ(f.size, 1u);
    EXPECT_FALSE(f.flow[0].rocket);
    EXPECT_EQ(f.flow[0].thrust, 4.0 * one.thrust);
    EXPECT_EQ(f.flow[0].mass_flow, 4.0 * one.fuel_flow);
    EXPECT_EQ(f.flow[0].heating_value, e.fuel_heating_value);
    EXPECT_TRUE(f.air_breathing);
    EXPECT_EQ(f.inlet_total_temperature, one.inlet_total_temperature);
    EXPECT_EQ(f.burner_exit_temperature, e.burner_exit_temperature);
  }
  // Mach 7 at 220 K: Tt0 = 220 (1 + 0.2 * 49) = 2376 K > Tt4. Cut off, the
  // engine gives nothing; extended, eq 54 still gives thrust for negative fuel.
  const std::vector<AirBreatherBurn> abs{{1, e, 0}};
  const auto cut = engine_flows<1>(std::vector<RocketBurn<double>>{}, abs, kAir, 2100.0, 7.0, 1.4, kCutOff);
  EXPECT_EQ(cut.thrust, 0.0);
  EXPECT_EQ(cut.mass_flow, 0.0);
  EXPECT_GT(cut.inlet_total_temperature, cut.burner_exit_temperature);
  const auto ext = engine_flows<1>(std::vector<RocketBurn<double>>{}, abs, kAir, 2100.0, 7.0, 1.4, kExtend);
  EXPECT_GT(ext.thrust, 0.0);
  EXPECT_LT(ext.mass_flow, 0.0);
}

// Mass conservation: the total is the sum of the groups, and the tagged
// flows (per stage, or per variable-flow state) partition it; the energy
// ledger reads the same flows (sum mdot, sum mdot H).
TEST(EngineFlows, TotalsAndTaggedFlowsConserveTheMassFlow) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    std::vector<RocketBurn<double>> rockets;
    for (int k = 0; k < 5; ++k)
      rockets.push_back({double(1 + k), 10 + 500 * u(rng), 2000 + 2500 * u(rng), 0.5 + 0.5 * u(rng), 0.4 + 0.6 * u(rng), k % 3 - 1});
    const std::vector<AirBreatherBurn> abs{{2, scramjet(), 1}};
    const auto f = engine_flows<6>(rockets, abs, kAir, 1500.0, 5.0, 1.4, kCutOff);
    ASSERT_EQ(f.size, 6u);
    double thrust = 0.0, mdot = 0.0, fuel_power = 0.0;
    for (const auto& g : f) {
      thrust += g.thrust;
      mdot += g.mass_flow;
      fuel_power += g.mass_flow * g.heating_value;
    }
    EXPECT_EQ(f.thrust, thrust);  // summed in the same order: exactly
    EXPECT_EQ(f.mass_flow, mdot);
    EXPECT_NEAR(f.slot_flow(-1) + f.slot_flow(0) + f.slot_flow(1), f.mass_flow, 1e-13 * f.mass_flow);
    EXPECT_EQ(f.slot_flow(2), 0.0);
    // Rockets first, in order, then the air-breathers, each with its tag.
    for (int k = 0; k < 5; ++k) EXPECT_EQ(f.slot[static_cast<std::size_t>(k)], k % 3 - 1);
    EXPECT_FALSE(f.flow[5].rocket);
    EXPECT_EQ(f.slot[5], 1);
    const auto e = energy_rates(1e5, 1500.0, 10.0, 5.0, 9.5, 0.0, 0.0, f);
    EXPECT_EQ(e.propellant_rate, f.mass_flow);
    EXPECT_NEAR(e.fuel_power, fuel_power, 1e-14 * fuel_power);
  }
}

// With dual numbers: the thrust's derivative in the throttle is count mdot C,
// its second derivative zero; a fixed-thrust group has none.
TEST(EngineFlows, DualNumbersCarryTheThrottleDerivative) {
  using J = ascentopt::optim::Jet<1>;
  const J throttle = J::variable(0.75, 0);
  const std::vector<RocketBurn<J>> rockets{{2.0, 100.0, 3000.0, 1.0, throttle, 0}, {1.0, 50.0, 2000.0, 1.0, J(1.0), -1}};
  const AtmosphereState<J> air{J(220.0), J(2525.0), J(0.04)};
  const auto f = engine_flows<2>(rockets, std::vector<AirBreatherBurn>{}, air, J(1500.0), J(5.0), 1.4, kCutOff);
  EXPECT_EQ(f.flow[0].thrust.v, 0.75 * 2.0 * 100.0 * 3000.0);
  EXPECT_EQ(f.flow[0].thrust.g[0], 2.0 * 100.0 * 3000.0);
  EXPECT_EQ(f.flow[0].thrust.h(0, 0), 0.0);
  EXPECT_EQ(f.flow[1].thrust.g[0], 0.0);
  EXPECT_EQ(f.slot_flow(0).g[0], 200.0);
  EXPECT_EQ(f.mass_flow.v, 150.0 + 50.0);
}

TEST(EngineFlows, MoreGroupsThanTheCapacityAreRefused) {
  const std::vector<RocketBurn<double>> rockets(3, {1.0, 10.0, 3000.0, 1.0, 1.0, -1});
  EXPECT_THROW(engine_flows<2>(rockets, std::vector<AirBreatherBurn>{}, kAir, 100.0, 0.3, 1.4, kCutOff), std::length_error);
  EXPECT_NO_THROW(engine_flows<3>(rockets, std::vector<AirBreatherBurn>{}, kAir, 100.0, 0.3, 1.4, kCutOff));
}

}  // namespace
