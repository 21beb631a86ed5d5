// Tests for core/guidance.hpp: the thesis's hand-tuned guidance laws
// (section 4.2.6, Appendix A) on the RABCC's wing and guidance constants:
// the weight-balancing angle, the body-angle limiter, the wing legs and the
// thrust-vector altitude targeting, each from its own inputs.
#include "core/guidance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "problems/ascent/mission_config.hpp"
#include "tests/support/test_paths.hpp"

namespace {

using namespace ascentopt;
using ascentopt::testing::source_path;

const core::Mission& rabcc() {
  static const core::Mission m = problems::load_mission(source_path("configs/rabcc.yaml")).mission;
  return m;
}

core::WingAerodynamics wing() { return {rabcc().vehicle.geometry, rabcc().models.aero}; }

// Level flight at 25 km and 2 km/s, the wing at `alpha`, within the horizon limits.
core::WingFlight flight(double alpha, double weight) {
  core::WingFlight f;
  f.time = 100.0;
  f.wing_angle = alpha;
  f.flight_path_angle = 10.0 * core::kDegToRad;
  f.atmosphere = rabcc().models.atmosphere.at(25000.0);
  f.speed = 2000.0;
  f.weight = weight;
  f.body_factor = rabcc().vehicle.airbreather_body_factor;
  return f;
}

double lift(const core::WingFlight& f, double alpha) {
  return core::aero_forces(f.atmosphere, f.speed, alpha, wing().geometry, f.body_factor, wing().options).lift;
}

TEST(BalanceWingAngle, TheAngleFoundLiftsTheWeight) {
  const double max_wing = rabcc().guidance.max_wing_angle;
  for (double deg : {1.0, 5.0, 12.0}) {
    const core::WingFlight probe = flight(0.0, 0.0);
    const double weight = lift(probe, deg * core::kDegToRad);
    const double a = core::balance_wing_angle(flight(0.0, weight), wing(), max_wing);
    // The law stops at a lift within 1e-9 of the weight (or a bracket of 1e-12 rad).
    EXPECT_NEAR(lift(probe, a), weight, 1e-9 * weight) << deg;
    EXPECT_NEAR(a, deg * core::kDegToRad, 1e-6) << deg;
  }
}

TEST(BalanceWingAngle, TheSearchEndsAtItsBoundsWhereNoAngleBalances) {
  const double max_wing = rabcc().guidance.max_wing_angle;
  const core::WingFlight probe = flight(0.0, 0.0);
  // Heavier than the lift at 1.5 times the limit: the upper end, which the wing-angle limit fails.
  const double too_heavy = 2.0 * lift(probe, 1.5 * max_wing);
  EXPECT_EQ(core::balance_wing_angle(flight(0.0, too_heavy), wing(), max_wing), 1.5 * max_wing);
  // Above the atmosphere no angle lifts anything.
  core::WingFlight vacuum = flight(0.0, 1e5);
  vacuum.atmosphere.density = 0.0;
  EXPECT_EQ(core::balance_wing_angle(vacuum, wing(), max_wing), 1.5 * max_wing);
  // Nothing to balance: zero incidence.
  EXPECT_EQ(core::balance_wing_angle(flight(0.0, 0.0), wing(), max_wing), 0.0);
}

// The limiter: past a horizon-angle limit by a fraction of the band the wing
// turns at that fraction of the correction rate, at most the rate, and not
// beyond the wing-angle limit; inside the limits it is silent.
TEST(WingCommandRate, TheBodyAngleLimiterCorrectsProportionallyAndSaturates) {
  const core::Guidance& g = rabcc().guidance;
  const core::WingLeg limiter{};
  core::WingFlight f = flight(0.0, 0.0);
  EXPECT_EQ(core::wing_command_rate(g, &limiter, {}, f, wing()), 0.0);
  f.flight_path_angle = g.max_horizon_angle + 0.5 * g.limiter_band;
  EXPECT_NEAR(core::wing_command_rate(g, &limiter, {}, f, wing()), -0.5 * g.wing_correction_rate, 1e-12);
  f.flight_path_angle = g.max_horizon_angle + 10.0 * g.limiter_band;
  EXPECT_EQ(core::wing_command_rate(g, &limiter, {}, f, wing()), -g.wing_correction_rate);
  EXPECT_EQ(core::wing_command_rate(g, nullptr, {}, f, wing()), -g.wing_correction_rate);  // unpowered too
  f.wing_angle = -g.max_wing_angle;
  EXPECT_EQ(core::wing_command_rate(g, &limiter, {}, f, wing()), 0.0);
  f.wing_angle = 0.0;
  f.flight_path_angle = g.min_horizon_angle - 10.0 * g.limiter_band;
  EXPECT_EQ(core::wing_command_rate(g, &limiter, {}, f, wing()), g.wing_correction_rate);
  // A weight-balancing leg flies its own law past the limits.
  core::WingLeg balance;
  balance.law = core::WingLaw::balance_weight;
  balance.rate = 1.0;
  EXPECT_EQ(core::wing_command_rate(g, &balance, {}, f, wing()), 0.0);  // weight 0: hold zero incidence
  EXPECT_EQ(core::wing_command_rate(g, nullptr, {}, flight(0.0, 0.0), wing()), 0.0);
}

TEST(WingCommandRate, TrackTurnsAtMostAtItsRateTowardItsAngle) {
  const core::Guidance& g = rabcc().guidance;
  core::WingLeg track;
  track.law = core::WingLaw::track;
  track.angle = 2.0 * core::kDegToRad;
  track.rate = 0.05 * core::kDegToRad;
  EXPECT_EQ(core::wing_command_rate(g, &track, {}, flight(0.0, 0.0), wing()), track.rate);
  EXPECT_EQ(core::wing_command_rate(g, &track, {}, flight(0.5, 0.0), wing()), -track.rate);
  // Within the rate bound: a first-order approach over 0.5 s.
  const double near = track.angle - 0.01 * track.rate;
  EXPECT_NEAR(core::wing_command_rate(g, &track, {}, flight(near, 0.0), wing()), 0.02 * track.rate, 1e-15);
}

TEST(WingCommandRate, BalanceWeightTracksTheBalancingAngle) {
  const core::Guidance& g = rabcc().guidance;
  core::WingLeg balance;
  balance.law = core::WingLaw::balance_weight;
  balance.rate = 1.0;
  const double weight = lift(flight(0.0, 0.0), 4.0 * core::kDegToRad);
  const double target = core::balance_wing_angle(flight(0.0, weight), wing(), g.max_wing_angle);
  const double alpha = target - 0.1;
  EXPECT_NEAR(core::wing_command_rate(g, &balance, {}, flight(alpha, weight), wing()), 0.1 / 0.5, 1e-12);
}

// The AB-to-rocket transition: rise from the leg's start at the rate bound
// to the peak, then decay linearly to the hold angle over decay_time.
TEST(WingCommandRate, TransitionRisesToItsPeakThenDecaysToItsHoldAngle) {
  const core::Guidance& g = rabcc().guidance;
  core::WingLeg leg;
  leg.law = core::WingLaw::transition;
  leg.rate = 0.8 * core::kDegToRad;
  leg.peak_angle = 16.5 * core::kDegToRad;
  leg.hold_angle = 6.0 * core::kDegToRad;
  leg.decay_time = 100.0;
  const core::WingLegStart start{90.0, 1.0 * core::kDegToRad};
  const double rise = (leg.peak_angle - start.wing_angle) / leg.rate;  // s to the peak
  // Inside the rate bound the command is (target - alpha) / 0.5 s: a wing a
  // little short of the expected target is turned toward it at that rate.
  auto target_at = [&](double t, double expected) {
    core::WingFlight f = flight(expected - 1e-3, 0.0);
    f.time = t;
    return f.wing_angle + 0.5 * core::wing_command_rate(g, &leg, start, f, wing());
  };
  for (const auto& [t, expected] : {std::pair{start.time + 5.0, start.wing_angle + leg.rate * 5.0},
                                   std::pair{start.time + rise + 50.0, leg.peak_angle * 0.5},
                                   std::pair{start.time + rise + 90.0, leg.hold_angle}})  // decayed below the hold
    EXPECT_NEAR(target_at(t, expected), expected, 1e-12) << t;
}

// Thrust-vector targeting at the target altitude in level flight over a
// flat Earth, without lift: the command is to hold the path, so the thrust's
// normal component carries the weight, sin(eps) = m g / T; past the limit it
// saturates.
TEST(ThrustVectorAngle, LevelFlightAtTheTargetCarriesTheWeight) {
  core::ThrustVectorControl tvc;
  tvc.target_altitude = 190000.0;
  tvc.max_angle = 0.5;
  const core::PlanarState<double> s{6378137.0 + 190000.0, 0.0, 7000.0, 0.0, 10000.0};
  const double g = 9.25, thrust = 4.0 * 10000.0 * g;
  EXPECT_NEAR(core::thrust_vector_angle(tvc, s, 190000.0, g, 0.0, thrust, core::EarthShape::flat), std::asin(0.25),
              1e-14);
  // A lift that carries the weight leaves nothing for the thrust.
  EXPECT_NEAR(core::thrust_vector_angle(tvc, s, 190000.0, g, 10000.0 * g, thrust, core::EarthShape::flat), 0.0, 1e-14);
  // A round Earth's curvature carries V^2 / r of it.
  const double round = core::thrust_vector_angle(tvc, s, 190000.0, g, 0.0, thrust, core::EarthShape::round);
  EXPECT_NEAR(std::sin(round) * thrust, 10000.0 * (g - 7000.0 * 7000.0 / s.radius), 1e-6);
  // Too weak a thrust saturates at the angle limit.
  EXPECT_NEAR(core::thrust_vector_angle(tvc, s, 190000.0, g, 0.0, 10000.0 * g, core::EarthShape::flat), tvc.max_angle,
              1e-15);
}

}  // namespace
