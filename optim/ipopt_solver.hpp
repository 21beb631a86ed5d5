#pragma once
// Ipopt behind an adapter: the Nlp in, a result out (status in words,
// iterations, objective, maximum constraint violation, and the wall time
// split into solver and function-evaluation time).
#include <Eigen/Core>
#include <map>
#include <string>

#include "optim/nlp.hpp"

namespace ascentopt::optim {

struct IpoptOptions {
  double tolerance = 1e-8;
  double constraint_tolerance = 1e-6;  // unscaled: Ipopt tests it on the model's own units
  int max_iterations = 3000;
  bool exact_hessian = true;       // false: L-BFGS
  int print_level = 0;
  std::map<std::string, std::string> string_options;
  std::map<std::string, double> numeric_options;
  std::map<std::string, int> integer_options;
};

struct SolveResult {
  bool success = false;          // Ipopt converged (to the tolerance or acceptably)
  std::string status;            // "success" or Ipopt's status in words
  int iterations = 0;
  double objective = 0.0;        // of the Nlp (minimised form)
  double max_violation = 0.0;    // largest bound or constraint violation, unscaled
  double wall_seconds = 0.0;
  double eval_seconds = 0.0;
  Eigen::VectorXd x;             // the last iterate (the solution on success)
  Eigen::VectorXd multipliers;   // constraint multipliers
  Eigen::VectorXd lower_bound_multipliers, upper_bound_multipliers;  // z_L, z_U (Ipopt's signs: both >= 0)
};

// A primal-dual start: a converged solution of an NLP of the same
// structure (a neighbouring problem on the same mesh). Ipopt starts from
// these multipliers too (warm_start_init_point), with its warm-start bound
// pushes small so the point stays where it is.
struct PrimalDualStart {
  Eigen::VectorXd x, multipliers, lower_bound_multipliers, upper_bound_multipliers;
  bool fits(int variables, int constraints) const {
    return x.size() == variables && lower_bound_multipliers.size() == variables &&
           upper_bound_multipliers.size() == variables && multipliers.size() == constraints;
  }
};

SolveResult solve_with_ipopt(Nlp& nlp, const IpoptOptions& options, const PrimalDualStart* start = nullptr);

// Keeps the factorisations' workspaces in the heap between Ipopt
// iterations (glibc's malloc: mmap threshold 32 MiB, trim threshold 1 GiB).
// MUMPS allocates and frees its arrays around every factorisation; above
// glibc's default (dynamic) mmap threshold each of those is a fresh mapping
// whose pages fault in again, which cost 10-20 % of a Goddard or SSTO solve
// (docs/bench.md, "Where the time goes"). It also asks for transparent huge
// pages on the heap's first 64 MiB, so a short process's first solve faults
// its memory in 2 MiB at a time (Delta III's whole process 0.123 -> 0.111 s,
// at 2-23 MiB more resident memory). Process-wide, so the program
// calls it once at start-up (app/main.cpp); a library user may too. A no-op
// where the C library is not glibc.
void keep_solver_memory_in_heap();

// Set to request that a running solve stops at its next iteration (SIGINT).
void request_solver_stop();
void clear_solver_stop();

// Called at the start of every Ipopt iteration with its number (before the
// stop request is read), or never when null: the app's fault injection for
// the interrupt path raises SIGINT from here.
using IterationObserver = void (*)(int iteration);
void set_iteration_observer(IterationObserver observer);

}  // namespace ascentopt::optim
