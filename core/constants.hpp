#pragma once
// The thesis code's constants (Winter 2008, Appendix A; the tests check them
// against tests/data/thesis_data.yaml).
namespace ascentopt::core {

struct PhysicalConstants {
  double g0 = 9.81;               // m/s^2, sea-level gravity of the thesis code; also converts Isp to C
  double earth_radius = 6378137.0;  // m
  // The Earth's gravitational parameter, one value for the dynamics (eq 46,
  // g = mu / (Re + h)^2), the circular speed, the circularisation impulse
  // (eqs 77-79), the NLP's terminal and the orbit elements. 0 (the default):
  // g0 Re^2 = 3.9907e14 m^3/s^2, so eq 46's sea-level gravity is g0. The
  // thesis code uses G M = 6.67e-11 x 5.97e24 = 3.9820e14 for the circular
  // speed but g0 Re^2 in the dynamics; its "circular" orbit is then an
  // ellipse in its own gravity (a 200 km orbit with a 171 km perigee).
  double gravitational_parameter = 0.0;
  double gas_constant = 287.0;    // J/(kg K)
  double gamma = 1.4;             // ratio of specific heats of air
  double atmosphere_top = 105000.0;  // m, density and pressure are zero above

  double mu() const { return gravitational_parameter > 0.0 ? gravitational_parameter : g0 * earth_radius * earth_radius; }
  // Eq 46's sea-level gravity for this mu (g0 itself by default).
  double surface_gravity() const { return gravitational_parameter > 0.0 ? mu() / (earth_radius * earth_radius) : g0; }
};

}  // namespace ascentopt::core
