// The collocation NLP: exact derivatives against finite differences, and
// unequal meshes (the published optimum of the orbit-raising problem on a
// graded mesh). The benchmarks' own optima: tests/problems/benchmarks/.
#include "optim/collocation.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <random>

#include "tests/support/nlp_derivative_check.hpp"
#include "optim/ipopt_solver.hpp"
#include "problems/benchmarks/goddard.hpp"
#include "problems/benchmarks/orbit_raising.hpp"

namespace {
using namespace ascentopt;
namespace check = ascentopt::testing;

constexpr std::array kCollocations = {optim::Transcription::hermite_simpson, optim::Transcription::hermite_simpson_compressed,
                                      optim::Transcription::trapezoidal};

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
  // Relative steps 1e-6, model units; 1e-7 for compressed Hermite-Simpson,
  // whose midpoint drag is exp(500 (1 - h_m)) with h_m itself a function of
  // the nodes' rates, so the composed rows' third derivatives (the
  // differences' truncation) are larger: at 1e-6 the worst Goddard entries
  // reach 1.02 to 6.6 times the bound, and they fall 11-fold at 3e-7 (as
  // the step squared: truncation, not a wrong term).
  check::DerivativeCheckOptions o = check::ocp_check_options(nlp, [&](int) { return noise(rng); });
  if (nlp.spec().transcription == optim::Transcription::hermite_simpson_compressed) o.value_step = o.derivative_step = 1e-7;
  check::expect_nlp_derivatives(nlp, x, o, optim::transcription_name(nlp.spec().transcription));
}

TEST(CollocationDerivatives, GoddardHermiteSimpsonAndTrapezoid) {
  for (auto tr : kCollocations) {
    problems::GoddardModel model;
    optim::Collocation<problems::GoddardModel> nlp(model, problems::goddard_spec(6, tr));
    nlp.set_guess({0.2}, problems::goddard_guess);
    check_derivatives(nlp, 3);
  }
}

TEST(CollocationDerivatives, OrbitRaising) {
  for (auto tr : {optim::Transcription::hermite_simpson, optim::Transcription::hermite_simpson_compressed}) {
    problems::OrbitRaisingModel model;
    optim::Collocation<problems::OrbitRaisingModel> nlp(model, problems::orbit_raising_spec(5, tr));
    nlp.set_guess({3.32}, problems::orbit_raising_guess);
    check_derivatives(nlp, 5);
  }
}

TEST(CollocationDerivatives, UnequalMeshControlSmoothingAndRateBounds) {
  // Interval widths enter every defect row and the duration derivatives;
  // the smoothing penalty adds couplings between neighbouring controls.
  for (auto tr : kCollocations) {
    problems::GoddardModel model;
    optim::OcpSpec spec = problems::goddard_spec(5, tr);
    spec.phases[0].mesh = {0.0, 0.1, 0.15, 0.5, 0.8, 1.0};
    spec.phases[0].control_smoothing = Eigen::VectorXd::Constant(1, 0.3);
    spec.phases[0].u_rate_max = Eigen::VectorXd::Constant(1, 5.0);  // rows linear in u and T
    optim::Collocation<problems::GoddardModel> nlp(model, spec);
    const bool hs = optim::is_hermite_simpson(tr);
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
  for (auto tr : kCollocations) {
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

TEST(CollocationDerivatives, StaticParametersInJumpsTerminalObjectiveAndLinearRows) {
  // A design variable (a stage's propellant load) enters the phase jump,
  // the terminal floor, the objective and linear rows (the liftoff mass,
  // a depletion-ended phase's length), all linearly: two Goddard phases
  // joined by a jump in the mass, two parameters.
  for (auto tr : kCollocations) {
    problems::GoddardModel model;
    optim::OcpSpec spec = problems::goddard_spec(3, tr);
    spec.phases.push_back(spec.phases[0]);
    spec.phases[1].jump = Eigen::Vector3d(0.0, 0.0, -0.01);
    spec.phases[1].jump_per_parameter = Eigen::MatrixXd::Zero(3, 2);
    spec.phases[1].jump_per_parameter(2, 0) = -0.5;
    spec.phases[1].jump_per_parameter(1, 1) = 0.2;
    spec.parameter_lo = Eigen::Vector2d(0.0, -1.0);
    spec.parameter_hi = Eigen::Vector2d(1.0, 1.0);
    spec.parameter_scale = Eigen::Vector2d(2.0, 1.0);
    spec.parameter_guess = Eigen::Vector2d(0.3, -0.2);
    spec.terminal_per_parameter = Eigen::MatrixXd::Zero(1, 2);
    spec.terminal_per_parameter(0, 1) = 0.9;
    spec.objective_per_parameter = Eigen::Vector2d(-0.4, 0.0);
    optim::LinearRow mass;
    mass.terms = {{optim::LinearTerm::Of::initial_state, 2, 1.0}, {optim::LinearTerm::Of::parameter, 0, -0.1}};
    mass.lo = mass.hi = 0.97;
    optim::LinearRow length;
    length.terms = {{optim::LinearTerm::Of::duration, 1, 1.0}, {optim::LinearTerm::Of::parameter, 1, -0.05}};
    length.lo = -1e20;
    length.hi = 0.3;
    spec.linear_rows = {mass, length};
    optim::Collocation<problems::GoddardModel> nlp(model, spec);
    nlp.set_guess({0.1, 0.1}, problems::goddard_guess);
    ASSERT_EQ(nlp.parameters(), 2);
    EXPECT_EQ(nlp.initial_guess()[nlp.parameter_var(0)], 0.3);
    check_derivatives(nlp, 13);

    // The rows' values at the guess, by hand.
    Eigen::VectorXd x = nlp.initial_guess();
    x[nlp.parameter_var(0)] = 0.6;
    x[nlp.parameter_var(1)] = 0.5;
    Eigen::VectorXd g(nlp.num_constraints());
    nlp.constraints(x.data(), g.data());
    const int m = nlp.num_constraints();
    EXPECT_NEAR(g[m - 2], x[nlp.var(0, 0, 2)] - 0.06, 1e-15);
    EXPECT_NEAR(g[m - 1], x[nlp.duration_var(1)] - 0.025, 1e-15);
    const int end0 = nlp.points(0) - 1;
    Eigen::VectorXd xl, xu, gl, gu;
    nlp.bounds(xl, xu, gl, gu);
    EXPECT_EQ(gl[m - 2], 0.97);
    EXPECT_EQ(gu[m - 1], 0.3);
    EXPECT_EQ(xu[nlp.parameter_var(1)], 1.0);
    // The mass linkage row: z_start - z_end - J p = jump.
    int link = -1;
    for (int r = 0; r < m; ++r)
      if (gl[r] == -0.01 && gu[r] == -0.01) link = r;
    ASSERT_GE(link, 0);
    EXPECT_NEAR(g[link], x[nlp.var(1, 0, 2)] - x[nlp.var(0, end0, 2)] + 0.5 * 0.6, 1e-15);
  }
}

// Two rocket stages in field-free space (no gravity, no drag): speed and
// mass, the stage's rated flow and exhaust speed per phase, the speed at
// burnout maximised. The propellant loads are the static parameters.
struct FieldFreeTwoStage {
  static constexpr int NX = 2, NQ = 0, NU = 1, NC = 0, NT = 1;
  std::array<double, 2> exhaust_speed{}, mass_flow{};
  template <class T>
  void rates(int phase, const T* x, const T*, T* dx, T*) const {
    const auto p = static_cast<std::size_t>(phase);
    dx[0] = mass_flow[p] * exhaust_speed[p] / x[1];
    dx[1] = T(-mass_flow[p]);
  }
  template <class T>
  void path(int, const T*, const T*, T*) const {}
  template <class T>
  void terminal(const T* z, T* psi) const {
    psi[0] = z[1];
  }
  template <class T>
  T objective(const T* z) const {
    return z[0];
  }
};

struct StagingOptimum {
  double p1, p2, delta_v;
};

// liftoff mass m0, payload P, structural ratios eps (inert over inert plus
// propellant), exhaust speeds c; the loads trade at fixed m0.
StagingOptimum solve_field_free_staging(double m0, double payload, std::array<double, 2> eps, std::array<double, 2> c) {
  FieldFreeTwoStage model;
  model.exhaust_speed = c;
  model.mass_flow = {500.0, 100.0};
  const double r1 = eps[0] / (1 - eps[0]), r2 = eps[1] / (1 - eps[1]);
  optim::OcpSpec spec;
  spec.transcription = optim::Transcription::hermite_simpson;
  for (int k = 0; k < 2; ++k) {
    optim::PhaseSpec ph;
    ph.intervals = 40;
    ph.duration_lo = 0.0;
    ph.duration_hi = 1e4;
    ph.duration_scale = 1e-2;
    ph.z_lo = Eigen::Vector2d(-1e20, 1.0);
    ph.z_hi = Eigen::Vector2d(1e20, m0);
    ph.z_scale = Eigen::Vector2d(1e-3, 1.0 / m0);
    ph.u_lo = ph.u_hi = Eigen::VectorXd::Zero(1);
    ph.u_scale = Eigen::VectorXd::Ones(1);
    spec.phases.push_back(ph);
  }
  // Into stage 2: the mass at stage 1's burnout (m0 - mdot1 T1) less its
  // inert mass r1 p1 and what it did not burn, p1 - mdot1 T1.
  spec.phases[1].jump = Eigen::Vector2d::Zero();
  spec.phases[1].jump_per_previous_duration = Eigen::Vector2d(0.0, model.mass_flow[0]);
  spec.phases[1].jump_per_parameter = Eigen::MatrixXd::Zero(2, 2);
  spec.phases[1].jump_per_parameter(1, 0) = -(1.0 + r1);
  spec.initial_lo = spec.initial_hi = Eigen::Vector2d(0.0, m0);
  spec.terminal_lo = Eigen::VectorXd::Constant(1, payload);
  spec.terminal_hi = Eigen::VectorXd::Constant(1, 1e20);
  spec.terminal_scale = Eigen::VectorXd::Constant(1, 1.0 / m0);
  spec.objective_scale = 1e-3;
  spec.parameter_lo = Eigen::Vector2d(1e3, 1e3);
  spec.parameter_hi = Eigen::Vector2d(m0, m0);
  spec.parameter_scale = Eigen::Vector2d(1.0 / m0, 1.0 / m0);
  const double p1 = 0.7 * (m0 - payload) / (1 + r1), p2 = ((m0 - payload) - (1 + r1) * p1) / (1 + r2);
  spec.parameter_guess = Eigen::Vector2d(p1, p2);
  using Of = optim::LinearTerm::Of;
  for (int k = 0; k < 2; ++k) {  // each stage burns its load: T_k = p_k / mdot_k
    optim::LinearRow burn;
    burn.terms = {{Of::duration, k, 1.0}, {Of::parameter, k, -1.0 / model.mass_flow[static_cast<std::size_t>(k)]}};
    burn.scale = 1e-2;
    spec.linear_rows.push_back(burn);
  }
  optim::LinearRow liftoff;  // m0 = payload + both stages, loaded
  liftoff.terms = {{Of::initial_state, 1, 1.0}, {Of::parameter, 0, -(1 + r1)}, {Of::parameter, 1, -(1 + r2)}};
  liftoff.lo = liftoff.hi = payload;
  liftoff.scale = 1.0 / m0;
  spec.linear_rows.push_back(liftoff);
  optim::Collocation<FieldFreeTwoStage> nlp(model, spec);
  const double t1 = p1 / model.mass_flow[0], t2 = p2 / model.mass_flow[1];
  nlp.set_guess({t1, t2}, [&](int phase, double tau, double* z, double* u) {
    const double start = phase == 0 ? m0 : m0 - (1 + r1) * p1;
    z[0] = 1000.0 * (phase + tau);
    z[1] = start - tau * (phase == 0 ? p1 : p2);
    u[0] = 0.0;
  });
  const optim::SolveResult r = optim::solve_with_ipopt(nlp, optim::IpoptOptions{});
  EXPECT_TRUE(r.success) << r.status;
  const Eigen::VectorXd p = nlp.parameter_values(r.x);
  return {p[0], p[1], -r.objective};
}

// The classical closed form: delta-v = sum c_k ln R_k, R_k the stage's mass
// ratio; at the optimum R_k = (c_k eta - 1) / (c_k eps_k eta) for one
// Lagrange multiplier eta (equal c and eps: equal mass ratios).
TEST(StaticParameters, OptimalStagingMatchesTheLagrangeMultiplierSolution) {
  const double m0 = 1e5, payload = 2000.0;
  for (const auto& [eps, c] : {std::pair{std::array{0.1, 0.1}, std::array{3000.0, 3000.0}},
                               std::pair{std::array{0.08, 0.12}, std::array{2800.0, 4400.0}}}) {
    const StagingOptimum o = solve_field_free_staging(m0, payload, eps, c);
    const double r1 = eps[0] / (1 - eps[0]);
    const double stage2_start = m0 - (1 + r1) * o.p1;
    const double R1 = m0 / (m0 - o.p1), R2 = stage2_start / (stage2_start - o.p2);
    // The transcription integrates dv = c dm / m; its speed is the rocket
    // equation's to the collocation error (1e-9 of it on 40 intervals).
    EXPECT_NEAR(o.delta_v, c[0] * std::log(R1) + c[1] * std::log(R2), 1e-6 * o.delta_v);
    const double eta = 1.0 / (c[0] * (1.0 - eps[0] * R1));
    const double R2_lagrange = (c[1] * eta - 1.0) / (c[1] * eps[1] * eta);
    std::printf("eps %.2f/%.2f c %.0f/%.0f: R1 %.9f R2 %.9f (Lagrange %.9f), dv %.6f m/s\n", eps[0], eps[1], c[0], c[1], R1,
                R2, R2_lagrange, o.delta_v);
    EXPECT_NEAR(R2, R2_lagrange, 1e-6 * R2_lagrange);
    if (eps[0] == eps[1] && c[0] == c[1]) {
      EXPECT_NEAR(R1, R2, 1e-6 * R1);
    }
    // And against a direct search of the closed form over the split: the
    // loads to 1e-6 of the vehicle.
    auto delta_v = [&](double p1) {
      const double r2 = eps[1] / (1 - eps[1]);
      const double p2 = ((m0 - payload) - (1 + r1) * p1) / (1 + r2);
      const double s2 = m0 - (1 + r1) * p1;
      return c[0] * std::log(m0 / (m0 - p1)) + c[1] * std::log(s2 / (s2 - p2));
    };
    double lo = 1e3, hi = (m0 - payload) / (1 + r1) - 1e3;
    for (int k = 0; k < 200; ++k) {
      const double a = lo + (hi - lo) * 0.381966, b = hi - (hi - lo) * 0.381966;
      (delta_v(a) < delta_v(b) ? lo : hi) = delta_v(a) < delta_v(b) ? a : b;
    }
    EXPECT_NEAR(o.p1, 0.5 * (lo + hi), 1e-6 * m0);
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

TEST(CollocationPassengers, AQuadratureNothingReadsIsIntegratedAfterTheSolve) {
  // Orbit raising's polar angle theta (z[4]) is read by neither the
  // objective nor the terminal rows. Declared a passenger it is no variable
  // and has no rows (60 intervals: 121 or 61 points fewer of each), the solve
  // reaches the same optimum, and trajectory() reports theta integrated by
  // the transcription's own rule: at every point the value the defect rows
  // imposed on the state, to the agreement of the two solves (tol 1e-10;
  // theta moves with the controls at O(1): bound 1e-8 rad, measured 9e-16
  // to 6e-14), in all three collocation forms.
  for (auto tr : kCollocations) {
    SCOPED_TRACE(optim::transcription_name(tr));
    problems::OrbitRaisingModel model;
    optim::OcpSpec with_theta = problems::orbit_raising_spec(60, tr), without_theta = with_theta;
    without_theta.passengers = {4};
    optim::Collocation<problems::OrbitRaisingModel> full(model, with_theta), reduced(model, without_theta);
    const int points = full.points(0);
    EXPECT_EQ(full.num_variables() - reduced.num_variables(), tr == optim::Transcription::hermite_simpson_compressed ? 61 : points);
    EXPECT_EQ(full.num_constraints() - reduced.num_constraints(), full.intervals(0) * (tr == optim::Transcription::hermite_simpson ? 2 : 1));
    EXPECT_FALSE(reduced.is_variable_state(4));
    full.set_guess({3.32}, problems::orbit_raising_guess);
    reduced.set_guess({3.32}, problems::orbit_raising_guess);
    optim::IpoptOptions o;
    o.tolerance = 1e-10;
    const optim::SolveResult a = optim::solve_with_ipopt(full, o), b = optim::solve_with_ipopt(reduced, o);
    ASSERT_TRUE(a.success && b.success) << a.status << " / " << b.status;
    EXPECT_NEAR(b.objective, a.objective, 1e-9);
    const auto ta = full.trajectory(a.x), tb = reduced.trajectory(b.x);
    double worst = 0.0;
    for (int j = 0; j < points; ++j) worst = std::max(worst, std::abs(ta[0].z[j][4] - tb[0].z[j][4]));
    std::printf("%s: r_f %.9f against %.9f, theta worst difference %.2e rad (theta_f %.6f)\n", optim::transcription_name(tr),
                -b.objective, -a.objective, worst, tb[0].z.back()[4]);
    EXPECT_LT(worst, 1e-8);
    EXPECT_GT(tb[0].z.back()[4], 1.0);  // integrated, not left at zero
    // The interval errors of the mesh refinement see the passenger too.
    const std::vector<double> ea = full.interval_errors(a.x, 0), eb = reduced.interval_errors(b.x, 0);
    for (std::size_t k = 0; k < ea.size(); ++k) EXPECT_NEAR(eb[k], ea[k], 1e-6 * std::max(1.0, ea[k])) << k;
  }
}

struct OrbitRaisingReadingTheta : problems::OrbitRaisingModel {
  template <class T>
  T objective(const T* z) const {
    return z[0] + 1e-3 * z[4];
  }
};

TEST(CollocationPassengers, OnlyAnUnconstrainedQuadratureNothingReadsMayBeOne) {
  problems::OrbitRaisingModel model;
  auto spec_with = [](int passenger) {
    optim::OcpSpec s = problems::orbit_raising_spec(5, optim::Transcription::hermite_simpson);
    s.passengers = {passenger};
    return s;
  };
  EXPECT_THROW((optim::Collocation<problems::OrbitRaisingModel>(model, spec_with(3))), std::invalid_argument);  // a dynamic state
  optim::OcpSpec bounded = spec_with(4);
  bounded.phases[0].z_hi[4] = 10.0;
  EXPECT_THROW((optim::Collocation<problems::OrbitRaisingModel>(model, bounded)), std::invalid_argument);
  optim::OcpSpec free_start = spec_with(4);
  free_start.initial_hi[4] = 1.0;
  EXPECT_THROW((optim::Collocation<problems::OrbitRaisingModel>(model, free_start)), std::invalid_argument);
  // A model whose objective reads the quadrature: refused at the first evaluation.
  const OrbitRaisingReadingTheta reads;
  optim::Collocation<OrbitRaisingReadingTheta> nlp(reads, spec_with(4));
  nlp.set_guess({3.32}, problems::orbit_raising_guess);
  const Eigen::VectorXd x = nlp.initial_guess();
  std::vector<double> grad(static_cast<std::size_t>(nlp.num_variables()));
  EXPECT_THROW(nlp.objective_gradient(x.data(), grad.data()), std::logic_error);
}

TEST(CollocationDerivatives, WithAPassenger) {
  for (auto tr : kCollocations) {
    problems::OrbitRaisingModel model;
    optim::OcpSpec spec = problems::orbit_raising_spec(5, tr);
    spec.passengers = {4};
    optim::Collocation<problems::OrbitRaisingModel> nlp(model, spec);
    nlp.set_guess({3.32}, problems::orbit_raising_guess);
    check_derivatives(nlp, 17);
  }
}

}  // namespace

// A model that leaves its domain above a height (as an ascent model does at
// a trial point outside its tables): the evaluation throws, Ipopt's adapter
// turns that into an evaluation error, and the point must not stay cached as
// evaluated. Asked again at that point, the values and the derivatives
// throw again; a good point in between evaluates.
struct GoddardWithACeiling : problems::GoddardModel {
  double ceiling = 1.5;
  template <class T>
  void rates(int phase, const T* x, const T* u, T* dx, T* dq) const {
    double h;
    if constexpr (std::is_same_v<T, double>) h = x[0];
    else h = x[0].v;
    if (h > ceiling) throw std::domain_error("above the ceiling");
    problems::GoddardModel::rates(phase, x, u, dx, dq);
  }
};

TEST(CollocationCache, APointWhereTheModelThrowsIsNotKept) {
  const GoddardWithACeiling model;
  optim::Collocation<GoddardWithACeiling> nlp(model, problems::goddard_spec(4, optim::Transcription::hermite_simpson));
  nlp.set_guess({0.2}, problems::goddard_guess);
  const Eigen::VectorXd good = nlp.initial_guess();
  Eigen::VectorXd bad = good;
  bad[nlp.var(0, 5, 0)] = 2.0;  // one point above the ceiling
  Eigen::VectorXd g(nlp.num_constraints()), jac(nlp.jacobian_pattern().size());
  for (int round = 0; round < 2; ++round) {
    EXPECT_THROW(nlp.constraints(bad.data(), g.data()), std::domain_error) << round;
    EXPECT_THROW(nlp.objective(bad.data()), std::domain_error) << round;
    EXPECT_THROW(nlp.jacobian_values(bad.data(), jac.data()), std::domain_error) << round;
    EXPECT_NO_THROW(nlp.constraints(good.data(), g.data()));
    EXPECT_NO_THROW(nlp.jacobian_values(good.data(), jac.data()));
  }
}
