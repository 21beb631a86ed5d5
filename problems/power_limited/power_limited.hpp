#pragma once
// Power-limited (electric-propulsion) mission analysis models: the note
// "Mission Analysis Models for Power-Limited Systems" (eqs 1-6).
// A spacecraft with a powerplant of specific mass alpha_W (kg per W of
// electric power) is sized by its net mass fraction mu_L; the search
// variables are chosen by a bounded derivative-free search (NLopt) that
// maximises mu_L, as the note's "numerical direct search procedure" did.
//
// Notation (SI throughout: kg, W, m, s):
//   J = integral of a^2 dt over a low-thrust phase (m^2/s^3), the
//   power-limited trajectory requirement; gamma^2 = alpha_W J / 2
//   (dimensionless, since kg/W * m^2/s^3 = 1); eta the thruster efficiency
//   (jet power / electric power); m_W powerplant mass, P = m_W / alpha_W.
//   Every formula follows from the constant-power rocket relation
//   1/m_end - 1/m_start = J / (2 eta P), which holds for any thrust program
//   at constant jet power.
//
// How the scanned text was read (the extraction garbled some symbols; each
// reading below was checked by rederiving the equation from the constant-
// power relation, and the tests check the derivations numerically):
//   eq 1  mu_L = [1 + alpha_W (J_D + J_H + J_C) / (2 eta mu_W)]^-1 - mu_W.
//         Clean in the scan. mu_W = m_W / m_0.
//   eq 2  mu_L = (1 - gamma_D^2 / (eta mu_WH mu_Delta)) mu_Delta
//                [(1 + (gamma_H^2 + gamma_C^2) / (eta mu_WH))^-1 - mu_WH].
//         mu_WH = m_W / m_2, the powerplant fraction when the heliocentric
//         phase starts (after the departure spiral m_0 -> m_1 and the
//         high-thrust impulse m_1 -> m_2 = mu_Delta m_1). The first factor is
//         m_1/m_0, which the constant-power relation gives as
//         1 - gamma_D^2 m_1 / (eta m_W) with m_1/m_W = 1/(mu_WH mu_Delta).
//         It must be positive: the formula alone would turn a negative
//         departure factor times a negative bracket into a positive mu_L, so
//         such points are infeasible here.
//   eq 3  printed "mu_Delta = (1 - mu_h beta)/(1 - beta)mu_h"; read as
//         mu_Delta = (1 - mu_h beta) / ((1 - beta) mu_h), mu_h in the
//         denominator. That is the payload/gross fraction of a stage whose
//         inert mass is beta (inert + propellant) and whose mass ratio is
//         mu_h = exp(dV / (Isp g)); (1 - mu_h beta)/(1 - beta) * mu_h would
//         exceed 1 and grow with dV. "I_sp g" is the rocket exhaust speed.
//   eq 4  mu_L = 1 - (1 + sigma)/rho [1 - (1 + gamma^2/(eta mu_W))^-1]
//                - (1 + sigma)(1 + alpha_F/alpha_W) mu_W,
//         gamma^2 = alpha_W (J_D + J_H + J_C)/2 (single stage). Clean in the
//         scan. Implemented as printed: the factor (1 + sigma)/rho multiplies
//         the propellant fraction, so the structure fraction sigma is charged
//         on propellant + tanks + powerplant + thrusters (the text's "fraction
//         sigma of the total inert mass" would leave the propellant out; the
//         printed equation is what is coded). alpha_F = thruster mass per W of
//         input power, so thruster mass = (alpha_F/alpha_W) m_W.
//   eq 5  printed "gamma_{D^2}" etc. read as gamma_D^2:
//         m_L/m_W = [(m_W/m_0 + gamma_D^2/eta)/mu_Delta
//                    + (gamma_H^2 + gamma_C^2)/eta]^-1 - 1,
//         i.e. m_W/m_f built up phase by phase (departure, impulse, rest).
//         With m_W and P fixed, m_0 is the search variable (or fixed by a
//         given booster).
//   eq 6  AM: abar alpha_W C = 2 eta mu_WH + gamma_H^2,
//         GM: abar alpha_W C = 2 eta mu_WH (1 + gamma_H^2/(eta mu_WH))^1/2
//         (printed "gamma_{H^2}" read as gamma_H^2), abar = (a_0 + a_1)/2 or
//         sqrt(a_0 a_1) of the reference constant-thrust heliocentric
//         trajectory. Check: with thrust F = 2 eta P / C, a_0 = F/m_2 and
//         a_1 = F/m_f give a_0 alpha_W C = 2 eta mu_WH and
//         a_1 alpha_W C = 2 eta mu_WH + 2 gamma_H^2, whose means are the two
//         forms. C is found from mu_WH at every search step (with eta = eta(C)
//         it is a root-find); where several roots exist the largest C, the one
//         with the highest eta, is used. eq 6 uses J_H only (the reference
//         trajectory is the heliocentric one).
//   In eqs 1 and 4 (and 5) the powerplant fraction at the start of the
//   heliocentric phase, which eq 6 needs, is m_W/m_2 = mu_W + gamma_D^2/eta
//   (eq 5: (m_W/m_0 + gamma_D^2/eta)/mu_Delta).
//   alpha_W,max: the alpha_W at which the optimised net fraction falls to
//   zero, found by bisection on the sign of the optimum.
//
// What is not modelled: the note's r_1 (radius of the impulse) is not a
// search variable; its effect enters only through the tables given for J_D
// and dV. The spirals' J are given (numbers or tables over their duration);
// the note computes them "from straightforward equations".
#include <cmath>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "problems/common/config_reader.hpp"

namespace ascentopt::problems {

// ---------------------------------------------------------------------------
// The equations (template on the scalar type so an AD type can be used later).

// gamma^2 = alpha_W J / 2 (eq 2's definition).
template <class T>
T gamma_squared(const T& alpha_w, const T& j) {
  return alpha_w * j / T(2);
}

// Terminal mass fraction of one constant-power phase: m_end/m_start =
// [1 + alpha_W J / (2 eta mu)]^-1 with mu = m_W/m_start.
template <class T>
T terminal_fraction(const T& mu, const T& alpha_w, const T& eta, const T& j) {
  return T(1) / (T(1) + alpha_w * j / (T(2) * eta * mu));
}

// Eq 1: single-stage electric through departure, heliocentric and capture.
template <class T>
T eq1_net_fraction(const T& mu_w, const T& alpha_w, const T& eta, const T& j_total) {
  return terminal_fraction(mu_w, alpha_w, eta, j_total) - mu_w;
}

// Eq 2's first factor, m_1/m_0 (must be positive for a feasible point).
template <class T>
T eq2_departure_fraction(const T& mu_wh, const T& mu_delta, const T& gamma2_d, const T& eta) {
  return T(1) - gamma2_d / (eta * mu_wh * mu_delta);
}

// Eq 2: departure spiral, high-thrust impulse, heliocentric + capture.
template <class T>
T eq2_net_fraction(const T& mu_wh, const T& mu_delta, const T& gamma2_d, const T& gamma2_h, const T& gamma2_c,
                   const T& eta) {
  return eq2_departure_fraction(mu_wh, mu_delta, gamma2_d, eta) * mu_delta *
         (T(1) / (T(1) + (gamma2_h + gamma2_c) / (eta * mu_wh)) - mu_wh);
}

// Eq 3: payload/gross fraction of the high-thrust stage; exhaust_speed =
// Isp g, beta = inert/(inert + propellant).
template <class T>
T eq3_high_thrust_payload_fraction(const T& delta_v, const T& exhaust_speed, const T& beta) {
  using std::exp;
  const T mu_h = exp(delta_v / exhaust_speed);
  return (T(1) - mu_h * beta) / ((T(1) - beta) * mu_h);
}

// Eq 4: single stage with tanks (rho), structure (sigma) and thrusters
// (alpha_F); gamma2 = alpha_W (J_D + J_H + J_C)/2.
template <class T>
T eq4_net_fraction(const T& mu_w, const T& gamma2, const T& eta, const T& sigma, const T& rho, const T& alpha_f,
                   const T& alpha_w) {
  const T propellant = T(1) - T(1) / (T(1) + gamma2 / (eta * mu_w));
  return T(1) - (T(1) + sigma) / rho * propellant - (T(1) + sigma) * (T(1) + alpha_f / alpha_w) * mu_w;
}

// Eq 5: fixed powerplant mass and power; returns m_L/m_W.
template <class T>
T eq5_net_to_powerplant(const T& mw_over_m0, const T& mu_delta, const T& gamma2_d, const T& gamma2_h, const T& gamma2_c,
                        const T& eta) {
  return T(1) / ((mw_over_m0 + gamma2_d / eta) / mu_delta + (gamma2_h + gamma2_c) / eta) - T(1);
}

// Eq 6: which definition of the reference trajectory's average acceleration.
enum class MeanDefinition { arithmetic, geometric };

template <class T>
T eq6_mean_acceleration(const T& a0, const T& a1, MeanDefinition mean) {
  using std::sqrt;
  return mean == MeanDefinition::arithmetic ? (a0 + a1) / T(2) : sqrt(a0 * a1);
}

// Right-hand side of eq 6 (the left side is abar alpha_W C).
template <class T>
T eq6_right_side(const T& eta, const T& mu_wh, const T& gamma2_h, MeanDefinition mean) {
  using std::sqrt;
  return mean == MeanDefinition::arithmetic ? T(2) * eta * mu_wh + gamma2_h
                                            : T(2) * eta * mu_wh * sqrt(T(1) + gamma2_h / (eta * mu_wh));
}

// Eq 6 as a constraint: zero when C is consistent with mu_WH.
template <class T>
T eq6_residual(const T& exhaust_speed, const T& mean_acceleration, const T& alpha_w, const T& eta, const T& mu_wh,
               const T& gamma2_h, MeanDefinition mean) {
  return mean_acceleration * alpha_w * exhaust_speed - eq6_right_side(eta, mu_wh, gamma2_h, mean);
}

// Eq 6 solved for C when eta does not depend on C.
template <class T>
T eq6_exhaust_speed(const T& mean_acceleration, const T& alpha_w, const T& eta, const T& mu_wh, const T& gamma2_h,
                    MeanDefinition mean) {
  return eq6_right_side(eta, mu_wh, gamma2_h, mean) / (mean_acceleration * alpha_w);
}

// Closed forms of eq 1 with k = alpha_W J / (2 eta): d mu_L/d mu_W =
// k/(mu_W + k)^2 - 1 = 0 gives mu_W* = sqrt(k) - k, mu_L* = (1 - sqrt(k))^2,
// and mu_L* = 0 at k = 1, i.e. alpha_W,max = 2 eta / J.
template <class T>
T eq1_optimal_powerplant_fraction(const T& k) {
  using std::sqrt;
  return sqrt(k) - k;
}
template <class T>
T eq1_optimal_net_fraction(const T& k) {
  using std::sqrt;
  return (T(1) - sqrt(k)) * (T(1) - sqrt(k));
}
template <class T>
T eq1_alpha_w_max(const T& eta, const T& j_total) {
  return T(2) * eta / j_total;
}

// Closed forms of eq 4 (alpha_F, eta constant) with k = alpha_W J/(2 eta),
// A = (1 + sigma)/rho, B = (1 + sigma)(1 + alpha_F/alpha_W):
// mu_L = 1 - A k/(mu + k) - B mu, stationary at mu* = sqrt(A k/B) - k, where
// mu_L* = 1 - 2 sqrt(A B k) + B k. With x = sqrt(B k) the zero is the smaller
// root x = sqrt(A) - sqrt(A - 1) (the larger has mu* < 0), and since
// B k = (1 + sigma)(alpha_W + alpha_F) J/(2 eta):
// alpha_W,max = 2 eta (sqrt(A) - sqrt(A - 1))^2 / ((1 + sigma) J) - alpha_F.
template <class T>
T eq4_optimal_powerplant_fraction(const T& k, const T& a, const T& b) {
  using std::sqrt;
  return sqrt(a * k / b) - k;
}
template <class T>
T eq4_optimal_net_fraction(const T& k, const T& a, const T& b) {
  using std::sqrt;
  return T(1) - T(2) * sqrt(a * b * k) + b * k;
}
template <class T>
T eq4_alpha_w_max(const T& eta, const T& j_total, const T& sigma, const T& rho, const T& alpha_f) {
  using std::sqrt;
  const T a = (T(1) + sigma) / rho;
  const T x = sqrt(a) - sqrt(a - T(1));
  return T(2) * eta * x * x / ((T(1) + sigma) * j_total) - alpha_f;
}

// ---------------------------------------------------------------------------
// Inputs. Each struct's validate() throws std::invalid_argument naming the
// bad quantity; the YAML loader reports the same problems with key paths.

// Thruster efficiency law eta(C): constant, or eta = b / (1 + (d/C)^2), the
// usual fit for electrostatic thrusters (eta -> b at high C, falling as C
// drops toward d because fixed per-ion losses dominate).
struct EfficiencyLaw {
  enum class Kind { constant, rational };
  Kind kind = Kind::constant;
  double value = 0.7;                 // constant law
  double peak = 0.8;                  // b, the rational law's limit
  double characteristic_speed = 0.0;  // d, m/s
  bool depends_on_exhaust_speed() const { return kind == Kind::rational && characteristic_speed > 0.0; }
  template <class T>
  T at(const T& exhaust_speed) const {
    if (kind == Kind::constant) return T(value);
    const T r = T(characteristic_speed) / exhaust_speed;
    return T(peak) / (T(1) + r * r);
  }
  void validate() const;
};

// Piecewise-linear interpolation on a strictly increasing grid. Queries
// outside the grid throw std::out_of_range (the optimiser's bounds keep
// inside), except within a round-off tolerance of the ends.
namespace detail {
double grid_tolerance(const std::vector<double>& grid);
std::size_t grid_cell(const std::vector<double>& grid, double x, const char* what);
template <class T>
T clamp_to_grid(const std::vector<double>& grid, const T& x) {
  if (x < T(grid.front())) return T(grid.front());
  if (x > T(grid.back())) return T(grid.back());
  return x;
}
}  // namespace detail

// A trajectory requirement (J, an acceleration, dV): a number, or a table
// over trip time and/or hyperbolic excess speed, (bi)linearly interpolated.
// The cell search converts the query to double (the grid is data, not a
// function of T); an AD scalar type needs that conversion.
struct Requirement {
  enum class Axes { constant, time, v_inf, time_and_v_inf };
  Axes axes = Axes::constant;
  double constant = 0.0;
  std::vector<double> times;   // s, strictly increasing
  std::vector<double> v_infs;  // m/s, strictly increasing
  std::vector<double> values;  // row-major: values[i * v_infs.size() + j] at (times[i], v_infs[j])

  static Requirement number(double x) { return {Axes::constant, x, {}, {}, {}}; }
  bool over_time() const { return axes == Axes::time || axes == Axes::time_and_v_inf; }
  bool over_v_inf() const { return axes == Axes::v_inf || axes == Axes::time_and_v_inf; }

  template <class T>
  T at(const T& time, const T& v_inf) const {
    switch (axes) {
      case Axes::constant:
        return T(constant);
      case Axes::time:
        return interpolate_1d(times, time, "trip time");
      case Axes::v_inf:
        return interpolate_1d(v_infs, v_inf, "hyperbolic excess speed");
      case Axes::time_and_v_inf:
        break;
    }
    const std::size_t i = detail::grid_cell(times, double(time), "trip time");
    const std::size_t j = detail::grid_cell(v_infs, double(v_inf), "hyperbolic excess speed");
    const T t = detail::clamp_to_grid(times, time), v = detail::clamp_to_grid(v_infs, v_inf);
    const std::size_t n = v_infs.size();
    const T u = (t - T(times[i])) / T(times[i + 1] - times[i]);
    const T w = (v - T(v_infs[j])) / T(v_infs[j + 1] - v_infs[j]);
    return (T(1) - u) * (T(1) - w) * T(values[i * n + j]) + u * (T(1) - w) * T(values[(i + 1) * n + j]) +
           (T(1) - u) * w * T(values[i * n + j + 1]) + u * w * T(values[(i + 1) * n + j + 1]);
  }
  // Throws std::invalid_argument ("<what>: ...") for empty or unsorted axes,
  // wrong sizes, or values below min_value.
  void validate(const std::string& what, double min_value) const;

 private:
  template <class T>
  T interpolate_1d(const std::vector<double>& grid, const T& x, const char* what) const {
    const std::size_t i = detail::grid_cell(grid, double(x), what);
    const T xc = detail::clamp_to_grid(grid, x);
    const T u = (xc - T(grid[i])) / T(grid[i + 1] - grid[i]);
    return (T(1) - u) * T(values[i]) + u * T(values[i + 1]);
  }
};

// A quantity over exhaust speed (the thruster specific mass alpha_F(C)):
// a number or a table, held constant beyond the table's ends (a thruster
// fit is not extrapolated).
struct ExhaustSpeedCurve {
  double constant = 0.0;
  std::vector<double> speeds;  // m/s, strictly increasing; empty for a constant
  std::vector<double> values;
  bool is_table() const { return !speeds.empty(); }
  template <class T>
  T at(const T& exhaust_speed) const {
    if (!is_table()) return T(constant);
    if (speeds.size() == 1 || !(exhaust_speed > T(speeds.front()))) return T(values.front());
    if (!(exhaust_speed < T(speeds.back()))) return T(values.back());
    const std::size_t i = detail::grid_cell(speeds, double(exhaust_speed), "exhaust speed");
    const T u = (exhaust_speed - T(speeds[i])) / T(speeds[i + 1] - speeds[i]);
    return (T(1) - u) * T(values[i]) + u * T(values[i + 1]);
  }
  void validate(const std::string& what, double min_value) const;
};

enum class PowerLimitedMode { eq1, eq2, eq4, eq5 };
const char* mode_name(PowerLimitedMode mode);

struct PowerplantParams {
  double specific_mass = 0.02;  // alpha_W, kg/W (20 kg/kW); eq 5: mass / power
  double mass = 0.0;            // m_W, kg (eq 5 only)
  double power = 0.0;           // P, W (eq 5 only)
  void validate(PowerLimitedMode mode) const;
};

struct ThrusterParams {
  EfficiencyLaw efficiency;
  std::optional<double> exhaust_speed;  // C, m/s, fixed (when eq 6 is not used)
  ExhaustSpeedCurve specific_mass;      // alpha_F(C), kg/W (eq 4)
  double min_exhaust_speed = 1.0e3;     // bracket of eq 6's root, m/s
  double max_exhaust_speed = 1.0e6;
  void validate() const;
};

// Eq 6 (optional): C from mu_WH at each search step.
struct ExhaustSpeedRelation {
  bool enabled = false;
  MeanDefinition mean = MeanDefinition::arithmetic;
  Requirement initial_acceleration;  // a_0 of the reference heliocentric trajectory, m/s^2
  Requirement final_acceleration;    // a_1, m/s^2
  void validate() const;
};

// One low-thrust phase. Departure and capture J may be tables over their
// own duration; the heliocentric J over (T_H, V_inf).
struct PhaseParams {
  Requirement j;          // m^2/s^3
  double duration = 0.0;  // s; used when j is not a table over time (capture: always)
};

struct TrajectoryParams {
  double trip_time = 0.0;  // total mission duration T, s: T_H = T - T_D - T_C
  PhaseParams departure, heliocentric, capture;
  double v_inf = 0.0;  // fixed hyperbolic excess speed where it is not searched, m/s
  void validate() const;
};

// Eq 3: the high-thrust stage of eqs 2 and 5.
struct HighThrustParams {
  Requirement delta_v;          // m/s, a number or a table over V_inf
  double exhaust_speed = 3000;  // Isp g, m/s
  double inert_fraction = 0.1;  // beta, in [0, 1)
  void validate() const;
};

// Eq 4's tank and structure fractions.
struct StructureParams {
  double tank_fraction = 1.0;       // rho = propellant/(propellant + tank), (0, 1]
  double structure_fraction = 0.0;  // sigma >= 0
  void validate() const;
};

// Eq 5's initial mass: fixed (a given booster) or searched within bounds.
struct InitialMassParams {
  std::optional<double> fixed;  // kg
  double min = 0.0, max = 0.0;  // kg, when searched
  void validate(double powerplant_mass) const;
};

// Bounds of the searched variables.
struct SearchParams {
  double min_powerplant_fraction = 1e-6;  // mu_W (eq 2: mu_WH), inside (0, 1)
  double max_powerplant_fraction = 1.0 - 1e-6;
  std::optional<double> min_v_inf, max_v_inf;  // m/s; default: the tables' common range
  void validate() const;
};

struct OptimizerParams {
  enum class Local { bobyqa, sbplx };
  Local local = Local::bobyqa;
  bool global_search = true;  // DIRECT-L first, then the local polish
  int global_evaluations = 2000;
  int max_evaluations = 20000;        // local
  double relative_tolerance = 1e-12;  // on x and f
  void validate() const;
};

// The Fig. 2 sweep: optimum mu_L over an alpha_W grid for each trip time.
struct SweepParams {
  std::vector<double> trip_times;     // s; empty: the mission's trip time only
  std::optional<double> min_alpha_w;  // kg/W; default max/50
  std::optional<double> max_alpha_w;  // kg/W; default 1.05 x the largest alpha_W,max
  int points = 41;
  void validate() const;
};

struct PowerLimitedMission {
  std::string name = "power-limited mission";
  PowerLimitedMode mode = PowerLimitedMode::eq1;
  PowerplantParams powerplant;
  ThrusterParams thruster;
  ExhaustSpeedRelation eq6;
  TrajectoryParams trajectory;
  HighThrustParams high_thrust;    // eqs 2, 5
  StructureParams structure;       // eq 4
  InitialMassParams initial_mass;  // eq 5
  SearchParams search;
  OptimizerParams optimizer;
  SweepParams sweep;
  // All the parts, plus the checks between them (a thruster law over C needs
  // a fixed C or eq 6; every trip time must split into phases in the tables).
  void validate() const;
};

// ---------------------------------------------------------------------------
// Evaluation and optimisation.

// The searched variables; those a mission does not search are ignored.
struct SearchVariables {
  double fraction = 0.3;        // mu_W (eq 1, 4), mu_WH (eq 2), m_W/m_0 (eq 5)
  double departure_time = 0.0;  // T_D, s (when J_D is a table over time)
  double v_inf = 0.0;           // V_inf, m/s (eqs 2, 5, when something depends on it)
};

// Everything about one design point.
struct PowerLimitedPoint {
  bool feasible = false;
  double violation = 0.0;  // > 0 when infeasible
  // The maximised quantity: mu_L (eqs 1, 2, 4) or m_L/m_W (eq 5). Infeasible
  // points score -1 - violation, below every feasible point (mu_L and
  // m_L/m_W are both > -1), so the search is steered back.
  double objective = 0.0;
  double net_fraction = 0.0;                                                 // mu_L = m_L/m_0
  double powerplant_fraction = 0.0;                                          // mu_W = m_W/m_0
  double heliocentric_powerplant_fraction = 0.0;                             // mu_WH = m_W/m_2
  double departure_time = 0.0, heliocentric_time = 0.0, capture_time = 0.0;  // s
  double v_inf = 0.0;                                                        // m/s
  double j_departure = 0.0, j_heliocentric = 0.0, j_capture = 0.0;           // m^2/s^3
  double eta = 0.0;
  double exhaust_speed = std::nan("");      // m/s; NaN when the model does not fix it
  double mean_acceleration = std::nan("");  // eq 6's abar, m/s^2
  double thruster_specific_mass = 0.0;      // alpha_F, kg/W
  double delta_v = 0.0;                     // m/s
  double high_thrust_fraction = 1.0;        // mu_Delta
  double initial_mass = std::nan("");       // kg (eq 5)
  double net_mass = std::nan("");           // kg (eq 5)
};

// Evaluates the mission's model at one point. Throws std::invalid_argument
// where the trip time cannot be split into phases.
PowerLimitedPoint evaluate(const PowerLimitedMission& mission, double alpha_w, double trip_time,
                           const SearchVariables& variables);

// The searched variables and their bounds at one (alpha_W, trip time).
struct SearchBox {
  SearchVariables fixed;  // the values of the variables not searched
  std::vector<std::string> names;
  std::vector<double> lower, upper;
  int fraction_index = -1, departure_time_index = -1, v_inf_index = -1;
  SearchVariables to_variables(const std::vector<double>& x) const;
  std::vector<double> to_vector(const SearchVariables& v) const;
};
SearchBox search_box(const PowerLimitedMission& mission, double alpha_w, double trip_time);

struct PowerLimitedOptimum {
  PowerLimitedPoint point;
  SearchVariables variables;
  std::vector<std::string> names;        // searched variables
  std::vector<double> x;                 // their optimum values
  std::vector<bool> at_lower, at_upper;  // optimum on a bound
  int evaluations = 0;
  std::string algorithm;
  std::string status;  // NLopt's result of the local polish
};

// Maximises the objective over the search box: DIRECT-L (if enabled), then
// the local algorithm from the global result, the box centre and `start`;
// the best is kept.
PowerLimitedOptimum optimize(const PowerLimitedMission& mission, double alpha_w, double trip_time,
                             const std::optional<SearchVariables>& start = std::nullopt);

// alpha_W at which the optimum objective falls to zero (kg/W); nullopt when
// no alpha_W in (1e-12, 1e6) kg/W gives a positive optimum.
std::optional<double> alpha_w_max(const PowerLimitedMission& mission, double trip_time);

struct SweepRow {
  double trip_time = 0.0;  // s
  double alpha_w = 0.0;    // kg/W
  PowerLimitedOptimum optimum;
};
struct PowerLimitedSweep {
  std::vector<double> trip_times;                  // s
  std::vector<std::optional<double>> alpha_w_max;  // per trip time, kg/W
  std::vector<SweepRow> rows;
};
PowerLimitedSweep sweep(const PowerLimitedMission& mission);
std::string sweep_csv(const PowerLimitedSweep& sweep);

// The closed forms where the mission has them (eq 1, or eq 4 with a constant
// alpha_F; constant eta, constant J, no eq 6); null JSON otherwise.
nlohmann::json closed_form_json(const PowerLimitedMission& mission, double alpha_w, double trip_time);
nlohmann::json point_json(const PowerLimitedPoint& p);
nlohmann::json power_limited_summary_json(const PowerLimitedMission& mission, const PowerLimitedOptimum& optimum,
                                          const std::optional<double>& alpha_max, const PowerLimitedSweep& sweep);

// ---------------------------------------------------------------------------
// YAML: a `kind: power_limited` mission (keys in docs/power_limited.md).
// Throws ConfigError (key path and line for each problem).
struct LoadedPowerLimited {
  PowerLimitedMission mission;
  std::vector<std::string> warnings;
};
// From a file the command has parsed, or by its path.
LoadedPowerLimited load_power_limited(ConfigReader& file);
LoadedPowerLimited load_power_limited(const std::string& path);

}  // namespace ascentopt::problems
