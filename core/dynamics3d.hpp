#pragma once
// A 3-D point mass in Earth-centred inertial (ECI) coordinates over a
// spherical Earth turning at omega_e about the z axis (Betts, Practical
// Methods for Optimal Control, 2nd ed., ex. 6.15):
//
//   dr/dt = v
//   dv/dt = -mu r / |r|^3 + (T / m) u + D / m,    |u| = 1 (thrust direction)
//   dm/dt = -mdot
//   D = -1/2 rho(h) C_D S |v_rel| v_rel,   v_rel = v - omega x r,   h = |r| - R_e
//
// The atmosphere co-rotates with the Earth, so drag acts on the air-relative
// velocity and vanishes for a vehicle at rest on the pad (v = omega x r).
// Everything is written in one consistent unit system chosen by the caller
// (SI, or canonical units with mu = R_e = 1): the parameters carry it, only
// the seven-region atmosphere (tabulated in metres and kg/m^3) converts.
// Templated on the scalar: one implementation for double and jets.
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/atmosphere.hpp"
#include "core/orbital_elements.hpp"
#include "core/propulsion.hpp"
#include "core/scalar.hpp"

namespace ascentopt::core {

// Density of the co-rotating atmosphere as a function of altitude.
struct Atmosphere3d {
  enum class Kind { exponential, seven_region } kind = Kind::exponential;
  // Exponential: rho = surface_density exp(-h / scale_height), no top (Betts).
  double surface_density = 1.225;  // in the model's density unit
  double scale_height = 7200.0;    // in the model's length unit
  // Seven-region (core/atmosphere.hpp, thesis eqs 47-52, zero above its top):
  // altitude unit -> m and kg/m^3 -> density unit.
  AtmosphereModel seven_region{};
  double metres_per_length_unit = 1.0;
  double density_units_per_kg_m3 = 1.0;

  void validate() const {
    if (kind == Kind::exponential) {
      if (!(std::isfinite(surface_density) && surface_density >= 0.0))
        throw std::invalid_argument("Atmosphere3d: surface_density must be finite and >= 0");
      if (!(std::isfinite(scale_height) && scale_height > 0.0))
        throw std::invalid_argument("Atmosphere3d: scale_height must be finite and > 0");
    } else {
      seven_region.validate();
      if (!(metres_per_length_unit > 0.0 && density_units_per_kg_m3 > 0.0))
        throw std::invalid_argument("Atmosphere3d: unit factors must be > 0");
    }
  }

  template <class T>
  T density(const T& altitude) const {
    using std::exp;
    if (kind == Kind::exponential) return surface_density * exp(-altitude / scale_height);
    // The tabulated model rejects altitudes below -1 km; an optimiser's trial
    // point may dip below the ground, where the lowest layer's formula at
    // -1 km stands in (the |r| >= R_e path constraint removes such points).
    const T h_m = altitude * metres_per_length_unit;
    const T h = value_of(h_m) < AtmosphereModel::kMinAltitude ? T(AtmosphereModel::kMinAltitude) : h_m;
    return seven_region.at(h).density * density_units_per_kg_m3;
  }
};

struct Earth3d {
  double mu = 3.986012e14;            // gravitational parameter
  double radius = 6378145.0;          // spherical Earth
  double rotation_rate = 7.29211585e-5;  // about +z, rad per time unit

  void validate() const {
    if (!(mu > 0.0 && std::isfinite(mu))) throw std::invalid_argument("Earth3d: mu must be finite and > 0");
    if (!(radius > 0.0 && std::isfinite(radius))) throw std::invalid_argument("Earth3d: radius must be finite and > 0");
    if (!std::isfinite(rotation_rate)) throw std::invalid_argument("Earth3d: rotation_rate must be finite");
  }

  // omega x r for omega = (0, 0, rotation_rate).
  template <class T>
  Vec3T<T> surface_velocity(const Vec3T<T>& r) const {
    return {-rotation_rate * r[1], rotation_rate * r[0], T(0.0)};
  }
  template <class T>
  Vec3T<T> air_relative_velocity(const Vec3T<T>& r, const Vec3T<T>& v) const {
    const Vec3T<T> w = surface_velocity(r);
    return {v[0] - w[0], v[1] - w[1], v[2] - w[2]};
  }
  // A point at rest on the rotating Earth (geocentric latitude and
  // longitude at t = 0, altitude above the sphere), in ECI.
  CartesianState site(double latitude, double longitude, double altitude = 0.0) const {
    const double rr = radius + altitude;
    CartesianState s;
    s.position = {rr * std::cos(latitude) * std::cos(longitude), rr * std::cos(latitude) * std::sin(longitude),
                  rr * std::sin(latitude)};
    s.velocity = surface_velocity(s.position);
    return s;
  }
};

// The vehicle's forces at one instant: thrust magnitude and mass flow of the
// engines burning, and the drag area C_D S.
struct Propulsion3d {
  double thrust = 0.0, mass_flow = 0.0;
};

template <class T>
struct PointMass3dRates {
  Vec3T<T> position_rate{}, velocity_rate{};
  T mass_rate{0.0};
  Vec3T<T> drag{};     // the drag force D (not divided by the mass)
  T gravity{0.0};      // mu / |r|^2
};

struct PointMass3d {
  Earth3d earth{};
  Atmosphere3d atmosphere{};
  double drag_area = 0.5 * 4.0 * kPi;  // C_D S
  // |v_rel| is evaluated as sqrt(|v_rel|^2 + floor^2): at rest on the pad
  // |v_rel| has no second derivative, and a jet would carry inf * 0 there.
  // The drag D = k |v_rel| v_rel changes by at most k floor^2 / 2 per unit
  // v_rel, nothing at the pad (v_rel = 0 exactly). In the velocity unit.
  double drag_speed_floor = 1e-6;

  void validate() const {
    earth.validate();
    atmosphere.validate();
    if (!(drag_area >= 0.0 && std::isfinite(drag_area))) throw std::invalid_argument("PointMass3d: drag_area must be >= 0");
  }

  // The drag force on the air-relative velocity.
  template <class T>
  Vec3T<T> drag(const Vec3T<T>& r, const Vec3T<T>& v) const {
    using std::sqrt;
    const T rn = sqrt(dot3(r, r));
    const Vec3T<T> vr = earth.air_relative_velocity(r, v);
    const T speed = sqrt(dot3(vr, vr) + drag_speed_floor * drag_speed_floor);
    const T k = (-0.5 * drag_area) * atmosphere.density(rn - earth.radius) * speed;
    return {k * vr[0], k * vr[1], k * vr[2]};
  }

  // Right-hand side; u is the thrust direction as given (a unit vector when
  // the caller enforces |u| = 1).
  template <class T>
  PointMass3dRates<T> rhs(const Vec3T<T>& r, const Vec3T<T>& v, const T& mass, const Vec3T<T>& u,
                          const Propulsion3d& p) const {
    using std::sqrt;
    PointMass3dRates<T> out;
    const T r2 = dot3(r, r);
    const T rn = sqrt(r2);
    const T g_over_r = earth.mu / (r2 * rn);  // mu / r^3
    out.gravity = g_over_r * rn;
    out.drag = drag(r, v);
    const T inv_m = 1.0 / mass;
    const T thrust_accel = p.thrust * inv_m;
    for (int j = 0; j < 3; ++j) {
      out.position_rate[j] = v[j];
      out.velocity_rate[j] = -g_over_r * r[j] + thrust_accel * u[j] + out.drag[j] * inv_m;
    }
    out.mass_rate = T(-p.mass_flow);
    return out;
  }
};

// The on-board energy ledger of core/energy.hpp (thesis eqs 5 and 14) on the
// 3-D trajectory, with the kinetic energy on the INERTIAL velocity v (so the
// launch site's rotation speed is kinetic energy the vehicle starts with).
// The planar definitions, with the angle between thrust and velocity and the
// drag along the velocity replaced by the vector products they stand for
// (u the unit thrust direction, T = sum mdot_i C_i, H_i the heating value of
// core/propulsion.hpp, C_i^2 / (2 rae_i)):
//   useful power W = (T u + D) . v
//   lost-work rate = sum mdot_i (H_i + V^2/2) - W
//   exhaust wake   sum mdot_i (C_i - V)^2 / 2,   steering  T (V - u . v)   (= T V (1 - cos eps))
//   drag           -D . v,                       accelerator sum mdot_i (H_i - C_i^2 / 2)
//   dm_KE/dt = m v . dv/dt / (H + V^2/2),   dm_PE/dt = m g dr/dt / (H + V^2/2),  g = mu / r^2
// with H the flow-weighted heating value, so dm_KE + dm_PE = W / (H + V^2/2)
// as in the planar ledger. The four mechanisms sum to the lost-work rate.
// In the co-rotating atmosphere -D . v = k |v_rel|^2 + k v_rel . (omega x r):
// dissipation plus the work the vehicle does on the moving air.
template <class T>
struct EnergyRates3d {
  T fuel_power{0.0}, useful_power{0.0}, lost_work_rate{0.0};
  T exhaust{0.0}, steering{0.0}, drag{0.0}, accelerator{0.0};
  T propellant_rate{0.0}, propellant_to_kinetic{0.0}, propellant_to_potential{0.0};
};

struct RocketFlow3d {
  double mass_flow = 0.0, exhaust_speed = 0.0, accelerator_efficiency = 1.0;
  AcceleratorEnergy accelerator_energy = AcceleratorEnergy::second_law;
  double heating_value() const { return rocket_heating_value(exhaust_speed, accelerator_efficiency, accelerator_energy); }
};

template <class T, class Flows>
EnergyRates3d<T> energy_rates_3d(const Vec3T<T>& r, const Vec3T<T>& v, const T& mass, const Vec3T<T>& u,
                                 const PointMass3dRates<T>& d, const Flows& flows) {
  using std::sqrt;
  EnergyRates3d<T> e;
  const T v2 = dot3(v, v);
  const T speed = sqrt(v2);
  double thrust = 0.0, mdot = 0.0, fuel = 0.0;
  for (const RocketFlow3d& f : flows) {
    const double jet = 0.5 * f.exhaust_speed * f.exhaust_speed;
    thrust += f.mass_flow * f.exhaust_speed;
    mdot += f.mass_flow;
    fuel += f.heating_value() * f.mass_flow;
    const T slip = f.exhaust_speed - speed;
    e.exhaust = e.exhaust + 0.5 * f.mass_flow * slip * slip;
    e.accelerator = e.accelerator + (f.heating_value() - jet) * f.mass_flow;
  }
  const T thrust_along = thrust * dot3(u, v);
  e.fuel_power = T(fuel);
  e.propellant_rate = T(mdot);
  e.useful_power = thrust_along + dot3(d.drag, v);
  e.lost_work_rate = e.fuel_power + mdot * 0.5 * v2 - e.useful_power;
  e.steering = thrust * speed - thrust_along;
  e.drag = -dot3(d.drag, v);
  if (mdot > 0.0) {
    const T denom = fuel / mdot + 0.5 * v2;
    const T climb = dot3(r, v) / sqrt(dot3(r, r));
    e.propellant_to_kinetic = mass * dot3(v, d.velocity_rate) / denom;
    e.propellant_to_potential = mass * d.gravity * climb / denom;
  }
  return e;
}

}  // namespace ascentopt::core
