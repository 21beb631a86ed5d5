#pragma once
// Engine models of thesis section 4.2.4: the rocket (eq 53) and the
// air-breather (eq 54 with the burner energy balance of Appendix A).
#include <stdexcept>
#include <string>

#include "core/atmosphere_state.hpp"
#include "core/scalar.hpp"

namespace ascentopt::core {

// How a rocket's propellant energy H is booked when only the share rae (the
// accelerator efficiency, thesis section 4.2.7) of it ends up in the jet's
// kinetic energy C^2/2:
//   second_law  H = C^2 / (2 rae): the propellant holds at least the energy
//               its jet carries, and the accelerator loss H - C^2/2 =
//               (1 - rae) H is never negative (the default);
//   thesis_code H = rae C^2 / 2, as the thesis's Appendix A code books it:
//               less than the jet's energy, so the "accelerator loss" is
//               negative; kept to reproduce the thesis's tables.
// Both are the same at rae = 1 (every shipped vehicle).
enum class AcceleratorEnergy { second_law, thesis_code };

inline double rocket_heating_value(double exhaust_speed, double accelerator_efficiency, AcceleratorEnergy booking) {
  const double jet = exhaust_speed * exhaust_speed / 2.0;
  return booking == AcceleratorEnergy::thesis_code ? accelerator_efficiency * jet : jet / accelerator_efficiency;
}

struct RocketEngine {
  double exhaust_speed = 0.0;  // C, m/s (Isp * g0)
  double mass_flow = 0.0;      // kg/s, per engine
  double accelerator_efficiency = 1.0;  // rae: the share of the propellant's energy that reaches the jet
  AcceleratorEnergy accelerator_energy = AcceleratorEnergy::second_law;
  // The lowest throttle setting, as a fraction of the rated mass flow; 1 is
  // the thesis's fixed-thrust rocket. Throttling scales the mass flow and
  // the thrust together (the exhaust speed, hence eq 53's ratio, is kept).
  double min_throttle = 1.0;

  void validate() const {
    if (!(exhaust_speed > 0.0)) throw std::invalid_argument("rocket exhaust speed must be > 0");
    if (!(mass_flow > 0.0)) throw std::invalid_argument("rocket mass flow must be > 0");
    if (!(accelerator_efficiency > 0.0 && accelerator_efficiency <= 1.0))
      throw std::invalid_argument("rocket accelerator efficiency must be in (0, 1]");
    if (!(min_throttle > 0.0 && min_throttle <= 1.0)) throw std::invalid_argument("rocket min throttle must be in (0, 1]");
  }
  bool throttleable() const { return min_throttle < 1.0; }
  double thrust() const { return mass_flow * exhaust_speed; }  // eq 53
  double heating_value() const { return rocket_heating_value(exhaust_speed, accelerator_efficiency, accelerator_energy); }
};

template <typename T>
struct AirBreatherOutput {
  T thrust;          // N
  T air_flow;        // kg/s
  T fuel_flow;       // kg/s
  T inlet_total_temperature;  // K
  bool burner_overheated;     // Tt0 >= Tt4: no heat can be added
};

struct AirBreatherEngine {
  double capture_area = 0.0;          // m^2 (capture-to-cross-section ratio times A_c)
  double burner_exit_temperature = 0.0;  // Tt4, K
  double cp = 1005.0;                 // J/(kg K)
  double fuel_heating_value = 0.0;    // J/kg of fuel

  void validate() const {
    if (!(capture_area > 0.0)) throw std::invalid_argument("air-breather capture area must be > 0");
    if (!(burner_exit_temperature > 0.0)) throw std::invalid_argument("air-breather Tt4 must be > 0");
    if (!(cp > 0.0)) throw std::invalid_argument("air-breather cp must be > 0");
    if (!(fuel_heating_value > 0.0)) throw std::invalid_argument("air-breather heating value must be > 0");
  }

  // eq 54: T = mdot_air (sqrt(2 cp Tt4) - V); fuel from the burner balance
  // mdot_f H = mdot_air cp (Tt4 - Tt0) with Tt0 = T_inf (1 + (g-1)/2 M^2).
  // Past the burner limit the thesis cuts the engine off (no heat can be
  // added); `extend` continues the formulas smoothly instead, for an
  // optimiser that bounds Tt0 <= Tt4 itself and must not see a jump in thrust
  // at its own constraint boundary.
  enum class PastBurnerLimit { cut_off, extend };

  template <typename T>
  AirBreatherOutput<T> evaluate(const AtmosphereState<T>& atm, const T& speed, const T& mach, double gamma,
                                PastBurnerLimit past_limit = PastBurnerLimit::cut_off) const {
    using std::sqrt;
    const T air_flow = atm.density * speed * capture_area;
    const T inlet_tt = atm.temperature * (1.0 + 0.5 * (gamma - 1.0) * mach * mach);
    const bool overheated =
        past_limit == PastBurnerLimit::cut_off && value_of(inlet_tt) >= burner_exit_temperature;
    const T fuel_flow = overheated ? T(0.0)
                                   : air_flow * cp * (burner_exit_temperature - inlet_tt) / fuel_heating_value;
    const T thrust = overheated ? T(0.0) : air_flow * (sqrt(2.0 * cp * burner_exit_temperature) - speed);
    return {thrust, air_flow, fuel_flow, inlet_tt, overheated};
  }
};

}  // namespace ascentopt::core
