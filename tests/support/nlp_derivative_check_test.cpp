// The shared derivative checker (tests/nlp_derivative_check.hpp) on a small
// NLP with closed-form derivatives: it passes them, and it finds each kind
// of fault fed to it (a wrong gradient, Jacobian or Hessian entry, the last
// Hessian column included, an undeclared entry, an upper-triangle entry),
// in the units it is asked to compare in.
#include "tests/support/nlp_derivative_check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "problems/ascent/ascent_ocp.hpp"
#include "problems/ascent/mission_config.hpp"
#include "tests/support/test_paths.hpp"

namespace {
using namespace ascentopt;
namespace check = ascentopt::testing;
using check::CompareIn;
using check::DerivativeCheckOptions;
using check::DerivativeCheckReport;
using check::StepUnits;

enum class Fault { none, gradient, jacobian_value, jacobian_pattern, hessian_last_column, hessian_pattern, hessian_upper };

// Hock and Schittkowski's problem 71: f = x0 x3 (x0 + x1 + x2) + x2,
// g = (x0 x1 x2 x3, |x|^2); a dense lower-triangle Hessian.
class Hs071 final : public optim::Nlp {
 public:
  explicit Hs071(Fault fault = Fault::none, bool exact_hessian = true) : fault_(fault), exact_(exact_hessian) {
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 2; ++r) {
        if (fault_ == Fault::jacobian_pattern && r == 0 && c == 3) continue;
        jac_.rows.push_back(r);
        jac_.cols.push_back(c);
      }
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c <= r; ++c) {
        if (fault_ == Fault::hessian_pattern && r == 3 && c == 2) continue;
        const bool swap = fault_ == Fault::hessian_upper && r == 3 && c == 2;
        hess_.rows.push_back(swap ? c : r);
        hess_.cols.push_back(swap ? r : c);
      }
  }
  int num_variables() const override { return 4; }
  int num_constraints() const override { return 2; }
  void bounds(Eigen::VectorXd& xl, Eigen::VectorXd& xu, Eigen::VectorXd& gl, Eigen::VectorXd& gu) const override {
    xl = Eigen::VectorXd::Constant(4, 1.0);
    xu = Eigen::VectorXd::Constant(4, 5.0);
    gl = Eigen::Vector2d(25.0, 40.0);
    gu = Eigen::Vector2d(2e19, 40.0);
  }
  Eigen::VectorXd initial_guess() const override { return Eigen::Vector4d(1.0, 5.0, 5.0, 1.0); }
  double objective(const double* x) override { return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2]; }
  void objective_gradient(const double* x, double* g) override {
    g[0] = x[3] * (2 * x[0] + x[1] + x[2]);
    g[1] = x[0] * x[3];
    g[2] = x[0] * x[3] + 1.0;
    g[3] = x[0] * (x[0] + x[1] + x[2]);
    if (fault_ == Fault::gradient) g[1] += fault_size_;
  }
  void constraints(const double* x, double* g) override {
    g[0] = x[0] * x[1] * x[2] * x[3];
    g[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
  }
  const optim::SparsityPattern& jacobian_pattern() const override { return jac_; }
  void jacobian_values(const double* x, double* v) override {
    const double p = x[0] * x[1] * x[2] * x[3];
    for (std::size_t e = 0; e < jac_.size(); ++e) {
      const int r = jac_.rows[e], c = jac_.cols[e];
      v[e] = r == 0 ? p / x[c] : 2 * x[c];
      if (fault_ == Fault::jacobian_value && r == 1 && c == 2) v[e] += fault_size_;
    }
  }
  bool has_exact_hessian() const override { return exact_; }
  const optim::SparsityPattern& hessian_pattern() const override { return hess_; }
  void hessian_values(const double* x, double sigma, const double* lambda, double* v) override {
    for (std::size_t e = 0; e < hess_.size(); ++e) {
      const int r = std::max(hess_.rows[e], hess_.cols[e]), c = std::min(hess_.rows[e], hess_.cols[e]);
      v[e] = sigma * f_hessian(x, r, c) + lambda[0] * g0_hessian(x, r, c) + (r == c ? 2.0 * lambda[1] : 0.0);
      if (fault_ == Fault::hessian_last_column && r == 3 && c == 3) v[e] += fault_size_;
    }
  }
  Eigen::VectorXd variable_scaling() const override { return xs_; }
  Eigen::VectorXd constraint_scaling() const override { return gs_; }
  double objective_scaling() const override { return os_; }

  static constexpr double kFault = 1e-3;  // far above the differences' error (~1e-9 here)
  double fault_size_ = kFault;
  Eigen::VectorXd xs_ = Eigen::VectorXd::Ones(4), gs_ = Eigen::VectorXd::Ones(2);
  double os_ = 1.0;

 private:
  static double f_hessian(const double* x, int r, int c) {
    if (r == 0 && c == 0) return 2 * x[3];
    if (r == 3 && c == 0) return 2 * x[0] + x[1] + x[2];
    if (r == 3) return c == 3 ? 0.0 : x[0];
    return c == 0 ? x[3] : 0.0;  // (1, 0), (2, 0); (1, 1), (2, 1), (2, 2) are zero
  }
  static double g0_hessian(const double* x, int r, int c) {
    if (r == c) return 0.0;
    double p = 1.0;
    for (int k = 0; k < 4; ++k)
      if (k != r && k != c) p *= x[k];
    return p;
  }
  Fault fault_;
  bool exact_;
  optim::SparsityPattern jac_, hess_;
};

const Eigen::Vector4d kPoint(1.2, 4.1, 3.7, 1.5);

DerivativeCheckOptions options() {
  DerivativeCheckOptions o;
  o.sigma = 0.7;
  o.multipliers = Eigen::Vector2d(-0.4, 1.3);
  return o;
}

TEST(NlpDerivativeCheck, ExactDerivativesPass) {
  Hs071 nlp;
  const DerivativeCheckReport r = check::check_nlp_derivatives(nlp, kPoint, options());
  EXPECT_TRUE(r.passed()) << check::describe(r, options());
  EXPECT_TRUE(r.gradient.checked && r.jacobian.checked && r.hessian.checked);
  // Relative step 1e-6 on O(1) to O(10) polynomials of degree 4: truncation
  // ~1e-12 times the third derivatives, round-off ~1e-16 * 100 / 1e-6.
  EXPECT_LT(r.gradient.worst.error, 1e-8);
  EXPECT_LT(r.jacobian.worst.error, 1e-8);
  EXPECT_LT(r.hessian.worst.error, 1e-8);
  EXPECT_GT(r.hessian.largest, 1.0);  // the Hessian was compared, not read as zero
}

TEST(NlpDerivativeCheck, WrongGradientEntryIsFound) {
  Hs071 nlp(Fault::gradient);
  const DerivativeCheckReport r = check::check_nlp_derivatives(nlp, kPoint, options());
  EXPECT_FALSE(r.gradient.passed());
  EXPECT_EQ(r.gradient.worst.col, 1);
  EXPECT_NEAR(r.gradient.worst.error, Hs071::kFault, 1e-8);
  EXPECT_TRUE(r.jacobian.passed());
  // The Hessian's differences of the gradient are shifted by a constant:
  // the exact Hessian still matches them.
  EXPECT_TRUE(r.hessian.passed());
}

TEST(NlpDerivativeCheck, WrongJacobianEntryIsFound) {
  Hs071 nlp(Fault::jacobian_value);
  const DerivativeCheckReport r = check::check_nlp_derivatives(nlp, kPoint, options());
  EXPECT_FALSE(r.jacobian.passed());
  EXPECT_EQ(r.jacobian.worst.row, 1);
  EXPECT_EQ(r.jacobian.worst.col, 2);
  EXPECT_NEAR(r.jacobian.worst.difference, 2 * kPoint[2], 1e-8);
  EXPECT_NEAR(r.jacobian.worst.exact, 2 * kPoint[2] + Hs071::kFault, 1e-12);
  EXPECT_EQ(r.jacobian.undeclared_count, 0);
}

TEST(NlpDerivativeCheck, UndeclaredJacobianEntryIsFound) {
  Hs071 nlp(Fault::jacobian_pattern);
  const DerivativeCheckReport r = check::check_nlp_derivatives(nlp, kPoint, options());
  EXPECT_FALSE(r.jacobian.passed());
  ASSERT_EQ(r.jacobian.undeclared_count, 1);
  EXPECT_EQ(r.jacobian.undeclared[0].row, 0);
  EXPECT_EQ(r.jacobian.undeclared[0].col, 3);
  // The Lagrangian gradient misses the same entry, so the Hessian rows of
  // x3 disagree with its differences as well.
  EXPECT_FALSE(r.hessian.passed());
}

TEST(NlpDerivativeCheck, WrongEntryInTheLastHessianColumnIsFound) {
  // The (3, 3) entry is seen only when differencing along x3, the last
  // variable: a checker stopping short of the last column misses it.
  Hs071 nlp(Fault::hessian_last_column);
  const DerivativeCheckReport r = check::check_nlp_derivatives(nlp, kPoint, options());
  EXPECT_FALSE(r.hessian.passed());
  EXPECT_EQ(r.hessian.worst.row, 3);
  EXPECT_EQ(r.hessian.worst.col, 3);
  EXPECT_NEAR(r.hessian.worst.error, Hs071::kFault, 1e-8);
  EXPECT_TRUE(r.gradient.passed() && r.jacobian.passed());
}

TEST(NlpDerivativeCheck, UndeclaredHessianEntryIsFoundOnBothSides) {
  Hs071 nlp(Fault::hessian_pattern);
  const DerivativeCheckReport r = check::check_nlp_derivatives(nlp, kPoint, options());
  EXPECT_FALSE(r.hessian.passed());
  ASSERT_EQ(r.hessian.undeclared_count, 2);  // (3, 2) from column 2, (2, 3) from column 3
  for (const auto& e : r.hessian.undeclared) EXPECT_EQ(std::min(e.row, e.col) * 10 + std::max(e.row, e.col), 23);
}

TEST(NlpDerivativeCheck, UpperTriangleHessianEntryIsRefused) {
  Hs071 nlp(Fault::hessian_upper);
  const DerivativeCheckReport r = check::check_nlp_derivatives(nlp, kPoint, options());
  EXPECT_FALSE(r.passed());
  ASSERT_EQ(r.pattern_errors.size(), 1u);
  EXPECT_NE(r.pattern_errors[0].find("above the diagonal"), std::string::npos) << r.pattern_errors[0];
}

TEST(NlpDerivativeCheck, NoExactHessianChecksFirstDerivativesOnly) {
  Hs071 nlp(Fault::jacobian_value, false);
  DerivativeCheckOptions o = options();
  o.multipliers.resize(0);  // not needed without a Hessian
  const DerivativeCheckReport r = check::check_nlp_derivatives(nlp, kPoint, o);
  EXPECT_FALSE(r.hessian.checked);
  EXPECT_FALSE(r.jacobian.passed());
  EXPECT_TRUE(r.pattern_errors.empty());
}

TEST(NlpDerivativeCheck, ComparesInTheUnitsAskedFor) {
  // The same faults read in the scaled problem: d(s_g g) / d(x / s_x)
  // multiplies a Jacobian error by s_g / s_x and a gradient error by the
  // objective scaling over s_x; in step units by the step's unit 1 + |x|.
  for (const CompareIn units : {CompareIn::scaled_problem, CompareIn::step_units}) {
    for (const Fault fault : {Fault::gradient, Fault::jacobian_value}) {
      Hs071 nlp(fault);
      nlp.xs_ = Eigen::Vector4d(10.0, 0.5, 0.1, 2.0);
      nlp.gs_ = Eigen::Vector2d(0.05, 3.0);
      nlp.os_ = 0.2;
      DerivativeCheckOptions o = options();
      o.step_units = StepUnits::scaled;
      o.compare = units;
      const DerivativeCheckReport r = check::check_nlp_derivatives(nlp, kPoint, o);
      const bool scaled = units == CompareIn::scaled_problem;
      if (fault == Fault::gradient) {
        // x1: scaled 0.2 / 0.5; step units 1 / s_x (the scaled step).
        EXPECT_NEAR(r.gradient.worst.error, Hs071::kFault * (scaled ? 0.2 / 0.5 : 1.0 / 0.5), 1e-7);
      } else {
        EXPECT_NEAR(r.jacobian.worst.error, Hs071::kFault * (scaled ? 3.0 / 0.1 : 1.0 / 0.1), 1e-7);
      }
    }
  }
}

TEST(NlpDerivativeCheck, RowAndColumnReferenceHoldsSmallEntriesToTheirOwnScale) {
  // In step units with x0's scale 1e-3 its Hessian column grows by 1e3 and
  // its diagonal by 1e6 (3e6 here): 1e-6 of the largest entry admits an
  // error of 3 anywhere, so a fault of 0.1 in the (3, 3) entry (O(1), its
  // row's largest ~1e4) passes; held to its own row and column it does not.
  Hs071 nlp(Fault::hessian_last_column);
  nlp.fault_size_ = 0.1;
  nlp.xs_ = Eigen::Vector4d(1e-3, 1.0, 1.0, 1.0);
  DerivativeCheckOptions o = options();
  o.step_units = StepUnits::scaled;
  o.compare = CompareIn::step_units;
  const DerivativeCheckReport global = check::check_nlp_derivatives(nlp, kPoint, o);
  EXPECT_TRUE(global.hessian.passed()) << check::describe(global, o);
  EXPECT_GT(global.hessian.largest, 1e6);
  o.hessian.of = check::Tolerance::Of::largest_in_its_row_or_column_or_one;
  const DerivativeCheckReport local = check::check_nlp_derivatives(nlp, kPoint, o);
  EXPECT_FALSE(local.hessian.passed());
  EXPECT_EQ(local.hessian.failing, 1);
  EXPECT_EQ(local.hessian.worst.row, 3);
  EXPECT_EQ(local.hessian.worst.col, 3);
  // The exact derivatives pass the stricter reference too.
  nlp.fault_size_ = 0.0;
  EXPECT_TRUE(check::check_nlp_derivatives(nlp, kPoint, o).passed());
}

// f = c x1^4, g = a x0 + b x0^3: the Lagrangian gradient's x0 entry is
// lambda (a + 3 b x0^2) ~ 1e8, its second derivative 6 b x0 lambda ~ 6e-3;
// c = 1e6 makes the largest Hessian entry 1.2e7.
class LinearRowWithACurvedTerm final : public optim::Nlp {
 public:
  int num_variables() const override { return 2; }
  int num_constraints() const override { return 1; }
  void bounds(Eigen::VectorXd& xl, Eigen::VectorXd& xu, Eigen::VectorXd& gl, Eigen::VectorXd& gu) const override {
    xl = Eigen::Vector2d::Constant(-1e19);
    xu = Eigen::Vector2d::Constant(1e19);
    gl = gu = Eigen::VectorXd::Zero(1);
  }
  Eigen::VectorXd initial_guess() const override { return Eigen::Vector2d(1.0, 1.0); }
  double objective(const double* x) override { return kC * std::pow(x[1], 4); }
  void objective_gradient(const double* x, double* g) override {
    g[0] = 0.0;
    g[1] = 4 * kC * std::pow(x[1], 3);
  }
  void constraints(const double* x, double* g) override { g[0] = kA * x[0] + kB * x[0] * x[0] * x[0]; }
  const optim::SparsityPattern& jacobian_pattern() const override { return jac_; }
  void jacobian_values(const double* x, double* v) override { v[0] = kA + 3 * kB * x[0] * x[0]; }
  const optim::SparsityPattern& hessian_pattern() const override { return hess_; }
  void hessian_values(const double* x, double sigma, const double* lambda, double* v) override {
    v[0] = 6 * kB * x[0] * lambda[0] + fault;
    v[1] = 12 * kC * x[1] * x[1] * sigma;
  }
  double fault = 0.0;

 private:
  static constexpr double kA = 1e8, kB = 1e-3, kC = 1e6;
  optim::SparsityPattern jac_{{0}, {0}}, hess_{{0, 1}, {0, 1}};
};

TEST(NlpDerivativeCheck, RoundOffAllowanceAdmitsLinearTermsOnly) {
  // The difference of the x0 gradient entry carries eps 1e8 / 2e-6 ~ 1e-2
  // of round-off: held to its own row and column (one) the exact entry
  // fails; with 4 times that estimate it passes, and a fault of 1 (which
  // the bound of the whole matrix, 12, lets through) still fails.
  LinearRowWithACurvedTerm nlp;
  const Eigen::Vector2d x(1.3, 1.0);
  DerivativeCheckOptions o;
  o.multipliers = Eigen::VectorXd::Ones(1);
  o.hessian.of = check::Tolerance::Of::largest_in_its_row_or_column_or_one;
  const DerivativeCheckReport bare = check::check_nlp_derivatives(nlp, x, o);
  EXPECT_FALSE(bare.hessian.passed()) << check::describe(bare, o);
  EXPECT_EQ(bare.hessian.worst.row, 0);
  EXPECT_GT(bare.hessian.worst.error, 1e-4);
  o.hessian_roundoff = 4.0;
  const DerivativeCheckReport allowed = check::check_nlp_derivatives(nlp, x, o);
  EXPECT_TRUE(allowed.passed()) << check::describe(allowed, o);
  nlp.fault = 1.0;
  const DerivativeCheckReport faulty = check::check_nlp_derivatives(nlp, x, o);
  EXPECT_FALSE(faulty.hessian.passed()) << check::describe(faulty, o);
  o.hessian.of = check::Tolerance::Of::largest_entry_or_one;
  EXPECT_TRUE(check::check_nlp_derivatives(nlp, x, o).hessian.passed());
}

TEST(NlpDerivativeCheck, NonFiniteDerivativeFails) {
  // A NaN compares false with every bound: it must count as a failure.
  LinearRowWithACurvedTerm nlp;
  nlp.fault = std::numeric_limits<double>::quiet_NaN();
  DerivativeCheckOptions o;
  o.multipliers = Eigen::VectorXd::Ones(1);
  const DerivativeCheckReport r = check::check_nlp_derivatives(nlp, Eigen::Vector2d(1.3, 1.0), o);
  EXPECT_FALSE(r.hessian.passed());
  EXPECT_EQ(r.hessian.failing, 1);
  EXPECT_EQ(r.hessian.worst.row, 0);
  EXPECT_EQ(r.hessian.worst.col, 0);
  EXPECT_TRUE(r.jacobian.passed());
}

TEST(NlpDerivativeCheck, NamesOfAnOcpLayoutFollowItsStructure) {
  // Messages name variables and rows by phase and point; the names must
  // agree with the Jacobian's structure: a path row of point j touches only
  // that point's variables, a terminal row only the last point's, a linkage
  // row only the two ends it joins (and a duration). Delta II: several
  // phases, path and linkage rows.
  const core::Mission m = problems::load_mission(ascentopt::testing::source_path("configs/delta2.yaml")).mission;
  problems::OptimizeSettings st;
  st.intervals_per_phase = 2;
  const auto built = problems::build_ascent_nlp(m, st);
  const optim::Collocation<problems::AscentModel>& nlp = *built->nlp;
  DerivativeCheckOptions o;
  check::name_ocp_layout(nlp, o);
  ASSERT_TRUE(o.variable_name && o.row_name);
  const std::size_t np = nlp.spec().phases.size();
  ASSERT_GT(np, 2u);
  for (int i = 0; i < nlp.num_variables(); ++i) EXPECT_EQ(o.variable_name(i).rfind("phase ", 0), 0u) << i;
  int terminal = 0, linkage = 0, path = 0;
  const auto& jp = nlp.jacobian_pattern();
  const std::string last = "phase " + std::to_string(np - 1) + " point " + std::to_string(nlp.points(np - 1) - 1) + " ";
  for (std::size_t e = 0; e < jp.size(); ++e) {
    const std::string row = o.row_name(jp.rows[e]), var = o.variable_name(jp.cols[e]);
    ASSERT_NE(row.rfind("g[", 0), 0u) << row;
    if (row.rfind("terminal", 0) == 0) {
      ++terminal;
      EXPECT_EQ(var.rfind(last, 0), 0u) << row << " / " << var;
    } else if (row.find(" path ") != std::string::npos) {
      ++path;
      const std::string point = row.substr(0, row.find(" path "));
      EXPECT_EQ(var.rfind(point + " ", 0), 0u) << row << " / " << var;
    } else if (row.find(" linkage ") != std::string::npos) {
      ++linkage;
      const int p = std::stoi(row.substr(6));
      const std::string start = "phase " + std::to_string(p) + " point 0 ";
      const std::string end = "phase " + std::to_string(p - 1) + " point " + std::to_string(nlp.points(p - 1) - 1) + " ";
      const std::string duration = "phase " + std::to_string(p - 1) + " duration";
      EXPECT_TRUE(var.rfind(start, 0) == 0 || var.rfind(end, 0) == 0 || var.rfind(duration, 0) == 0) << row << " / " << var;
    }
  }
  EXPECT_GT(terminal, 0);
  EXPECT_GT(path, 0);
  EXPECT_GT(linkage, 0);
}

}  // namespace
