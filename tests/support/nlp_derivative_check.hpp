#pragma once
// One check of an Nlp's exact derivatives (optim/nlp.hpp) against central
// differences, for every NLP the tests build: at a point x it compares
//   (a) the objective gradient with differences of the objective,
//   (b) the constraint Jacobian with differences of the constraints,
//   (c) when has_exact_hessian(), the Hessian of sigma f + lambda' g (the
//       declared lower triangle, mirrored) with differences of the exact
//       gradient sigma grad f + J' lambda, on every column,
//   (d) that the declared Jacobian and Hessian patterns hold every entry the
//       differences see, and that the Hessian pattern is a lower triangle.
// The Hessian is differenced from exact first derivatives, not from values:
// a second difference of values carries round-off eps |f| / h^2 (1e-4 at
// h = 1e-6), a first difference of the gradient eps |grad| / h (1e-10).
//
// Cost: per column two evaluations of f and g (and, with a Hessian, two of
// the gradient and the Jacobian; one each per point when both steps agree,
// a collocation NLP caching its point jets per x), and O(m + n) work to
// compare; no dense matrix is formed (memory of the order of the nonzeros),
// so an NLP of a few thousand variables is checked whole. The tests keep n
// small (few intervals per phase) for the sanitizer build instead of
// skipping columns.
//
// check_nlp_derivatives returns what it found (the checker's own tests feed
// it wrong derivatives); expect_nlp_derivatives reports it through GoogleTest.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "optim/nlp.hpp"
#include "optim/ocp.hpp"

namespace ascentopt::testing {

// How the difference step of variable i is sized: `step` times (1 + |x_i|)
// (relative), or `step` in Ipopt's scaled variable, step / variable_scaling_i
// (scaled: states spanning 1e-1 to 1e6 all get a step their scale resolves).
enum class StepUnits { relative, scaled };

// In which units derivatives are compared (and tolerances read):
//   model_units: d g_r / d x_i as the model writes them;
//   step_units: per unit of the step of each variable, d g_r / d x_i * u_i
//     with u_i = 1 + |x_i| or 1 / variable_scaling_i (the Hessian entry
//     times u_r u_c), so a column of large variables does not hide the rest;
//   scaled_problem: as Ipopt sees them, d(s_r g_r) / d(x_i s_i^-1) with the
//     constraint and objective scaling (the Hessian of the given Lagrangian
//     divided by the two variables' scalings).
enum class CompareIn { model_units, step_units, scaled_problem };

// A bound on |exact - difference| of each entry: `value` times a reference,
// the largest differenced entry of the whole derivative, that or one, one
// (absolute), or the largest of one and the differenced entries in the
// entry's own row and column (a model whose entries span decades, such as
// the ascent's flight-path rates near the 1 m/s launch against the rest of
// the flight, then has every entry held to its own scale rather than to the
// largest one's; plus the Hessian's round-off allowance below, and never
// more than `value` times the larger of one and the largest entry). A
// difference above `sparsity` times the same reference must be a declared
// entry.
struct Tolerance {
  enum class Of { largest_entry, largest_entry_or_one, one, largest_in_its_row_or_column_or_one };
  double value = 1e-6;
  Of of = Of::largest_entry_or_one;
};

struct DerivativeCheckOptions {
  StepUnits step_units = StepUnits::relative;
  double value_step = 1e-6;       // gradient and Jacobian, from differences of f and g
  double derivative_step = 1e-6;  // Hessian, from differences of the exact gradient and Jacobian
  CompareIn compare = CompareIn::model_units;
  Tolerance gradient, jacobian, hessian;
  double jacobian_sparsity = 1e-8, hessian_sparsity = 1e-8;  // fractions of the tolerance's reference
  // Each Hessian entry's bound also admits this many times the round-off of
  // its difference, eps S_r / h: S_r the sum of the magnitudes of the terms
  // of the Lagrangian gradient's entry r (sigma |df/dx_r| + sum |lambda_k
  // dg_k/dx_r|), h the step. A variable in linear rows (a defect's x_b -
  // x_a) has a gradient entry of O(lambda) whose difference carries that
  // round-off, however small its second derivatives; held to its own row
  // and column it needs the allowance. Zero: none.
  double hessian_roundoff = 0.0;
  double sigma = 1.0;            // objective factor of the Lagrangian
  Eigen::VectorXd multipliers;  // one per constraint; needed when the NLP has an exact Hessian
  // Names of variables and constraint rows in messages (index alone if unset).
  std::function<std::string(int)> variable_name, row_name;
};

struct EntryError {
  int row = -1, col = -1;  // gradient: row -1
  double exact = 0.0, difference = 0.0, error = 0.0, bound = 0.0;
};

struct DerivativeResult {
  bool checked = false;
  double largest = 0.0;  // largest |differenced entry|, compare units
  EntryError worst;      // the entry with the largest error relative to its bound (col -1: none differs)
  int failing = 0;       // entries above their bound
  std::vector<EntryError> undeclared;  // seen by the differences, not declared, largest first (at most 20)
  int undeclared_count = 0;
  bool passed() const { return !checked || (failing == 0 && undeclared_count == 0); }
};

struct DerivativeCheckReport {
  int variables = 0, constraints = 0;
  DerivativeResult gradient, jacobian, hessian;
  std::vector<std::string> pattern_errors;  // out of range, or above the diagonal
  bool passed() const {
    return gradient.passed() && jacobian.passed() && hessian.passed() && pattern_errors.empty();
  }
};

namespace detail {

constexpr std::size_t kMaxListed = 20;

// Entries of a sparse pattern by column, each with its value slot; the
// Hessian's off-diagonal entries listed under both of their columns.
inline std::vector<std::vector<std::pair<int, std::size_t>>> by_column(const optim::SparsityPattern& p, int n,
                                                                       bool symmetric) {
  std::vector<std::vector<std::pair<int, std::size_t>>> cols(static_cast<std::size_t>(n));
  for (std::size_t e = 0; e < p.size(); ++e) {
    const int r = p.rows[e], c = p.cols[e];
    cols[static_cast<std::size_t>(c)].push_back({r, e});
    if (symmetric && r != c) cols[static_cast<std::size_t>(r)].push_back({c, e});
  }
  return cols;
}

// One derivative's comparison: the largest differences by row and column,
// and every entry that differs from its difference or is undeclared, judged
// at the end once the references are known (O(nonzeros) memory).
class Comparison {
 public:
  Comparison(int rows, int cols)
      : row_max_(static_cast<std::size_t>(rows), 0.0), col_max_(static_cast<std::size_t>(cols), 0.0) {}
  // allowance: added to the entry's bound (the differences' estimated round-off).
  void add(int r, int c, double exact, double difference, bool declared, double allowance = 0.0) {
    const double a = std::abs(difference);
    largest_ = std::max(largest_, a);
    row_max_[static_cast<std::size_t>(r)] = std::max(row_max_[static_cast<std::size_t>(r)], a);
    col_max_[static_cast<std::size_t>(c)] = std::max(col_max_[static_cast<std::size_t>(c)], a);
    if (exact != difference || (!declared && difference != 0.0))
      entries_.push_back({r, c, exact, difference, allowance, declared});
  }
  DerivativeResult finish(const Tolerance& t, double sparsity, bool row_is_gradient) const {
    DerivativeResult d;
    d.checked = true;
    d.largest = largest_;
    double worst_ratio = -1.0;
    std::vector<EntryError> undeclared;
    for (const Entry& e : entries_) {
      const double ref = reference(t, e.r, e.c);
      const double err = std::abs(e.exact - e.difference);
      double bound = t.value * ref + e.allowance;
      if (t.of == Tolerance::Of::largest_in_its_row_or_column_or_one)  // never above the whole derivative's
        bound = std::min(bound, t.value * std::max(1.0, largest_));
      const EntryError out{row_is_gradient ? -1 : e.r, e.c, e.exact, e.difference, err, bound};
      if (!e.declared && std::abs(e.difference) > sparsity * ref) undeclared.push_back(out);
      if (!(err <= bound)) ++d.failing;  // a NaN fails too
      const double ratio = !std::isfinite(err) ? std::numeric_limits<double>::infinity()
                           : bound > 0.0      ? err / bound
                           : err > 0.0        ? std::numeric_limits<double>::infinity()
                                              : 0.0;
      if (ratio > worst_ratio && !(err == 0.0)) {
        worst_ratio = ratio;
        d.worst = out;
      }
    }
    std::sort(undeclared.begin(), undeclared.end(),
              [](const EntryError& a, const EntryError& b) { return std::abs(a.difference) > std::abs(b.difference); });
    d.undeclared_count = static_cast<int>(undeclared.size());
    if (undeclared.size() > kMaxListed) undeclared.resize(kMaxListed);
    d.undeclared = std::move(undeclared);
    return d;
  }

 private:
  struct Entry {
    int r, c;
    double exact, difference, allowance;
    bool declared;
  };
  double reference(const Tolerance& t, int r, int c) const {
    switch (t.of) {
      case Tolerance::Of::largest_entry: return largest_;
      case Tolerance::Of::largest_entry_or_one: return std::max(1.0, largest_);
      case Tolerance::Of::one: return 1.0;
      case Tolerance::Of::largest_in_its_row_or_column_or_one:
        return std::max({1.0, row_max_[static_cast<std::size_t>(r)], col_max_[static_cast<std::size_t>(c)]});
    }
    return 1.0;
  }
  std::vector<double> row_max_, col_max_;
  double largest_ = 0.0;
  std::vector<Entry> entries_;
};

}  // namespace detail

// The check at x (see the top of this file); nothing is reported through
// GoogleTest.
inline DerivativeCheckReport check_nlp_derivatives(optim::Nlp& nlp, const Eigen::VectorXd& x0,
                                                   const DerivativeCheckOptions& o) {
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  DerivativeCheckReport rep;
  rep.variables = n;
  rep.constraints = m;
  const bool hessian = nlp.has_exact_hessian();
  if (x0.size() != n) {
    rep.pattern_errors.push_back("the point has " + std::to_string(x0.size()) + " entries, the NLP " + std::to_string(n));
    return rep;
  }
  if (hessian && o.multipliers.size() != m) {
    rep.pattern_errors.push_back("an exact Hessian needs one multiplier per constraint");
    return rep;
  }
  const Eigen::VectorXd xs = nlp.variable_scaling(), gs = nlp.constraint_scaling();
  const double os = nlp.objective_scaling();

  // Step and comparison units.
  Eigen::VectorXd unit(n), col_factor(n), row_factor = Eigen::VectorXd::Ones(m);
  for (int i = 0; i < n; ++i) {
    unit[i] = o.step_units == StepUnits::relative ? 1.0 + std::abs(x0[i]) : 1.0 / xs[i];
    col_factor[i] = o.compare == CompareIn::model_units ? 1.0 : o.compare == CompareIn::step_units ? unit[i] : 1.0 / xs[i];
  }
  if (o.compare == CompareIn::scaled_problem) row_factor = gs;
  const double objective_factor = o.compare == CompareIn::scaled_problem ? os : 1.0;

  const optim::SparsityPattern& jp = nlp.jacobian_pattern();
  for (std::size_t e = 0; e < jp.size(); ++e)
    if (jp.rows[e] < 0 || jp.rows[e] >= m || jp.cols[e] < 0 || jp.cols[e] >= n)
      rep.pattern_errors.push_back("Jacobian entry " + std::to_string(e) + " (" + std::to_string(jp.rows[e]) + ", " +
                                   std::to_string(jp.cols[e]) + ") out of range");
  const optim::SparsityPattern* hp = hessian ? &nlp.hessian_pattern() : nullptr;
  if (hp)
    for (std::size_t e = 0; e < hp->size(); ++e) {
      const int r = hp->rows[e], c = hp->cols[e];
      if (r < 0 || r >= n || c < 0 || c >= n)
        rep.pattern_errors.push_back("Hessian entry " + std::to_string(e) + " out of range");
      else if (r < c)
        rep.pattern_errors.push_back("Hessian entry " + std::to_string(e) + " (" + std::to_string(r) + ", " +
                                     std::to_string(c) + ") above the diagonal");
    }
  if (!rep.pattern_errors.empty()) return rep;

  const auto jcols = detail::by_column(jp, n, false);
  std::vector<std::vector<std::pair<int, std::size_t>>> hcols;
  if (hp) hcols = detail::by_column(*hp, n, true);

  // Exact derivatives at x.
  Eigen::VectorXd x = x0;
  Eigen::VectorXd grad(n);
  nlp.objective_gradient(x.data(), grad.data());
  std::vector<double> jv(jp.size()), hv;
  nlp.jacobian_values(x.data(), jv.data());
  if (hp) {
    hv.resize(hp->size());
    nlp.hessian_values(x.data(), o.sigma, o.multipliers.data(), hv.data());
  }

  std::vector<double> jvt(jp.size());
  auto lagrangian_gradient = [&](Eigen::VectorXd& out) {
    nlp.objective_gradient(x.data(), out.data());
    out *= o.sigma;
    nlp.jacobian_values(x.data(), jvt.data());
    for (std::size_t e = 0; e < jp.size(); ++e) out[jp.cols[e]] += o.multipliers[jp.rows[e]] * jvt[e];
  };

  Eigen::VectorXd terms = std::abs(o.sigma) * grad.cwiseAbs();  // S_r at x
  if (hp)
    for (std::size_t e = 0; e < jp.size(); ++e) terms[jp.cols[e]] += std::abs(o.multipliers[jp.rows[e]] * jv[e]);
  constexpr double kEps = std::numeric_limits<double>::epsilon();

  Eigen::VectorXd gp(m), gm(m), lp(n), lm(n), exact_j = Eigen::VectorXd::Zero(m), exact_h = Eigen::VectorXd::Zero(n);
  std::vector<char> declared_j(static_cast<std::size_t>(m), 0), declared_h(static_cast<std::size_t>(n), 0);
  detail::Comparison cg(1, n), cj(m, n), ch(n, n);
  const bool shared = hp && o.value_step == o.derivative_step;
  for (int i = 0; i < n; ++i) {
    const double xi = x0[i];
    // Values at x +/- h, and the Lagrangian gradient at the same points when
    // the steps agree (a collocation NLP then prepares each point once).
    const double h = o.value_step * unit[i];
    x[i] = xi + h;
    nlp.constraints(x.data(), gp.data());
    const double fp = nlp.objective(x.data());
    if (shared) lagrangian_gradient(lp);
    x[i] = xi - h;
    nlp.constraints(x.data(), gm.data());
    const double fm = nlp.objective(x.data());
    if (shared) lagrangian_gradient(lm);
    const double hh = o.derivative_step * unit[i];
    if (hp && !shared) {
      x[i] = xi + hh;
      lagrangian_gradient(lp);
      x[i] = xi - hh;
      lagrangian_gradient(lm);
    }
    x[i] = xi;

    // (a) the gradient
    const double fg = objective_factor * col_factor[i];
    cg.add(0, i, grad[i] * fg, (fp - fm) / (2 * h) * fg, true);
    // (b), (d) the Jacobian's column i
    for (const auto& [r, e] : jcols[static_cast<std::size_t>(i)]) {
      exact_j[r] += jv[e];
      declared_j[static_cast<std::size_t>(r)] = 1;
    }
    for (int r = 0; r < m; ++r) {
      const double f = row_factor[r] * col_factor[i];
      cj.add(r, i, exact_j[r] * f, (gp[r] - gm[r]) / (2 * h) * f, declared_j[static_cast<std::size_t>(r)] != 0);
    }
    for (const auto& [r, e] : jcols[static_cast<std::size_t>(i)]) {
      exact_j[r] = 0.0;
      declared_j[static_cast<std::size_t>(r)] = 0;
    }
    // (c), (d) the Hessian's column i, every row
    if (!hp) continue;
    for (const auto& [r, e] : hcols[static_cast<std::size_t>(i)]) {
      exact_h[r] += hv[e];
      declared_h[static_cast<std::size_t>(r)] = 1;
    }
    for (int r = 0; r < n; ++r) {
      const double f = col_factor[r] * col_factor[i];
      ch.add(r, i, exact_h[r] * f, (lp[r] - lm[r]) / (2 * hh) * f, declared_h[static_cast<std::size_t>(r)] != 0,
             o.hessian_roundoff * kEps * terms[r] / hh * f);
    }
    for (const auto& [r, e] : hcols[static_cast<std::size_t>(i)]) {
      exact_h[r] = 0.0;
      declared_h[static_cast<std::size_t>(r)] = 0;
    }
  }
  rep.gradient = cg.finish(o.gradient, 0.0, true);
  rep.jacobian = cj.finish(o.jacobian, o.jacobian_sparsity, false);
  if (hp) rep.hessian = ch.finish(o.hessian, o.hessian_sparsity, false);
  return rep;
}

// The report in words: each check's worst entry (named), its bound, and the
// undeclared entries.
inline std::string describe(const DerivativeCheckReport& rep, const DerivativeCheckOptions& o) {
  auto var = [&](int i) { return o.variable_name ? o.variable_name(i) : "x[" + std::to_string(i) + "]"; };
  auto row = [&](int r) { return o.row_name ? o.row_name(r) : "g[" + std::to_string(r) + "]"; };
  std::ostringstream s;
  s.precision(6);
  s << rep.variables << " variables, " << rep.constraints << " constraints\n";
  for (const std::string& e : rep.pattern_errors) s << "  pattern: " << e << "\n";
  auto one = [&](const char* what, const DerivativeResult& d, bool hessian) {
    if (!d.checked) return;
    s << "  " << what << (d.passed() ? "" : " FAILED") << ": largest entry " << d.largest << ", " << d.failing
      << " entries above their bound";
    if (d.worst.col >= 0) {
      s << "; worst relative to its bound: ";
      if (d.worst.row >= 0) s << (hessian ? var(d.worst.row) : row(d.worst.row)) << " / ";
      s << var(d.worst.col) << ": exact " << d.worst.exact << ", difference " << d.worst.difference << ", error "
        << d.worst.error << " (bound " << d.worst.bound << ")";
    }
    s << "\n";
    if (d.undeclared_count > 0) s << "    " << d.undeclared_count << " entries seen but not declared, largest first:\n";
    for (const EntryError& e : d.undeclared)
      s << "      " << (hessian ? var(e.row) : row(e.row)) << " / " << var(e.col) << ": " << e.difference << "\n";
  };
  one("objective gradient", rep.gradient, false);
  one("Jacobian", rep.jacobian, false);
  one("Hessian of the Lagrangian", rep.hessian, true);
  return s.str();
}

// The check at x, its failures reported through GoogleTest (with `what`
// naming the case); returns the report for further expectations.
inline DerivativeCheckReport expect_nlp_derivatives(optim::Nlp& nlp, const Eigen::VectorXd& x,
                                                    const DerivativeCheckOptions& o, const std::string& what = "") {
  const DerivativeCheckReport rep = check_nlp_derivatives(nlp, x, o);
  EXPECT_TRUE(rep.passed()) << what << (what.empty() ? "" : ": ") << describe(rep, o);
  EXPECT_TRUE(rep.jacobian.checked) << what;
  EXPECT_EQ(rep.hessian.checked, nlp.has_exact_hessian()) << what;
  return rep;
}

// Names of an optimal-control NLP's variables and rows (optim/ocp.hpp's
// layout: per phase a duration and each point's states and controls; per
// phase its defect rows, path rows and the linkage to the previous phase;
// then the terminal rows and the control-rate rows), for messages.
template <optim::OcpModel Model>
void name_ocp_layout(const optim::OcpTranscription<Model>& nlp, DerivativeCheckOptions& o) {
  using T = optim::OcpTranscription<Model>;
  struct Block {
    int first;
    std::string name;
  };
  std::vector<Block> vars, rows;
  int row = 0;
  const std::size_t np = nlp.spec().phases.size();
  for (std::size_t p = 0; p < np; ++p) {
    const std::string ph = "phase " + std::to_string(p) + " ";
    vars.push_back({nlp.duration_var(p), ph + "duration"});
    for (int j = 0; j < nlp.points(p); ++j) {
      const std::string point = ph + "point " + std::to_string(j);
      for (int c = 0; c < T::NZ && nlp.point_has_states(j); ++c)
        if (nlp.is_variable_state(c)) vars.push_back({nlp.var(p, j, c), point + " z" + std::to_string(c)});
      for (int c = 0; c < T::NU; ++c) vars.push_back({nlp.var(p, j, T::NZ + c), point + " u" + std::to_string(c)});
    }
    // Defect blocks per interval: separated Hermite-Simpson has a midpoint block too.
    const int k = nlp.intervals(p), per = nlp.spec().transcription == optim::Transcription::hermite_simpson ? 2 : 1;
    for (int i = 0; i < k; ++i)
      for (int b = 0; b < per; ++b)
        for (int r = 0; r < nlp.variable_states(); ++r)
          rows.push_back({row++, ph + "interval " + std::to_string(i) + " defect " + (b ? "(midpoint) " : "") + "z" +
                                     std::to_string(nlp.variable_state(r))});
    for (int j = 0; j < nlp.points(p); ++j)
      for (int c = 0; c < T::NC; ++c)
        rows.push_back({row++, ph + "point " + std::to_string(j) + " path c" + std::to_string(c)});
    if (p > 0)
      for (int r = 0; r < nlp.variable_states(); ++r) rows.push_back({row++, ph + "linkage z" + std::to_string(nlp.variable_state(r))});
  }
  for (int c = 0; c < T::NT; ++c) rows.push_back({row++, "terminal psi" + std::to_string(c)});
  const int named_rows = row, m = nlp.num_constraints();
  if (named_rows > m) return;  // not the layout described above: indices alone
  auto lookup = [](const std::vector<Block>& blocks, int i, const char* fallback) {
    for (const Block& b : blocks)
      if (b.first == i) return b.name + " [" + std::to_string(i) + "]";
    return std::string(fallback) + "[" + std::to_string(i) + "]";
  };
  o.variable_name = [vars, lookup](int i) { return lookup(vars, i, "x"); };
  o.row_name = [rows, lookup, named_rows, m](int r) {
    if (r >= named_rows && r < m) return "control-rate row [" + std::to_string(r) + "]";
    return lookup(rows, r, "g");
  };
}

// The options the optimal-control tests share: Jacobian and Hessian entries
// held to the largest entry of their row or column (or one), the Hessian's
// round-off allowance, one multiplier per row from `multiplier(row)`, sigma
// 0.7 (so a Hessian that drops the objective factor fails) and the layout's
// names in messages.
template <optim::OcpModel Model>
DerivativeCheckOptions ocp_check_options(const optim::OcpTranscription<Model>& nlp,
                                         const std::function<double(int)>& multiplier) {
  DerivativeCheckOptions o;
  o.jacobian.of = o.hessian.of = Tolerance::Of::largest_in_its_row_or_column_or_one;
  o.hessian_roundoff = 4.0;
  o.multipliers.resize(nlp.num_constraints());
  for (int r = 0; r < nlp.num_constraints(); ++r) o.multipliers[r] = multiplier(r);
  o.sigma = 0.7;
  name_ocp_layout(nlp, o);
  return o;
}

}  // namespace ascentopt::testing
