// The collocation NLP: exact derivatives against finite differences, and
// unequal meshes (the published optimum of the orbit-raising problem on a
// graded mesh). The benchmarks' own optima: tests/problems/benchmarks/.
#include "optim/collocation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/support/nlp_derivative_check.hpp"
#include "optim/ipopt_solver.hpp"
#include "problems/benchmarks/goddard.hpp"
#include "problems/benchmarks/orbit_raising.hpp"

namespace {
using namespace ascentopt;
namespace check = ascentopt::testing;

// The shared check (tests/nlp_derivative_check.hpp) at a perturbed guess,
// relative steps 1e-6 (1 + |x|), in the model's units: the gradient from
// differences of the objective within 1e-6 of its largest entry (or of
// one); the Jacobian of the constraints and the Hessian of 0.7 f + lambda' g
// (lambda normal; differences of the exact gradient and Jacobian, every
// column) with each entry within 1e-6 of the largest of one and the entries
// of its row and column (Goddard's drag exp(500 (1 - h)) puts 8e11 in the
// altitude entries and O(1) elsewhere; one bound for all would hide any
// error elsewhere), the Hessian's plus 4 times the estimated round-off of
// its difference (nlp_derivative_check.hpp). A wrong term shows far above
// it; the truncation of a
// 2e-6 step on exp(500 h) is (500 h)^2 / 6 = 2e-7 of the entry, 5 times
// below, 1e-10 on the smoother models. A difference above 1e-8 of the same
// reference must be declared.
template <class Model>
void check_derivatives(optim::Collocation<Model>& nlp, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  Eigen::VectorXd x = nlp.initial_guess();
  for (int i = 0; i < nlp.num_variables(); ++i) x[i] += 1e-2 * noise(rng) * (1.0 + std::abs(x[i]));
  // Relative steps 1e-6, model units.
  const check::DerivativeCheckOptions o = check::ocp_check_options(nlp, [&](int) { return noise(rng); });
  check::expect_nlp_derivatives(nlp, x, o);
}

TEST(CollocationDerivatives, GoddardHermiteSimpsonAndTrapezoid) {
  for (auto tr : {optim::Transcription::hermite_simpson, optim::Transcription::trapezoidal}) {
    problems::GoddardModel model;
    optim::Collocation<problems::GoddardModel> nlp(model, problems::goddard_spec(6, tr));
    nlp.set_guess({0.2}, problems::goddard_guess);
    check_derivatives(nlp, 3);
  }
}

TEST(CollocationDerivatives, OrbitRaising) {
  problems::OrbitRaisingModel model;
  optim::Collocation<problems::OrbitRaisingModel> nlp(model, problems::orbit_raising_spec(5, optim::Transcription::hermite_simpson));
  nlp.set_guess({3.32}, problems::orbit_raising_guess);
  check_derivatives(nlp, 5);
}

TEST(CollocationDerivatives, UnequalMeshControlSmoothingAndRateBounds) {
  // Interval widths enter every defect row and the duration derivatives;
  // the smoothing penalty adds couplings between neighbouring controls.
  for (auto tr : {optim::Transcription::hermite_simpson, optim::Transcription::trapezoidal}) {
    problems::GoddardModel model;
    optim::OcpSpec spec = problems::goddard_spec(5, tr);
    spec.phases[0].mesh = {0.0, 0.1, 0.15, 0.5, 0.8, 1.0};
    spec.phases[0].control_smoothing = Eigen::VectorXd::Constant(1, 0.3);
    spec.phases[0].u_rate_max = Eigen::VectorXd::Constant(1, 5.0);  // rows linear in u and T
    optim::Collocation<problems::GoddardModel> nlp(model, spec);
    const bool hs = tr == optim::Transcription::hermite_simpson;
    EXPECT_DOUBLE_EQ(nlp.tau(0, 2), hs ? 0.1 : 0.15);  // HS: node, midpoint, node, ...
    if (hs) {
      EXPECT_DOUBLE_EQ(nlp.tau(0, 3), 0.125);
    }
    nlp.set_guess({0.2}, problems::goddard_guess);
    check_derivatives(nlp, 7);
  }
}

TEST(CollocationDerivatives, LinearTermsInTheFirstPointsState) {
  // A free liftoff mass enters the terminal floor and the payload objective
  // linearly (OcpSpec::terminal_per_initial_state, objective_per_initial_state):
  // their Jacobian and gradient entries sit in the first point's columns.
  for (auto tr : {optim::Transcription::hermite_simpson, optim::Transcription::trapezoidal}) {
    problems::GoddardModel model;
    optim::OcpSpec spec = problems::goddard_spec(4, tr);
    spec.terminal_per_initial_state = Eigen::MatrixXd::Zero(1, 3);
    spec.terminal_per_initial_state(0, 2) = -0.7;
    spec.terminal_per_initial_state(0, 0) = 0.3;
    spec.objective_per_initial_state = Eigen::Vector3d(0.0, 0.25, -1.5);
    optim::Collocation<problems::GoddardModel> nlp(model, spec);
    nlp.set_guess({0.2}, problems::goddard_guess);
    check_derivatives(nlp, 11);

    // The values: each term moves its row and the objective by exactly its
    // coefficient times the first point's state (maximised: the sign flips).
    optim::Collocation<problems::GoddardModel> plain(model, problems::goddard_spec(4, tr));
    plain.set_guess({0.2}, problems::goddard_guess);
    const Eigen::VectorXd x = nlp.initial_guess();
    Eigen::VectorXd g(nlp.num_constraints()), g0(plain.num_constraints());
    nlp.constraints(x.data(), g.data());
    plain.constraints(x.data(), g0.data());
    const int t = nlp.num_constraints() - 1;  // Goddard has no rate rows: its terminal row is the last
    const double h0 = x[nlp.var(0, 0, 0)], m0 = x[nlp.var(0, 0, 2)], v0 = x[nlp.var(0, 0, 1)];
    EXPECT_NEAR(g[t] - g0[t], 0.3 * h0 - 0.7 * m0, 1e-12);
    const double sign = spec.maximize ? -1.0 : 1.0;
    EXPECT_NEAR(nlp.objective(x.data()) - plain.objective(x.data()), sign * (0.25 * v0 - 1.5 * m0), 1e-12);
  }
  problems::GoddardModel model;
  optim::OcpSpec bad = problems::goddard_spec(4, optim::Transcription::hermite_simpson);
  bad.terminal_per_initial_state = Eigen::MatrixXd::Zero(2, 3);
  EXPECT_THROW((optim::Collocation<problems::GoddardModel>(model, bad)), std::invalid_argument);
}

TEST(CollocationMesh, RejectsAMeshThatDoesNotSpanThePhase) {
  problems::GoddardModel model;
  for (const std::vector<double>& mesh : {std::vector<double>{0.0, 0.5, 1.0}, std::vector<double>{0.0, 0.5, 0.4, 0.9, 1.0},
                                          std::vector<double>{0.1, 0.3, 0.5, 0.7, 1.0}}) {
    optim::OcpSpec spec = problems::goddard_spec(4, optim::Transcription::hermite_simpson);
    spec.phases[0].mesh = mesh;
    EXPECT_THROW((optim::Collocation<problems::GoddardModel>(model, spec)), std::invalid_argument);
  }
}

TEST(CollocationMesh, OrbitRaisingOnAGradedMesh) {
  // The same optimum (1.5252777, 1e-5) from 60 intervals graded towards the
  // end, where the thrust swings round: unequal intervals are exact, not an
  // approximation of the uniform mesh.
  problems::OrbitRaisingModel model;
  optim::OcpSpec spec = problems::orbit_raising_spec(60, optim::Transcription::hermite_simpson);
  for (int k = 0; k <= 60; ++k) spec.phases[0].mesh.push_back(std::sin(0.5 * 3.14159265358979 * k / 60.0));
  spec.phases[0].mesh.back() = 1.0;
  optim::Collocation<problems::OrbitRaisingModel> nlp(model, spec);
  nlp.set_guess({3.32}, problems::orbit_raising_guess);
  const optim::SolveResult r = optim::solve_with_ipopt(nlp, optim::IpoptOptions{});
  ASSERT_TRUE(r.success) << r.status;
  EXPECT_NEAR(-r.objective, 1.5252777, 1e-5);
}

}  // namespace
