#pragma once
// The second-law energy ledger of thesis section 3 (eqs 5-34) and 4.2.7,
// integrated with the trajectory, and its closed-form tools (eqs 28-30, 81).
//
// Lost-work rate (eq 5 rearranged, thrust at eps to the velocity):
//   T_i dS/dt = sum_i mdot_i (H_i + V^2/2) - (T cos eps - D) V
// and, term by term, the mechanisms (no residual bucket):
//   rocket exhaust wake   mdot (C - V)^2 / 2
//   rocket accelerator    mdot (H - C^2/2)          ((1 - rae) mdot H >= 0; negative only under the
//                                                    thesis code's booking, core/propulsion.hpp)
//   steering              T V (1 - cos eps)
//   drag                  D V
//   air-breather cycle    mdot_f (H + V^2/2) - T_ab V
#include <string>
#include <vector>

#include "core/gravity.hpp"
#include "core/scalar.hpp"

namespace ascentopt::core {

// What one engine group contributes at an instant.
template <typename T>
struct EngineFlow {
  bool rocket = true;
  T mass_flow{0.0};     // kg/s
  T thrust{0.0};        // N (along the thrust line)
  T heating_value{0.0}; // J/kg
  T exhaust_speed{0.0}; // m/s (rockets)
};

template <typename T>
struct EnergyRates {
  T fuel_power{0.0};      // sum mdot H, W
  T potential_power{0.0}; // m g dh/dt, W
  T lost_work_rate{0.0};  // W
  T exhaust{0.0}, drag{0.0}, steering{0.0}, airbreather_cycle{0.0}, accelerator{0.0};  // W
  T propellant_rate{0.0};     // kg/s
  T propellant_to_kinetic{0.0};   // kg/s: m d(V^2/2)/dt / (H + V^2/2), thesis Lost_Work dmke
  T propellant_to_potential{0.0}; // kg/s: m g dh/dt / (H + V^2/2), thesis dmpe
  T ideal_accel{0.0}, drag_accel{0.0}, gravity_accel{0.0}, steering_accel{0.0};  // m/s^2, delta-v budget
};

// Rates of the ledger states. speed_rate is dV/dt from the equations of
// motion (so the kinetic allocation uses the same acceleration as the state).
// This form takes the cosine of the thrust's angle to the velocity: a 3-D
// thrust's is the ratio of its work to T V, which has no smooth angle where
// the two are parallel. energy_rates below takes the angle.
template <typename T, typename Flows>
EnergyRates<T> energy_rates_cos(const T& mass, const T& speed, const T& climb_rate, const T& speed_rate,
                                const T& gravity, const T& cos_thrust_angle, const T& drag, const Flows& flows) {
  EnergyRates<T> r;
  const T v2 = 0.5 * speed * speed;
  T thrust{0.0};
  for (const auto& f : flows) {
    r.fuel_power += f.mass_flow * f.heating_value;
    r.propellant_rate += f.mass_flow;
    thrust += f.thrust;
    if (f.rocket) {
      const T slip = f.exhaust_speed - speed;
      r.exhaust += 0.5 * f.mass_flow * slip * slip;
      r.accelerator += f.mass_flow * (f.heating_value - 0.5 * f.exhaust_speed * f.exhaust_speed);
    } else {
      r.airbreather_cycle += f.mass_flow * (f.heating_value + v2) - f.thrust * speed;
    }
  }
  const T one_minus_cos = 1.0 - cos_thrust_angle;
  r.steering = thrust * speed * one_minus_cos;
  r.drag = drag * speed;
  r.potential_power = mass * gravity * climb_rate;
  r.lost_work_rate = r.fuel_power + r.propellant_rate * v2 - (thrust * cos_thrust_angle - drag) * speed;
  if (value_of(r.propellant_rate) > 0.0) {
    const T effective_h = r.fuel_power / r.propellant_rate;
    r.propellant_to_kinetic = mass * speed * speed_rate / (effective_h + v2);
    r.propellant_to_potential = mass * gravity * climb_rate / (effective_h + v2);
  }
  r.ideal_accel = thrust / mass;
  r.steering_accel = thrust * one_minus_cos / mass;
  r.drag_accel = drag / mass;
  r.gravity_accel = climb_rate / speed * gravity;  // g sin(gamma)
  return r;
}

template <typename T, typename Flows>
EnergyRates<T> energy_rates(const T& mass, const T& speed, const T& climb_rate, const T& speed_rate,
                            const T& gravity, const T& thrust_angle, const T& drag, const Flows& flows) {
  using std::cos;
  return energy_rates_cos(mass, speed, climb_rate, speed_rate, gravity, T(cos(thrust_angle)), drag, flows);
}

// Potential energy per kilogram gained from h0 to h: integral of g dh, which
// is path independent because g depends on altitude alone.
double specific_potential(const GravityModel& gravity, double altitude, double reference_altitude);

// The ledger of an impulsive burn (the circularisation of eqs 77-79), booked
// as a short constant-direction burn along dV: the same mechanism terms,
// integrated by Gauss-Legendre quadrature along the velocity change.
struct ImpulseLedger {
  double propellant = 0, fuel = 0, lost_work = 0, exhaust = 0, steering = 0, accelerator = 0;
  double propellant_to_kinetic = 0;
  double ideal_delta_v = 0, steering_delta_v = 0;
  double final_mass = 0;
};
ImpulseLedger impulse_ledger(double initial_mass, double speed, double flight_path_angle, double target_speed,
                             double exhaust_speed, double heating_value);

// The mass fractions of the liftoff mass (thesis Fig 5.7): propellant
// burned P = P_KE + P_PE + P_LOSS, unused propellant UP, structure D and
// payload PL.
struct LambdaBreakdown {
  double P = 0, P_KE = 0, P_PE = 0, P_LOSS = 0, UP = 0, D = 0, PL = 0;
};

// What a flight measured, in kg.
struct MassBudget {
  double liftoff = 0;
  double propellant_burned = 0;
  // The shares of it that went to kinetic and to potential energy (the
  // ledger's dm_KE and dm_PE: m d(V^2/2) and m g dh over H + V^2/2).
  double propellant_to_kinetic = 0, propellant_to_potential = 0;
  // Left in the stages still attached, plus what dropped stages carried off unburned.
  double unused_propellant = 0;
  double structural = 0;  // inert mass of every stage, attached or dropped
  double payload = 0;
};

// Eqs 14-34's fractions of the liftoff mass. P_LOSS is what the burned
// propellant gave to neither kinetic nor potential energy (eq 23). UP is the
// unused propellant itself, so P + UP + D + PL = 1 is not built in: it holds
// only when every kilogram at liftoff is accounted for.
LambdaBreakdown lambda_breakdown(const MassBudget& m);

// Eq 34, the velocity-change breakdown: its three terms (velocity change,
// altitude change, lost work), each over (H + Vf^2/2) and scaled by
// 1 + g dh / (2 (H + Vf^2/2)). P is their sum, eq 34's lambda_P: it treats
// the mission as one stage with one heating value, so it differs from the
// flown lambda_P (the thesis's "rebalancing"); UP, D and PL are copied.
LambdaBreakdown velocity_change_breakdown(const LambdaBreakdown& energy_breakdown, double heating_value, double vi,
                                          double vf, double hi, double hf, double g0, double lost_work,
                                          double initial_mass);

// Eq 81: the lost work of a stage from its end states, with the potential
// integral approximated at constant mass flow and constant g.
double lost_work_eq81(double heating_value, double vi, double vf, double propellant_used, double initial_mass,
                      double hi, double hf, double g0);

// Eqs 28-30: the SSTO breakdown for a propellant fraction lambda_P, from rest
// at the ground to speed vf at altitude hf.
struct SstoBreakdown {
  double P = 0, P_KE = 0, P_PE = 0, P_LOSS = 0;
};
SstoBreakdown ssto_breakdown(double lambda_p, double heating_value, double hf, double vf, double g0);
// The smallest thermodynamically possible propellant fraction (lambda_P,LOSS = 0).
double ssto_minimum_propellant_fraction(double heating_value, double hf, double vf, double g0);

}  // namespace ascentopt::core
