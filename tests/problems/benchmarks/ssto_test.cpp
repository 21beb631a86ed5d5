// Longuski's flat-Earth single-stage-to-orbit minimum-time ascent (Longuski,
// Guzman and Prussing, Optimal Control with Aerospace Applications, 2014,
// pp. 222-226): the vacuum variant's exact solution is
// the linear-tangent law tan(theta) = a + b t; with the reference statement's
// per-component drag the optimum is t_f about 143 s.
#include "problems/benchmarks/ssto.hpp"

#include "optim/collocation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "tests/support/nlp_derivative_check.hpp"
#include "optim/ipopt_solver.hpp"

namespace {
using namespace ascentopt;
namespace check = ascentopt::testing;

struct SstoSolution {
  optim::SolveResult result;
  std::vector<double> t, theta;
};

struct LinearTangentFit {
  double a = 0, b = 0, worst = 0;  // worst |theta - atan(a + b t)|, rad
};

// Least-squares fit of tan(theta) = a + b t over every collocation point.
LinearTangentFit fit_linear_tangent(const SstoSolution& s) {
  const double n = static_cast<double>(s.t.size());
  double st = 0, stt = 0, sy = 0, sty = 0;
  for (std::size_t j = 0; j < s.t.size(); ++j) {
    const double y = std::tan(s.theta[j]);
    st += s.t[j];
    stt += s.t[j] * s.t[j];
    sy += y;
    sty += s.t[j] * y;
  }
  LinearTangentFit f;
  f.b = (n * sty - st * sy) / (n * stt - st * st);
  f.a = (sy - f.b * st) / n;
  for (std::size_t j = 0; j < s.t.size(); ++j)
    f.worst = std::max(f.worst, std::abs(s.theta[j] - std::atan(f.a + f.b * s.t[j])));
  return f;
}

SstoSolution solve_ssto(const problems::SstoParameters& p, int intervals) {
  problems::SstoModel model{p};
  optim::Collocation<problems::SstoModel> nlp(model, problems::ssto_spec(p, intervals, optim::Transcription::hermite_simpson));
  nlp.set_guess({problems::ssto_duration_guess(p)}, problems::ssto_guess(p));
  SstoSolution s;
  s.result = optim::solve_with_ipopt(nlp, optim::IpoptOptions{});
  const auto tr = nlp.trajectory(s.result.x).front();
  for (std::size_t j = 0; j < tr.tau.size(); ++j) {
    s.t.push_back(tr.tau[j] * tr.duration);
    s.theta.push_back(tr.u[j][0]);
  }
  return s;
}

// The NLP's exact gradient, Jacobian and Hessian of the Lagrangian (Jets)
// against central differences at a perturbed guess (the shared check,
// every Hessian column), compared per unit of each variable's relative step
// 1e-6 (1 + |x|) (d g / d x times the variable's magnitude, so the mass and
// range columns, the states spanning 1e-1 to 1e5, do not hide the angle
// columns). The gradient within 1e-6 of its largest entry; each Jacobian
// and Hessian entry within 1e-6 of the largest of one and the entries of
// its row and column (they span 1e-3 to 5e5), the Hessian's plus 4 times
// the round-off of its difference (the altitude at the last point: linear
// defect terms of O(lambda) in its gradient entry, round-off 4e-5 against
// a second derivative of 2e-3; measured error 1/3 of the estimate). The
// truncation error of the 1e-6 relative step is ~1e-9 of an entry. A
// difference above 1e-8 of the same reference must be declared.
TEST(Ssto, DerivativesMatchCentralDifferences) {
  for (bool vacuum : {false, true}) {
    problems::SstoParameters p;
    p.vacuum = vacuum;
    problems::SstoModel model{p};
    optim::Collocation<problems::SstoModel> nlp(model, problems::ssto_spec(p, 4, optim::Transcription::hermite_simpson));
    nlp.set_guess({problems::ssto_duration_guess(p)}, problems::ssto_guess(p));
    Eigen::VectorXd x = nlp.initial_guess();
    for (int i = 0; i < nlp.num_variables(); ++i) x[i] *= 1.0 + 0.01 * std::sin(1.0 + i);  // away from the guess's symmetries
    check::DerivativeCheckOptions o = check::ocp_check_options(nlp, [](int r) { return std::cos(0.3 * r); });
    o.compare = check::CompareIn::step_units;
    o.gradient.of = check::Tolerance::Of::largest_entry;
    check::expect_nlp_derivatives(nlp, x, o, vacuum ? "vacuum" : "with drag");
  }
}

TEST(Ssto, VacuumFollowsTheLinearTangentLaw) {
  problems::SstoParameters p;
  p.vacuum = true;
  const SstoSolution s = solve_ssto(p, 200);
  ASSERT_TRUE(s.result.success) << s.result.status;
  const LinearTangentFit f = fit_linear_tangent(s);
  std::printf("vacuum SSTO: t_f = %.4f s, tan(theta) = %.5f %+.6f t, worst angle residual %.2e rad, %d iterations\n",
              s.t.back(), f.a, f.b, f.worst, s.result.iterations);
  // The continuous optimum is exactly linear-tangent (flat Earth, constant g,
  // no drag); what remains is solver and discretisation noise, measured at
  // 4.3e-6 rad on 200 intervals (4e-7 to 8e-6 from 10 to 400, Ipopt tol
  // 1e-8). 1e-4 rad (0.006 deg) is well above that noise and three orders
  // below the 0.15 rad by which the drag variant departs from the law (next
  // test).
  EXPECT_LT(f.worst, 1e-4);

  // Independent check: the fitted law flown open loop (RK4, 20000 steps) to
  // the collocated t_f reaches the target. The end acceleration is ~1.7 km/s^2
  // (2.1 MN on 1.26 t), so the end state is as sensitive as t_f's
  // discretisation error: the miss in vx measured 17, 1.9, 0.14 and 0.01 m/s on
  // 50, 100, 200 and 400 intervals (order ~3.5). On 200 intervals 1 m/s and
  // 10 m are what that convergence allows with a factor ~5 to spare, and
  // 100 intervals would already fail them.
  const double tf = s.t.back();
  const int steps = 20000;
  const double dt = tf / steps;
  auto f_rhs = [&](double t, const std::array<double, 4>& z) {  // (y, vx, vy, m)
    const double th = std::atan(f.a + f.b * t);
    return std::array<double, 4>{z[2], p.thrust * std::cos(th) / z[3], p.thrust * std::sin(th) / z[3] - p.g0,
                                 -p.mass_flow()};
  };
  std::array<double, 4> z{0.0, 0.0, 0.0, p.initial_mass};
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    auto add = [](const std::array<double, 4>& a, const std::array<double, 4>& b, double c) {
      std::array<double, 4> r{};
      for (int i = 0; i < 4; ++i) r[i] = a[i] + c * b[i];
      return r;
    };
    const auto k1 = f_rhs(t, z);
    const auto k2 = f_rhs(t + dt / 2, add(z, k1, dt / 2));
    const auto k3 = f_rhs(t + dt / 2, add(z, k2, dt / 2));
    const auto k4 = f_rhs(t + dt, add(z, k3, dt));
    for (int i = 0; i < 4; ++i) z[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  std::printf("  law flown open loop: y %.2f m, vx %.4f m/s, vy %.4f m/s\n", z[0], z[1], z[2]);
  EXPECT_NEAR(z[0], p.target_altitude, 10.0);
  EXPECT_NEAR(z[1], p.target_speed, 1.0);
  EXPECT_NEAR(z[2], 0.0, 1.0);
}

TEST(Ssto, DragVariantTakesAbout143Seconds) {
  problems::SstoParameters p;
  const SstoSolution s = solve_ssto(p, 50);
  ASSERT_TRUE(s.result.success) << s.result.status;
  const LinearTangentFit f = fit_linear_tangent(s);
  std::printf("SSTO with drag: t_f = %.4f s, %d iterations, linear-tangent residual %.3f rad\n", s.t.back(),
              s.result.iterations, f.worst);
  // Longuski et al. give "about 143 s" (peer tests hold 5 %, 7 s); measured
  // 143.56 s here (143.58 s at 200 intervals). 1 s is the precision of the
  // published figure.
  EXPECT_NEAR(s.t.back(), 143.0, 1.0);
  // Drag bends the optimal pitch away from the law, so the vacuum test's fit
  // is a real discriminator (measured 0.147 rad).
  EXPECT_GT(f.worst, 0.05);
}

}  // namespace
