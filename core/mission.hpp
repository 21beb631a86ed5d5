#pragma once
// Everything a forward simulation needs: the vehicle, the models, the launch
// and target, and the hand-tuned guidance constants of the thesis.
#include <algorithm>
#include <optional>
#include <vector>
#include <string>

#include "core/aero.hpp"
#include "core/atmosphere.hpp"
#include "core/constants.hpp"
#include "core/dynamics.hpp"
#include "core/gravity.hpp"
#include "core/integrator.hpp"
#include "core/vehicle.hpp"

namespace ascentopt::core {

// Thrust-vector altitude targeting (the thesis's Apollo 11 control): above a
// start altitude the thrust is turned off the velocity so the flight path
// follows a commanded climb rate toward a target altitude.
struct ThrustVectorControl {
  double start_altitude = 0.0;   // m
  double target_altitude = 0.0;  // m
  double altitude_time_constant = 60.0;  // s: commanded climb rate = (h_t - h) / tau_h
  double path_time_constant = 10.0;      // s: flight-path-angle tracking
  double max_climb_rate = 500.0;         // m/s
  double max_angle = 0.3;                // rad
};

struct Guidance {
  double launch_angle = 0.0;         // rad from the horizon
  double initial_wing_angle = 0.0;   // rad
  double max_wing_angle = 0.0;       // rad: larger is a failure ("increase the wing area")
  double max_horizon_angle = 0.0;    // rad: body-angle limits
  double min_horizon_angle = 0.0;    // rad
  double wing_correction_rate = 0.1; // rad/s (thesis: dac = 0.001 rad per 0.01 s step)
  double limiter_band = 0.001;       // rad: proportional band of the correction
  std::optional<ThrustVectorControl> thrust_vector;
};

struct Launch {
  double altitude = 0.0;  // m
  double speed = 1.0;     // m/s, small so the equations of motion are defined
  // The launch site and the launch plane, read by the globe model alone
  // (Models::globe): geocentric latitude and longitude, and the azimuth of
  // the Earth-fixed great circle flown, clockwise from north.
  double latitude = 0.0;            // rad
  double longitude = 0.0;           // rad
  double azimuth = 0.5 * 3.14159265358979323846;  // rad: due east
};

struct Target {
  double orbital_altitude = 0.0;  // m
  double burnout_altitude = 0.0;  // m: engines cut off here, then coast
  // Globe model: the orbit's inclination; the launch azimuth follows from it
  // (core/orbit.hpp, launch_azimuth) and replaces Launch::azimuth.
  std::optional<double> inclination;  // rad
};

struct Models {
  AtmosphereModel atmosphere;
  GravityModel gravity;
  EarthShape earth = EarthShape::round;
  AeroOptions aero;
  PhysicalConstants constants;
  // The globe model: the flight over a spherical Earth turning at
  // earth_rotation_rate about its axis, from a launch site and in a launch
  // plane (core/dynamics.hpp, globe_rates), the guidance acting in that
  // plane. Off: the thesis's planar flight over a non-rotating Earth.
  bool globe = false;
  double earth_rotation_rate = 0.0;  // rad/s, globe model only
};

struct SimulationSettings {
  IntegratorOptions integrator;
  double max_time = 10000.0;      // s
  double output_interval = 1.0;   // s between trajectory rows
};

// Open-loop controls replacing the hand-tuned guidance (an optimiser's
// solution flown through the exact models): thrust and wing angles and the
// throttle interpolated linearly in time, each vehicle phase ending at its
// scheduled duration, and the circularisation impulse at end_time.
struct ControlSchedule {
  std::vector<double> time, thrust_angle, wing_angle;  // rad
  // Fraction of the rated mass flow for the throttleable rockets
  // (RocketEngine::min_throttle < 1), held within each engine's range;
  // empty: full thrust. Fixed-thrust engines ignore it.
  std::vector<double> throttle;
  std::vector<double> phase_durations;                 // one per vehicle phase
  double end_time = 0.0;
  double launch_angle = 0.0;                           // rad, replaces the guidance's
  // s: under the globe model the thrust angle holds the flight-path angle
  // until then (an optimum's vertical rise, in which the thrust cancels the
  // rotation's turn of the path; sampled, the cancellation would be lost at
  // liftoff speeds, where a vertical climb is unstable).
  double vertical_rise = 0.0;

  double thrust_angle_at(double t) const { return interpolate(thrust_angle, t); }
  double wing_angle_at(double t) const { return interpolate(wing_angle, t); }
  double throttle_at(double t) const { return throttle.empty() ? 1.0 : interpolate(throttle, t); }

 private:
  double interpolate(const std::vector<double>& v, double t) const {
    if (time.empty()) return 0.0;
    if (t <= time.front()) return v.front();
    if (t >= time.back()) return v.back();
    const auto it = std::upper_bound(time.begin(), time.end(), t);
    const std::size_t i = static_cast<std::size_t>(it - time.begin());
    const double w = (t - time[i - 1]) / (time[i] - time[i - 1]);
    return v[i - 1] + w * (v[i] - v[i - 1]);
  }
};

struct Mission {
  std::string name;
  Vehicle vehicle;
  Models models;
  Launch launch;
  Target target;
  Guidance guidance;
  SimulationSettings simulation;
  std::optional<ControlSchedule> schedule;
};

}  // namespace ascentopt::core
