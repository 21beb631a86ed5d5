#pragma once
// The thesis code's constants (Winter 2008, Appendix A; the tests check them
// against tests/data/thesis_data.yaml).
namespace ascentopt::core {

struct PhysicalConstants {
  double g0 = 9.81;               // m/s^2, sea-level gravity of the thesis code
  double earth_radius = 6378137.0;  // m
  double gravitational_constant = 6.67e-11;  // m^3/(kg s^2)
  double earth_mass = 5.97e24;    // kg
  double gas_constant = 287.0;    // J/(kg K)
  double gamma = 1.4;             // ratio of specific heats of air
  double atmosphere_top = 105000.0;  // m, density and pressure are zero above

  double mu() const { return gravitational_constant * earth_mass; }
};

}  // namespace ascentopt::core
