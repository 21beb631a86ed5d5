#include "core/failures.hpp"

namespace ascentopt::core {

std::string to_string(FailureReason reason) {
  switch (reason) {
    case FailureReason::none: return "none";
    case FailureReason::below_90_percent_of_max_altitude: return "dropped below 90% of the highest attained altitude";
    case FailureReason::out_of_fuel: return "out of fuel before reaching the orbital altitude";
    case FailureReason::wing_angle_too_large: return "wing angle too large";
    case FailureReason::below_burnout_altitude: return "dropped below the burnout altitude";
    case FailureReason::below_phase_min_altitude: return "dropped below the transition altitude";
    case FailureReason::ground_impact: return "hit the ground";
    case FailureReason::apex_below_orbit: return "coast apex below the orbital altitude";
    case FailureReason::circularisation_propellant: return "not enough propellant for the circularisation burn";
    case FailureReason::burner_overheated: return "air-breather inlet total temperature reached the burner exit temperature";
    case FailureReason::time_limit: return "mission time limit reached";
    case FailureReason::model_domain: return "model evaluated outside its domain";
  }
  return "unknown";
}

std::string failure_advice(FailureReason reason) {
  switch (reason) {
    case FailureReason::below_90_percent_of_max_altitude:
      return "angle of attack may not be large enough; launch angle may be too small; burnout altitude may be set too low";
    case FailureReason::out_of_fuel:
      return "add propellant, raise the launch angle, or lower the orbital altitude";
    case FailureReason::wing_angle_too_large:
      return "consider increasing the area of the wing";
    case FailureReason::below_burnout_altitude:
    case FailureReason::apex_below_orbit:
      return "burnout altitude may be set too low; launch angle may be too small";
    case FailureReason::below_phase_min_altitude:
      return "the vehicle did not hold altitude: increase the wing area or the transition altitude";
    case FailureReason::ground_impact:
      return "launch angle may be too small or the thrust too low for the liftoff mass";
    case FailureReason::circularisation_propellant:
      return "the final stage needs more propellant, or the ascent must end closer to circular speed";
    case FailureReason::burner_overheated:
      return "lower the transition Mach number or raise the burner exit temperature";
    case FailureReason::time_limit:
      return "raise simulation.max_time_s or check that the vehicle can reach the orbital altitude";
    case FailureReason::model_domain:
      return "check the inputs for physically meaningful values";
    case FailureReason::none: break;
  }
  return "";
}

}  // namespace ascentopt::core
