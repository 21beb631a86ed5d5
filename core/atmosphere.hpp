#pragma once
// Atmosphere models of the thesis (Winter 2008), section 4.2.2, eqs 47-52,
// and Appendix A subroutine Atmospheric_Model.
//
//  * seven_region: the 7-part standard atmosphere. Per layer, exactly as the
//    thesis code: gradient layers
//        T = T1 + a (h - h1),  p = p1 (T/T1)^(-g0/(a R)),
//        rho = rho1 (T/T1)^(-g0/(a R) - 1)                     (eqs 50-52)
//    isothermal layers
//        T = T1,  p = p1 exp(-g0 (h - h1)/(R T1)),  rho likewise (eqs 47-49)
//    with each layer's TABULATED base values (thesis_seven_region_layers()).
//    The tabulated bases are not exactly continuous with the layer below, so
//    p and rho jump slightly at 11, 25, 47, 53, 79 and 90 km (upwards at all
//    but 79 km). Boundary convention as the code: h <= 11000 is layer 1,
//    h <= 25000 layer 2, ... h <= top is layer 7.
//  * exponential: p = p_sl exp(-h/H), T = const, rho = p/(R T)  (thesis:
//    H = 7000 m, T = 230 K).
//
// Above top_altitude (105 km) density and pressure are zero and temperature
// is held at its value at the top (the thesis code leaves it undefined).
// Down to kMinAltitude (-1000 m) the lowest layer is extended (integrators
// probe slightly below ground before a ground event is located); lower
// altitudes and NaN throw ModelDomainError.
//
// smooth = true gives a C1 variant for gradient-based optimisation:
//  * at each interior layer boundary hb the neighbouring layer formulas are
//    blended over [hb - band, hb + band] with w = smoothstep01, temperature
//    linearly and pressure and density in log-space;
//  * over [top - 2 band, top] pressure and density are multiplied by
//    1 - smoothstep01 (C1 fade to zero) and temperature is blended towards
//    its top value (C1 join to the constant above the top).
//  Outside those bands the smooth model evaluates the very same formulas as
//  the exact one. Note: with the tabulated jumps, the smooth density stays
//  monotone only while the band is wide enough (about 190 m at 47 km, where
//  the jump is largest); the default 500 m is.
//
// density_scale (default 1) multiplies pressure AND density at every
// altitude, temperature unchanged, for both kinds and both variants (a
// dispersion of air density, e.g. Monte Carlo). So p = rho R T still holds
// and the speed of sound and Mach number are unchanged, while the dynamic
// pressure, the aerodynamic forces and an air-breather's air mass flow scale
// with it. It is applied in at(), the one place a state is produced, as one
// multiplication (1 leaves every value bit for bit as it was).
//
// All evaluation is templated on the scalar type T (double, dual numbers);
// branches look only at value_of(x). Call validate() once after building a
// model; at() does not re-validate.
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/atmosphere_state.hpp"
#include "core/errors.hpp"
#include "core/scalar.hpp"

namespace ascentopt::core {

enum class AtmosphereKind { seven_region, exponential };

struct AtmosphereLayer {
  double base_altitude;     // h1, m
  double top_altitude;      // h2, m
  double lapse_rate;        // a, K/m; 0 = isothermal
  double base_temperature;  // T1, K
  double base_pressure;     // p1, Pa
  double base_density;      // rho1, kg/m^3
};

// The thesis constants exactly (Appendix A Atmospheric_Model; the tests
// check them against tests/data/thesis_data.yaml atmosphere_7_region). Layer 1 uses Tsl, Psl, Rhosl.
inline const std::array<AtmosphereLayer, 7>& thesis_seven_region_layers() {
  static constexpr std::array<AtmosphereLayer, 7> kLayers{{
      {0.0, 11000.0, -6.5e-3, 288.16, 101325.0, 1.225},
      {11000.0, 25000.0, 0.0, 216.66, 22700.0, 0.3648},
      {25000.0, 47000.0, 3.0e-3, 216.66, 2527.3, 0.040639},
      {47000.0, 53000.0, 0.0, 282.66, 125.58, 0.0015535},
      {53000.0, 79000.0, -4.5e-3, 282.66, 61.493, 0.00075791},
      {79000.0, 90000.0, 0.0, 165.66, 1.062, 0.0000223398},
      {90000.0, 105000.0, 4.0e-3, 165.66, 0.109784, 0.000002308744},
  }};
  return kLayers;
}

struct AtmosphereModel {
  static constexpr double kMinAltitude = -1000.0;  // m, lowest accepted altitude

  AtmosphereKind kind = AtmosphereKind::seven_region;
  bool smooth = false;             // C1 variant for gradient-based optimisation
  double top_altitude = 105000.0;  // m, zero density and pressure above (thesis)
  double g0 = 9.81;                // m/s^2
  double gas_constant = 287.0;     // J/(kg K)
  // Exponential model: p = p_sl exp(-h/H), T = const, rho = p/(R T).
  double exp_surface_pressure = 101325.0;  // Pa
  double exp_scale_height = 7000.0;        // m
  double exp_temperature = 230.0;          // K
  double smoothing_band = 500.0;           // m, half-width of the C1 blends
  double density_scale = 1.0;              // multiplies p and rho everywhere, T unchanged

  void validate() const {
    auto positive = [](double v, const char* name) {
      if (!(std::isfinite(v) && v > 0.0)) {
        throw std::invalid_argument(std::string("AtmosphereModel: ") + name +
                                    " must be finite and > 0, got " + std::to_string(v));
      }
    };
    positive(top_altitude, "top_altitude");
    positive(g0, "g0");
    positive(gas_constant, "gas_constant");
    positive(smoothing_band, "smoothing_band");
    positive(density_scale, "density_scale");
    if (kind == AtmosphereKind::exponential) {
      positive(exp_surface_pressure, "exp_surface_pressure");
      positive(exp_scale_height, "exp_scale_height");
      positive(exp_temperature, "exp_temperature");
      if (smooth && 2.0 * smoothing_band > top_altitude) {
        throw std::invalid_argument(
            "AtmosphereModel: smooth exponential model needs 2*smoothing_band <= top_altitude");
      }
      return;
    }
    if (kind != AtmosphereKind::seven_region) {
      throw std::invalid_argument("AtmosphereModel: unknown kind");
    }
    const auto& layers = thesis_seven_region_layers();
    const double last_base = layers.back().base_altitude;
    if (top_altitude <= last_base) {
      throw std::invalid_argument(
          "AtmosphereModel: seven_region top_altitude must be above the last layer base (" +
          std::to_string(last_base) + " m), got " + std::to_string(top_altitude));
    }
    if (smooth) {
      // Boundary blends must not overlap each other (band <= half the
      // thinnest interior layer) nor the top fade.
      for (std::size_t i = 1; i + 1 < layers.size(); ++i) {
        const double thickness = layers[i].top_altitude - layers[i].base_altitude;
        if (2.0 * smoothing_band > thickness) {
          throw std::invalid_argument(
              "AtmosphereModel: smoothing_band " + std::to_string(smoothing_band) +
              " m exceeds half the thickness of layer " + std::to_string(i + 1) + " (" +
              std::to_string(thickness) + " m)");
        }
      }
      if (last_base + smoothing_band > top_altitude - 2.0 * smoothing_band) {
        throw std::invalid_argument(
            "AtmosphereModel: smoothing_band too wide: the last boundary blend overlaps the "
            "top fade (need last_base + band <= top_altitude - 2*band)");
      }
    }
  }

  template <class T>
  AtmosphereState<T> at(const T& altitude) const {
    const double h = value_of(altitude);
    if (std::isnan(h) || h < kMinAltitude) {
      throw ModelDomainError("AtmosphereModel: altitude " + std::to_string(h) +
                             " m is NaN or below " + std::to_string(kMinAltitude) + " m");
    }
    if (h > top_altitude) {
      return {T(raw_temperature_at_top()), T(0.0), T(0.0)};
    }
    AtmosphereState<T> s = smooth ? raw_smooth(altitude) : raw_exact(altitude);
    if (smooth) {
      const double fade_start = top_altitude - 2.0 * smoothing_band;
      if (h > fade_start) {
        const T w = smoothstep01((altitude - fade_start) / (2.0 * smoothing_band));
        const T keep = 1.0 - w;
        s.pressure = s.pressure * keep;
        s.density = s.density * keep;
        s.temperature = s.temperature * keep + w * raw_temperature_at_top();
      }
    }
    s.pressure = s.pressure * density_scale;
    s.density = s.density * density_scale;
    return s;
  }

  // a = sqrt(gamma R T).
  template <class T>
  T speed_of_sound(const T& temperature, double gamma) const {
    using std::sqrt;
    if (!(std::isfinite(gamma) && gamma > 0.0)) {
      throw std::invalid_argument("AtmosphereModel::speed_of_sound: gamma must be finite and > 0");
    }
    const double t = value_of(temperature);
    if (!(t > 0.0) || !std::isfinite(t)) {
      throw ModelDomainError("AtmosphereModel::speed_of_sound: temperature " + std::to_string(t) +
                             " K is not positive and finite");
    }
    return sqrt(gamma * gas_constant * temperature);
  }

 private:
  // One layer's formulas (eqs 47-52), evaluated for any h (also outside the
  // layer, for the blends and the sub-ground extension).
  template <class T>
  AtmosphereState<T> layer_state(const AtmosphereLayer& L, const T& h) const {
    using std::exp;
    using std::pow;
    if (L.lapse_rate == 0.0) {
      const T e = exp((-g0 / (gas_constant * L.base_temperature)) * (h - L.base_altitude));
      return {T(L.base_temperature), L.base_pressure * e, L.base_density * e};
    }
    const T temp = L.base_temperature + L.lapse_rate * (h - L.base_altitude);
    const T ratio = temp / L.base_temperature;
    const double k = -g0 / (L.lapse_rate * gas_constant);
    return {temp, L.base_pressure * pow(ratio, k), L.base_density * pow(ratio, k - 1.0)};
  }

  // Index of the layer holding h by the code's convention (h <= h2 of layer i).
  static std::size_t layer_index(double h) {
    const auto& layers = thesis_seven_region_layers();
    std::size_t i = 0;
    while (i + 1 < layers.size() && h > layers[i].top_altitude) ++i;
    return i;
  }

  template <class T>
  AtmosphereState<T> exponential_state(const T& h) const {
    using std::exp;
    const T p = exp_surface_pressure * exp(-h / exp_scale_height);
    return {T(exp_temperature), p, p / (gas_constant * exp_temperature)};
  }

  // Exact model below the top (no fade).
  template <class T>
  AtmosphereState<T> raw_exact(const T& h) const {
    if (kind == AtmosphereKind::exponential) return exponential_state(h);
    return layer_state(thesis_seven_region_layers()[layer_index(value_of(h))], h);
  }

  // Smooth model below the top, before the top fade.
  template <class T>
  AtmosphereState<T> raw_smooth(const T& h) const {
    using std::exp;
    using std::log;
    if (kind == AtmosphereKind::exponential) return exponential_state(h);
    const auto& layers = thesis_seven_region_layers();
    const double hv = value_of(h);
    const std::size_t i = layer_index(hv);
    std::size_t lo = i, hi = i;
    double hb = 0.0;
    if (i > 0 && hv - layers[i].base_altitude < smoothing_band) {
      lo = i - 1;
      hb = layers[i].base_altitude;
    } else if (i + 1 < layers.size() && layers[i].top_altitude - hv < smoothing_band) {
      hi = i + 1;
      hb = layers[i].top_altitude;
    }
    if (lo == hi) return layer_state(layers[i], h);
    const AtmosphereState<T> a = layer_state(layers[lo], h);
    const AtmosphereState<T> b = layer_state(layers[hi], h);
    const T w = smoothstep01((h - (hb - smoothing_band)) / (2.0 * smoothing_band));
    const T v = 1.0 - w;
    return {v * a.temperature + w * b.temperature,
            exp(v * log(a.pressure) + w * log(b.pressure)),
            exp(v * log(a.density) + w * log(b.density))};
  }

  // Temperature at the top, held constant above it (no fade or blend is
  // active there: validate() keeps the blends below the fade).
  double raw_temperature_at_top() const {
    if (kind == AtmosphereKind::exponential) return exp_temperature;
    const auto& layers = thesis_seven_region_layers();
    return layer_state(layers[layer_index(top_altitude)], top_altitude).temperature;
  }
};

}  // namespace ascentopt::core
