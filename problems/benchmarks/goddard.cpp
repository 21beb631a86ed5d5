#include "problems/benchmarks/goddard.hpp"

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

void read_goddard(ConfigMap& c, GoddardModel& m) {
  c.only_keys({"drag_coefficient", "drag_scale", "exhaust_speed", "max_thrust", "final_mass"});
  m.drag_coefficient = c.number("drag_coefficient", Range::non_negative(), m.drag_coefficient);
  m.drag_scale = c.number("drag_scale", Range::non_negative(), m.drag_scale);
  m.exhaust_speed = c.number("exhaust_speed", Range::positive(), m.exhaust_speed);
  m.max_thrust = c.number("max_thrust", Range::positive(), m.max_thrust);
  // Dimensionless: the initial mass is 1.
  m.final_mass = c.number("final_mass", {0.0, 1.0, true, true, "(initial mass 1)"}, m.final_mass);
}

}  // namespace

optim::OcpSpec goddard_spec(int intervals, optim::Transcription transcription, const GoddardModel& model) {
  optim::OcpSpec s = optim::one_phase_spec(intervals, transcription);
  optim::PhaseSpec& p = s.phases[0];
  p.duration_lo = 0.01;
  p.duration_hi = 1.0;
  p.duration_guess = 0.2;
  p.z_lo = vector_of({1.0, 0.0, model.final_mass});
  p.z_hi = vector_of({kInf, kInf, 1.0});
  p.z_scale = vector_of({1.0, 10.0, 1.0});
  p.u_lo = vector_of({0.0});
  p.u_hi = vector_of({model.max_thrust});
  p.u_scale = vector_of({1.0});
  p.c_lo = p.c_hi = p.c_scale = Eigen::VectorXd(0);
  p.jump = Eigen::VectorXd::Zero(3);
  s.initial_lo = s.initial_hi = vector_of({1.0, 0.0, 1.0});
  s.terminal_lo = s.terminal_hi = vector_of({0.0});
  s.terminal_scale = vector_of({1.0});
  s.maximize = true;
  return s;
}

void goddard_guess(int, double tau, double* z, double* u) {
  z[0] = 1.0 + 0.01 * tau;
  z[1] = 0.1 * tau * (1.0 - tau);
  z[2] = 1.0 - 0.4 * tau;
  u[0] = 1.75;
}

const BenchmarkDefinition& goddard_benchmark() {
  // Bench tolerance: the published digits, 1e-4 of 1.01283 on HS 200 intervals.
  static const BenchmarkDefinition definition{
      "goddard", "Goddard", "goddard.yaml", 1e-4, 200, ocp_loader<GoddardModel>(read_goddard, [](const GoddardModel& m) {
        auto spec = [](const GoddardModel& g, int n, optim::Transcription t) { return goddard_spec(n, t, g); };
        return OcpBenchmark<GoddardModel>(m, spec, 0.2, goddard_guess, {{"h", "v", "m"}, {"thrust"}, "h_f"});
      })};
  return definition;
}

}  // namespace ascentopt::problems
