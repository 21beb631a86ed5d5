#include "problems/benchmark_ocp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ascentopt::problems {

namespace {
constexpr double kInf = 1e20;  // Ipopt's default "no bound"
Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}
}  // namespace

optim::OcpSpec goddard_spec(int intervals, optim::Transcription transcription) {
  return goddard_spec(GoddardModel{}, intervals, transcription);
}

optim::OcpSpec goddard_spec(const GoddardModel& model, int intervals, optim::Transcription transcription) {
  optim::OcpSpec s;
  s.transcription = transcription;
  optim::PhaseSpec p;
  p.intervals = intervals;
  p.duration_lo = 0.01;
  p.duration_hi = 1.0;
  p.duration_guess = 0.2;
  p.z_lo = vec({1.0, 0.0, model.final_mass});
  p.z_hi = vec({kInf, kInf, 1.0});
  p.z_scale = vec({1.0, 10.0, 1.0});
  p.u_lo = vec({0.0});
  p.u_hi = vec({model.max_thrust});
  p.u_scale = vec({1.0});
  p.c_lo = p.c_hi = p.c_scale = Eigen::VectorXd(0);
  p.jump = Eigen::VectorXd::Zero(3);
  s.phases.push_back(p);
  s.initial_lo = s.initial_hi = vec({1.0, 0.0, 1.0});
  s.terminal_lo = s.terminal_hi = vec({0.0});
  s.terminal_scale = vec({1.0});
  s.maximize = true;
  return s;
}

void goddard_guess(int, double tau, double* z, double* u) {
  z[0] = 1.0 + 0.01 * tau;
  z[1] = 0.1 * tau * (1.0 - tau);
  z[2] = 1.0 - 0.4 * tau;
  u[0] = 1.75;
}

optim::OcpSpec orbit_raising_spec(int intervals, optim::Transcription transcription) {
  return orbit_raising_spec(OrbitRaisingModel{}, intervals, transcription);
}

optim::OcpSpec orbit_raising_spec(const OrbitRaisingModel& model, int intervals, optim::Transcription transcription) {
  optim::OcpSpec s;
  s.transcription = transcription;
  optim::PhaseSpec p;
  p.intervals = intervals;
  p.duration_lo = p.duration_hi = p.duration_guess = model.duration;
  p.z_lo = vec({0.5, -kInf, -kInf, 0.1, -kInf});
  p.z_hi = vec({kInf, kInf, kInf, 1.0, kInf});
  p.z_scale = vec({1.0, 1.0, 1.0, 1.0, 1.0});
  p.u_lo = vec({-10.0});
  p.u_hi = vec({10.0});
  p.u_scale = vec({1.0});
  p.c_lo = p.c_hi = p.c_scale = Eigen::VectorXd(0);
  p.jump = Eigen::VectorXd::Zero(5);
  s.phases.push_back(p);
  s.initial_lo = s.initial_hi = vec({1.0, 0.0, 1.0, 1.0, 0.0});
  s.terminal_lo = s.terminal_hi = vec({0.0, 0.0});
  s.terminal_scale = vec({1.0, 1.0});
  s.maximize = true;
  return s;
}

void orbit_raising_guess(int, double tau, double* z, double* u) {
  z[0] = 1.0 + 0.5 * tau;
  z[1] = 0.1 * std::sin(3.14159 * tau);
  z[2] = 1.0 / std::sqrt(1.0 + 0.5 * tau);
  z[3] = 1.0 - 0.0749 * 3.32 * tau;
  z[4] = 2.0 * tau;
  // Thrust outward-forward, then past pi: the guess that leads Ipopt to the
  // known optimum (others converge to nearby local optima, 1.506-1.524).
  u[0] = tau < 0.5 ? 0.3 : 3.6;
}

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
  optim::OcpSpec s;
  s.transcription = transcription;
  optim::PhaseSpec ph;
  ph.intervals = intervals;
  // The burn cannot outlast the propellant (down to the mass floor).
  ph.duration_lo = 1.0;
  ph.duration_hi = (p.initial_mass - kSstoMassFloor) / p.mass_flow();
  ph.duration_guess = ssto_duration_guess(p);
  ph.duration_scale = 1e-2;
  ph.z_lo = vec({-kInf, 0.0, -kInf, -kInf, kSstoMassFloor, 0.0});
  ph.z_hi = vec({kInf, kInf, kInf, kInf, p.initial_mass, kInf});
  // Reference magnitudes: range and altitude ~1e5 m, speeds ~1e3-1e4 m/s,
  // mass ~1e5 kg, time ~1e2 s.
  ph.z_scale = vec({1e-5, 1e-5, 1e-3, 1e-3, 1e-5, 1e-2});
  const double half_pi = 0.5 * 3.14159265358979323846;
  ph.u_lo = vec({-half_pi});
  ph.u_hi = vec({half_pi});
  ph.u_scale = vec({1.0});
  ph.c_lo = ph.c_hi = ph.c_scale = Eigen::VectorXd(0);
  ph.jump = Eigen::VectorXd::Zero(6);
  s.phases.push_back(ph);
  s.initial_lo = s.initial_hi = vec({0.0, 0.0, 0.0, 0.0, p.initial_mass, 0.0});
  s.terminal_lo = s.terminal_hi = vec({0.0, 0.0, 0.0});
  s.terminal_scale = vec({1e-5, 1e-3, 1e-3});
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

}  // namespace ascentopt::problems
