#pragma once
// A nonlinear program as the solvers see it: bounds, a start, the objective
// (minimised), constraints with a sparse Jacobian and the sparse Hessian of
// the Lagrangian (lower triangle), and scaling from reference magnitudes.
#include <Eigen/Core>
#include <vector>

namespace ascentopt::optim {

struct SparsityPattern {
  std::vector<int> rows, cols;
  std::size_t size() const { return rows.size(); }
};

class Nlp {
 public:
  virtual ~Nlp() = default;
  virtual int num_variables() const = 0;
  virtual int num_constraints() const = 0;
  virtual void bounds(Eigen::VectorXd& x_lo, Eigen::VectorXd& x_hi, Eigen::VectorXd& g_lo,
                      Eigen::VectorXd& g_hi) const = 0;
  virtual Eigen::VectorXd initial_guess() const = 0;
  virtual double objective(const double* x) = 0;
  virtual void objective_gradient(const double* x, double* gradient) = 0;
  virtual void constraints(const double* x, double* g) = 0;
  virtual const SparsityPattern& jacobian_pattern() const = 0;
  virtual void jacobian_values(const double* x, double* values) = 0;
  // False: no exact Hessian; the solver approximates it (L-BFGS).
  virtual bool has_exact_hessian() const { return true; }
  virtual const SparsityPattern& hessian_pattern() const = 0;  // lower triangle (row >= col)
  virtual void hessian_values(const double* x, double objective_factor, const double* multipliers,
                              double* values) = 0;
  // Multiply each variable, constraint and the objective by these so the
  // scaled problem is O(1) (Ipopt's user scaling).
  virtual Eigen::VectorXd variable_scaling() const { return Eigen::VectorXd::Ones(num_variables()); }
  virtual Eigen::VectorXd constraint_scaling() const { return Eigen::VectorXd::Ones(num_constraints()); }
  virtual double objective_scaling() const { return 1.0; }
};

}  // namespace ascentopt::optim
