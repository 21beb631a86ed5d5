#pragma once
// Forward simulation of a mission under the thesis's hand-tuned guidance.
#include <string>
#include <vector>

#include "core/mission.hpp"

namespace ascentopt::core {

// The thesis's failure conditions (Appendix A STOP branches) as typed reasons.
enum class FailureReason {
  none,
  below_90_percent_of_max_altitude,
  out_of_fuel,
  wing_angle_too_large,
  below_burnout_altitude,
  below_phase_min_altitude,
  ground_impact,
  apex_below_orbit,
  circularisation_propellant,
  burner_overheated,
  time_limit,
  model_domain,
};

std::string to_string(FailureReason reason);
// The thesis's suggestions to the user for each failure.
std::string failure_advice(FailureReason reason);

struct TrajectoryRow {
  double time = 0, downrange = 0, altitude = 0, speed = 0, flight_path_angle = 0;
  double body_angle = 0, angle_of_attack = 0, thrust_angle = 0, mach = 0, dynamic_pressure = 0;
  double thrust = 0, lift = 0, drag = 0, mass = 0, axial_accel_g = 0;
  int phase = 0;  // phase index; phases.size() means unpowered (coast)
};

struct MissionEvent {
  std::string name;
  double time = 0, altitude = 0, speed = 0, downrange = 0, mass = 0;
};

struct SimulationResult {
  bool reached_orbit = false;
  FailureReason failure = FailureReason::none;
  std::string failure_message;
  std::vector<std::string> warnings;

  double final_mass = 0;        // kg in orbit after circularisation
  double circularisation_delta_v = 0, circularisation_propellant = 0, circular_speed = 0;
  double attached_inert_mass = 0;       // inert still attached in orbit
  double unused_propellant = 0;         // propellant still attached in orbit (after circularisation)
  double dropped_propellant = 0;        // propellant jettisoned with spent stages
  double payload_margin = 0;            // unused propellant in orbit: payload that could be added, to first order

  double burnout_time = 0, burnout_altitude = 0, burnout_speed = 0;
  double max_dynamic_pressure = 0, max_axial_accel_g = 0;
  long shock_detached_steps = 0;

  std::vector<MissionEvent> events;
  std::vector<TrajectoryRow> trajectory;
  std::vector<std::string> phase_names;

  IntegrationStats stats;
  double wall_seconds = 0;
};

SimulationResult simulate(const Mission& mission);

// Interpolates the trajectory (linear between rows) at time t.
TrajectoryRow trajectory_at(const std::vector<TrajectoryRow>& rows, double t);

}  // namespace ascentopt::core
