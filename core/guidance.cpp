#include "core/guidance.hpp"

#include <algorithm>
#include <cmath>

namespace ascentopt::core {

// Thesis: "the necessary wing angle to balance lift and weight was
// calculated at each time step"; here by bracketed false position on the lift.
double balance_wing_angle(const WingFlight& flight, const WingAerodynamics& aero, double max_wing_angle) {
  const AtmosphereState<double>& atm = flight.atmosphere;
  const double weight = flight.weight;
  const double upper = 1.5 * max_wing_angle;
  auto lift_excess = [&](double a) {
    return aero_forces(atm, flight.speed, a, aero.geometry, flight.body_factor, aero.options).lift - weight;
  };
  if (atm.density <= 0.0) return upper;
  double lo = 0.0, hi = upper;
  double f_lo = lift_excess(lo), f_hi = lift_excess(hi);
  if (f_hi < 0.0) return upper;  // no angle balances the weight: the wing-angle limit fails the run
  if (f_lo >= 0.0) return 0.0;
  auto shrink = [&](double m) {
    const double fm = lift_excess(m);
    if (fm < 0.0) {
      lo = m;
      f_lo = fm;
    } else {
      hi = m;
      f_hi = fm;
    }
    return fm;
  };
  for (int it = 0; it < 60 && (hi - lo) > 1e-12; ++it) {
    // False position, with a bisection every third step so a side that
    // stalls still moves.
    const double m = it % 3 == 2 ? 0.5 * (lo + hi) : lo - f_lo * (hi - lo) / (f_hi - f_lo);
    if (std::abs(shrink(m)) <= 1e-9 * weight) return m;
  }
  return 0.5 * (lo + hi);
}

double wing_command_rate(const Guidance& g, const WingLeg* leg, const WingLegStart& start, const WingFlight& flight,
                         const WingAerodynamics& aero) {
  const double t = flight.time;
  const double alpha = flight.wing_angle;
  const double path = flight.flight_path_angle;
  // Body-angle limiter (thesis: if the body angle leaves [min, max] to the
  // horizon, the wing angle is corrected by dac each step until it is back).
  const double over = (path - g.max_horizon_angle) / g.limiter_band;
  const double under = (g.min_horizon_angle - path) / g.limiter_band;
  const bool limiter_applies = !leg || leg->law != WingLaw::balance_weight;
  if (limiter_applies && (over > 0.0 || under > 0.0)) {
    // The correction saturates at the wing-angle limit: above the atmosphere
    // the wing has no authority, and the thesis code aborts on the limit only
    // where an angle is demanded (the weight-balancing leg).
    const double rate = g.wing_correction_rate * (std::clamp(under, 0.0, 1.0) - std::clamp(over, 0.0, 1.0));
    if ((rate > 0.0 && alpha >= g.max_wing_angle) || (rate < 0.0 && alpha <= -g.max_wing_angle)) return 0.0;
    return rate;
  }
  if (!leg) return 0.0;
  constexpr double kTrackTime = 0.5;  // s: first-order approach inside the rate bound
  switch (leg->law) {
    case WingLaw::limiter: return 0.0;
    case WingLaw::track: return std::clamp((leg->angle - alpha) / kTrackTime, -leg->rate, leg->rate);
    case WingLaw::balance_weight: {
      const double target = balance_wing_angle(flight, aero, g.max_wing_angle);
      return std::clamp((target - alpha) / kTrackTime, -leg->rate, leg->rate);
    }
    case WingLaw::transition: {
      // Rise at the rate bound to the peak, then decay linearly to the hold
      // angle (thesis: absmwasf * mrwalpha decaying over 100 s to mrwalpha).
      const double rise_time = std::max(0.0, (leg->peak_angle - start.wing_angle) / leg->rate);
      const double since_peak = t - start.time - rise_time;
      double target;
      if (since_peak < 0.0) {
        target = start.wing_angle + leg->rate * (t - start.time);
      } else {
        target = std::max(leg->hold_angle, leg->peak_angle * (1.0 - since_peak / leg->decay_time));
      }
      return std::clamp((target - alpha) / kTrackTime, -2.0 * leg->rate - leg->peak_angle / leg->decay_time,
                        2.0 * leg->rate + leg->peak_angle / leg->decay_time);
    }
  }
  return 0.0;
}

double thrust_vector_angle(const ThrustVectorControl& tvc, const PlanarState<double>& state, double altitude,
                           double gravity, double lift, double thrust, EarthShape earth,
                           double apparent_turn_rate) {
  const double speed = state.speed, mass = state.mass;
  const double climb_cmd = std::clamp((tvc.target_altitude - altitude) / tvc.altitude_time_constant,
                                      -tvc.max_climb_rate, tvc.max_climb_rate);
  const double path_cmd = std::asin(std::clamp(climb_cmd / speed, -1.0, 1.0));
  const double turn_cmd = (path_cmd - state.flight_path_angle) / tvc.path_time_constant;
  const double curvature = earth == EarthShape::round ? speed / state.radius : 0.0;
  const double needed =
      mass * speed * (turn_cmd + (gravity / speed - curvature) * std::cos(state.flight_path_angle) - apparent_turn_rate) -
      lift;
  const double limit = std::sin(tvc.max_angle);
  return std::asin(std::clamp(needed / thrust, -limit, limit));
}

}  // namespace ascentopt::core
