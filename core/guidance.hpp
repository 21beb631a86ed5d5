#pragma once
// The thesis's hand-tuned guidance laws (section 4.2.6, Appendix A) as
// functions of what they see: the wing-angle laws of a phase's WingLeg, the
// body-angle limiter, and the thrust-vector altitude targeting of Apollo 11.
#include "core/aero.hpp"
#include "core/atmosphere_state.hpp"
#include "core/dynamics.hpp"
#include "core/mission.hpp"
#include "core/vehicle.hpp"

namespace ascentopt::core {

// The flight as the wing-angle laws see it at an instant.
struct WingFlight {
  double time = 0.0;               // s
  double wing_angle = 0.0;         // rad, the angle being commanded
  double flight_path_angle = 0.0;  // rad
  AtmosphereState<double> atmosphere{};
  double speed = 0.0;        // m/s
  double weight = 0.0;       // N
  double body_factor = 1.0;  // eq 65
};

// The vehicle's wing and the aerodynamic model its lift comes from.
struct WingAerodynamics {
  const AeroGeometry& geometry;
  const AeroOptions& options;
};

// Where the current wing leg began: the transition law rises from there.
struct WingLegStart {
  double time = 0.0;        // s
  double wing_angle = 0.0;  // rad
};

// The wing angle whose lift equals the weight (thesis, constant-altitude
// air-breathing leg), searched in [0, 1.5 max_wing_angle]; the upper end
// where no angle there suffices, so that the wing-angle limit fails the run.
double balance_wing_angle(const WingFlight& flight, const WingAerodynamics& aero, double max_wing_angle);

// The wing-angle rate the guidance commands (rad/s): the body-angle limiter
// where the flight-path angle leaves the guidance's horizon-angle limits
// (except on a weight-balancing leg), else the phase's wing law; leg is
// null while unpowered (the limiter alone acts).
double wing_command_rate(const Guidance& guidance, const WingLeg* leg, const WingLegStart& start,
                         const WingFlight& flight, const WingAerodynamics& aero);

// The thrust angle (rad, off the velocity) that makes the flight path follow
// the commanded climb rate toward the target altitude: the turn rate the
// command asks for, less what gravity, the Earth's curvature and the lift
// already give (the flight-path equation of eqs 41-46 solved for the
// thrust's normal component), within the angle limit. apparent_turn_rate:
// what the Earth's rotation adds to dgamma/dt (globe model; 0 planar).
double thrust_vector_angle(const ThrustVectorControl& tvc, const PlanarState<double>& state, double altitude,
                           double gravity, double lift, double thrust, EarthShape earth,
                           double apparent_turn_rate = 0.0);

}  // namespace ascentopt::core
