// Power-limited mission models ("Mission Analysis Models for Power-Limited
// Systems", eqs 1-6): validation, the model
// evaluation for each flight mode, the NLopt search, alpha_W,max, the Fig. 2
// sweep, result files and the YAML loader. The equations themselves are the
// templates in power_limited.hpp.
#include "problems/power_limited/power_limited.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "optim/box_search.hpp"
#include "problems/common/config_reader.hpp"

namespace ascentopt::problems {

namespace {

constexpr double kDay = 86400.0;  // s; the YAML gives durations in days

[[noreturn]] void invalid(const std::string& message) { throw std::invalid_argument(message); }

std::string g(double x) { return fmt::format("{:g}", x); }

bool strictly_increasing(const std::vector<double>& v) {
  for (std::size_t i = 1; i < v.size(); ++i)
    if (!(v[i] > v[i - 1])) return false;
  return true;
}

bool finite_all(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

}  // namespace

// ---------------------------------------------------------------------------
// Tables

namespace detail {

double grid_tolerance(const std::vector<double>& grid) {
  // Round-off from T_H = T - T_D - T_C at a bound must not count as outside.
  return 1e-9 * std::max({std::abs(grid.front()), std::abs(grid.back()), grid.back() - grid.front(), 1.0});
}

std::size_t grid_cell(const std::vector<double>& grid, double x, const char* what) {
  const double tol = grid_tolerance(grid);
  if (!(x >= grid.front() - tol && x <= grid.back() + tol)) {
    throw std::out_of_range(
        fmt::format("{} {:g} is outside the table ({:g} to {:g})", what, x, grid.front(), grid.back()));
  }
  if (grid.size() < 2) return 0;
  const auto it = std::upper_bound(grid.begin(), grid.end(), x);
  const std::size_t i = it == grid.begin() ? 0 : static_cast<std::size_t>(it - grid.begin()) - 1;
  return std::min(i, grid.size() - 2);
}

}  // namespace detail

void Requirement::validate(const std::string& what, double min_value) const {
  if (axes == Axes::constant) {
    if (!std::isfinite(constant) || constant < min_value)
      invalid(fmt::format("{}: {} must be a finite number >= {}", what, g(constant), g(min_value)));
    return;
  }
  const auto check_axis = [&](const std::vector<double>& axis, const char* name) {
    if (axis.size() < 2) invalid(fmt::format("{}: the {} axis needs at least 2 points", what, name));
    if (!finite_all(axis) || !strictly_increasing(axis))
      invalid(fmt::format("{}: the {} axis must be finite and strictly increasing", what, name));
  };
  std::size_t expected = 1;
  if (over_time()) {
    check_axis(times, "trip time");
    if (times.front() < 0) invalid(what + ": trip times must be >= 0");
    expected *= times.size();
  }
  if (over_v_inf()) {
    check_axis(v_infs, "hyperbolic excess speed");
    if (v_infs.front() < 0) invalid(what + ": hyperbolic excess speeds must be >= 0");
    expected *= v_infs.size();
  }
  if (values.size() != expected)
    invalid(fmt::format("{}: {} values for a {}-point table", what, values.size(), expected));
  for (double v : values)
    if (!std::isfinite(v) || v < min_value)
      invalid(fmt::format("{}: value {} must be a finite number >= {}", what, g(v), g(min_value)));
}

void ExhaustSpeedCurve::validate(const std::string& what, double min_value) const {
  if (!is_table()) {
    if (!std::isfinite(constant) || constant < min_value)
      invalid(fmt::format("{}: {} must be a finite number >= {}", what, g(constant), g(min_value)));
    return;
  }
  if (speeds.size() != values.size()) invalid(what + ": as many values as exhaust speeds are needed");
  if (!finite_all(speeds) || !strictly_increasing(speeds) || speeds.front() <= 0)
    invalid(what + ": exhaust speeds must be positive and strictly increasing");
  for (double v : values)
    if (!std::isfinite(v) || v < min_value)
      invalid(fmt::format("{}: value {} must be a finite number >= {}", what, g(v), g(min_value)));
}

// ---------------------------------------------------------------------------
// Parameter checks

const char* mode_name(PowerLimitedMode mode) {
  switch (mode) {
    case PowerLimitedMode::eq1:
      return "eq1";
    case PowerLimitedMode::eq2:
      return "eq2";
    case PowerLimitedMode::eq4:
      return "eq4";
    case PowerLimitedMode::eq5:
      return "eq5";
  }
  return "?";
}

void EfficiencyLaw::validate() const {
  if (kind == Kind::constant) {
    if (!(value > 0.0 && value <= 1.0)) invalid("thruster efficiency must be in (0, 1], got " + g(value));
  } else {
    if (!(peak > 0.0 && peak <= 1.0)) invalid("thruster efficiency law: peak b must be in (0, 1], got " + g(peak));
    if (!(characteristic_speed >= 0.0) || !std::isfinite(characteristic_speed))
      invalid("thruster efficiency law: characteristic speed d must be >= 0 m/s, got " + g(characteristic_speed));
  }
}

void PowerplantParams::validate(PowerLimitedMode mode) const {
  if (!(specific_mass > 0.0) || !std::isfinite(specific_mass))
    invalid("powerplant specific mass alpha_W must be > 0 kg/W, got " + g(specific_mass));
  if (mode == PowerLimitedMode::eq5) {
    if (!(mass > 0.0) || !std::isfinite(mass)) invalid("eq 5: powerplant mass must be > 0 kg, got " + g(mass));
    if (!(power > 0.0) || !std::isfinite(power)) invalid("eq 5: powerplant power must be > 0 W, got " + g(power));
  }
}

void ThrusterParams::validate() const {
  efficiency.validate();
  if (exhaust_speed && !(*exhaust_speed > 0.0 && std::isfinite(*exhaust_speed)))
    invalid("thruster exhaust speed must be > 0 m/s, got " + g(*exhaust_speed));
  specific_mass.validate("thruster specific mass alpha_F (kg/W)", 0.0);
  if (!(min_exhaust_speed > 0.0 && max_exhaust_speed > min_exhaust_speed) || !std::isfinite(max_exhaust_speed))
    invalid(fmt::format("thruster exhaust-speed bracket must satisfy 0 < min < max, got {} to {} m/s",
                        g(min_exhaust_speed), g(max_exhaust_speed)));
}

void ExhaustSpeedRelation::validate() const {
  if (!enabled) return;
  initial_acceleration.validate("eq 6 initial acceleration a_0 (m/s^2)", 0.0);
  final_acceleration.validate("eq 6 final acceleration a_1 (m/s^2)", 0.0);
  if (initial_acceleration.axes == Requirement::Axes::constant && !(initial_acceleration.constant > 0))
    invalid("eq 6 initial acceleration a_0 must be > 0 m/s^2");
  if (final_acceleration.axes == Requirement::Axes::constant && !(final_acceleration.constant > 0))
    invalid("eq 6 final acceleration a_1 must be > 0 m/s^2");
}

void TrajectoryParams::validate() const {
  if (!(trip_time > 0.0) || !std::isfinite(trip_time))
    invalid("trip time must be > 0, got " + g(trip_time / kDay) + " days");
  departure.j.validate("departure J (m^2/s^3)", 0.0);
  heliocentric.j.validate("heliocentric J (m^2/s^3)", 0.0);
  capture.j.validate("capture J (m^2/s^3)", 0.0);
  if (departure.j.over_v_inf())
    invalid("departure J cannot depend on the hyperbolic excess speed (it comes before the impulse)");
  if (capture.j.over_v_inf()) invalid("capture J cannot depend on the hyperbolic excess speed");
  if (!(departure.duration >= 0.0) || !(capture.duration >= 0.0)) invalid("phase durations must be >= 0");
  if (capture.j.over_time()) {
    const auto& t = capture.j.times;
    if (capture.duration < t.front() || capture.duration > t.back())
      invalid(fmt::format("capture duration {} days is outside the capture J table ({} to {} days)",
                          g(capture.duration / kDay), g(t.front() / kDay), g(t.back() / kDay)));
  }
  if (!(v_inf >= 0.0) || !std::isfinite(v_inf)) invalid("hyperbolic excess speed must be >= 0 m/s, got " + g(v_inf));
}

void HighThrustParams::validate() const {
  delta_v.validate("high-thrust dV (m/s)", 0.0);
  if (delta_v.over_time()) invalid("high-thrust dV can depend on the hyperbolic excess speed only");
  if (!(exhaust_speed > 0.0) || !std::isfinite(exhaust_speed))
    invalid("high-thrust exhaust speed Isp g must be > 0 m/s, got " + g(exhaust_speed));
  if (!(inert_fraction >= 0.0 && inert_fraction < 1.0))
    invalid("high-thrust inert fraction beta must be in [0, 1), got " + g(inert_fraction));
}

void StructureParams::validate() const {
  if (!(tank_fraction > 0.0 && tank_fraction <= 1.0))
    invalid("tank fraction rho must be in (0, 1], got " + g(tank_fraction));
  if (!(structure_fraction >= 0.0) || !std::isfinite(structure_fraction))
    invalid("structure fraction sigma must be >= 0, got " + g(structure_fraction));
}

void InitialMassParams::validate(double powerplant_mass) const {
  if (fixed) {
    if (!(*fixed > powerplant_mass) || !std::isfinite(*fixed))
      invalid(fmt::format("initial mass {} kg must exceed the powerplant mass {} kg (mu_W = m_W/m_0 must be in (0, 1))",
                          g(*fixed), g(powerplant_mass)));
    return;
  }
  if (!(min > powerplant_mass) || !(max > min) || !std::isfinite(max))
    invalid(fmt::format("initial mass bounds must satisfy powerplant mass {} kg < min < max, got {} to {} kg",
                        g(powerplant_mass), g(min), g(max)));
}

void SearchParams::validate() const {
  if (!(min_powerplant_fraction > 0.0 && max_powerplant_fraction < 1.0 &&
        min_powerplant_fraction < max_powerplant_fraction))
    invalid(fmt::format("powerplant fraction bounds must satisfy 0 < min < max < 1, got {} to {}",
                        g(min_powerplant_fraction), g(max_powerplant_fraction)));
  if (min_v_inf && !(*min_v_inf >= 0.0)) invalid("minimum hyperbolic excess speed must be >= 0 m/s");
  if (min_v_inf && max_v_inf && !(*max_v_inf > *min_v_inf))
    invalid("hyperbolic excess speed bounds must satisfy min < max");
}

void OptimizerParams::validate() const {
  if (global_evaluations < 10) invalid("optimizer: global_evaluations must be >= 10");
  if (max_evaluations < 10) invalid("optimizer: max_evaluations must be >= 10");
  if (!(relative_tolerance > 0.0 && relative_tolerance < 1e-2))
    invalid("optimizer: relative tolerance must be in (0, 0.01)");
}

void SweepParams::validate() const {
  for (double t : trip_times)
    if (!(t > 0.0) || !std::isfinite(t)) invalid("sweep trip times must be > 0");
  if (min_alpha_w && !(*min_alpha_w > 0.0)) invalid("sweep minimum alpha_W must be > 0 kg/W");
  if (min_alpha_w && max_alpha_w && !(*max_alpha_w > *min_alpha_w))
    invalid("sweep alpha_W bounds must satisfy min < max");
  if (points < 2 || points > 10000) invalid("sweep points must be between 2 and 10000");
}

namespace {

bool uses_high_thrust(PowerLimitedMode mode) { return mode == PowerLimitedMode::eq2 || mode == PowerLimitedMode::eq5; }

// Whether anything the mission uses depends on V_inf, and so V_inf is searched
// (only where a high-thrust impulse provides it: eqs 2 and 5).
bool v_inf_searched(const PowerLimitedMission& m) {
  if (!uses_high_thrust(m.mode)) return false;
  return m.trajectory.heliocentric.j.over_v_inf() || m.high_thrust.delta_v.over_v_inf() ||
         (m.eq6.enabled && (m.eq6.initial_acceleration.over_v_inf() || m.eq6.final_acceleration.over_v_inf()));
}

struct PhaseSplit {
  bool search_departure = false;
  double departure_min = 0, departure_max = 0;  // s, when searched
  double departure = 0;                         // s, when fixed
  double capture = 0;                           // s
};

// T = T_D + T_H + T_C with each time inside its table: the range of T_D.
PhaseSplit phase_split(const PowerLimitedMission& m, double trip_time) {
  const TrajectoryParams& t = m.trajectory;
  PhaseSplit s;
  s.capture = t.capture.duration;
  double lo = 0, hi = 0;
  if (t.departure.j.over_time()) {
    lo = t.departure.j.times.front();
    hi = t.departure.j.times.back();
  } else {
    lo = hi = t.departure.duration;
  }
  const double rest = trip_time - s.capture;  // T_D + T_H
  double h_lo = 0.0, h_hi = std::numeric_limits<double>::infinity();
  if (t.heliocentric.j.over_time()) {
    h_lo = t.heliocentric.j.times.front();
    h_hi = t.heliocentric.j.times.back();
  }
  for (const Requirement* r : {&m.eq6.initial_acceleration, &m.eq6.final_acceleration}) {
    if (m.eq6.enabled && r->over_time()) {
      h_lo = std::max(h_lo, r->times.front());
      h_hi = std::min(h_hi, r->times.back());
    }
  }
  lo = std::max(lo, rest - h_hi);
  hi = std::min(hi, rest - h_lo);
  if (!(hi >= lo - 1e-9 * std::max(1.0, std::abs(hi)))) {
    invalid(fmt::format(
        "trip time {} days cannot be split into departure + heliocentric + capture phases "
        "within the tables (departure {} to {} days, heliocentric {} to {} days, capture {} days)",
        g(trip_time / kDay), g((t.departure.j.over_time() ? t.departure.j.times.front() : t.departure.duration) / kDay),
        g((t.departure.j.over_time() ? t.departure.j.times.back() : t.departure.duration) / kDay), g(h_lo / kDay),
        std::isfinite(h_hi) ? g(h_hi / kDay) : "any", g(s.capture / kDay)));
  }
  if (t.departure.j.over_time() && hi > lo + 1e-9 * std::max(1.0, hi)) {
    s.search_departure = true;
    s.departure_min = lo;
    s.departure_max = hi;
  } else {
    s.departure = t.departure.j.over_time() ? lo : t.departure.duration;
  }
  return s;
}

// The V_inf range that every V_inf table covers.
std::pair<double, double> v_inf_range(const PowerLimitedMission& m) {
  double lo = 0.0, hi = std::numeric_limits<double>::infinity();
  const auto narrow = [&](const Requirement& r) {
    if (!r.over_v_inf()) return;
    lo = std::max(lo, r.v_infs.front());
    hi = std::min(hi, r.v_infs.back());
  };
  narrow(m.trajectory.heliocentric.j);
  if (uses_high_thrust(m.mode)) narrow(m.high_thrust.delta_v);
  if (m.eq6.enabled) {
    narrow(m.eq6.initial_acceleration);
    narrow(m.eq6.final_acceleration);
  }
  if (m.search.min_v_inf) lo = std::max(lo, *m.search.min_v_inf);
  if (m.search.max_v_inf) hi = std::min(hi, *m.search.max_v_inf);
  return {lo, hi};
}

}  // namespace

void PowerLimitedMission::validate() const {
  powerplant.validate(mode);
  thruster.validate();
  eq6.validate();
  trajectory.validate();
  search.validate();
  optimizer.validate();
  sweep.validate();
  if (uses_high_thrust(mode)) high_thrust.validate();
  if (mode == PowerLimitedMode::eq4) structure.validate();
  if (mode == PowerLimitedMode::eq5) initial_mass.validate(powerplant.mass);
  const bool has_c = eq6.enabled || thruster.exhaust_speed.has_value();
  if (thruster.efficiency.depends_on_exhaust_speed() && !has_c)
    invalid(
        "the thruster efficiency depends on the exhaust speed: give a fixed exhaust speed or the "
        "exhaust-speed relation (eq 6)");
  if (mode == PowerLimitedMode::eq4 && thruster.specific_mass.is_table() && !has_c)
    invalid(
        "the thruster specific mass depends on the exhaust speed: give a fixed exhaust speed or the "
        "exhaust-speed relation (eq 6)");
  if (eq6.enabled && thruster.exhaust_speed)
    invalid("a fixed exhaust speed and the exhaust-speed relation (eq 6) exclude each other");
  // Every trip time must split into phases, and V_inf must lie in its tables.
  std::vector<double> times = sweep.trip_times;
  times.push_back(trajectory.trip_time);
  for (double t : times) (void)search_box(*this, powerplant.specific_mass, t);
}

// ---------------------------------------------------------------------------
// Evaluation

namespace {

struct ExhaustSpeedSolution {
  bool ok = false;
  double exhaust_speed = std::nan("");
  double eta = 0.0;
  double violation = 0.0;
};

// Eq 6 at one search step: C (and eta(C)) consistent with mu_WH(eta).
template <class MuOfEta>
ExhaustSpeedSolution solve_eq6(const PowerLimitedMission& m, double abar, double alpha_w, double gamma2_h,
                               const MuOfEta& mu_of_eta) {
  const EfficiencyLaw& law = m.thruster.efficiency;
  const MeanDefinition mean = m.eq6.mean;
  const double c_min = m.thruster.min_exhaust_speed, c_max = m.thruster.max_exhaust_speed;
  ExhaustSpeedSolution s;
  if (!law.depends_on_exhaust_speed()) {
    s.eta = law.at(1.0);
    s.exhaust_speed = eq6_exhaust_speed(abar, alpha_w, s.eta, mu_of_eta(s.eta), gamma2_h, mean);
    if (s.exhaust_speed < c_min) s.violation = std::log(c_min / s.exhaust_speed);
    if (s.exhaust_speed > c_max) s.violation = std::log(s.exhaust_speed / c_max);
    s.ok = s.violation == 0.0;
    return s;
  }
  const auto residual = [&](double c) {
    const double eta = law.at(c);
    // Scaled by the left side so the sign test is independent of units.
    return eq6_residual(c, abar, alpha_w, eta, mu_of_eta(eta), gamma2_h, mean) / (abar * alpha_w * c);
  };
  // Scan a log grid for the upward crossings (residual <= 0 -> > 0) and take
  // the largest C: of several consistent exhaust speeds it has the highest eta.
  constexpr int kScan = 96;
  const double ratio = std::log(c_max / c_min);
  double c_prev = c_min, r_prev = residual(c_min);
  const double r_first = r_prev;
  double bracket_lo = 0, bracket_hi = 0;
  bool found = false;
  for (int i = 1; i <= kScan; ++i) {
    const double c = c_min * std::exp(ratio * i / kScan);
    const double r = residual(c);
    if (r_prev <= 0.0 && r > 0.0) {
      bracket_lo = c_prev;
      bracket_hi = c;
      found = true;
    }
    c_prev = c;
    r_prev = r;
  }
  if (!found) {
    // r_prev is the residual at c_max: <= 0 means eq 6 needs C > c_max.
    s.violation = r_prev <= 0.0 ? -r_prev + 1e-12 : r_first + 1e-12;
    return s;
  }
  for (int it = 0; it < 200 && bracket_hi - bracket_lo > 1e-15 * bracket_hi; ++it) {
    const double mid = 0.5 * (bracket_lo + bracket_hi);
    (residual(mid) <= 0.0 ? bracket_lo : bracket_hi) = mid;
  }
  s.exhaust_speed = 0.5 * (bracket_lo + bracket_hi);
  s.eta = law.at(s.exhaust_speed);
  s.ok = true;
  return s;
}

void mark_infeasible(PowerLimitedPoint& p, double violation) {
  p.feasible = false;
  p.violation = std::max(violation, 1e-12);
  p.objective = -1.0 - p.violation;
}

}  // namespace

PowerLimitedPoint evaluate(const PowerLimitedMission& m, double alpha_w, double trip_time, const SearchVariables& v) {
  const PhaseSplit split = phase_split(m, trip_time);
  PowerLimitedPoint p;
  p.departure_time = split.search_departure ? v.departure_time : split.departure;
  p.capture_time = split.capture;
  p.heliocentric_time = trip_time - p.departure_time - p.capture_time;
  p.v_inf = v_inf_searched(m) ? v.v_inf : m.trajectory.v_inf;
  const TrajectoryParams& t = m.trajectory;
  p.j_departure = t.departure.j.at(p.departure_time, 0.0);
  p.j_heliocentric = t.heliocentric.j.at(p.heliocentric_time, p.v_inf);
  p.j_capture = t.capture.j.at(p.capture_time, 0.0);
  const double g2d = gamma_squared(alpha_w, p.j_departure);
  const double g2h = gamma_squared(alpha_w, p.j_heliocentric);
  const double g2c = gamma_squared(alpha_w, p.j_capture);
  const double f = v.fraction;

  if (uses_high_thrust(m.mode)) {
    p.delta_v = m.high_thrust.delta_v.at(0.0, p.v_inf);
    p.high_thrust_fraction =
        eq3_high_thrust_payload_fraction(p.delta_v, m.high_thrust.exhaust_speed, m.high_thrust.inert_fraction);
    if (!(p.high_thrust_fraction > 0.0)) {
      // The stage cannot give this dV with its inert fraction (mu_h beta >= 1).
      mark_infeasible(p, -p.high_thrust_fraction);
      return p;
    }
  }
  const double mu_delta = p.high_thrust_fraction;
  // mu_WH = m_W/m_2 as a function of eta (the departure spiral's mass use
  // depends on eta): see the header.
  const auto mu_wh_of_eta = [&](double eta) {
    switch (m.mode) {
      case PowerLimitedMode::eq2:
        return f;
      case PowerLimitedMode::eq5:
        return (f + g2d / eta) / mu_delta;
      default:
        return f + g2d / eta;
    }
  };

  if (m.eq6.enabled) {
    const double a0 = m.eq6.initial_acceleration.at(p.heliocentric_time, p.v_inf);
    const double a1 = m.eq6.final_acceleration.at(p.heliocentric_time, p.v_inf);
    p.mean_acceleration = eq6_mean_acceleration(a0, a1, m.eq6.mean);
    if (!(p.mean_acceleration > 0.0)) {
      mark_infeasible(p, 1.0);
      return p;
    }
    const ExhaustSpeedSolution s = solve_eq6(m, p.mean_acceleration, alpha_w, g2h, mu_wh_of_eta);
    if (!s.ok) {
      mark_infeasible(p, s.violation);
      return p;
    }
    p.exhaust_speed = s.exhaust_speed;
    p.eta = s.eta;
  } else if (m.thruster.exhaust_speed) {
    p.exhaust_speed = *m.thruster.exhaust_speed;
    p.eta = m.thruster.efficiency.at(p.exhaust_speed);
  } else {
    p.eta = m.thruster.efficiency.at(1.0);  // constant law (validate() ensures it)
  }
  const double eta = p.eta;
  p.heliocentric_powerplant_fraction = mu_wh_of_eta(eta);

  switch (m.mode) {
    case PowerLimitedMode::eq1:
      p.powerplant_fraction = f;
      p.net_fraction = eq1_net_fraction(f, alpha_w, eta, p.j_departure + p.j_heliocentric + p.j_capture);
      p.objective = p.net_fraction;
      break;
    case PowerLimitedMode::eq2: {
      const double departure = eq2_departure_fraction(f, mu_delta, g2d, eta);
      if (!(departure > 0.0)) {
        // The spiral would use more than the whole initial mass.
        mark_infeasible(p, -departure);
        return p;
      }
      p.powerplant_fraction = f * mu_delta * departure;
      p.net_fraction = eq2_net_fraction(f, mu_delta, g2d, g2h, g2c, eta);
      p.objective = p.net_fraction;
      break;
    }
    case PowerLimitedMode::eq4:
      p.thruster_specific_mass = m.thruster.specific_mass.at(std::isnan(p.exhaust_speed) ? 1.0 : p.exhaust_speed);
      p.powerplant_fraction = f;
      p.net_fraction = eq4_net_fraction(f, g2d + g2h + g2c, eta, m.structure.structure_fraction,
                                        m.structure.tank_fraction, p.thruster_specific_mass, alpha_w);
      p.objective = p.net_fraction;
      break;
    case PowerLimitedMode::eq5: {
      const double ratio = eq5_net_to_powerplant(f, mu_delta, g2d, g2h, g2c, eta);
      p.powerplant_fraction = f;
      p.objective = ratio;
      p.net_fraction = ratio * f;
      p.initial_mass = m.powerplant.mass / f;
      p.net_mass = ratio * m.powerplant.mass;
      break;
    }
  }
  p.feasible = std::isfinite(p.objective);
  if (!p.feasible) mark_infeasible(p, 1.0);
  return p;
}

// ---------------------------------------------------------------------------
// Search

SearchVariables SearchBox::to_variables(const std::vector<double>& x) const {
  SearchVariables v = fixed;
  if (fraction_index >= 0) v.fraction = x[static_cast<std::size_t>(fraction_index)];
  if (departure_time_index >= 0) v.departure_time = x[static_cast<std::size_t>(departure_time_index)];
  if (v_inf_index >= 0) v.v_inf = x[static_cast<std::size_t>(v_inf_index)];
  return v;
}

std::vector<double> SearchBox::to_vector(const SearchVariables& v) const {
  std::vector<double> x(names.size());
  if (fraction_index >= 0) x[static_cast<std::size_t>(fraction_index)] = v.fraction;
  if (departure_time_index >= 0) x[static_cast<std::size_t>(departure_time_index)] = v.departure_time;
  if (v_inf_index >= 0) x[static_cast<std::size_t>(v_inf_index)] = v.v_inf;
  return x;
}

SearchBox search_box(const PowerLimitedMission& m, double /*alpha_w*/, double trip_time) {
  SearchBox box;
  const auto add = [&](const std::string& name, double lo, double hi, int& index) {
    index = static_cast<int>(box.names.size());
    box.names.push_back(name);
    box.lower.push_back(lo);
    box.upper.push_back(hi);
  };
  if (m.mode == PowerLimitedMode::eq5) {
    if (m.initial_mass.fixed) {
      box.fixed.fraction = m.powerplant.mass / *m.initial_mass.fixed;
    } else {
      add("powerplant_to_initial_mass", m.powerplant.mass / m.initial_mass.max, m.powerplant.mass / m.initial_mass.min,
          box.fraction_index);
    }
  } else {
    add(m.mode == PowerLimitedMode::eq2 ? "heliocentric_powerplant_fraction" : "powerplant_fraction",
        m.search.min_powerplant_fraction, m.search.max_powerplant_fraction, box.fraction_index);
  }
  const PhaseSplit split = phase_split(m, trip_time);
  if (split.search_departure) {
    add("departure_time_s", split.departure_min, split.departure_max, box.departure_time_index);
  } else {
    box.fixed.departure_time = split.departure;
  }
  const auto [v_lo, v_hi] = v_inf_range(m);
  if (v_inf_searched(m)) {
    if (!(v_hi > v_lo))
      invalid(
          fmt::format("the hyperbolic excess speed range is empty ({} to {} m/s): the V_inf "
                      "tables and search bounds do not overlap",
                      g(v_lo), g(v_hi)));
    add("v_inf_m_s", v_lo, v_hi, box.v_inf_index);
  } else {
    box.fixed.v_inf = m.trajectory.v_inf;
    const double tol = 1e-9 * std::max(1.0, std::abs(v_hi));
    if (m.trajectory.heliocentric.j.over_v_inf() &&
        (m.trajectory.v_inf < v_lo - tol || m.trajectory.v_inf > v_hi + tol))
      invalid(fmt::format("the fixed hyperbolic excess speed {} m/s is outside the V_inf tables ({} to {} m/s)",
                          g(m.trajectory.v_inf), g(v_lo), g(v_hi)));
  }
  return box;
}

namespace {

// The search runs on u in [0, 1]^n (x = lower + u (upper - lower)) so that
// fractions, seconds and m/s get the same trust-region scale.
struct Search {
  const PowerLimitedMission& mission;
  const SearchBox& box;
  double alpha_w, trip_time;
  int evaluations = 0;
  double best_f = -std::numeric_limits<double>::infinity();
  std::vector<double> best_u;

  std::vector<double> to_x(const double* u) const {
    std::vector<double> x(box.names.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double ui = std::clamp(u[i], 0.0, 1.0);
      x[i] = box.lower[i] + ui * (box.upper[i] - box.lower[i]);
    }
    return x;
  }
  double value(const double* u) {
    ++evaluations;
    const PowerLimitedPoint p = evaluate(mission, alpha_w, trip_time, box.to_variables(to_x(u)));
    if (p.objective > best_f) {
      best_f = p.objective;
      best_u.assign(u, u + box.names.size());
    }
    return p.objective;
  }
  // Runs one NLopt algorithm from u0; NLopt's round-off and stop answers
  // are not errors here: the best point seen is kept either way.
  std::string run(optim::BoxAlgorithm algorithm, std::vector<double> u0, int max_evaluations, double tolerance) {
    const std::size_t n = u0.size();
    optim::BoxSearchOptions o;
    o.algorithm = algorithm;
    o.max_evaluations = max_evaluations;
    if (tolerance > 0) {
      o.xtol_rel = tolerance;
      o.xtol_abs = tolerance;
      o.ftol_rel = tolerance;
      o.ftol_abs = 1e-15;
      o.initial_step.resize(n);
      for (std::size_t i = 0; i < n; ++i) o.initial_step[i] = std::max(1e-3, std::min({0.1, u0[i], 1.0 - u0[i]}));
    }
    return optim::maximize_in_unit_box([this](const double* u) { return value(u); }, nullptr, u0, o);
  }
};

}  // namespace

PowerLimitedOptimum optimize(const PowerLimitedMission& m, double alpha_w, double trip_time,
                             const std::optional<SearchVariables>& start) {
  const SearchBox box = search_box(m, alpha_w, trip_time);
  PowerLimitedOptimum out;
  out.names = box.names;
  const std::size_t n = box.names.size();
  if (n == 0) {
    out.variables = box.fixed;
    out.point = evaluate(m, alpha_w, trip_time, out.variables);
    out.evaluations = 1;
    out.algorithm = "none (no search variables)";
    out.status = "evaluated";
    return out;
  }
  Search search{m, box, alpha_w, trip_time, 0, -std::numeric_limits<double>::infinity(), {}};
  const OptimizerParams& o = m.optimizer;
  const optim::BoxAlgorithm local = o.local == OptimizerParams::Local::bobyqa ? optim::BoxAlgorithm::bobyqa : optim::BoxAlgorithm::sbplx;
  out.algorithm = o.local == OptimizerParams::Local::bobyqa ? "BOBYQA" : "Sbplx";
  std::vector<std::vector<double>> starts;
  if (o.global_search) {
    search.run(optim::BoxAlgorithm::direct_l, std::vector<double>(n, 0.5), o.global_evaluations, 0.0);
    starts.push_back(search.best_u);
    out.algorithm = "DIRECT-L + " + out.algorithm;
  }
  starts.emplace_back(n, 0.5);
  if (start) {
    const std::vector<double> x = box.to_vector(*start);
    std::vector<double> u(n);
    for (std::size_t i = 0; i < n; ++i)
      u[i] = box.upper[i] > box.lower[i] ? std::clamp((x[i] - box.lower[i]) / (box.upper[i] - box.lower[i]), 0.0, 1.0)
                                         : 0.5;
    starts.push_back(u);
  }
  for (const auto& u0 : starts) {
    const double before = search.best_f;
    const std::string status = search.run(local, u0, o.max_evaluations, o.relative_tolerance);
    if (out.status.empty() || search.best_f > before) out.status = status;
  }
  // A last polish from the best point, where the earlier runs may have
  // stopped on a kink of the piecewise-linear tables.
  {
    const double before = search.best_f;
    const std::string status = search.run(local, search.best_u, o.max_evaluations, o.relative_tolerance);
    if (search.best_f > before) out.status = status;
  }
  out.x = search.to_x(search.best_u.data());
  out.variables = box.to_variables(out.x);
  out.point = evaluate(m, alpha_w, trip_time, out.variables);
  out.evaluations = search.evaluations;
  for (std::size_t i = 0; i < n; ++i) {
    const double span = box.upper[i] - box.lower[i];
    out.at_lower.push_back(out.x[i] <= box.lower[i] + 1e-7 * span);
    out.at_upper.push_back(out.x[i] >= box.upper[i] - 1e-7 * span);
  }
  return out;
}

std::optional<double> alpha_w_max(const PowerLimitedMission& m, double trip_time) {
  // Continuation in alpha_W (the note's advice: alpha_W as the principal
  // variable, starting solutions generated internally): each search starts,
  // besides its own starts, from the optimum at the largest alpha_W known to
  // be positive. Near alpha_W,max the positive region shrinks to a small
  // island, which a global pass alone can miss (eq 2 then finds only the
  // mu_L -> 0- ridge where the departure factor vanishes).
  std::optional<SearchVariables> warm;
  const auto positive = [&](double alpha) {
    const PowerLimitedOptimum o = optimize(m, alpha, trip_time, warm);
    const bool yes = o.point.feasible && o.point.objective > 0.0;
    if (yes) warm = o.variables;
    return yes;
  };
  // Bracket: lo with a positive optimum, hi without.
  double lo = m.powerplant.specific_mass, hi = lo;
  if (positive(lo)) {
    for (int i = 0; i < 80 && positive(hi *= 2.0); ++i) lo = hi;
    if (positive(hi)) return std::nullopt;
  } else {
    bool found = false;
    for (int i = 0; i < 80 && !found; ++i) {
      hi = lo;
      lo *= 0.5;
      found = lo > 1e-12 && positive(lo);
    }
    if (!found) return std::nullopt;
  }
  // Bisection on the sign of the optimum: robust where the optimum touches
  // zero tangentially (eq 1: mu_L* = (1 - sqrt(k))^2 has a double root).
  for (int i = 0; i < 200 && hi - lo > 1e-11 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (positive(mid) ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

PowerLimitedSweep sweep(const PowerLimitedMission& m) {
  PowerLimitedSweep s;
  s.trip_times = m.sweep.trip_times.empty() ? std::vector<double>{m.trajectory.trip_time} : m.sweep.trip_times;
  double largest = 0.0;
  for (double t : s.trip_times) {
    s.alpha_w_max.push_back(alpha_w_max(m, t));
    if (s.alpha_w_max.back()) largest = std::max(largest, *s.alpha_w_max.back());
  }
  const double hi = m.sweep.max_alpha_w.value_or(largest > 0 ? 1.05 * largest : 2.0 * m.powerplant.specific_mass);
  const double lo = m.sweep.min_alpha_w.value_or(hi / 50.0);
  for (double t : s.trip_times) {
    // alpha_W is the principal variable: each optimum starts from the last
    // (the note's advice), besides the optimiser's own starts.
    std::optional<SearchVariables> warm;
    for (int i = 0; i < m.sweep.points; ++i) {
      const double alpha = lo + (hi - lo) * i / (m.sweep.points - 1);
      SweepRow row{t, alpha, optimize(m, alpha, t, warm)};
      if (row.optimum.point.feasible && row.optimum.point.objective > 0.0) warm = row.optimum.variables;
      s.rows.push_back(std::move(row));
    }
  }
  return s;
}

namespace {
std::string csv_number(double x) { return std::isfinite(x) ? fmt::format("{:.10g}", x) : ""; }
}  // namespace

std::string sweep_csv(const PowerLimitedSweep& s) {
  std::ostringstream os;
  os << "trip_time_days,alpha_w_kg_per_w,objective,net_fraction,powerplant_fraction,"
        "heliocentric_powerplant_fraction,departure_time_days,heliocentric_time_days,capture_time_days,v_inf_m_s,"
        "eta,exhaust_speed_m_s,high_thrust_fraction,initial_mass_kg,net_mass_kg,feasible\n";
  for (const SweepRow& r : s.rows) {
    const PowerLimitedPoint& p = r.optimum.point;
    os << csv_number(r.trip_time / kDay) << ',' << csv_number(r.alpha_w) << ',' << csv_number(p.objective) << ','
       << csv_number(p.net_fraction) << ',' << csv_number(p.powerplant_fraction) << ','
       << csv_number(p.heliocentric_powerplant_fraction) << ',' << csv_number(p.departure_time / kDay) << ','
       << csv_number(p.heliocentric_time / kDay) << ',' << csv_number(p.capture_time / kDay) << ','
       << csv_number(p.v_inf) << ',' << csv_number(p.eta) << ',' << csv_number(p.exhaust_speed) << ','
       << csv_number(p.high_thrust_fraction) << ',' << csv_number(p.initial_mass) << ',' << csv_number(p.net_mass)
       << ',' << (p.feasible ? 1 : 0) << '\n';
  }
  return os.str();
}

// ---------------------------------------------------------------------------
// JSON

namespace {
nlohmann::json number_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }
}  // namespace

nlohmann::json closed_form_json(const PowerLimitedMission& m, double alpha_w, double trip_time) {
  const bool constant_data = m.trajectory.departure.j.axes == Requirement::Axes::constant &&
                             m.trajectory.heliocentric.j.axes == Requirement::Axes::constant &&
                             m.trajectory.capture.j.axes == Requirement::Axes::constant && !m.eq6.enabled &&
                             (m.thruster.exhaust_speed || !m.thruster.efficiency.depends_on_exhaust_speed());
  if (!constant_data) return nullptr;
  (void)trip_time;
  const double j =
      m.trajectory.departure.j.constant + m.trajectory.heliocentric.j.constant + m.trajectory.capture.j.constant;
  const double eta = m.thruster.efficiency.at(m.thruster.exhaust_speed.value_or(1.0));
  const double k = alpha_w * j / (2.0 * eta);
  if (m.mode == PowerLimitedMode::eq1) {
    return {{"equation",
             "eq 1: k = alpha_W J/(2 eta), mu_W* = sqrt(k) - k, mu_L* = (1 - sqrt(k))^2, "
             "alpha_W,max = 2 eta/J"},
            {"k", k},
            {"powerplant_fraction", eq1_optimal_powerplant_fraction(k)},
            {"net_fraction", eq1_optimal_net_fraction(k)},
            {"alpha_w_max_kg_per_w", eq1_alpha_w_max(eta, j)}};
  }
  if (m.mode == PowerLimitedMode::eq4 && !m.thruster.specific_mass.is_table()) {
    const double sigma = m.structure.structure_fraction, rho = m.structure.tank_fraction;
    const double alpha_f = m.thruster.specific_mass.constant;
    const double a = (1 + sigma) / rho, b = (1 + sigma) * (1 + alpha_f / alpha_w);
    return {{"equation",
             "eq 4: A = (1+sigma)/rho, B = (1+sigma)(1+alpha_F/alpha_W), mu_W* = sqrt(A k/B) - k, "
             "mu_L* = 1 - 2 sqrt(A B k) + B k"},
            {"k", k},
            {"powerplant_fraction", eq4_optimal_powerplant_fraction(k, a, b)},
            {"net_fraction", eq4_optimal_net_fraction(k, a, b)},
            {"alpha_w_max_kg_per_w", eq4_alpha_w_max(eta, j, sigma, rho, alpha_f)}};
  }
  return nullptr;
}

nlohmann::json point_json(const PowerLimitedPoint& p) {
  nlohmann::json j = {{"feasible", p.feasible},
                      {"objective", p.objective},
                      {"net_fraction", p.net_fraction},
                      {"powerplant_fraction", p.powerplant_fraction},
                      {"heliocentric_powerplant_fraction", number_or_null(p.heliocentric_powerplant_fraction)},
                      {"departure_time_days", p.departure_time / kDay},
                      {"heliocentric_time_days", p.heliocentric_time / kDay},
                      {"capture_time_days", p.capture_time / kDay},
                      {"v_inf_m_s", p.v_inf},
                      {"j_departure_m2_s3", p.j_departure},
                      {"j_heliocentric_m2_s3", p.j_heliocentric},
                      {"j_capture_m2_s3", p.j_capture},
                      {"eta", p.eta},
                      {"exhaust_speed_m_s", number_or_null(p.exhaust_speed)},
                      {"mean_acceleration_m_s2", number_or_null(p.mean_acceleration)},
                      {"thruster_specific_mass_kg_per_w", p.thruster_specific_mass},
                      {"delta_v_m_s", p.delta_v},
                      {"high_thrust_fraction", p.high_thrust_fraction},
                      {"initial_mass_kg", number_or_null(p.initial_mass)},
                      {"net_mass_kg", number_or_null(p.net_mass)}};
  if (!p.feasible) j["violation"] = p.violation;
  return j;
}

nlohmann::json power_limited_summary_json(const PowerLimitedMission& m, const PowerLimitedOptimum& o,
                                          const std::optional<double>& alpha_max, const PowerLimitedSweep& s) {
  nlohmann::json vars = nlohmann::json::object();
  for (std::size_t i = 0; i < o.names.size(); ++i) {
    vars[o.names[i]] = {
        {"value", o.x[i]}, {"at_lower_bound", bool(o.at_lower[i])}, {"at_upper_bound", bool(o.at_upper[i])}};
  }
  nlohmann::json per_trip = nlohmann::json::array();
  for (std::size_t i = 0; i < s.trip_times.size(); ++i) {
    per_trip.push_back({{"trip_time_days", s.trip_times[i] / kDay},
                        {"alpha_w_max_kg_per_w", s.alpha_w_max[i] ? nlohmann::json(*s.alpha_w_max[i]) : nullptr}});
  }
  const double alpha_w = m.powerplant.specific_mass;
  return {{"kind", "power_limited"},
          {"name", m.name},
          {"mode", mode_name(m.mode)},
          {"objective", m.mode == PowerLimitedMode::eq5 ? "m_L/m_W (eq 5)" : "mu_L"},
          {"alpha_w_kg_per_w", alpha_w},
          {"trip_time_days", m.trajectory.trip_time / kDay},
          {"optimum", point_json(o.point)},
          {"search_variables", vars},
          {"optimizer", {{"algorithm", o.algorithm}, {"status", o.status}, {"evaluations", o.evaluations}}},
          {"alpha_w_max_kg_per_w", alpha_max ? nlohmann::json(*alpha_max) : nullptr},
          {"closed_form", closed_form_json(m, alpha_w, m.trajectory.trip_time)},
          {"sweep", {{"file", "sweep.csv"}, {"points_per_trip_time", m.sweep.points}, {"trip_times", per_trip}}}};
}

// ---------------------------------------------------------------------------
// YAML

namespace {

struct Interval {
  double lo, hi;
  bool lo_open, hi_open;
  std::string unit;
  bool contains(double x) const { return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi); }
  std::string describe() const {
    const auto bound = [](double x) { return std::isinf(x) ? std::string(x > 0 ? "inf" : "-inf") : g(x); };
    return fmt::format("{}{}, {}{}{}", lo_open ? '(' : '[', bound(lo), bound(hi), hi_open ? ')' : ']',
                       unit.empty() ? "" : " " + unit);
  }
};
constexpr double kInf = std::numeric_limits<double>::infinity();

// A number in an interval, with the interval written out in the message
// (eta in (0, 1] reads better than "between 0 and 1").
double number_in(ConfigMap& map, const std::string& key, const Interval& in, std::optional<double> fallback) {
  if (!map.has(key)) {
    if (fallback) return *fallback;
    map.error(key, "missing required key (a number in " + in.describe() + ")");
    return std::isfinite(in.lo) ? in.lo + (in.lo_open ? 1.0 : 0.0) : 0.0;
  }
  const std::optional<double> x = map.optional_number(key, Range::any(in.unit));
  if (!x) return fallback.value_or(0.0);
  if (!in.contains(*x)) {
    map.error(key, fmt::format("value {} is out of range: must be in {}", g(*x), in.describe()));
    return fallback.value_or(0.0);
  }
  return *x;
}

// A list of numbers at map[key], each in the interval, scaled by `scale`.
std::optional<std::vector<double>> number_list(ConfigReader& reader, ConfigMap& map, const std::string& key,
                                               const Interval& in, double scale, bool required) {
  if (!map.has(key)) {
    if (required) map.error(key, "missing required list of numbers");
    return std::nullopt;
  }
  const YAML::Node parent = map.node();
  const YAML::Node n = static_cast<const YAML::Node&>(parent)[key];
  if (!n.IsSequence() || n.size() == 0) {
    map.error(key, "expected a non-empty list of numbers");
    return std::nullopt;
  }
  std::vector<double> out;
  bool ok = true;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string path = map.child_path(key) + "[" + std::to_string(i) + "]";
    double x = 0;
    bool good = n[i].IsScalar();
    if (good) {
      try {
        x = n[i].as<double>();
      } catch (const YAML::Exception&) {
        good = false;
      }
    }
    if (!good || !std::isfinite(x)) {
      reader.add(path, n[i], "expected a finite number");
      ok = false;
      continue;
    }
    if (!in.contains(x)) {
      reader.add(path, n[i], fmt::format("value {} is out of range: must be in {}", g(x), in.describe()));
      ok = false;
      continue;
    }
    out.push_back(x * scale);
  }
  if (!ok) return std::nullopt;
  return out;
}

bool increasing_or_error(ConfigMap& map, const std::string& key, const std::vector<double>& v) {
  if (strictly_increasing(v)) return true;
  map.error(key, "values must be strictly increasing");
  return false;
}

// A requirement: a number, or a table
//   {time_days: [...], values: [...]}                  (over trip time)
//   {v_inf_m_s: [...], values: [...]}                  (over V_inf)
//   {time_days: [...], v_inf_m_s: [...], values: [[row per time], ...]}
Requirement read_requirement(ConfigReader& reader, ConfigMap& map, const std::string& key, const Interval& in,
                             bool allow_time, bool allow_v_inf, std::optional<double> fallback) {
  Requirement r;
  const std::string shapes = std::string("a number in ") + in.describe() + " or a table over " +
                             (allow_time && allow_v_inf ? "time_days and/or v_inf_m_s"
                              : allow_time              ? "time_days"
                                                        : "v_inf_m_s");
  if (!map.has(key)) {
    if (fallback) return Requirement::number(*fallback);
    map.error(key, "missing required key (" + shapes + ")");
    return r;
  }
  const YAML::Node parent = map.node();
  const YAML::Node n = static_cast<const YAML::Node&>(parent)[key];
  if (n.IsScalar()) return Requirement::number(number_in(map, key, in, fallback));
  if (!n.IsMap()) {
    map.error(key, "expected " + shapes);
    return r;
  }
  ConfigMap t = *map.map(key, true);
  std::vector<std::string> allowed{"values"};
  if (allow_time) allowed.push_back("time_days");
  if (allow_v_inf) allowed.push_back("v_inf_m_s");
  t.only_keys(allowed);
  const Interval non_negative{0.0, kInf, false, true, ""};
  std::optional<std::vector<double>> times, v_infs;
  if (allow_time) times = number_list(reader, t, "time_days", non_negative, kDay, false);
  if (allow_v_inf) v_infs = number_list(reader, t, "v_inf_m_s", non_negative, 1.0, false);
  const bool has_time = t.has("time_days"), has_v = t.has("v_inf_m_s");
  if (!has_time && !has_v) {
    t.error("", "a table needs " + std::string(allow_time && allow_v_inf ? "time_days and/or v_inf_m_s"
                                               : allow_time              ? "time_days"
                                                                         : "v_inf_m_s"));
    return r;
  }
  bool ok = (!has_time || times) && (!has_v || v_infs);
  if (times && !increasing_or_error(t, "time_days", *times)) ok = false;
  if (v_infs && !increasing_or_error(t, "v_inf_m_s", *v_infs)) ok = false;
  if (times && times->size() < 2) {
    t.error("time_days", "a table axis needs at least 2 points");
    ok = false;
  }
  if (v_infs && v_infs->size() < 2) {
    t.error("v_inf_m_s", "a table axis needs at least 2 points");
    ok = false;
  }
  if (!t.has("values")) {
    t.error("values", "missing required key (the table's values)");
    return r;
  }
  if (!ok) return r;
  if (has_time && has_v) {
    r.axes = Requirement::Axes::time_and_v_inf;
    r.times = *times;
    r.v_infs = *v_infs;
    const YAML::Node tn = t.node();
    const YAML::Node rows = static_cast<const YAML::Node&>(tn)["values"];
    if (!rows.IsSequence() || rows.size() != r.times.size()) {
      t.error("values", fmt::format("expected a list of {} rows (one per time_days entry), each of {} numbers (one "
                                    "per v_inf_m_s entry)",
                                    r.times.size(), r.v_infs.size()));
      return Requirement{};
    }
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const std::string path = t.child_path("values") + "[" + std::to_string(i) + "]";
      if (!rows[i].IsSequence() || rows[i].size() != r.v_infs.size()) {
        reader.add(path, rows[i],
                   fmt::format("expected a row of {} numbers (one per v_inf_m_s entry)", r.v_infs.size()));
        return Requirement{};
      }
      for (std::size_t j = 0; j < rows[i].size(); ++j) {
        double x = 0;
        bool good = rows[i][j].IsScalar();
        if (good) {
          try {
            x = rows[i][j].as<double>();
          } catch (const YAML::Exception&) {
            good = false;
          }
        }
        const std::string cell = path + "[" + std::to_string(j) + "]";
        if (!good || !std::isfinite(x)) {
          reader.add(cell, rows[i][j], "expected a finite number");
          return Requirement{};
        }
        if (!in.contains(x)) {
          reader.add(cell, rows[i][j], fmt::format("value {} is out of range: must be in {}", g(x), in.describe()));
          return Requirement{};
        }
        r.values.push_back(x);
      }
    }
    return r;
  }
  r.axes = has_time ? Requirement::Axes::time : Requirement::Axes::v_inf;
  if (has_time)
    r.times = *times;
  else
    r.v_infs = *v_infs;
  const auto values = number_list(reader, t, "values", in, 1.0, true);
  if (!values) return Requirement{};
  const std::size_t expected = has_time ? r.times.size() : r.v_infs.size();
  if (values->size() != expected) {
    t.error("values", fmt::format("expected {} values (one per {} entry), got {}", expected,
                                  has_time ? "time_days" : "v_inf_m_s", values->size()));
    return Requirement{};
  }
  r.values = *values;
  return r;
}

EfficiencyLaw read_efficiency(ConfigMap& thruster) {
  EfficiencyLaw law;
  const Interval unit_interval{0.0, 1.0, true, false, ""};
  if (!thruster.has("efficiency")) {
    thruster.error("efficiency",
                   "missing required key (a number in (0, 1] or {law: rational, peak, "
                   "characteristic_speed_m_s})");
    return law;
  }
  const YAML::Node parent = thruster.node();
  const YAML::Node n = static_cast<const YAML::Node&>(parent)["efficiency"];
  if (n.IsScalar()) {
    law.kind = EfficiencyLaw::Kind::constant;
    law.value = number_in(thruster, "efficiency", unit_interval, std::nullopt);
    return law;
  }
  auto e = thruster.map("efficiency", true);
  if (!e) return law;
  e->only_keys({"law", "value", "peak", "characteristic_speed_m_s"});
  const std::string kind = e->choice("law", {"constant", "rational"});
  if (kind == "constant") {
    law.kind = EfficiencyLaw::Kind::constant;
    law.value = number_in(*e, "value", unit_interval, std::nullopt);
    if (e->has("peak")) e->error("peak", "only used by law: rational");
    if (e->has("characteristic_speed_m_s")) e->error("characteristic_speed_m_s", "only used by law: rational");
  } else {
    law.kind = EfficiencyLaw::Kind::rational;
    law.peak = number_in(*e, "peak", unit_interval, std::nullopt);
    law.characteristic_speed = number_in(*e, "characteristic_speed_m_s", {0.0, kInf, false, true, "m/s"}, std::nullopt);
    if (e->has("value")) e->error("value", "only used by law: constant");
  }
  return law;
}

ExhaustSpeedCurve read_curve(ConfigReader& reader, ConfigMap& map, const std::string& key, const Interval& in,
                             double fallback) {
  ExhaustSpeedCurve c;
  c.constant = fallback;
  if (!map.has(key)) return c;
  const YAML::Node parent = map.node();
  const YAML::Node n = static_cast<const YAML::Node&>(parent)[key];
  if (n.IsScalar()) {
    c.constant = number_in(map, key, in, fallback);
    return c;
  }
  auto t = map.map(key, true);
  if (!t) return c;
  t->only_keys({"exhaust_speed_m_s", "values"});
  const auto speeds = number_list(reader, *t, "exhaust_speed_m_s", {0.0, kInf, true, true, "m/s"}, 1.0, true);
  const auto values = number_list(reader, *t, "values", in, 1.0, true);
  if (!speeds || !values) return c;
  if (!increasing_or_error(*t, "exhaust_speed_m_s", *speeds)) return c;
  if (speeds->size() != values->size()) {
    t->error("values", fmt::format("expected {} values (one per exhaust_speed_m_s entry), got {}", speeds->size(),
                                   values->size()));
    return c;
  }
  c.speeds = *speeds;
  c.values = *values;
  return c;
}

void not_for_mode(ConfigMap& root, const std::string& key, const std::string& modes, PowerLimitedMode mode) {
  if (root.has(key))
    root.error(key, fmt::format("section only used by mode {} (this mission is mode {})", modes, mode_name(mode)));
}

LoadedPowerLimited read_power_limited(ConfigReader& reader) {
  ConfigMap root = reader.root();
  root.only_keys({"kind", "name", "description", "mode", "powerplant", "thruster", "exhaust_speed_relation",
                  "trajectory", "high_thrust", "structure", "initial_mass", "search", "optimizer", "sweep"});
  LoadedPowerLimited out;
  PowerLimitedMission& m = out.mission;
  root.choice("kind", {"power_limited"});
  m.name = root.string("name", m.name);
  if (root.has("description")) (void)root.string("description");
  const std::string mode = root.choice("mode", {"eq1", "eq2", "eq4", "eq5"});
  m.mode = mode == "eq2"   ? PowerLimitedMode::eq2
           : mode == "eq4" ? PowerLimitedMode::eq4
           : mode == "eq5" ? PowerLimitedMode::eq5
                           : PowerLimitedMode::eq1;
  const Interval positive{0.0, kInf, true, true, ""};
  const Interval non_negative{0.0, kInf, false, true, ""};

  if (auto p = root.map("powerplant", true)) {
    if (m.mode == PowerLimitedMode::eq5) {
      p->only_keys({"mass_kg", "power_w"});
      m.powerplant.mass = number_in(*p, "mass_kg", {0.0, kInf, true, true, "kg"}, std::nullopt);
      m.powerplant.power = number_in(*p, "power_w", {0.0, kInf, true, true, "W"}, std::nullopt);
      if (m.powerplant.mass > 0 && m.powerplant.power > 0)
        m.powerplant.specific_mass = m.powerplant.mass / m.powerplant.power;
    } else {
      p->only_keys({"specific_mass_kg_per_w"});
      m.powerplant.specific_mass =
          number_in(*p, "specific_mass_kg_per_w", {0.0, kInf, true, true, "kg/W"}, std::nullopt);
    }
  }

  if (auto t = root.map("thruster", true)) {
    t->only_keys({"efficiency", "exhaust_speed_m_s", "specific_mass_kg_per_w", "min_exhaust_speed_m_s",
                  "max_exhaust_speed_m_s"});
    m.thruster.efficiency = read_efficiency(*t);
    if (t->has("exhaust_speed_m_s"))
      m.thruster.exhaust_speed = number_in(*t, "exhaust_speed_m_s", {0.0, kInf, true, true, "m/s"}, std::nullopt);
    if (m.mode == PowerLimitedMode::eq4) {
      m.thruster.specific_mass =
          read_curve(reader, *t, "specific_mass_kg_per_w", {0.0, kInf, false, true, "kg/W"}, 0.0);
    } else if (t->has("specific_mass_kg_per_w")) {
      t->error("specific_mass_kg_per_w", "the thruster specific mass alpha_F is only used by mode eq4");
    }
    m.thruster.min_exhaust_speed =
        number_in(*t, "min_exhaust_speed_m_s", {0.0, kInf, true, true, "m/s"}, m.thruster.min_exhaust_speed);
    m.thruster.max_exhaust_speed =
        number_in(*t, "max_exhaust_speed_m_s", {0.0, kInf, true, true, "m/s"}, m.thruster.max_exhaust_speed);
    if (!(m.thruster.max_exhaust_speed > m.thruster.min_exhaust_speed))
      t->error("max_exhaust_speed_m_s", "must exceed min_exhaust_speed_m_s");
    if (m.thruster.efficiency.depends_on_exhaust_speed() && !m.thruster.exhaust_speed &&
        !root.has("exhaust_speed_relation"))
      t->error("efficiency",
               "this law depends on the exhaust speed: give thruster.exhaust_speed_m_s or an "
               "exhaust_speed_relation (eq 6)");
    if (m.mode == PowerLimitedMode::eq4 && m.thruster.specific_mass.is_table() && !m.thruster.exhaust_speed &&
        !root.has("exhaust_speed_relation"))
      t->error("specific_mass_kg_per_w",
               "this table is over exhaust speed: give thruster.exhaust_speed_m_s or an "
               "exhaust_speed_relation (eq 6)");
    if (m.thruster.exhaust_speed && root.has("exhaust_speed_relation"))
      t->error("exhaust_speed_m_s", "a fixed exhaust speed and exhaust_speed_relation (eq 6) exclude each other");
  }

  if (auto e = root.map("exhaust_speed_relation", false)) {
    e->only_keys({"mean", "initial_acceleration_m_s2", "final_acceleration_m_s2"});
    m.eq6.enabled = true;
    m.eq6.mean = e->choice("mean", {"arithmetic", "geometric"}) == "geometric" ? MeanDefinition::geometric
                                                                               : MeanDefinition::arithmetic;
    m.eq6.initial_acceleration =
        read_requirement(reader, *e, "initial_acceleration_m_s2", positive, true, true, std::nullopt);
    m.eq6.final_acceleration =
        read_requirement(reader, *e, "final_acceleration_m_s2", positive, true, true, std::nullopt);
  }

  if (auto t = root.map("trajectory", true)) {
    t->only_keys({"trip_time_days", "v_inf_m_s", "departure", "heliocentric", "capture"});
    m.trajectory.trip_time = number_in(*t, "trip_time_days", {0.0, kInf, true, true, "days"}, std::nullopt) * kDay;
    m.trajectory.v_inf = number_in(*t, "v_inf_m_s", {0.0, kInf, false, true, "m/s"}, 0.0);
    if (auto d = t->map("departure", true)) {
      d->only_keys({"j_m2_s3", "duration_days"});
      m.trajectory.departure.j = read_requirement(reader, *d, "j_m2_s3", non_negative, true, false, std::nullopt);
      if (m.trajectory.departure.j.over_time()) {
        if (d->has("duration_days"))
          d->error("duration_days", "the departure time is searched over the j_m2_s3 table; remove duration_days");
      } else {
        m.trajectory.departure.duration = number_in(*d, "duration_days", {0.0, kInf, false, true, "days"}, 0.0) * kDay;
      }
    }
    if (auto h = t->map("heliocentric", true)) {
      h->only_keys({"j_m2_s3"});
      m.trajectory.heliocentric.j = read_requirement(reader, *h, "j_m2_s3", non_negative, true, true, std::nullopt);
    }
    if (auto c = t->map("capture", false)) {
      c->only_keys({"j_m2_s3", "duration_days"});
      m.trajectory.capture.j = read_requirement(reader, *c, "j_m2_s3", non_negative, true, false, std::nullopt);
      m.trajectory.capture.duration =
          number_in(*c, "duration_days", {0.0, kInf, false, true, "days"},
                    m.trajectory.capture.j.over_time() ? std::nullopt : std::optional<double>(0.0)) *
          kDay;
      if (m.trajectory.capture.j.over_time() && !reader.has_errors()) {
        const auto& ts = m.trajectory.capture.j.times;
        if (m.trajectory.capture.duration < ts.front() || m.trajectory.capture.duration > ts.back())
          c->error("duration_days", fmt::format("outside the capture j_m2_s3 table ({} to {} days)",
                                                g(ts.front() / kDay), g(ts.back() / kDay)));
      }
    }
  }

  if (uses_high_thrust(m.mode)) {
    if (auto h = root.map("high_thrust", true)) {
      h->only_keys({"delta_v_m_s", "specific_impulse_s", "g0_m_s2", "inert_fraction"});
      m.high_thrust.delta_v = read_requirement(reader, *h, "delta_v_m_s", non_negative, false, true, std::nullopt);
      const double isp = number_in(*h, "specific_impulse_s", {0.0, kInf, true, true, "s"}, std::nullopt);
      const double g0 = number_in(*h, "g0_m_s2", {0.0, kInf, true, true, "m/s^2"}, 9.80665);
      m.high_thrust.exhaust_speed = isp * g0;
      m.high_thrust.inert_fraction = number_in(*h, "inert_fraction", {0.0, 1.0, false, true, ""}, std::nullopt);
    }
  } else {
    not_for_mode(root, "high_thrust", "eq2 or eq5", m.mode);
  }

  if (m.mode == PowerLimitedMode::eq4) {
    if (auto s = root.map("structure", true)) {
      s->only_keys({"tank_fraction", "structure_fraction"});
      m.structure.tank_fraction = number_in(*s, "tank_fraction", {0.0, 1.0, true, false, ""}, std::nullopt);
      m.structure.structure_fraction = number_in(*s, "structure_fraction", non_negative, std::nullopt);
    }
  } else {
    not_for_mode(root, "structure", "eq4", m.mode);
  }

  if (m.mode == PowerLimitedMode::eq5) {
    if (auto i = root.map("initial_mass", true)) {
      i->only_keys({"fixed_kg", "min_kg", "max_kg"});
      const Interval kg{0.0, kInf, true, true, "kg"};
      if (i->has("fixed_kg")) {
        if (i->has("min_kg"))
          i->error("min_kg", "give fixed_kg (a given booster) or min_kg/max_kg (searched), not both");
        if (i->has("max_kg"))
          i->error("max_kg", "give fixed_kg (a given booster) or min_kg/max_kg (searched), not both");
        m.initial_mass.fixed = number_in(*i, "fixed_kg", kg, std::nullopt);
        if (m.powerplant.mass > 0 && *m.initial_mass.fixed <= m.powerplant.mass)
          i->error("fixed_kg", fmt::format("must exceed powerplant.mass_kg = {} kg (mu_W = m_W/m_0 must be in (0, 1))",
                                           g(m.powerplant.mass)));
      } else {
        m.initial_mass.min = number_in(*i, "min_kg", kg, std::nullopt);
        m.initial_mass.max = number_in(*i, "max_kg", kg, std::nullopt);
        if (m.powerplant.mass > 0 && m.initial_mass.min > 0 && m.initial_mass.min <= m.powerplant.mass)
          i->error("min_kg", fmt::format("must exceed powerplant.mass_kg = {} kg (mu_W = m_W/m_0 must be in (0, 1))",
                                         g(m.powerplant.mass)));
        if (m.initial_mass.max > 0 && m.initial_mass.max <= m.initial_mass.min)
          i->error("max_kg", "must exceed min_kg");
        if (!m.eq6.enabled)
          out.warnings.push_back(
              "eq5 with the initial mass searched and no exhaust_speed_relation: at fixed power "
              "m_L/m_W grows with m_0, so the optimum lies at initial_mass.max_kg");
      }
    }
  } else {
    not_for_mode(root, "initial_mass", "eq5", m.mode);
  }

  if (auto s = root.map("search", false)) {
    s->only_keys({"min_powerplant_fraction", "max_powerplant_fraction", "min_v_inf_m_s", "max_v_inf_m_s"});
    const Interval open_unit{0.0, 1.0, true, true, ""};
    m.search.min_powerplant_fraction =
        number_in(*s, "min_powerplant_fraction", open_unit, m.search.min_powerplant_fraction);
    m.search.max_powerplant_fraction =
        number_in(*s, "max_powerplant_fraction", open_unit, m.search.max_powerplant_fraction);
    if (!(m.search.max_powerplant_fraction > m.search.min_powerplant_fraction))
      s->error("max_powerplant_fraction", "must exceed min_powerplant_fraction");
    if (s->has("min_v_inf_m_s")) m.search.min_v_inf = number_in(*s, "min_v_inf_m_s", non_negative, std::nullopt);
    if (s->has("max_v_inf_m_s")) m.search.max_v_inf = number_in(*s, "max_v_inf_m_s", non_negative, std::nullopt);
    if (m.search.min_v_inf && m.search.max_v_inf && !(*m.search.max_v_inf > *m.search.min_v_inf))
      s->error("max_v_inf_m_s", "must exceed min_v_inf_m_s");
  }

  if (auto o = root.map("optimizer", false)) {
    o->only_keys({"local", "global_search", "global_evaluations", "max_evaluations", "relative_tolerance"});
    m.optimizer.local = o->choice("local", {"bobyqa", "sbplx"}, "bobyqa") == "sbplx" ? OptimizerParams::Local::sbplx
                                                                                     : OptimizerParams::Local::bobyqa;
    m.optimizer.global_search = o->boolean("global_search", true);
    m.optimizer.global_evaluations = o->integer("global_evaluations", 10, 1000000, m.optimizer.global_evaluations);
    m.optimizer.max_evaluations = o->integer("max_evaluations", 10, 10000000, m.optimizer.max_evaluations);
    m.optimizer.relative_tolerance =
        number_in(*o, "relative_tolerance", {0.0, 1e-2, true, true, ""}, m.optimizer.relative_tolerance);
  }

  if (auto s = root.map("sweep", false)) {
    s->only_keys({"trip_times_days", "min_alpha_w_kg_per_w", "max_alpha_w_kg_per_w", "points"});
    if (auto times = number_list(reader, *s, "trip_times_days", {0.0, kInf, true, true, "days"}, kDay, false))
      m.sweep.trip_times = *times;
    if (s->has("min_alpha_w_kg_per_w"))
      m.sweep.min_alpha_w = number_in(*s, "min_alpha_w_kg_per_w", {0.0, kInf, true, true, "kg/W"}, std::nullopt);
    if (s->has("max_alpha_w_kg_per_w"))
      m.sweep.max_alpha_w = number_in(*s, "max_alpha_w_kg_per_w", {0.0, kInf, true, true, "kg/W"}, std::nullopt);
    if (m.sweep.min_alpha_w && m.sweep.max_alpha_w && !(*m.sweep.max_alpha_w > *m.sweep.min_alpha_w))
      s->error("max_alpha_w_kg_per_w", "must exceed min_alpha_w_kg_per_w");
    m.sweep.points = s->integer("points", 2, 10000, m.sweep.points);
  }
  reader.throw_if_errors();

  // Cross-section checks (trip times against the tables, V_inf ranges), each
  // attached to the key that sets it.
  {
    auto t = root.map("trajectory", true);
    try {
      (void)search_box(m, m.powerplant.specific_mass, m.trajectory.trip_time);
    } catch (const std::invalid_argument& e) {
      t->error("trip_time_days", e.what());
    }
  }
  if (auto s = root.map("sweep", false)) {
    const YAML::Node sn = s->node();
    const YAML::Node list = static_cast<const YAML::Node&>(sn)["trip_times_days"];
    for (std::size_t i = 0; i < m.sweep.trip_times.size(); ++i) {
      try {
        (void)search_box(m, m.powerplant.specific_mass, m.sweep.trip_times[i]);
      } catch (const std::invalid_argument& e) {
        reader.add(s->child_path("trip_times_days") + "[" + std::to_string(i) + "]", list[i], e.what());
      }
    }
  }
  reader.throw_if_errors();
  try {
    m.validate();
  } catch (const std::invalid_argument& e) {
    // Anything the key-by-key reading above did not already catch.
    reader.add("", 0, 0, e.what());
    reader.throw_if_errors();
  }
  if (uses_high_thrust(m.mode) && v_inf_searched(m) && !m.high_thrust.delta_v.over_v_inf())
    out.warnings.push_back(
        "V_inf is searched but high_thrust.delta_v_m_s does not depend on it: the search will "
        "take the V_inf that is best for the tables at no impulse cost");
  return out;
}

}  // namespace

LoadedPowerLimited load_power_limited(ConfigReader& file) { return read_guarded(file, read_power_limited); }

LoadedPowerLimited load_power_limited(const std::string& path) { return read_file_guarded(path, read_power_limited); }

}  // namespace ascentopt::problems
