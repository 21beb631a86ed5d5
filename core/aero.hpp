#pragma once
// External aerodynamics of the thesis vehicle (section 4.2.5, eqs 55-75;
// Appendix A Lift_Model / Drag_Model / Btbm / MPMF / PMF; Appendix B): a flat
// plate wing that gives lift and wave drag, plus a fuselage that gives body
// drag only.
//
// Everything is templated on the scalar so the same code serves double and
// forward-mode dual numbers. Branches test value_of(x) only. Iterative solves
// (inverse Prandtl-Meyer, oblique-shock angle) run in double and then take one
// Newton step in T, which carries the derivative of the implicit solution
// (implicit function theorem) without differentiating through the iterations.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>

#include "core/atmosphere_state.hpp"
#include "core/errors.hpp"
#include "core/scalar.hpp"

namespace ascentopt::core {

enum class WingModel { linearised, shock_expansion };  // eqs 55-62 vs 66-75 above the transonic band
enum class PrandtlMeyerInverse { exact, thesis_fit };  // Newton solve vs the thesis MPMF curve fits

struct AeroOptions {
  WingModel wing = WingModel::shock_expansion;
  PrandtlMeyerInverse pm_inverse = PrandtlMeyerInverse::exact;
  double gamma = 1.4;
  double gas_constant = 287.0;  // J/(kg K)
  // Half-width (in Mach) of C1 blends across the regime switches: the body
  // drag at Mach 4 (eq 63 to eq 64) and the wing's band edges (the jump of
  // eq 55 to eq 56 at 0.3, the kinks of the transonic interpolation at 0.7,
  // 1.0 and 1.3); with a blend the subsonic and transonic wing drag is taken
  // at a smoothed incidence and the zero-incidence rule is dropped (see
  // wing_coefficients). 0 is the thesis's switches; the optimiser uses a
  // blend so that its derivatives exist.
  double regime_blend = 0.0;
};

// Mach bands of the thesis. Every Mach threshold of this module is here and
// only classify_mach_regime() compares against them.
struct MachBands {
  static constexpr double incompressible_end = 0.3;  // eqs 55, 59
  static constexpr double transonic_start = 0.7;     // end of eqs 56, 60
  static constexpr double sonic = 1.0;               // eqs 57, 61
  static constexpr double supersonic_start = 1.3;    // eqs 58, 62 / 66-75
  static constexpr double body_wedge_start = 4.0;    // eq 64 replaces eq 63
};

enum class MachRegime {
  incompressible,   // M < 0.3
  prandtl_glauert,  // 0.3 <= M < 0.7
  transonic,        // 0.7 <= M < 1.3 (interpolated)
  supersonic,       // 1.3 <= M < 4
  hypersonic,       // M >= 4: wing as supersonic, body drag by the wedge fit
};

// Throws for negative or NaN Mach (the thesis STOPs on negative Mach).
inline MachRegime classify_mach_regime(double mach) {
  if (!(mach >= 0.0)) {
    throw ModelDomainError("aero: Mach number must be finite and >= 0, got " + std::to_string(mach));
  }
  if (mach < MachBands::incompressible_end) return MachRegime::incompressible;
  if (mach < MachBands::transonic_start) return MachRegime::prandtl_glauert;
  if (mach < MachBands::supersonic_start) return MachRegime::transonic;
  if (mach < MachBands::body_wedge_start) return MachRegime::supersonic;
  return MachRegime::hypersonic;
}

namespace detail {

// Below this |alpha| (rad) the thesis sets the wing drag to zero (Drag_Model).
inline constexpr double kZeroIncidence = 1e-5;
// With regime blending, the wing drag is evaluated at a smoothed incidence
// sqrt(alpha^2 + d^2) - d with this d (rad): smooth through zero incidence,
// within d of |alpha| (eq 59's drag 0.008 per degree then errs by 4e-4).
inline constexpr double kIncidenceSmoothing = 0.05 * kPi / 180.0;

template <class T>
T smoothed_incidence(const T& alpha) {
  using std::sqrt;
  return sqrt(alpha * alpha + kIncidenceSmoothing * kIncidenceSmoothing) - kIncidenceSmoothing;
}

inline void require_gamma(double gamma) {
  if (!(gamma > 1.0) || !std::isfinite(gamma)) {
    throw ModelDomainError("aero: ratio of specific heats must be > 1, got " + std::to_string(gamma));
  }
}

inline void require_finite(double x, const char* what) {
  if (!std::isfinite(x)) throw ModelDomainError(std::string("aero: non-finite ") + what);
}

struct PrandtlMeyerConstants {
  double sqrt_k;  // sqrt((g+1)/(g-1))
  double nu_max;  // limit of eq 66 as M -> infinity (expansion to vacuum)
};

inline PrandtlMeyerConstants prandtl_meyer_constants(double gamma) {
  require_gamma(gamma);
  const double sqrt_k = std::sqrt((gamma + 1.0) / (gamma - 1.0));
  return {sqrt_k, (sqrt_k - 1.0) * kPi / 2.0};
}

// Eq 66 written in x = sqrt(M^2 - 1), the variable the inverse iterates on.
inline double prandtl_meyer_of_x(double x, double sqrt_k) {
  return sqrt_k * std::atan(x / sqrt_k) - std::atan(x);
}

// d(nu)/dM; zero at M = 1.
inline double prandtl_meyer_slope(double mach, double gamma) {
  const double x = std::sqrt((mach - 1.0) * (mach + 1.0));
  return x / (mach * (1.0 + 0.5 * (gamma - 1.0) * mach * mach));
}

// Inverse of eq 66 in double. The residual is taken on
// h = ln(nu / (nu_max - nu)) versus u = ln(x): h ~ 3u near M = 1 (nu ~ x^3) and
// h ~ u near nu_max (nu_max - nu ~ (k-1)/x), so Newton sees an almost linear
// function over the whole range. A bracket guards the few wild steps.
inline double inverse_prandtl_meyer_value(double nu, double gamma) {
  const PrandtlMeyerConstants c = prandtl_meyer_constants(gamma);
  if (!(nu >= 0.0) || !(nu < c.nu_max)) {
    throw ModelDomainError("aero: Prandtl-Meyer angle must be in [0, nu_max), got " +
                           std::to_string(nu) + " rad");
  }
  if (nu == 0.0) return 1.0;
  const double k = c.sqrt_k * c.sqrt_k;
  const double target = std::log(nu / (c.nu_max - nu));

  // Start from whichever asymptote fits better.
  const double x_small = std::cbrt(3.0 * nu / (1.0 - 1.0 / k));
  const double x_large = (k - 1.0) / (c.nu_max - nu);
  const double x0 = std::fabs(prandtl_meyer_of_x(x_small, c.sqrt_k) - nu) <
                            std::fabs(prandtl_meyer_of_x(x_large, c.sqrt_k) - nu)
                        ? x_small
                        : x_large;

  double u = std::log(x0);
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  double best_x = x0;
  double best_residual = std::numeric_limits<double>::infinity();
  for (int iter = 0; iter < 200; ++iter) {
    const double x = std::exp(u);
    const double nu_x = prandtl_meyer_of_x(x, c.sqrt_k);
    const double residual = nu_x - nu;
    if (std::fabs(residual) < best_residual) {
      best_residual = std::fabs(residual);
      best_x = x;
    }
    if (best_residual <= 1e-15 * (1.0 + nu)) break;
    if (residual < 0.0) lo = u; else hi = u;
    const double x2 = x * x;
    const double dnu_du = x * x2 * (1.0 - 1.0 / k) / ((1.0 + x2 / k) * (1.0 + x2));
    const double h = std::log(nu_x / (c.nu_max - nu_x));
    const double dh_du = dnu_du * c.nu_max / (nu_x * (c.nu_max - nu_x));
    double u_next = u - (h - target) / dh_du;
    if (!std::isfinite(u_next) || !(u_next > lo && u_next < hi)) {
      if (std::isfinite(lo) && std::isfinite(hi)) u_next = 0.5 * (lo + hi);
      else if (std::isfinite(lo)) u_next = lo + 1.0;
      else u_next = hi - 1.0;
    }
    if (u_next == u) break;
    u = u_next;
  }
  return std::sqrt(1.0 + best_x * best_x);
}

// Right-hand side of the theta-beta-M relation (eq 69, with the cos(2 beta)
// of Appendix B; eq 69 as printed has lost the factor 2).
template <class T>
T tan_deflection(const T& beta, const T& mach, double gamma) {
  using std::cos;
  using std::sin;
  const T m2 = mach * mach;
  const T s = sin(beta);
  return 2.0 * cos(beta) / s * (m2 * s * s - 1.0) / (m2 * (gamma + cos(2.0 * beta)) + 2.0);
}

// d(tan theta)/d(beta) at fixed Mach (Appendix B, first display).
inline double tan_deflection_slope(double beta, double mach, double gamma) {
  const double m2 = mach * mach;
  const double s = std::sin(beta);
  const double n = m2 * s * s - 1.0;
  const double d = m2 * (gamma + std::cos(2.0 * beta)) + 2.0;
  const double cot = std::cos(beta) / s;
  return -2.0 / (s * s) * n / d + 2.0 * cot * m2 * std::sin(2.0 * beta) * (d + 2.0 * n) / (d * d);
}

template <class T>
struct DetachmentPoint {
  T beta;   // shock angle at which the deflection is largest
  T theta;  // that largest deflection
};

// Appendix B closed form (Shapiro): the maximising sin^2(beta) is the
// positive root of the biquadratic; theta_max then follows from eq 69.
template <class T>
DetachmentPoint<T> detachment_point(const T& mach, double gamma) {
  using std::asin;
  using std::atan;
  using std::sqrt;
  require_gamma(gamma);
  if (!(value_of(mach) >= 1.0) || !std::isfinite(value_of(mach))) {
    throw ModelDomainError("aero: shock detachment needs finite Mach >= 1, got " + std::to_string(value_of(mach)));
  }
  const T m2 = mach * mach;
  const T radicand = (m2 * m2 * (gamma + 1.0) + 8.0 * (gamma - 1.0) * m2 + 16.0) * (gamma + 1.0);
  T sin2 = (m2 * (gamma + 1.0) - 4.0 + sqrt(radicand)) / (4.0 * gamma * m2);
  // At M = 1 the root is 1 up to rounding; asin must not see 1 + eps.
  if (value_of(sin2) > 1.0) sin2 = T(1.0);
  const T beta = asin(sqrt(sin2));
  return {beta, atan(tan_deflection(beta, mach, gamma))};
}

// Weak root of eq 69 in double, bracketed by the Mach angle (theta = 0) and
// beta_max (theta = theta_max); tan_deflection increases monotonically in
// between. The exact cubic of Btbm (delta = 1) gives the start and a
// safeguarded Newton polishes it.
inline double weak_shock_angle_value(double mach, double theta, double gamma, double beta_max) {
  const double mu = std::asin(1.0 / mach);
  if (theta == 0.0) return mu;
  const double tan_theta = std::tan(theta);
  const double m2 = mach * mach;
  const double a = 1.0 + 0.5 * (gamma - 1.0) * m2;
  double beta = 0.5 * (mu + beta_max);
  const double lambda2 = (m2 - 1.0) * (m2 - 1.0) - 3.0 * a * (1.0 + 0.5 * (gamma + 1.0) * m2) * tan_theta * tan_theta;
  if (lambda2 > 0.0) {
    const double lambda = std::sqrt(lambda2);
    double chi = ((m2 - 1.0) * (m2 - 1.0) * (m2 - 1.0) -
                  9.0 * a * (a + 0.25 * (gamma + 1.0) * m2 * m2) * tan_theta * tan_theta) /
                 (lambda * lambda2);
    chi = chi > 1.0 ? 1.0 : (chi < -1.0 ? -1.0 : chi);
    const double guess =
        std::atan((m2 - 1.0 + 2.0 * lambda * std::cos((4.0 * kPi + std::acos(chi)) / 3.0)) / (3.0 * a * tan_theta));
    if (guess > mu && guess < beta_max) beta = guess;
  }
  double lo = mu;
  double hi = beta_max;
  double best_beta = beta;
  double best_residual = std::numeric_limits<double>::infinity();
  for (int iter = 0; iter < 200; ++iter) {
    const double residual = tan_deflection(beta, mach, gamma) - tan_theta;
    if (std::fabs(residual) < best_residual) {
      best_residual = std::fabs(residual);
      best_beta = beta;
    }
    if (best_residual <= 1e-15 * (1.0 + tan_theta)) break;
    if (residual < 0.0) lo = beta; else hi = beta;
    double next = beta - residual / tan_deflection_slope(beta, mach, gamma);
    if (!std::isfinite(next) || !(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (next == beta) break;
    beta = next;
  }
  return best_beta;
}

}  // namespace detail

// Eq 66 (PMF), radians. Defined for M >= 1.
template <class T>
T prandtl_meyer(const T& mach, double gamma) {
  using std::atan;
  using std::sqrt;
  const detail::PrandtlMeyerConstants c = detail::prandtl_meyer_constants(gamma);
  if (!(value_of(mach) >= 1.0) || !std::isfinite(value_of(mach))) {
    throw ModelDomainError("aero: Prandtl-Meyer function needs finite Mach >= 1, got " +
                           std::to_string(value_of(mach)));
  }
  // sqrt(M^2-1) has an infinite slope at M = 1 while nu ~ x^3 has zero slope.
  if (value_of(mach) == 1.0) return T(0.0);
  const T x = sqrt((mach - 1.0) * (mach + 1.0));
  return c.sqrt_k * atan(x / c.sqrt_k) - atan(x);
}

// Exact inverse of eq 66: M with nu(M) = nu, |nu(M) - nu| < 1e-13 rad.
template <class T>
T inverse_prandtl_meyer(const T& nu, double gamma) {
  const double m0 = detail::inverse_prandtl_meyer_value(value_of(nu), gamma);
  if constexpr (std::is_same_v<T, double>) {
    return m0;
  } else {
    // dM/dnu is unbounded at M = 1; return the value and no derivative there.
    if (m0 == 1.0) return T(1.0);
    // Two chord steps from the converged value: the first makes the first
    // derivatives exact, the second the second derivatives (the chord's
    // error contracts by one order of the perturbation per step).
    const double slope = detail::prandtl_meyer_slope(m0, gamma);
    const T mach1 = T(m0) + (nu - prandtl_meyer(T(m0), gamma)) / slope;
    return mach1 + (nu - prandtl_meyer(mach1, gamma)) / slope;
  }
}

// Thesis MPMF: piecewise exponential/logarithmic fits of M(nu) for gamma = 1.4,
// breakpoints at nu(M = 5, 10, 15, 20, 25, 30). The fits are discontinuous at
// the breakpoints and not within the 1% the thesis claims everywhere (see
// tests/core/aero_test.cpp). Beyond nu(30) the thesis warns and keeps the log fit;
// it STOPs past 130.45 deg (nu_max), and so does this (ModelDomainError).
inline double inverse_prandtl_meyer_thesis_fit(double nu_rad) {
  const double d = nu_rad * kRadToDeg;
  if (!(d >= 0.0) || d > 130.45) {
    throw ModelDomainError("aero: thesis Prandtl-Meyer fit needs nu in [0, 130.45] deg, got " +
                           std::to_string(d) + " deg");
  }
  // The thesis leaves nu = 0 undefined; M = 1 is the exact answer there.
  if (d == 0.0) return 1.0;
  if (d <= 76.9202) return 1.169 * std::exp(0.0189 * d);
  if (d < 102.3162) return 0.5756 * std::exp(0.0276 * d);
  if (d <= 111.5090) return 0.1049 * std::exp(0.0444 * d);
  if (d < 116.1952) return 0.0154 * std::exp(0.0616 * d);
  if (d < 119.0283) return 0.0021 * std::exp(0.079 * d);
  return 317.4 * std::log(d) - 1492.1;
}

// Appendix B closed form for the detachment (maximum deflection) angle, rad.
inline double max_deflection_angle(double mach, double gamma) {
  return detail::detachment_point(mach, gamma).theta;
}

template <class T>
struct ObliqueShock {
  T beta;         // shock angle, rad
  bool detached;  // theta >= theta_max: beta is then beta at theta_max (Btbm)
};

// Weak solution of eq 69 for deflection theta >= 0 (theta = 0 gives the Mach
// angle). The residual of eq 69 in tan(theta) is below 1e-13.
template <class T>
ObliqueShock<T> weak_oblique_shock(const T& mach, const T& theta, double gamma) {
  using std::tan;
  const double m = value_of(mach);
  const double th = value_of(theta);
  if (!(th >= 0.0) || !std::isfinite(th)) {
    throw ModelDomainError("aero: oblique-shock deflection must be finite and >= 0, got " + std::to_string(th));
  }
  const detail::DetachmentPoint<T> limit = detail::detachment_point(mach, gamma);
  // Btbm: at or past theta_max the shock detaches and beta is pinned to beta_max.
  if (th >= value_of(limit.theta)) return {limit.beta, true};
  const double b = detail::weak_shock_angle_value(m, th, gamma, value_of(limit.beta));
  if constexpr (std::is_same_v<T, double>) {
    return {b, false};
  } else {
    // Two chord steps: exact first and second derivatives (as for the
    // inverse Prandtl-Meyer function above).
    const double slope = detail::tan_deflection_slope(b, m, gamma);
    const T beta1 = T(b) - (detail::tan_deflection(T(b), mach, gamma) - tan(theta)) / slope;
    return {beta1 - (detail::tan_deflection(beta1, mach, gamma) - tan(theta)) / slope, false};
  }
}

namespace detail {

// Wing coefficients for alpha >= 0; the public function restores the sign.
template <class T>
struct WingPolar {
  T lift;
  T drag;
  bool detached;
};

template <class T>
WingPolar<T> incompressible_wing(const T& alpha) {
  // eqs 55, 59: slopes per degree.
  const T alpha_deg = alpha * kRadToDeg;
  return {0.11 * alpha_deg, 0.008 * alpha_deg, false};
}

template <class T>
WingPolar<T> prandtl_glauert_wing(const T& mach, const T& alpha) {
  using std::sqrt;
  // eqs 56, 60: only the lift is compressibility-corrected.
  const WingPolar<T> c0 = incompressible_wing(alpha);
  return {c0.lift / sqrt(1.0 - mach * mach), c0.drag, false};
}

template <class T>
WingPolar<T> sonic_wing() {
  // eqs 57, 61.
  return {T(0.0), T(0.2), false};
}

template <class T>
T expansion_pressure_ratio(const T& mach, const T& alpha, const AeroOptions& opt) {
  using std::pow;
  const double g = opt.gamma;
  const T nu2 = prandtl_meyer(mach, g) + alpha;  // eq 67
  // Past nu_max the fan would turn the flow beyond the vacuum limit: the
  // upper surface sees zero pressure (the thesis STOPs here instead).
  if (value_of(nu2) >= prandtl_meyer_constants(g).nu_max) return T(0.0);
  T m2;
  if constexpr (std::is_same_v<T, double>) {
    m2 = opt.pm_inverse == PrandtlMeyerInverse::thesis_fit ? inverse_prandtl_meyer_thesis_fit(nu2)
                                                            : inverse_prandtl_meyer(nu2, g);
  } else {
    // The fit is a double-only reproduction aid; derivatives use the exact inverse.
    m2 = inverse_prandtl_meyer(nu2, g);
  }
  // eq 68: isentropic fan, equal stagnation pressures.
  const double h = 0.5 * (g - 1.0);
  return pow((1.0 + h * mach * mach) / (1.0 + h * m2 * m2), g / (g - 1.0));
}

template <class T>
WingPolar<T> supersonic_wing(const T& mach, const T& alpha, const AeroOptions& opt) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  if (opt.wing == WingModel::linearised) {
    // eqs 58, 62.
    const T root = sqrt(mach * mach - 1.0);
    return {4.0 * alpha / root, 4.0 * alpha * alpha / root, false};
  }
  const double g = opt.gamma;
  const T p2 = expansion_pressure_ratio(mach, alpha, opt);  // upper surface
  const ObliqueShock<T> shock = weak_oblique_shock(mach, alpha, g);
  const T mn = mach * sin(shock.beta);                      // eq 70
  const T p3 = 1.0 + 2.0 * g / (g + 1.0) * (mn * mn - 1.0);  // eq 71, lower surface
  const T scale = 2.0 * (p3 - p2) / (g * mach * mach);
  return {scale * cos(alpha), scale * sin(alpha), shock.detached};  // eqs 74, 75
}

template <class T>
WingPolar<T> lerp(const WingPolar<T>& a, const WingPolar<T>& b, const T& w) {
  return {(1.0 - w) * a.lift + w * b.lift, (1.0 - w) * a.drag + w * b.drag, false};
}

// "Linearly interpolated throughout the transonic Mach regime": 0.7 -> 1.0 ->
// 1.3, anchored on the neighbouring models so the band joins them
// continuously.
template <class T>
WingPolar<T> transonic_subsonic_wing(const T& mach, const T& alpha) {
  const WingPolar<T> sub = prandtl_glauert_wing(T(MachBands::transonic_start), alpha);
  const T w = (mach - MachBands::transonic_start) / (MachBands::sonic - MachBands::transonic_start);
  return lerp(sub, sonic_wing<T>(), w);
}
template <class T>
WingPolar<T> transonic_supersonic_wing(const T& mach, const T& alpha, const AeroOptions& opt) {
  const WingPolar<T> sup = supersonic_wing(T(MachBands::supersonic_start), alpha, opt);
  const T w = (mach - MachBands::sonic) / (MachBands::supersonic_start - MachBands::sonic);
  WingPolar<T> c = lerp(sonic_wing<T>(), sup, w);
  c.detached = sup.detached && value_of(w) > 0.0;
  return c;
}

// The wing models in Mach order; each is valid a little past its band's
// ends, which the blends use.
enum class WingPiece { incompressible, prandtl_glauert, transonic_subsonic, transonic_supersonic, supersonic };

template <class T>
WingPolar<T> wing_piece(WingPiece piece, const T& mach, const T& alpha, const AeroOptions& opt) {
  switch (piece) {
    case WingPiece::incompressible: return incompressible_wing(alpha);
    case WingPiece::prandtl_glauert: return prandtl_glauert_wing(mach, alpha);
    case WingPiece::transonic_subsonic: return transonic_subsonic_wing(mach, alpha);
    case WingPiece::transonic_supersonic: return transonic_supersonic_wing(mach, alpha, opt);
    case WingPiece::supersonic: break;
  }
  return supersonic_wing(mach, alpha, opt);
}

inline WingPiece wing_piece_at(double mach) {
  switch (classify_mach_regime(mach)) {
    case MachRegime::incompressible: return WingPiece::incompressible;
    case MachRegime::prandtl_glauert: return WingPiece::prandtl_glauert;
    case MachRegime::transonic: return mach < MachBands::sonic ? WingPiece::transonic_subsonic : WingPiece::transonic_supersonic;
    case MachRegime::supersonic:
    case MachRegime::hypersonic: break;
  }
  return WingPiece::supersonic;
}

// A C1 blend window [lo, hi] across one band edge and the pieces either
// side. The supersonic (shock-expansion) piece is not evaluated below Mach
// 1.3, where the shock detaches, so that window lies above the edge.
struct WingBlend {
  double lo, hi;
  WingPiece below, above;
};
inline std::optional<WingBlend> wing_blend_at(double mach, double half_width) {
  if (!(half_width > 0.0)) return std::nullopt;
  const double b = std::min(half_width, 0.1);
  const std::array<WingBlend, 4> windows{{
      {MachBands::incompressible_end - b, MachBands::incompressible_end + b, WingPiece::incompressible,
       WingPiece::prandtl_glauert},
      {MachBands::transonic_start - b, MachBands::transonic_start + b, WingPiece::prandtl_glauert,
       WingPiece::transonic_subsonic},
      {MachBands::sonic - b, MachBands::sonic + b, WingPiece::transonic_subsonic, WingPiece::transonic_supersonic},
      {MachBands::supersonic_start, MachBands::supersonic_start + 2.0 * b, WingPiece::transonic_supersonic,
       WingPiece::supersonic},
  }};
  for (const WingBlend& w : windows)
    if (mach > w.lo && mach < w.hi) return w;
  return std::nullopt;
}

}  // namespace detail

template <class T>
struct WingCoefficients {
  T lift;
  T drag;
  bool shock_detached;
};

// Flat-plate wing lift and drag coefficients (eqs 55-62, 66-75). Lift is odd
// and drag even in alpha. As in the thesis Drag_Model, drag is zero for
// |alpha| < 1e-5 rad in every regime, including the sonic Cdw = 0.2 point
// (eq 61): a plate at zero incidence has no wave drag in this model, and the
// 0.2 is taken as an incidence-driven transonic penalty. Lift is not zeroed:
// it tends to zero on its own, and zeroing it would kill dCl/dalpha at 0.
template <class T>
WingCoefficients<T> wing_coefficients(const T& mach, const T& alpha_rad, const AeroOptions& opt) {
  detail::require_gamma(opt.gamma);
  detail::require_finite(value_of(alpha_rad), "angle of attack");
  const detail::WingPiece piece = detail::wing_piece_at(value_of(mach));
  detail::require_finite(value_of(mach), "Mach number");
  const bool negative = value_of(alpha_rad) < 0.0;
  const T alpha = negative ? T(-alpha_rad) : alpha_rad;

  const auto blend = detail::wing_blend_at(value_of(mach), opt.regime_blend);
  auto polar_at = [&](const T& incidence) {
    detail::WingPolar<T> c = detail::wing_piece(piece, mach, incidence, opt);
    if (blend) {
      const detail::WingPolar<T> lo = detail::wing_piece(blend->below, mach, incidence, opt);
      const detail::WingPolar<T> hi = detail::wing_piece(blend->above, mach, incidence, opt);
      const T w = smoothstep01((mach - blend->lo) / (blend->hi - blend->lo));
      const bool detached = c.detached;
      c = detail::lerp(lo, hi, w);
      c.detached = detached;
    }
    return c;
  };
  detail::WingPolar<T> c = polar_at(alpha);
  if (opt.regime_blend > 0.0) {
    // The optimiser's variant. Up to Mach 1 the drag is linear in |alpha|
    // (eqs 59-61), a kink at zero: it is taken at the smoothed incidence.
    // The zero-incidence rule is not applied: across the transonic band it
    // would make the sonic drag (eq 61, 0.2) a step at alpha = 0 that a ramp
    // lets the optimiser skim under, while the exact model charges the full
    // 0.2 at any incidence a flown control has. Above Mach 1 the drag is
    // smooth in alpha (sonic constant, shock expansion ~ alpha^2): the
    // smoothing fades out by Mach 1.3.
    const double fade_start = MachBands::sonic + std::min(opt.regime_blend, 0.1);
    if (value_of(mach) < MachBands::supersonic_start) {
      const T smoothed = polar_at(detail::smoothed_incidence(alpha)).drag;
      const T v = value_of(mach) <= fade_start
                      ? T(0.0)
                      : smoothstep01((mach - fade_start) / (MachBands::supersonic_start - fade_start));
      c.drag = (1.0 - v) * smoothed + v * c.drag;
    }
  } else if (value_of(alpha) < detail::kZeroIncidence) {
    c.drag = T(0.0);
  }
  return {negative ? T(-c.lift) : c.lift, c.drag, c.detached};
}

// Body drag coefficient: cd_low_mach below Mach 4 (eq 63) and the wedge
// oblique-shock fit at and above it (eq 64). Multiply by F_ab (eq 65) outside.
template <class T>
T body_drag_coefficient(const T& mach, double cd_low_mach, double gamma, double blend = 0.0) {
  using std::sin;
  detail::require_gamma(gamma);
  const double m = value_of(mach);
  const bool blending = blend > 0.0 && std::abs(m - MachBands::body_wedge_start) < blend;
  if (!blending && classify_mach_regime(m) != MachRegime::hypersonic) return T(cd_low_mach);
  detail::require_finite(m, "Mach number");
  const T m2 = mach * mach;
  const T beta = (10.5 + 274.0 / m2) * kDegToRad;  // curve fit of the wedge shock angle
  const T s = sin(beta);
  const T wedge = 2.0 / (gamma * m2) * (1.0 + 2.0 * gamma / (gamma + 1.0) * (m2 * s * s - 1.0));
  if (!blending) return wedge;
  const T w = smoothstep01((mach - (MachBands::body_wedge_start - blend)) / (2.0 * blend));
  return (1.0 - w) * cd_low_mach + w * wedge;
}

struct AeroGeometry {
  double wing_area = 0;                // S_w, m^2
  double cross_section = 0;            // A_c, m^2
  double body_drag_coefficient = 0.34;  // eq 63 value below Mach 4
};

template <class T>
struct AeroForces {
  T lift;  // N, normal to the velocity
  T drag;  // N, along -velocity
  T mach;
  T dynamic_pressure;  // Pa
  bool shock_detached;
};

// body_factor: eq 65 air-breather factor F_ab in [0, 1] (1 for rockets)
// multiplying the body drag coefficient.
template <class T>
AeroForces<T> aero_forces(const AtmosphereState<T>& atm, const T& speed, const T& alpha_rad,
                          const AeroGeometry& geometry, double body_factor, const AeroOptions& opt) {
  using std::sqrt;
  detail::require_gamma(opt.gamma);
  detail::require_finite(value_of(speed), "speed");
  detail::require_finite(value_of(alpha_rad), "angle of attack");
  detail::require_finite(value_of(atm.density), "density");
  detail::require_finite(value_of(atm.temperature), "temperature");
  if (value_of(speed) < 0.0) throw ModelDomainError("aero: negative speed " + std::to_string(value_of(speed)));
  if (value_of(atm.density) < 0.0) throw ModelDomainError("aero: negative density");
  if (!(value_of(atm.temperature) > 0.0)) throw ModelDomainError("aero: temperature must be > 0");
  if (!(opt.gas_constant > 0.0)) throw ModelDomainError("aero: gas constant must be > 0");
  if (!(body_factor >= 0.0 && body_factor <= 1.0)) {
    throw ModelDomainError("aero: body factor F_ab must be in [0, 1] (eq 65), got " + std::to_string(body_factor));
  }

  const T mach = speed / sqrt(opt.gamma * opt.gas_constant * atm.temperature);
  // Above the atmosphere: no forces, and no coefficient evaluation at all.
  if (value_of(atm.density) == 0.0) return {T(0.0), T(0.0), mach, T(0.0), false};

  const T q = 0.5 * atm.density * speed * speed;
  // A flight at exactly zero incidence (the simulator's exact switches, not
  // the optimiser's blends, and not a jet, whose lift slope it would lose):
  // the plate's lift is zero (its shock-expansion evaluation leaves 1e-16)
  // and eq 59's rule makes its drag zero, so the wing costs nothing. Most of
  // a hand-tuned flight's right-hand sides are such points.
  if constexpr (std::is_same_v<T, double>) {
    if (alpha_rad == 0.0 && opt.regime_blend == 0.0) {
      const double cd_body = body_factor * body_drag_coefficient(mach, geometry.body_drag_coefficient, opt.gamma, 0.0);
      return {0.0, q * (0.0 * geometry.wing_area + cd_body * geometry.cross_section), mach, q, false};
    }
  }
  // No wing (the optimiser removes one it holds at zero incidence): its
  // shock-expansion evaluation would only be multiplied by zero.
  if (geometry.wing_area == 0.0) {
    const T cd_body =
        body_factor * body_drag_coefficient(mach, geometry.body_drag_coefficient, opt.gamma, opt.regime_blend);
    return {T(0.0), q * (cd_body * geometry.cross_section), mach, q, false};
  }
  const WingCoefficients<T> wing = wing_coefficients(mach, alpha_rad, opt);
  const T cd_body =
      body_factor * body_drag_coefficient(mach, geometry.body_drag_coefficient, opt.gamma, opt.regime_blend);
  return {q * wing.lift * geometry.wing_area,
          q * (wing.drag * geometry.wing_area + cd_body * geometry.cross_section), mach, q,
          wing.shock_detached};
}

}  // namespace ascentopt::core
