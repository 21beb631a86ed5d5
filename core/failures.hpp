#pragma once
// Why a forward simulation stops short of the orbit, and what the thesis
// tells the user to change.
#include <string>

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

}  // namespace ascentopt::core
