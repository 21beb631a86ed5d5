#pragma once
// Gravity models of the thesis (Winter 2008), section 4.2.1 eq 46 and
// Appendix A subroutine Gravity_Model:
//   constant       (gmodel = 0): g = g0
//   inverse_square (gmodel = 1): g = g0 (Re / (Re + h))^2          (eq 46)
// As for the atmosphere, altitudes down to kMinAltitude (-1000 m) are
// accepted (integrators probe slightly below ground before an event is
// located; the thesis code STOPs at h < 0); lower altitudes and NaN throw
// ModelDomainError. Templated on the scalar type; call validate() once.
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/errors.hpp"
#include "core/scalar.hpp"

namespace ascentopt::core {

struct GravityModel {
  static constexpr double kMinAltitude = -1000.0;  // m, lowest accepted altitude

  enum class Kind { constant, inverse_square } kind = Kind::inverse_square;
  double g0 = 9.81;                // m/s^2, sea-level gravity of the thesis code
  double earth_radius = 6378137.0;  // m

  void validate() const {
    if (!(std::isfinite(g0) && g0 > 0.0)) {
      throw std::invalid_argument("GravityModel: g0 must be finite and > 0, got " +
                                  std::to_string(g0));
    }
    if (!(std::isfinite(earth_radius) && earth_radius > 0.0)) {
      throw std::invalid_argument("GravityModel: earth_radius must be finite and > 0, got " +
                                  std::to_string(earth_radius));
    }
    if (earth_radius + kMinAltitude <= 0.0) {
      throw std::invalid_argument("GravityModel: earth_radius must exceed -kMinAltitude");
    }
    if (kind != Kind::constant && kind != Kind::inverse_square) {
      throw std::invalid_argument("GravityModel: unknown kind");
    }
  }

  // The inverse-square field's gravitational parameter, g0 Re^2 (the
  // mission's constants.mu(), core/constants.hpp, sets g0 from it).
  double mu() const { return g0 * earth_radius * earth_radius; }

  template <class T>
  T at(const T& altitude) const {
    const double h = value_of(altitude);
    if (std::isnan(h) || h < kMinAltitude) {
      throw ModelDomainError("GravityModel: altitude " + std::to_string(h) +
                             " m is NaN or below " + std::to_string(kMinAltitude) + " m");
    }
    if (kind == Kind::constant) return T(g0);
    const T ratio = earth_radius / (earth_radius + altitude);
    return g0 * ratio * ratio;
  }
};

}  // namespace ascentopt::core
