#pragma once
// Circular orbit speed and the impulsive circularisation of eqs 77-79.
#include <algorithm>
#include <cmath>

namespace ascentopt::core {

inline double circular_speed(double mu, double radius) { return std::sqrt(mu / radius); }

struct CircularisationBurn {
  double circular_speed;  // m/s
  double delta_v;         // m/s, eq 78
  double propellant;      // kg, eq 79
  double final_mass;      // kg
};

// dV = |V_circ - V| with V at flight-path angle gamma to the horizontal (the
// circular velocity is horizontal): eq 78 with lambda = gamma.
inline CircularisationBurn circularise(double mu, double radius, double speed,
                                       double flight_path_angle, double mass,
                                       double exhaust_speed) {
  const double vc = circular_speed(mu, radius);
  const double dv2 = vc * vc + speed * speed - 2.0 * vc * speed * std::cos(flight_path_angle);
  const double dv = std::sqrt(std::max(dv2, 0.0));
  const double final_mass = mass * std::exp(-dv / exhaust_speed);
  return {vc, dv, mass - final_mass, final_mass};
}

}  // namespace ascentopt::core
