#pragma once
// Circular orbit speed and the impulsive circularisation of eqs 77-79.
#include <algorithm>
#include <cmath>
#include <limits>

namespace ascentopt::core {

inline double circular_speed(double mu, double radius) { return std::sqrt(mu / radius); }

// Perigee and apogee altitudes above a sphere of radius RE of the Kepler orbit
// through radius r at speed v and flight-path angle gamma (vis-viva and the
// angular momentum r v cos gamma). An escape (or a radial) trajectory has no
// apogee: +inf.
struct ApsisAltitudes {
  double perigee, apogee;  // m
};
inline ApsisAltitudes apsis_altitudes(double mu, double re, double r, double v, double gamma) {
  const double energy = 0.5 * v * v - mu / r;
  const double h = r * v * std::cos(gamma);
  const double e = std::sqrt(std::max(0.0, 1.0 + 2.0 * energy * h * h / (mu * mu)));
  const double p = h * h / mu;  // semi-latus rectum
  const double rp = p / (1.0 + e);
  const double ra = e < 1.0 ? p / (1.0 - e) : std::numeric_limits<double>::infinity();
  return {rp - re, ra - re};
}

// The launch azimuth (rad clockwise from north, the northbound solution)
// from a site at geocentric latitude `latitude` into an orbit of inclination
// `inclination`: the inertial azimuth sin(A_i) = cos(i) / cos(latitude),
// turned into the Earth-relative azimuth of a vehicle that reaches the
// orbital speed v_orbit while the site moves east at v_site (the standard
// launch-window relation, e.g. Vallado, Fundamentals of Astrodynamics, eq 6-47).
// NaN where the inclination is below the latitude (no direct ascent).
inline double launch_azimuth(double latitude, double inclination, double v_orbit, double v_site) {
  const double s = std::cos(inclination) / std::cos(latitude);
  if (!(std::abs(s) <= 1.0 + 1e-12)) return std::numeric_limits<double>::quiet_NaN();
  const double inertial = std::asin(std::clamp(s, -1.0, 1.0));
  return std::atan2(v_orbit * std::sin(inertial) - v_site, v_orbit * std::cos(inertial));
}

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
