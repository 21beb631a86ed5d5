#pragma once
// Planar point mass over a round (or flat) non-rotating Earth. This is the
// continuous form of the thesis's eqs 41-46: thrust at angle eps to the
// velocity (eps = 0 in the thesis except under thrust vectoring), lift normal
// to the velocity, drag along it, gravity toward the Earth's centre.
#include "core/scalar.hpp"

namespace ascentopt::core {

enum class EarthShape { round, flat };

template <typename T>
struct PlanarState {
  T radius;             // m from the Earth's centre (altitude + Re)
  T range_angle;        // rad travelled about the centre (flat Earth: range / Re)
  T speed;              // m/s
  T flight_path_angle;  // rad above the local horizontal
  T mass;               // kg
};

template <typename T>
struct PlanarForces {
  T thrust;        // N
  T thrust_angle;  // rad, from the velocity toward the lift direction
  T lift;          // N
  T drag;          // N
  T gravity;       // m/s^2 at the current radius
  T mass_rate;     // kg/s, negative while burning
};

template <typename T>
PlanarState<T> planar_rhs(const PlanarState<T>& s, const PlanarForces<T>& f, EarthShape shape,
                          double earth_radius) {
  using std::cos;
  using std::sin;
  const T cg = cos(s.flight_path_angle);
  const T sg = sin(s.flight_path_angle);
  const T curvature_radius = shape == EarthShape::round ? s.radius : T(earth_radius);
  PlanarState<T> d;
  d.radius = s.speed * sg;
  d.range_angle = s.speed * cg / curvature_radius;
  d.speed = (f.thrust * cos(f.thrust_angle) - f.drag) / s.mass - f.gravity * sg;
  // The V/r term is the turn of the local horizontal under a moving vehicle;
  // it is absent on a flat Earth.
  const T centripetal = shape == EarthShape::round ? s.speed / s.radius : T(0.0);
  d.flight_path_angle = (f.thrust * sin(f.thrust_angle) + f.lift) / (s.mass * s.speed) -
                        (f.gravity / s.speed - centripetal) * cg;
  d.mass = f.mass_rate;
  return d;
}

}  // namespace ascentopt::core
