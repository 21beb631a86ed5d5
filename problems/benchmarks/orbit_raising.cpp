#include "problems/benchmarks/orbit_raising.hpp"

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

void read_orbit_raising(ConfigMap& c, OrbitRaisingModel& m) {
  c.only_keys({"thrust", "mass_rate", "duration"});
  m.thrust = c.number("thrust", Range::positive(), m.thrust);
  m.mass_rate = c.number("mass_rate", Range::non_negative(), m.mass_rate);
  m.duration = c.number("duration", Range::positive_up_to(100.0), m.duration);
  // Dimensionless: the initial mass is 1 and the spec keeps m >= 0.1.
  if (c.valid("mass_rate") && c.valid("duration") && m.mass_rate * m.duration >= 0.9)
    c.error("mass_rate", fmt::format("mass_rate x duration = {:.4g} would burn below the mass floor 0.1", m.mass_rate * m.duration));
}

}  // namespace

optim::OcpSpec orbit_raising_spec(int intervals, optim::Transcription transcription, const OrbitRaisingModel& model) {
  optim::OcpSpec s = optim::one_phase_spec(intervals, transcription);
  optim::PhaseSpec& p = s.phases[0];
  p.duration_lo = p.duration_hi = p.duration_guess = model.duration;
  p.z_lo = vector_of({0.5, -kInf, -kInf, 0.1, -kInf});
  p.z_hi = vector_of({kInf, kInf, kInf, 1.0, kInf});
  p.z_scale = vector_of({1.0, 1.0, 1.0, 1.0, 1.0});
  p.u_lo = vector_of({-10.0});
  p.u_hi = vector_of({10.0});
  p.u_scale = vector_of({1.0});
  p.c_lo = p.c_hi = p.c_scale = Eigen::VectorXd(0);
  p.jump = Eigen::VectorXd::Zero(5);
  s.initial_lo = s.initial_hi = vector_of({1.0, 0.0, 1.0, 1.0, 0.0});
  s.terminal_lo = s.terminal_hi = vector_of({0.0, 0.0});
  s.terminal_scale = vector_of({1.0, 1.0});
  s.maximize = true;
  return s;
}

void orbit_raising_guess(int, double tau, double* z, double* u) {
  z[0] = 1.0 + 0.5 * tau;
  z[1] = 0.1 * std::sin(3.14159 * tau);
  z[2] = 1.0 / std::sqrt(1.0 + 0.5 * tau);
  z[3] = 1.0 - 0.0749 * 3.32 * tau;
  z[4] = 2.0 * tau;
  // The thrust turning steadily from outward-forward through pi to
  // inward-forward. The angle enters through its sine and cosine only, so
  // each point may sit on any branch; a guess that steps across pi (0.3,
  // then 3.6) left the solve on nearby local optima on three meshes of five
  // (60, 80, 150 intervals: 1.52493 to 1.52511), the ramp on none, in
  // either Hermite-Simpson form (docs/bench.md).
  u[0] = 0.4 + 5.0 * tau;
}

const BenchmarkDefinition& orbit_raising_benchmark() {
  // Bench tolerance: the published digits, 1e-5 of 1.5252777.
  static const BenchmarkDefinition definition{
      "orbit_raising", "orbit raising", "orbit_raising.yaml", 1e-5, 100,
      ocp_loader<OrbitRaisingModel>(read_orbit_raising, [](const OrbitRaisingModel& m) {
        auto spec = [](const OrbitRaisingModel& o, int n, optim::Transcription t) { return orbit_raising_spec(n, t, o); };
        return OcpBenchmark<OrbitRaisingModel>(m, spec, m.duration, orbit_raising_guess,
                                               {{"r", "u", "v", "m", "theta"}, {"phi"}, "r_f"});
      })};
  return definition;
}

}  // namespace ascentopt::problems
