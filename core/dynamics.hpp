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

// The same point mass over a spherical Earth turning at omega about its
// polar axis, in spherical coordinates of the Earth-fixed frame (Vinh,
// Busemann and Culp, "Hypersonic and Planetary Entry Flight Mechanics",
// 1980, eqs 2.16-2.21). V, gamma and the heading are those of the velocity
// relative to the Earth (the air co-rotates, so it is also the airspeed);
// the heading is measured from east toward north. Thrust and lift act in
// the vertical plane of the velocity (the thesis's planar forces), a side
// force normal to it. The rotation adds the Coriolis and centrifugal
// accelerations; with omega = 0 and a due-east heading on the equator the
// in-plane equations are planar_rhs's, term for term.
template <typename T>
struct GlobeState {
  T latitude;  // rad, geocentric
  T longitude; // rad, Earth-fixed
  T heading;   // rad from east toward north
};

template <typename T>
struct GlobeRates {
  T latitude, longitude, heading;
  T speed_rotation;  // dV/dt added by the rotation (centrifugal), m/s^2
  T path_rotation;   // dgamma/dt added by the rotation (Coriolis and centrifugal), rad/s
};

// The rotation's share of dV/dt and dgamma/dt, and the heading, latitude
// and longitude rates. side_force: N along the horizontal normal to the
// velocity toward increasing heading. hold_plane: the side force cancels the
// rotation's turn of the heading (the caller computes it with
// plane_holding_side_force), so the heading follows the Earth-fixed great
// circle exactly; computed without the 1/cos(gamma) of either term, which
// cancel and are singular at the vertical.
template <typename T>
GlobeRates<T> globe_rates(const PlanarState<T>& s, const GlobeState<T>& g, const T& side_force, bool hold_plane,
                          double omega) {
  using std::cos;
  using std::sin;
  using std::tan;
  const T cg = cos(s.flight_path_angle), sg = sin(s.flight_path_angle);
  const T cl = cos(g.latitude), sl = sin(g.latitude);
  const T ch = cos(g.heading), sh = sin(g.heading);
  GlobeRates<T> d;
  d.latitude = s.speed * cg * sh / s.radius;
  d.longitude = s.speed * cg * ch / (s.radius * cl);
  const T w2r = omega * omega * s.radius;
  d.speed_rotation = w2r * cl * (sg * cl - cg * sl * sh);
  d.path_rotation = 2.0 * omega * cl * ch + w2r * cl * (cg * cl + sg * sl * sh) / s.speed;
  d.heading = -s.speed * cg * ch * tan(g.latitude) / s.radius;
  if (!hold_plane) {
    d.heading += side_force / (s.mass * s.speed * cg) + 2.0 * omega * (tan(s.flight_path_angle) * cl * sh - sl) -
                 w2r * cl * sl * ch / (s.speed * cg);
  }
  return d;
}

// The side force (N) that holds the velocity in the vertical plane of the
// Earth-fixed great circle: it cancels the Coriolis and centrifugal
// accelerations normal to that plane. Bounded (m (2 omega V + omega^2 r)).
template <typename T>
T plane_holding_side_force(const PlanarState<T>& s, const GlobeState<T>& g, double omega) {
  using std::cos;
  using std::sin;
  const T cg = cos(s.flight_path_angle), sg = sin(s.flight_path_angle);
  const T cl = cos(g.latitude), sl = sin(g.latitude);
  const T ch = cos(g.heading), sh = sin(g.heading);
  return -s.mass * (2.0 * omega * s.speed * (sg * cl * sh - sl * cg) - omega * omega * s.radius * cl * sl * ch);
}

// The velocity in the inertial frame, in the local (up, east, north) axes:
// the Earth-relative velocity plus omega x r.
template <typename T>
struct LocalVelocity {
  T up, east, north;
};
template <typename T>
LocalVelocity<T> inertial_velocity(const PlanarState<T>& s, const GlobeState<T>& g, double omega) {
  using std::cos;
  using std::sin;
  const T cg = cos(s.flight_path_angle);
  return {s.speed * sin(s.flight_path_angle), s.speed * cg * cos(g.heading) + omega * s.radius * cos(g.latitude),
          s.speed * cg * sin(g.heading)};
}

// The thrust on the globe while it holds the launch plane: the side
// component plane_holding_side_force asks for, at most the whole thrust
// (then the plane is not held), and what is left in the vertical plane.
template <typename T>
struct GlobeThrust {
  T side_force{0.0}, in_plane{0.0};
  bool holds_plane = false;
};
template <typename T>
GlobeThrust<T> globe_thrust(const PlanarState<T>& s, const GlobeState<T>& g, const T& thrust, double omega) {
  using std::abs;
  using std::sqrt;
  GlobeThrust<T> out;
  out.in_plane = thrust;
  if (!(value_of(thrust) > 0.0)) return out;
  const T wanted = plane_holding_side_force(s, g, omega);
  out.holds_plane = value_of(abs(wanted)) <= value_of(thrust);
  out.side_force = out.holds_plane ? wanted : (value_of(wanted) < 0.0 ? T(0.0) - thrust : thrust);
  if (value_of(out.side_force) != 0.0) out.in_plane = sqrt(thrust * thrust - out.side_force * out.side_force);
  return out;
}

// The energy ledger's view of a flight over the rotating Earth: it is
// written on the inertial velocity (kinetic energy, useful power and the
// exhaust's slip are inertial), so the thrust's angle and the speed's rate
// are those of the 3-D vectors. The aerodynamic force's inertial work splits
// into the dissipation D V on the airspeed (booked as drag, >= 0) and its
// work on the moving air's omega x r: an input of the rotating atmosphere,
// not lost work, so that the lost-work rate keeps the second law.
template <typename T>
struct InertialLedger {
  T speed, speed_rate;  // |v_inertial| and its rate, m/s and m/s^2
  T cos_thrust_angle;   // the thrust's work over T |v_inertial| (1 without thrust)
  T drag;               // N, booked as drag * speed = D V
  T air_work;           // W, the aerodynamic force's work on the air's omega x r
};
template <typename T>
InertialLedger<T> inertial_ledger(const PlanarState<T>& s, const GlobeState<T>& g, const T& climb_rate,
                                  const T& thrust, const T& thrust_angle, const GlobeThrust<T>& split, const T& lift,
                                  const T& drag, const T& gravity, double omega) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T u = omega * s.radius * cos(g.latitude);  // the Earth's surface speed under the vehicle
  const T cg = cos(s.flight_path_angle), sg = sin(s.flight_path_angle);
  const T ch = cos(g.heading), sh = sin(g.heading);
  // v_inertial along the velocity, the in-plane normal and the side axis
  const T along = s.speed + u * cg * ch, normal = T(0.0) - u * sg * ch, side = T(0.0) - u * sh;
  const T vi = sqrt(along * along + normal * normal + side * side);
  const T thrust_work =
      split.in_plane * (cos(thrust_angle) * along + sin(thrust_angle) * normal) + split.side_force * side;
  const T aero_work = lift * normal - drag * along;
  InertialLedger<T> out{vi, (thrust_work + aero_work) / (s.mass * vi) - gravity * climb_rate / vi, T(1.0),
                        drag * s.speed / vi, aero_work + drag * s.speed};
  if (value_of(thrust) > 0.0) {
    out.cos_thrust_angle = thrust_work / (thrust * vi);
    if (value_of(out.cos_thrust_angle) > 1.0) out.cos_thrust_angle = T(1.0);  // round-off
    if (value_of(out.cos_thrust_angle) < -1.0) out.cos_thrust_angle = T(-1.0);
  }
  return out;
}

}  // namespace ascentopt::core
