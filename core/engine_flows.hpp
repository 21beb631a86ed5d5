#pragma once
// The engines burning at one instant: each group's thrust, mass flow and
// energy terms, and their totals. One definition for the simulator (double)
// and the optimiser's models (dual numbers), so that what the NLP optimises
// is what the re-simulation flies.
//
// Rockets follow eq 53 at a throttle (a fraction of the rated mass flow; the
// exhaust speed, hence the thrust per kilogram, is kept), with the thesis's
// propellant energy rae C^2/2; air-breathers follow eq 54 with the burner
// balance (AirBreatherEngine::evaluate).
#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "core/atmosphere_state.hpp"
#include "core/energy.hpp"
#include "core/propulsion.hpp"

namespace ascentopt::core {

// A group of identical rockets burning together.
template <typename T>
struct RocketBurn {
  double count = 1.0;                   // engines in the group
  double mass_flow = 0.0;               // kg/s per engine at full throttle
  double exhaust_speed = 0.0;           // C, m/s
  double accelerator_efficiency = 1.0;  // rae
  T throttle{1.0};                      // fraction of the rated mass flow
  int slot = -1;                        // the caller's tag for this group's flow; -1: none
  AcceleratorEnergy accelerator_energy = AcceleratorEnergy::second_law;
};

// A group of identical air-breathers burning together.
struct AirBreatherBurn {
  int count = 1;
  AirBreatherEngine engine;
  int slot = -1;  // as RocketBurn::slot
};

// The flows of at most N groups, rockets first, each in the order given.
template <typename T, std::size_t N>
struct EngineFlows {
  std::array<EngineFlow<T>, N> flow{};
  std::array<int, N> slot{};  // the tag of each flow
  std::size_t size = 0;
  T thrust{0.0};     // N, along the thrust line
  T mass_flow{0.0};  // kg/s, propellant leaving the vehicle
  // The air-breather's burner (the last group, if several): the inlet total
  // temperature Tt0 it sees and the burner exit temperature Tt4 it must stay below.
  bool air_breathing = false;
  T inlet_total_temperature{0.0};
  double burner_exit_temperature = 0.0;

  // Iterable by energy_rates().
  const EngineFlow<T>* begin() const { return flow.data(); }
  const EngineFlow<T>* end() const { return flow.data() + size; }

  // The mass flow of the groups tagged k (a stage's or a variable-flow
  // state's propellant rate), summed in the order the groups were given.
  T slot_flow(int k) const {
    T sum{0.0};
    for (std::size_t i = 0; i < size; ++i)
      if (slot[i] == k) sum += flow[i].mass_flow;
    return sum;
  }
};

// The flows of the burning rockets and air-breathers at a flight state
// (atm, speed and Mach number of the free stream; the air-breathers'
// past_limit as in AirBreatherEngine::evaluate). Rockets and AirBreathers
// are ranges of RocketBurn<T> and AirBreatherBurn; more than N groups
// together is a std::length_error.
template <std::size_t N, typename T, typename Rockets, typename AirBreathers>
EngineFlows<T, N> engine_flows(Rockets&& rockets, AirBreathers&& airbreathers, const AtmosphereState<T>& atm,
                               const T& speed, const T& mach, double gamma,
                               AirBreatherEngine::PastBurnerLimit past_limit) {
  EngineFlows<T, N> out;
  auto next = [&out](int slot) -> EngineFlow<T>& {
    if (out.size == N) throw std::length_error("engine_flows: more than " + std::to_string(N) + " engine groups burn together");
    out.slot[out.size] = slot;
    return out.flow[out.size++];
  };
  for (auto&& item : rockets) {
    const RocketBurn<T>& r = item;
    EngineFlow<T>& f = next(r.slot);
    f.mass_flow = r.throttle * r.count * r.mass_flow;
    f.thrust = r.throttle * r.count * (r.mass_flow * r.exhaust_speed);  // eq 53
    f.heating_value = T(rocket_heating_value(r.exhaust_speed, r.accelerator_efficiency, r.accelerator_energy));
    f.exhaust_speed = T(r.exhaust_speed);
    out.thrust += f.thrust;
    out.mass_flow += f.mass_flow;
  }
  for (auto&& item : airbreathers) {
    const AirBreatherBurn& a = item;
    const AirBreatherOutput<T> e = a.engine.evaluate(atm, speed, mach, gamma, past_limit);
    EngineFlow<T>& f = next(a.slot);
    f.rocket = false;
    f.mass_flow = double(a.count) * e.fuel_flow;
    f.thrust = double(a.count) * e.thrust;
    f.heating_value = T(a.engine.fuel_heating_value);
    out.thrust += f.thrust;
    out.mass_flow += f.mass_flow;
    out.air_breathing = true;
    out.inlet_total_temperature = e.inlet_total_temperature;
    out.burner_exit_temperature = a.engine.burner_exit_temperature;
  }
  return out;
}

}  // namespace ascentopt::core
