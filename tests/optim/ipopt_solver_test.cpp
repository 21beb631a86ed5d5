// The Ipopt adapter (optim/ipopt_solver.hpp) on NLPs with closed-form
// optima: what a solve returns, the limited-memory path, evaluation errors
// turned into shorter steps, the user scaling handed to Ipopt, and a stop
// requested from the iteration observer; and keep_solver_memory_in_heap's
// huge pages.
#include "optim/ipopt_solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <sys/resource.h>

#include "tests/support/test_paths.hpp"

namespace {
using namespace ascentopt;

// The point of the sphere |x|^2 = 2.25 nearest c = (1, 2, 2): min |x - c|^2
// at x = 1.5 c / |c| = (0.5, 1, 1), f = (3 - 1.5)^2 = 2.25, and from
// 2 (x - c) + 2 lambda x = 0 the multiplier lambda = 1.
class SphereProjection final : public optim::Nlp {
 public:
  int num_variables() const override { return 3; }
  int num_constraints() const override { return 1; }
  void bounds(Eigen::VectorXd& xl, Eigen::VectorXd& xu, Eigen::VectorXd& gl, Eigen::VectorXd& gu) const override {
    xl = Eigen::VectorXd::Constant(3, -10.0);
    xu = Eigen::VectorXd::Constant(3, 10.0);
    gl = gu = Eigen::VectorXd::Constant(1, 2.25);
  }
  Eigen::VectorXd initial_guess() const override { return Eigen::Vector3d(2.0, 2.0, 2.0); }
  double objective(const double* x) override {
    double f = 0.0;
    for (int i = 0; i < 3; ++i) f += (x[i] - kC[i]) * (x[i] - kC[i]);
    return f;
  }
  void objective_gradient(const double* x, double* g) override {
    for (int i = 0; i < 3; ++i) g[i] = 2.0 * (x[i] - kC[i]);
  }
  void constraints(const double* x, double* g) override { g[0] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2]; }
  const optim::SparsityPattern& jacobian_pattern() const override { return jac_; }
  void jacobian_values(const double* x, double* v) override {
    for (int i = 0; i < 3; ++i) v[i] = 2.0 * x[i];
  }
  bool has_exact_hessian() const override { return exact_hessian; }
  const optim::SparsityPattern& hessian_pattern() const override { return hess_; }
  void hessian_values(const double*, double sigma, const double* lambda, double* v) override {
    ++hessian_calls;
    for (int i = 0; i < 3; ++i) v[i] = 2.0 * sigma + 2.0 * lambda[0];
  }
  Eigen::VectorXd variable_scaling() const override { return Eigen::VectorXd::Constant(3, x_scale); }
  Eigen::VectorXd constraint_scaling() const override { return Eigen::VectorXd::Constant(1, g_scale); }
  double objective_scaling() const override { return f_scale; }

  bool exact_hessian = true;
  int hessian_calls = 0;
  double x_scale = 1.0, g_scale = 1.0, f_scale = 1.0;

 private:
  static constexpr double kC[3] = {1.0, 2.0, 2.0};
  optim::SparsityPattern jac_{{0, 0, 0}, {0, 1, 2}}, hess_{{0, 1, 2}, {0, 1, 2}};
};

// f = x + 1/x on x > 0: minimum 2 at x = 1. From x = 4 Newton's step
// (-f'/f'' = -30) leaves the domain, where the model throws (a shooting
// segment's integrator failing, a negative density) or returns NaN.
class ReciprocalWithDomain final : public optim::Nlp {
 public:
  enum class OutsideDomain { throws, nan };
  explicit ReciprocalWithDomain(OutsideDomain outside = OutsideDomain::throws, double start = 4.0)
      : outside_(outside), start_(start) {}
  int num_variables() const override { return 1; }
  int num_constraints() const override { return 0; }
  void bounds(Eigen::VectorXd& xl, Eigen::VectorXd& xu, Eigen::VectorXd& gl, Eigen::VectorXd& gu) const override {
    xl = Eigen::VectorXd::Constant(1, -1e20);  // no bound: the domain is the model's own
    xu = Eigen::VectorXd::Constant(1, 1e20);
    gl.resize(0);
    gu.resize(0);
  }
  Eigen::VectorXd initial_guess() const override { return Eigen::VectorXd::Constant(1, start_); }
  double objective(const double* x) override {
    if (!(x[0] > 0.0)) {
      ++outside;
      if (outside_ == OutsideDomain::throws) throw std::domain_error("x + 1/x: x must be positive");
      return std::numeric_limits<double>::quiet_NaN();
    }
    return x[0] + 1.0 / x[0];
  }
  void objective_gradient(const double* x, double* g) override { g[0] = 1.0 - 1.0 / (x[0] * x[0]); }
  void constraints(const double*, double*) override {}
  const optim::SparsityPattern& jacobian_pattern() const override { return jac_; }
  void jacobian_values(const double*, double*) override {}
  const optim::SparsityPattern& hessian_pattern() const override { return hess_; }
  void hessian_values(const double* x, double sigma, const double*, double* v) override {
    v[0] = sigma * 2.0 / (x[0] * x[0] * x[0]);
  }
  Eigen::VectorXd variable_scaling() const override { return Eigen::VectorXd::Constant(1, x_scale); }
  double objective_scaling() const override { return f_scale; }

  int outside = 0;  // evaluations outside the domain
  double x_scale = 1.0, f_scale = 1.0;

 private:
  OutsideDomain outside_;
  double start_;
  optim::SparsityPattern jac_, hess_{{0}, {0}};
};

// Ipopt's tolerance 1e-8 on the (scaled) optimality error: x within 1e-6
// of the optimum, f within 1e-8 (it is quadratic about the optimum).
TEST(IpoptSolver, SolvesAConstrainedQuadraticToItsClosedForm) {
  SphereProjection nlp;
  const optim::SolveResult r = optim::solve_with_ipopt(nlp, optim::IpoptOptions{});
  ASSERT_TRUE(r.success) << r.status;
  EXPECT_EQ(r.status, "success");
  EXPECT_NEAR(r.objective, 2.25, 1e-8);
  ASSERT_EQ(r.x.size(), 3);
  EXPECT_NEAR(r.x[0], 0.5, 1e-6);
  EXPECT_NEAR(r.x[1], 1.0, 1e-6);
  EXPECT_NEAR(r.x[2], 1.0, 1e-6);
  ASSERT_EQ(r.multipliers.size(), 1);
  EXPECT_NEAR(r.multipliers[0], 1.0, 1e-6);
  // The equality holds to the (unscaled) constraint tolerance, and
  // max_violation is what the returned x gives.
  EXPECT_LT(r.max_violation, 1e-6);
  EXPECT_NEAR(r.max_violation, std::abs(r.x.squaredNorm() - 2.25), 1e-15);
  EXPECT_GT(r.iterations, 0);
  EXPECT_GT(nlp.hessian_calls, 0);
  EXPECT_GT(r.eval_seconds, 0.0);
  EXPECT_GE(r.wall_seconds, r.eval_seconds);
}

TEST(IpoptSolver, LimitedMemoryWhenThereIsNoExactHessian) {
  // Either the NLP has none or the options ask for L-BFGS: the Hessian is
  // never evaluated and the optimum is the same (L-BFGS converges to the
  // same tolerance, x to 1e-6).
  for (const bool nlp_has_one : {false, true}) {
    SphereProjection nlp;
    nlp.exact_hessian = nlp_has_one;
    optim::IpoptOptions o;
    o.exact_hessian = !nlp_has_one;  // without one in the NLP, the options' true must not matter
    const optim::SolveResult r = optim::solve_with_ipopt(nlp, o);
    ASSERT_TRUE(r.success) << r.status;
    EXPECT_EQ(nlp.hessian_calls, 0) << nlp_has_one;
    EXPECT_NEAR(r.objective, 2.25, 1e-7);
    EXPECT_NEAR(r.x[0], 0.5, 1e-6);
    EXPECT_NEAR(r.x[1], 1.0, 1e-6);
  }
}

TEST(IpoptSolver, EvaluationOutsideTheDomainShortensTheStep) {
  // A throw (or a NaN) at a trial point is an evaluation error: Ipopt cuts
  // the step back instead of the solve aborting, and reaches the optimum.
  for (const auto outside : {ReciprocalWithDomain::OutsideDomain::throws, ReciprocalWithDomain::OutsideDomain::nan}) {
    ReciprocalWithDomain nlp(outside);
    optim::SolveResult r;
    ASSERT_NO_THROW(r = optim::solve_with_ipopt(nlp, optim::IpoptOptions{}));
    ASSERT_TRUE(r.success) << r.status;
    EXPECT_GT(nlp.outside, 0);  // the full step did leave the domain
    EXPECT_NEAR(r.x[0], 1.0, 1e-6);
    EXPECT_NEAR(r.objective, 2.0, 1e-10);
  }
}

TEST(IpoptSolver, EvaluationErrorAtTheStartEndsTheSolveWithoutAnException) {
  // Nowhere to shorten a step to: the solve fails with Ipopt's status for
  // an evaluation error at the start, in words; the exception does not
  // escape.
  ReciprocalWithDomain nlp(ReciprocalWithDomain::OutsideDomain::throws, -1.0);
  optim::SolveResult r;
  ASSERT_NO_THROW(r = optim::solve_with_ipopt(nlp, optim::IpoptOptions{}));
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status, "invalid number detected");
  EXPECT_GT(nlp.outside, 0);
}

// The two columns (scaled, unscaled) of a row of Ipopt's final summary.
std::pair<double, double> summary_row(const std::string& text, const std::string& label) {
  const std::size_t at = text.find("\n" + label);
  constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  if (at == std::string::npos) return {kNone, kNone};
  std::istringstream line(text.substr(text.find(':', at) + 1));
  double scaled = kNone, unscaled = kNone;
  line >> scaled >> unscaled;
  return {scaled, unscaled};
}

std::string solve_to_file(optim::Nlp& nlp, const std::string& name, int max_iterations) {
  const std::string path = ascentopt::testing::scratch_path(name).string();
  optim::IpoptOptions o;
  o.max_iterations = max_iterations;
  o.string_options["output_file"] = path;
  o.integer_options["file_print_level"] = 5;  // the summary with its scaled and unscaled columns
  optim::solve_with_ipopt(nlp, o);
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(IpoptSolver, UserScalingReachesIpopt) {
  // Ipopt's summary gives each measure of the start (no iteration taken)
  // scaled and unscaled: the objective times the objective scaling, the
  // constraint violation (|x|^2 - 2.25 = 9.75 at (2, 2, 2)) times the
  // constraint scaling, and, without constraints, the dual infeasibility
  // |f'| times the objective scaling over the variable scaling. Ratios to
  // 1e-12: Ipopt prints 16 digits.
  {
    SphereProjection nlp;
    nlp.f_scale = 0.25;
    nlp.g_scale = 8.0;
    nlp.x_scale = 3.0;
    const std::string out = solve_to_file(nlp, "ipopt_scaling_sphere.txt", 0);
    const auto [f_scaled, f] = summary_row(out, "Objective");
    const auto [c_scaled, c] = summary_row(out, "Constraint violation");
    EXPECT_NEAR(f, 1.0, 1e-12) << out;  // |(2, 2, 2) - (1, 2, 2)|^2
    EXPECT_NEAR(f_scaled / f, 0.25, 1e-12) << out;
    EXPECT_NEAR(c, 9.75, 1e-12) << out;
    EXPECT_NEAR(c_scaled / c, 8.0, 1e-12) << out;
  }
  {
    ReciprocalWithDomain nlp;
    nlp.f_scale = 0.5;
    nlp.x_scale = 4.0;
    const std::string out = solve_to_file(nlp, "ipopt_scaling_reciprocal.txt", 0);
    const auto [d_scaled, d] = summary_row(out, "Dual infeasibility");
    EXPECT_NEAR(d, 1.0 - 1.0 / 16.0, 1e-12) << out;
    EXPECT_NEAR(d_scaled / d, 0.5 / 4.0, 1e-12) << out;
  }
}

TEST(IpoptSolver, ResultOfAnUnfinishedSolveIsItsLastIterate) {
  // Stopped after one iteration from the infeasible start: the status says
  // so, and max_violation is the largest bound or constraint violation of
  // the x returned (the constraint's, the iterates staying inside bounds).
  SphereProjection nlp;
  optim::IpoptOptions o;
  o.max_iterations = 1;
  const optim::SolveResult r = optim::solve_with_ipopt(nlp, o);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status, "maximum iterations exceeded");
  EXPECT_EQ(r.iterations, 1);
  ASSERT_EQ(r.x.size(), 3);
  EXPECT_GT(r.max_violation, 1e-3);
  EXPECT_NEAR(r.max_violation, std::abs(r.x.squaredNorm() - 2.25), 1e-15);
  EXPECT_NEAR(r.objective, nlp.objective(r.x.data()), 1e-15);
  // The maps of options reach Ipopt: its own max_iter wins over the field.
  o.max_iterations = 3000;
  o.integer_options["max_iter"] = 2;
  EXPECT_EQ(optim::solve_with_ipopt(nlp, o).iterations, 2);
}

// A stop request and the observer are process-wide: each test leaves them
// cleared, whatever it asserts.
struct StopGuard {
  ~StopGuard() {
    optim::set_iteration_observer(nullptr);
    optim::clear_solver_stop();
  }
};

int observed_calls = 0, observed_last = -1;
void stop_at_second_iteration(int iteration) {
  ++observed_calls;
  observed_last = iteration;
  if (iteration == 2) optim::request_solver_stop();
}

TEST(IpoptSolver, StopRequestedFromTheObserverEndsTheSolveAtThatIteration) {
  const StopGuard guard;
  SphereProjection free_nlp;
  const optim::SolveResult free = optim::solve_with_ipopt(free_nlp, optim::IpoptOptions{});
  ASSERT_TRUE(free.success);
  ASSERT_GT(free.iterations, 3);  // a stop at 2 is a real interruption
  // The observer sees every iteration from 0, before the request is read.
  observed_calls = 0;
  observed_last = -1;
  optim::set_iteration_observer(stop_at_second_iteration);
  SphereProjection nlp;
  const optim::SolveResult r = optim::solve_with_ipopt(nlp, optim::IpoptOptions{});
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status, "user requested stop");
  EXPECT_EQ(r.iterations, 2);
  EXPECT_EQ(observed_calls, 3);
  EXPECT_EQ(observed_last, 2);
  ASSERT_EQ(r.x.size(), 3);  // the last iterate comes back
}

TEST(IpoptSolver, StopRequestedBeforeTheSolveHoldsUntilCleared) {
  const StopGuard guard;
  optim::request_solver_stop();
  SphereProjection nlp;
  const optim::SolveResult stopped = optim::solve_with_ipopt(nlp, optim::IpoptOptions{});
  EXPECT_EQ(stopped.status, "user requested stop");
  EXPECT_EQ(stopped.iterations, 0);
  // Still set: a second solve stops too, until the request is cleared.
  EXPECT_EQ(optim::solve_with_ipopt(nlp, optim::IpoptOptions{}).status, "user requested stop");
  optim::clear_solver_stop();
  const optim::SolveResult r = optim::solve_with_ipopt(nlp, optim::IpoptOptions{});
  EXPECT_TRUE(r.success) << r.status;
  EXPECT_GT(r.iterations, 0);
}

// keep_solver_memory_in_heap asks for transparent huge pages on the heap
// the program starts with: 16 MiB allocated and touched after it (4096
// pages of 4 KiB) fault in far fewer times than that (measured: 77-387;
// 4097 without the call). The bound is half the small pages' count, since
// the kernel falls back to small pages where it finds no free 2 MiB block.
// The function is for start-up, so the check runs in a freshly started copy
// of this test program (gtest's "threadsafe" death-test style re-executes
// it): run after the other tests in one process, the heap they grew has
// free space that the call does not advise. Skipped where the kernel gives
// no huge pages on request (THP "never") and under AddressSanitizer, whose
// allocator is not glibc's heap.
TEST(SolverMemory, TheHeapFaultsInHugePages) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's allocator replaces glibc's heap";
#endif
  std::ifstream thp("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  std::getline(thp, modes);
  if (modes.find("[never]") != std::string::npos || modes.empty()) GTEST_SKIP() << "transparent huge pages: " << modes;
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        ascentopt::optim::keep_solver_memory_in_heap();
        auto faults = [] {
          rusage u{};
          getrusage(RUSAGE_SELF, &u);
          return u.ru_minflt;
        };
        const long before = faults();
        std::vector<char> block(std::size_t{16} << 20, 1);
        const long taken = faults() - before;
        std::fprintf(stderr, "16 MiB touched: %ld page faults\n", taken);
        std::exit(taken < 2048 && block[block.size() / 2] == 1 ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "16 MiB touched");
}

}  // namespace
