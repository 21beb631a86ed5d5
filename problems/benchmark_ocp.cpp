#include "problems/benchmark_ocp.hpp"

#include <limits>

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
  optim::OcpSpec s;
  s.transcription = transcription;
  optim::PhaseSpec p;
  p.intervals = intervals;
  p.duration_lo = 0.01;
  p.duration_hi = 1.0;
  p.duration_guess = 0.2;
  p.z_lo = vec({1.0, 0.0, 0.6});
  p.z_hi = vec({kInf, kInf, 1.0});
  p.z_scale = vec({1.0, 10.0, 1.0});
  p.u_lo = vec({0.0});
  p.u_hi = vec({3.5});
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
  optim::OcpSpec s;
  s.transcription = transcription;
  optim::PhaseSpec p;
  p.intervals = intervals;
  p.duration_lo = p.duration_hi = p.duration_guess = 3.32;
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

}  // namespace ascentopt::problems
