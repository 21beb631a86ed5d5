// Direct multiple shooting (optim/shooting.hpp): the sensitivities against
// central differences, the adaptive sensitivities against a fine fixed-step
// flight, and the published orbit-raising optimum (Bryson and Ho).
#include "optim/collocation.hpp"
#include "optim/shooting.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "tests/support/nlp_derivative_check.hpp"
#include "optim/ipopt_solver.hpp"
#include "problems/benchmarks/orbit_raising.hpp"

namespace {
using namespace ascentopt;
namespace check = ascentopt::testing;
using Shooting = optim::MultipleShooting<problems::OrbitRaisingModel>;

optim::ShootingOptions fixed_steps(int per_segment) {
  optim::ShootingOptions o;
  o.integrator.method = core::IntegrationMethod::fixed_step;
  o.integrator.fixed_step = 1.0 / per_segment;
  return o;
}

Eigen::VectorXd perturbed_guess(Shooting& nlp, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  Eigen::VectorXd x = nlp.initial_guess();
  for (int i = 0; i < x.size(); ++i) x[i] += 1e-2 * noise(rng) * (1.0 + std::abs(x[i]));
  return x;
}

Eigen::MatrixXd dense_jacobian(Shooting& nlp, const Eigen::VectorXd& x) {
  const auto& jp = nlp.jacobian_pattern();
  std::vector<double> jv(jp.size());
  nlp.jacobian_values(x.data(), jv.data());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(nlp.num_constraints(), nlp.num_variables());
  for (std::size_t e = 0; e < jp.size(); ++e) J(jp.rows[e], jp.cols[e]) += jv[e];
  return J;
}

// The Jacobian and the objective gradient at x against central differences
// (the shared check; shooting has no exact Hessian), relative steps 1e-6
// (1 + |x|), in the model's units: the Jacobian within 1e-6 of its largest
// entry (or of one), the gradient within 1e-8 absolute; the declared
// sparsity covering every difference above 1e-9 of the Jacobian's
// reference.
void check_first_derivatives(Shooting& nlp, const Eigen::VectorXd& x) {
  check::DerivativeCheckOptions o;
  o.gradient = {1e-8, check::Tolerance::Of::one};
  o.jacobian_sparsity = 1e-9;
  check::name_ocp_layout(nlp, o);
  check::expect_nlp_derivatives(nlp, x, o);
}

TEST(MultipleShooting, FixedStepSensitivitiesAreTheExactDerivativeOfTheFlow) {
  // With a fixed step sequence the variational equations integrated on the
  // same RK4 steps are the exact derivative of the discrete flow map, so
  // central differences (step 1e-6, truncation ~1e-12, round-off ~1e-10)
  // must agree to 1e-6 relative, far above both.
  problems::OrbitRaisingModel model;
  Shooting nlp(model, problems::orbit_raising_spec(5, optim::Transcription::multiple_shooting), fixed_steps(20));
  nlp.set_guess({3.32}, problems::orbit_raising_guess);
  check_first_derivatives(nlp, perturbed_guess(nlp, 3));
  EXPECT_FALSE(nlp.has_exact_hessian());
}

TEST(MultipleShooting, UnequalSegmentsRateBoundsAndSmoothingHaveExactDerivatives) {
  // The shared layout gives shooting what collocation has: segments on a
  // graded mesh (each flown over its own width of the phase), control-rate
  // rows and the smoothing penalty; the same central-difference check.
  problems::OrbitRaisingModel model;
  optim::OcpSpec spec = problems::orbit_raising_spec(5, optim::Transcription::multiple_shooting);
  spec.phases[0].mesh = {0.0, 0.05, 0.15, 0.4, 0.7, 1.0};
  spec.phases[0].u_rate_max = Eigen::VectorXd::Constant(1, 2.0);
  spec.phases[0].control_smoothing = Eigen::VectorXd::Constant(1, 0.1);
  Shooting nlp(model, spec, fixed_steps(20));
  constexpr int NZ = problems::OrbitRaisingModel::NX + problems::OrbitRaisingModel::NQ;
  EXPECT_EQ(nlp.num_constraints(), 5 * NZ + problems::OrbitRaisingModel::NT + 2 * 5);  // defects, terminal, rate rows
  EXPECT_DOUBLE_EQ(nlp.tau(0, 2), 0.15);
  nlp.set_guess({3.32}, problems::orbit_raising_guess);
  check_first_derivatives(nlp, perturbed_guess(nlp, 5));
}

TEST(MultipleShooting, AdaptiveSensitivitiesMatchAFineFixedStepFlight) {
  // Both approximate the derivative of the continuous flow: the adaptive one
  // at relative tolerance 1e-10, RK4 with 2000 steps per segment to ~1e-13.
  // 1e-7 of the largest entry leaves room for the adaptive error.
  problems::OrbitRaisingModel model;
  Shooting adaptive(model, problems::orbit_raising_spec(5, optim::Transcription::multiple_shooting));
  Shooting fine(model, problems::orbit_raising_spec(5, optim::Transcription::multiple_shooting), fixed_steps(2000));
  adaptive.set_guess({3.32}, problems::orbit_raising_guess);
  fine.set_guess({3.32}, problems::orbit_raising_guess);
  const Eigen::VectorXd x = perturbed_guess(adaptive, 7);
  const Eigen::MatrixXd Ja = dense_jacobian(adaptive, x), Jf = dense_jacobian(fine, x);
  EXPECT_LT((Ja - Jf).cwiseAbs().maxCoeff() / Jf.cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_GT(adaptive.last_stats().rhs_evaluations, 0);
  EXPECT_LT(adaptive.last_stats().rhs_evaluations, fine.last_stats().rhs_evaluations);
}

TEST(MultipleShooting, OrbitRaisingMaximumRadius) {
  // Bryson and Ho: r(t_f) = 1.5252777. Shooting integrates the dynamics to
  // 1e-10; what remains is the piecewise-linear control on 40 segments, an
  // O(h^2) loss of the objective: 1e-4 absolute. The guess sweeps the thrust
  // angle linearly; from the collocation tests' two-valued guess the
  // quasi-Newton shooting solve stops in the 1.5189 local optimum.
  problems::OrbitRaisingModel model;
  Shooting nlp(model, problems::orbit_raising_spec(40, optim::Transcription::multiple_shooting));
  nlp.set_guess({3.32}, [](int p, double tau, double* z, double* u) {
    problems::orbit_raising_guess(p, tau, z, u);
    u[0] = 0.3 + 4.0 * tau;
  });
  const optim::SolveResult r = optim::solve_with_ipopt(nlp, optim::IpoptOptions{});
  ASSERT_TRUE(r.success) << r.status;
  const double rf = -r.objective;
  std::printf("orbit raising by multiple shooting: r_f = %.8f, %d iterations, %.3f s (eval %.3f s)\n", rf, r.iterations,
              r.wall_seconds, r.eval_seconds);
  EXPECT_NEAR(rf, 1.5252777, 1e-4);
  EXPECT_LE(rf, 1.5252777 + 1e-6);  // a control parameterisation can only lose
  EXPECT_LT(r.max_violation, 1e-6);
}

TEST(MultipleShooting, ControlRateBoundHoldsAtEveryNodeAndCannotGain) {
  // The free 40-segment optimum's steepest thrust-angle rate, halved, as a
  // bound: every pair of nodes meets it (to the constraint tolerance) and
  // the radius cannot grow.
  problems::OrbitRaisingModel model;
  auto solve = [&](double rate_max) {
    optim::OcpSpec spec = problems::orbit_raising_spec(40, optim::Transcription::multiple_shooting);
    if (rate_max > 0.0) spec.phases[0].u_rate_max = Eigen::VectorXd::Constant(1, rate_max);
    Shooting nlp(model, spec);
    nlp.set_guess({3.32}, [](int p, double tau, double* z, double* u) {
      problems::orbit_raising_guess(p, tau, z, u);
      u[0] = 0.3 + 4.0 * tau;
    });
    const optim::SolveResult r = optim::solve_with_ipopt(nlp, optim::IpoptOptions{});
    EXPECT_TRUE(r.success) << r.status;
    const optim::PhaseTrajectory tr = nlp.trajectory(r.x).front();
    double peak = 0.0;
    for (std::size_t j = 0; j + 1 < tr.u.size(); ++j)
      peak = std::max(peak, std::abs(tr.u[j + 1][0] - tr.u[j][0]) / ((tr.tau[j + 1] - tr.tau[j]) * tr.duration));
    return std::pair{-r.objective, peak};
  };
  const auto [free_rf, free_peak] = solve(0.0);
  ASSERT_GT(free_peak, 0.0);
  const auto [bounded_rf, bounded_peak] = solve(0.5 * free_peak);
  std::printf("orbit raising, shooting: free r_f %.7f (peak rate %.4f), rate-bounded r_f %.7f (peak %.4f)\n", free_rf,
              free_peak, bounded_rf, bounded_peak);
  EXPECT_LE(bounded_peak, 0.5 * free_peak * (1.0 + 1e-6));
  EXPECT_LE(bounded_rf, free_rf + 1e-8);
}

TEST(MultipleShooting, CollocationSpecIsRefused) {
  problems::OrbitRaisingModel model;
  EXPECT_THROW(optim::Collocation<problems::OrbitRaisingModel>(
                   model, problems::orbit_raising_spec(5, optim::Transcription::multiple_shooting)),
               std::invalid_argument);
}

}  // namespace
