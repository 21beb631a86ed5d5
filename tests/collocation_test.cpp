// The collocation NLP: exact derivatives against finite differences, and the
// published optima of the Goddard rocket (COPS 10) and the orbit-raising
// problem (Bryson and Ho).
#include "optim/collocation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "optim/ipopt_solver.hpp"
#include "problems/benchmark_ocp.hpp"

namespace {
using namespace ascentopt;

// Central differences of the constraints and of the Lagrangian gradient at a
// perturbed guess; relative error 1e-6 of the largest entry (a wrong term
// shows far above it; truncation of a 1e-6 step is ~1e-10 on these smooth models).
template <class Nlp>
void check_derivatives(Nlp& nlp, unsigned seed) {
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  Eigen::VectorXd x = nlp.initial_guess();
  for (int i = 0; i < n; ++i) x[i] += 1e-2 * noise(rng) * (1.0 + std::abs(x[i]));
  const auto& jp = nlp.jacobian_pattern();
  std::vector<double> jv(jp.size());
  nlp.jacobian_values(x.data(), jv.data());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(m, n);
  for (std::size_t e = 0; e < jp.size(); ++e) J(jp.rows[e], jp.cols[e]) += jv[e];
  Eigen::MatrixXd Jfd(m, n);
  Eigen::VectorXd gp(m), gm(m);
  for (int i = 0; i < n; ++i) {
    const double step = 1e-6 * (1.0 + std::abs(x[i]));
    Eigen::VectorXd xp = x, xm = x;
    xp[i] += step;
    xm[i] -= step;
    nlp.constraints(xp.data(), gp.data());
    nlp.constraints(xm.data(), gm.data());
    Jfd.col(i) = (gp - gm) / (2 * step);
  }
  // The objective gradient against differences of the objective.
  Eigen::VectorXd grad(n), grad_fd(n);
  nlp.objective_gradient(x.data(), grad.data());
  for (int i = 0; i < n; ++i) {
    const double step = 1e-6 * (1.0 + std::abs(x[i]));
    Eigen::VectorXd xp = x, xm = x;
    xp[i] += step;
    xm[i] -= step;
    grad_fd[i] = (nlp.objective(xp.data()) - nlp.objective(xm.data())) / (2 * step);
  }
  EXPECT_LT((grad - grad_fd).cwiseAbs().maxCoeff() / std::max(1.0, grad_fd.cwiseAbs().maxCoeff()), 1e-6);
  const double jscale = std::max(1.0, Jfd.cwiseAbs().maxCoeff());
  EXPECT_LT((J - Jfd).cwiseAbs().maxCoeff() / jscale, 1e-6);
  // Every entry the differences see is in the declared sparsity.
  Eigen::MatrixXi declared = Eigen::MatrixXi::Zero(m, n);
  for (std::size_t e = 0; e < jp.size(); ++e) declared(jp.rows[e], jp.cols[e]) = 1;
  for (int r = 0; r < m; ++r)
    for (int c = 0; c < n; ++c)
      if (std::abs(Jfd(r, c)) > 1e-8 * jscale) {
        EXPECT_EQ(declared(r, c), 1) << "row " << r << " col " << c;
      }

  // Hessian of sigma f + lambda' g from differences of its gradient.
  Eigen::VectorXd lambda(m);
  for (int r = 0; r < m; ++r) lambda[r] = noise(rng);
  const double sigma = 0.7;
  auto lagrangian_gradient = [&](const Eigen::VectorXd& xx) {
    Eigen::VectorXd grad(n);
    nlp.objective_gradient(xx.data(), grad.data());
    grad *= sigma;
    std::vector<double> v(jp.size());
    nlp.jacobian_values(xx.data(), v.data());
    for (std::size_t e = 0; e < jp.size(); ++e) grad[jp.cols[e]] += lambda[jp.rows[e]] * v[e];
    return grad;
  };
  const auto& hp = nlp.hessian_pattern();
  std::vector<double> hv(hp.size());
  nlp.hessian_values(x.data(), sigma, lambda.data(), hv.data());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t e = 0; e < hp.size(); ++e) {
    EXPECT_GE(hp.rows[e], hp.cols[e]);
    H(hp.rows[e], hp.cols[e]) += hv[e];
    if (hp.rows[e] != hp.cols[e]) H(hp.cols[e], hp.rows[e]) += hv[e];
  }
  Eigen::MatrixXd Hfd(n, n);
  for (int i = 0; i < n; ++i) {
    const double step = 1e-6 * (1.0 + std::abs(x[i]));
    Eigen::VectorXd xp = x, xm = x;
    xp[i] += step;
    xm[i] -= step;
    Hfd.col(i) = (lagrangian_gradient(xp) - lagrangian_gradient(xm)) / (2 * step);
  }
  const double hscale = std::max(1.0, Hfd.cwiseAbs().maxCoeff());
  EXPECT_LT((H - Hfd).cwiseAbs().maxCoeff() / hscale, 1e-6);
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

TEST(CollocationMesh, RejectsAMeshThatDoesNotSpanThePhase) {
  problems::GoddardModel model;
  for (const std::vector<double>& mesh : {std::vector<double>{0.0, 0.5, 1.0}, std::vector<double>{0.0, 0.5, 0.4, 0.9, 1.0},
                                          std::vector<double>{0.1, 0.3, 0.5, 0.7, 1.0}}) {
    optim::OcpSpec spec = problems::goddard_spec(4, optim::Transcription::hermite_simpson);
    spec.phases[0].mesh = mesh;
    EXPECT_THROW((optim::Collocation<problems::GoddardModel>(model, spec)), std::invalid_argument);
  }
}

TEST(Benchmarks, OrbitRaisingOnAGradedMesh) {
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

TEST(Benchmarks, GoddardMaximumAltitude) {
  // COPS 10: optimum about 1.01283 (finer meshes 1.012836); 1e-4, the
  // published digits, with Hermite-Simpson on 200 intervals.
  problems::GoddardModel model;
  optim::Collocation<problems::GoddardModel> nlp(model, problems::goddard_spec(200, optim::Transcription::hermite_simpson));
  nlp.set_guess({0.2}, problems::goddard_guess);
  optim::IpoptOptions opt;
  const optim::SolveResult r = optim::solve_with_ipopt(nlp, opt);
  ASSERT_TRUE(r.success) << r.status;
  const double hf = -r.objective;
  std::printf("Goddard: h_f = %.7f, %d iterations, %.3f s (eval %.3f s)\n", hf, r.iterations, r.wall_seconds, r.eval_seconds);
  EXPECT_NEAR(hf, 1.01283, 1e-4);
  EXPECT_LT(r.max_violation, 1e-6);
}

TEST(Benchmarks, OrbitRaisingMaximumRadius) {
  // Bryson and Ho: r(t_f) = 1.5252777; within 1e-5.
  problems::OrbitRaisingModel model;
  optim::Collocation<problems::OrbitRaisingModel> nlp(model, problems::orbit_raising_spec(100, optim::Transcription::hermite_simpson));
  nlp.set_guess({3.32}, problems::orbit_raising_guess);
  const optim::SolveResult r = optim::solve_with_ipopt(nlp, optim::IpoptOptions{});
  ASSERT_TRUE(r.success) << r.status;
  const double rf = -r.objective;
  std::printf("orbit raising: r_f = %.8f, %d iterations, %.3f s\n", rf, r.iterations, r.wall_seconds);
  EXPECT_NEAR(rf, 1.5252777, 1e-5);
}

}  // namespace
