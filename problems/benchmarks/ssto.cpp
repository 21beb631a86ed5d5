#include "problems/benchmarks/ssto.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "problems/benchmarks/ocp_benchmark.hpp"

namespace ascentopt::problems {

namespace {

constexpr double kInf = optim::kNoBound;
using optim::vector_of;

void read_ssto(ConfigMap& c, SstoParameters& p) {
  c.only_keys({"initial_mass_kg", "thrust_n", "isp_s", "g0_m_s2", "drag_coefficient", "reference_area_m2",
               "sea_level_density_kg_m3", "scale_height_m", "target_altitude_m", "target_speed_m_s", "vacuum"});
  p.initial_mass = c.number("initial_mass_kg", Range::positive_up_to(1e10, "kg"), p.initial_mass);
  p.thrust = c.number("thrust_n", Range::positive_up_to(1e11, "N"), p.thrust);
  p.isp = c.number("isp_s", Range::positive_up_to(1e5, "s"), p.isp);
  p.g0 = c.number("g0_m_s2", Range::positive_up_to(100.0, "m/s^2"), p.g0);
  p.drag_coefficient = c.number("drag_coefficient", Range::positive_up_to(100.0), p.drag_coefficient);
  p.reference_area = c.number("reference_area_m2", Range::positive_up_to(1e6, "m^2"), p.reference_area);
  p.sea_level_density = c.number("sea_level_density_kg_m3", Range::positive_up_to(1e3, "kg/m^3"), p.sea_level_density);
  p.scale_height = c.number("scale_height_m", Range::positive_up_to(1e6, "m"), p.scale_height);
  p.target_altitude = c.number("target_altitude_m", Range::positive_up_to(1e9, "m"), p.target_altitude);
  p.target_speed = c.number("target_speed_m_s", Range::positive_up_to(1e5, "m/s"), p.target_speed);
  p.vacuum = c.boolean("vacuum", false);
  if (c.valid("thrust_n") && c.valid("initial_mass_kg") && c.valid("g0_m_s2") && p.thrust <= p.initial_mass * p.g0)
    c.error("thrust_n", fmt::format("{:.6g} N does not lift the initial weight {:.6g} N", p.thrust, p.initial_mass * p.g0));
}

}  // namespace

void SstoParameters::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) throw std::invalid_argument(std::string("ssto: ") + name + " must be positive");
  };
  positive(initial_mass, "initial_mass");
  positive(thrust, "thrust");
  positive(isp, "isp");
  positive(g0, "g0");
  positive(drag_coefficient, "drag_coefficient");
  positive(reference_area, "reference_area");
  positive(sea_level_density, "sea_level_density");
  positive(scale_height, "scale_height");
  positive(target_altitude, "target_altitude");
  positive(target_speed, "target_speed");
  if (thrust <= initial_mass * g0) throw std::invalid_argument("ssto: thrust must exceed the initial weight");
}

namespace {
constexpr double kSstoMassFloor = 100.0;  // kg: keeps 1/m away from zero
}

optim::OcpSpec ssto_spec(const SstoParameters& p, int intervals, optim::Transcription transcription) {
  p.validate();
  optim::OcpSpec s = optim::one_phase_spec(intervals, transcription);
  optim::PhaseSpec& ph = s.phases[0];
  // The burn cannot outlast the propellant (down to the mass floor).
  ph.duration_lo = 1.0;
  ph.duration_hi = (p.initial_mass - kSstoMassFloor) / p.mass_flow();
  ph.duration_guess = ssto_duration_guess(p);
  ph.duration_scale = 1e-2;
  ph.z_lo = vector_of({-kInf, 0.0, -kInf, -kInf, kSstoMassFloor, 0.0});
  ph.z_hi = vector_of({kInf, kInf, kInf, kInf, p.initial_mass, kInf});
  // Reference magnitudes: range and altitude ~1e5 m, speeds ~1e3-1e4 m/s,
  // mass ~1e5 kg, time ~1e2 s.
  ph.z_scale = vector_of({1e-5, 1e-5, 1e-3, 1e-3, 1e-5, 1e-2});
  const double half_pi = 0.5 * 3.14159265358979323846;
  ph.u_lo = vector_of({-half_pi});
  ph.u_hi = vector_of({half_pi});
  ph.u_scale = vector_of({1.0});
  ph.c_lo = ph.c_hi = ph.c_scale = Eigen::VectorXd(0);
  ph.jump = Eigen::VectorXd::Zero(6);
  s.initial_lo = s.initial_hi = vector_of({0.0, 0.0, 0.0, 0.0, p.initial_mass, 0.0});
  s.terminal_lo = s.terminal_hi = vector_of({0.0, 0.0, 0.0});
  s.terminal_scale = vector_of({1e-5, 1e-3, 1e-3});
  s.maximize = false;
  s.objective_scale = 1e-2;
  return s;
}

double ssto_duration_guess(const SstoParameters& p) {
  // Ideal-rocket time to the target speed, at most 90 % of the burn-out time.
  const double ve = p.isp * p.g0;
  const double t_ideal = p.initial_mass * (1.0 - std::exp(-p.target_speed / ve)) / p.mass_flow();
  return std::min(t_ideal, 0.9 * p.initial_mass / p.mass_flow());
}

optim::GuessFunction ssto_guess(const SstoParameters& p) {
  const double tf = ssto_duration_guess(p);
  return [p, tf](int, double tau, double* z, double* u) {
    z[0] = 0.5 * p.target_speed * tf * tau * tau;
    z[1] = p.target_altitude * tau * tau * (3.0 - 2.0 * tau);
    z[2] = p.target_speed * tau;
    z[3] = 6.0 * p.target_altitude / tf * tau * (1.0 - tau);
    z[4] = p.initial_mass - p.mass_flow() * tf * tau;
    z[5] = tf * tau;
    u[0] = (1.0 - tau) * 60.0 * 3.14159265358979323846 / 180.0;
  };
}

const BenchmarkDefinition& ssto_benchmark() {
  // Bench tolerance: t_f is published as "about 143 s", so 1 s, its precision.
  auto read = [](ConfigMap& c, SstoModel& m) { read_ssto(c, m.p); };
  static const BenchmarkDefinition definition{
      "ssto", "SSTO", "ssto.yaml", 1.0, 100, ocp_loader<SstoModel>(read, [](const SstoModel& m) {
        auto spec = [](const SstoModel& s, int n, optim::Transcription t) { return ssto_spec(s.p, n, t); };
        return OcpBenchmark<SstoModel>(m, spec, ssto_duration_guess(m.p), ssto_guess(m.p),
                                       {{"x_m", "y_m", "vx_m_s", "vy_m_s", "m_kg", "t_s"}, {"theta_rad"}, "t_f"});
      })};
  return definition;
}

}  // namespace ascentopt::problems
