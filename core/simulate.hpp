#pragma once
// Forward simulation of a mission under the thesis's hand-tuned guidance.
#include <limits>
#include <string>
#include <vector>

#include "core/energy.hpp"
#include "core/failures.hpp"
#include "core/mission.hpp"

namespace ascentopt::core {

struct TrajectoryRow {
  double time = 0, downrange = 0, altitude = 0, speed = 0, flight_path_angle = 0;
  double body_angle = 0, angle_of_attack = 0, thrust_angle = 0, mach = 0, dynamic_pressure = 0;
  double thrust = 0, lift = 0, drag = 0, mass = 0, axial_accel_g = 0;
  int phase = 0;  // phase index; phases.size() means unpowered (coast)
  // Energy ledger, cumulative from liftoff (J), and its rates (W).
  double fuel_energy = 0, kinetic_energy = 0, potential_energy = 0, lost_work = 0, dropped_energy = 0;
  double fuel_power = 0, lost_work_rate = 0, exhaust_loss_rate = 0, drag_loss_rate = 0, steering_loss_rate = 0;
  double cycle_loss_rate = 0, accelerator_loss_rate = 0;
  double effectiveness = 0;  // eq 19, instantaneous; NaN while no propellant flows
  // speed is relative to the Earth (the airspeed); inertial_speed equals it
  // in the planar model. The site and heading (rad, heading from east toward
  // north) move only under the globe model.
  double inertial_speed = 0, latitude = 0, longitude = 0, heading = 0;
};

// One burn segment (phase) of the ledger, with eq 81 beside the integral
// (thesis Table 5.5 against Tables 5.3/5.4).
struct StageEnergy {
  std::string name;
  double heating_value = 0, initial_speed = 0, final_speed = 0, propellant_used = 0, initial_mass = 0;
  double initial_altitude = 0, final_altitude = 0, lost_work_integrated = 0, lost_work_eq81 = 0;
  // The air-breather cycle's share of lost_work_integrated: the one term
  // that can be negative. Eq 54's ideal nozzle expands the captured air to
  // 0 K, spending its enthalpy as jet power the fuel did not supply, so at
  // high Mach the cycle "loss" is negative; exhaust, drag, steering and the
  // accelerator are never negative. A segment's lost work below zero is this
  // model artefact (simulate warns), not a second-law violation of the code.
  double airbreather_cycle = 0;
};

struct EnergyReport {
  // Eq 14 terms over the mission (J). kinetic is the change of m V^2/2;
  // potential is the integral of m g dh less the share jettisoned masses
  // carried off, which is in dropped together with their kinetic energy.
  double fuel = 0, kinetic = 0, potential = 0, lost_work = 0, dropped = 0;
  double dropped_potential = 0;  // J, the part of `dropped` that is the potential integral of the dropped masses
  double closure_rel = 0;  // |fuel - kinetic - potential - lost_work - dropped| / fuel
  // The lost work by mechanism (J); they sum to lost_work.
  double exhaust = 0, drag = 0, steering = 0, airbreather_cycle = 0, accelerator = 0;
  // lambda: the propellant split as the thesis's Appendix A code allocates
  // it (dm_KE, dm_PE: m d(V^2/2) and m g dh over H + V^2/2, per instant), the
  // split compared with the thesis's figures. lambda_energy_integrals: eqs
  // 24-26 as written, each energy integral over H m_i (H the mission's mean
  // heating value), with the potential integral over every mass while it
  // flew (unlike `potential`, which leaves out what dropped stages carried
  // off); dropped_kinetic_share is the kinetic energy the dropped stages
  // carried off over H m_i, the term that closes eq 14 for a staged vehicle
  // (P_KE + P_PE + P_LOSS + dropped_kinetic_share = P; 0 for one stage).
  LambdaBreakdown lambda, lambda_velocity_change, lambda_energy_integrals;
  double dropped_kinetic_share = 0;
  double eta_mission = 0;      // eq 18
  double vehicle_exergy = 0;   // eq 20, J
  double mean_heating_value = 0;
  // Delta-v budget (m/s): ideal = achieved + gravity + drag + steering.
  double dv_ideal = 0, dv_achieved = 0, dv_gravity = 0, dv_drag = 0, dv_steering = 0;
  // Globe model: the launch site's speed omega r cos(latitude), inertial
  // kinetic energy at liftoff, and its share of the final specific kinetic
  // energy (V0^2 / Vf^2); 0 in the planar model.
  double earth_rotation_speed = 0, rotation_share_of_final_kinetic = 0;
  // Globe model: the work of the aerodynamic force on the moving air's
  // omega x r (J), what the rotating atmosphere gives the vehicle (negative:
  // takes), and its share of the delta-v (m/s). The balance is then
  // fuel + rotating_air_work = kinetic + potential + lost_work + dropped,
  // and ideal + rotating_air = achieved + gravity + drag + steering;
  // lost_work stays the second law's (drag is D V on the airspeed).
  double rotating_air_work = 0, dv_rotating_air = 0;
  std::vector<StageEnergy> stages;
};

struct MissionEvent {
  std::string name;
  double time = 0, altitude = 0, speed = 0, downrange = 0, mass = 0;
  double inertial_speed = 0, latitude = 0, longitude = 0;  // as in TrajectoryRow
};

struct SimulationResult {
  bool reached_orbit = false;
  FailureReason failure = FailureReason::none;
  std::string failure_message;
  std::vector<std::string> warnings;

  double final_mass = 0;        // kg in orbit after circularisation
  double circularisation_delta_v = 0, circularisation_propellant = 0, circular_speed = 0;
  // The orbit the flight ends in (after the circularisation), from its
  // final state in the simulator's own gravity (mu of core/constants.hpp);
  // NaN when no orbit was reached.
  double perigee_altitude = std::numeric_limits<double>::quiet_NaN();
  double apogee_altitude = std::numeric_limits<double>::quiet_NaN();
  // Globe model: the launch azimuth flown (rad clockwise from north) and the
  // orbit's inclination after the circularisation; NaN otherwise.
  double launch_azimuth = std::numeric_limits<double>::quiet_NaN();
  double inclination = std::numeric_limits<double>::quiet_NaN();
  double attached_inert_mass = 0;       // inert still attached in orbit
  double unused_propellant = 0;         // propellant still attached in orbit (after circularisation)
  double dropped_propellant = 0;        // propellant jettisoned with spent stages
  double payload_margin = 0;            // unused propellant in orbit: payload that could be added, to first order

  double burnout_time = 0, burnout_altitude = 0, burnout_speed = 0;
  // Maxima over the accepted steps' ends and events; the dynamic pressure
  // also at every output interval inside a step (on the step's cubic).
  double max_dynamic_pressure = 0, max_axial_accel_g = 0;
  long shock_detached_steps = 0;
  EnergyReport energy;

  std::vector<MissionEvent> events;
  std::vector<TrajectoryRow> trajectory;
  std::vector<std::string> phase_names;

  IntegrationStats stats;
  double wall_seconds = 0;
};

// What a flight records besides its summary. A caller that wants only the
// summary (a tuning trial, a Monte Carlo case) asks for the event rows
// alone: the interval rows are most of a flight's cost after its
// right-hand sides, and every summary figure (final mass, ledger, maxima,
// events, failure) and the last row are the same either way.
enum class TrajectoryRows {
  every_output_interval,  // a row each simulation.output_interval_s, and at every event
  events_only,            // liftoff, every event (phase ends, staging, cut-off, failure) and the end
};

struct SimulationOptions {
  TrajectoryRows rows = TrajectoryRows::every_output_interval;
};

SimulationResult simulate(const Mission& mission, const SimulationOptions& options = {});

// Interpolates the trajectory (linear between rows) at time t.
TrajectoryRow trajectory_at(const std::vector<TrajectoryRow>& rows, double t);

}  // namespace ascentopt::core
