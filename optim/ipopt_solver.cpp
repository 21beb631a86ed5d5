#include "optim/ipopt_solver.hpp"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#if defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace ascentopt::optim {

namespace {

std::atomic<bool> stop_requested{false};
std::atomic<IterationObserver> iteration_observer{nullptr};

using Clock = std::chrono::steady_clock;

class Adapter : public Ipopt::TNLP {
 public:
  Adapter(Nlp& nlp, SolveResult& result, const PrimalDualStart* start) : nlp_(nlp), result_(result), start_(start) {}

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = nlp_.num_variables();
    m = nlp_.num_constraints();
    nnz_jac = static_cast<Ipopt::Index>(nlp_.jacobian_pattern().size());
    nnz_h = static_cast<Ipopt::Index>(nlp_.hessian_pattern().size());
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m, Ipopt::Number* gl,
                       Ipopt::Number* gu) override {
    Eigen::VectorXd a, b, c, d;
    nlp_.bounds(a, b, c, d);
    std::copy(a.data(), a.data() + n, xl);
    std::copy(b.data(), b.data() + n, xu);
    std::copy(c.data(), c.data() + m, gl);
    std::copy(d.data(), d.data() + m, gu);
    x_lo_ = a;
    x_hi_ = b;
    g_lo_ = c;
    g_hi_ = d;
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number* z_L,
                          Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda, Ipopt::Number* lambda) override {
    if (init_x) {
      const Eigen::VectorXd x0 = start_ ? start_->x : nlp_.initial_guess();
      for (Ipopt::Index i = 0; i < n; ++i) x[i] = std::clamp(x0[i], x_lo_[i], x_hi_[i]);
    }
    if (init_z) {
      if (!start_) return false;
      std::copy(start_->lower_bound_multipliers.data(), start_->lower_bound_multipliers.data() + n, z_L);
      std::copy(start_->upper_bound_multipliers.data(), start_->upper_bound_multipliers.data() + n, z_U);
    }
    if (init_lambda) {
      if (!start_) return false;
      std::copy(start_->multipliers.data(), start_->multipliers.data() + m, lambda);
    }
    return true;
  }
  bool get_scaling_parameters(Ipopt::Number& obj_scaling, bool& use_x_scaling, Ipopt::Index n, Ipopt::Number* x_scaling,
                              bool& use_g_scaling, Ipopt::Index m, Ipopt::Number* g_scaling) override {
    obj_scaling = nlp_.objective_scaling();
    const Eigen::VectorXd xs = nlp_.variable_scaling(), gs = nlp_.constraint_scaling();
    use_x_scaling = true;
    use_g_scaling = true;
    std::copy(xs.data(), xs.data() + n, x_scaling);
    std::copy(gs.data(), gs.data() + m, g_scaling);
    return true;
  }
  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    const Timer t(eval_seconds_);
    return guarded([&] {
      f = nlp_.objective(x);
      return std::isfinite(f);
    });
  }
  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* grad) override {
    const Timer t(eval_seconds_);
    return guarded([&] {
      nlp_.objective_gradient(x, grad);
      return true;
    });
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Number* g) override {
    const Timer t(eval_seconds_);
    return guarded([&] {
      nlp_.constraints(x, g);
      return std::all_of(g, g + m, [](double v) { return std::isfinite(v); });
    });
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index nele, Ipopt::Index* rows,
                  Ipopt::Index* cols, Ipopt::Number* values) override {
    const Timer t(eval_seconds_);
    if (!values) {
      const SparsityPattern& p = nlp_.jacobian_pattern();
      for (Ipopt::Index e = 0; e < nele; ++e) {
        rows[e] = p.rows[static_cast<std::size_t>(e)];
        cols[e] = p.cols[static_cast<std::size_t>(e)];
      }
      return true;
    }
    return guarded([&] {
      nlp_.jacobian_values(x, values);
      return true;
    });
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number sigma, Ipopt::Index, const Ipopt::Number* lambda,
              bool, Ipopt::Index nele, Ipopt::Index* rows, Ipopt::Index* cols, Ipopt::Number* values) override {
    const Timer t(eval_seconds_);
    if (!values) {
      const SparsityPattern& p = nlp_.hessian_pattern();
      for (Ipopt::Index e = 0; e < nele; ++e) {
        rows[e] = p.rows[static_cast<std::size_t>(e)];
        cols[e] = p.cols[static_cast<std::size_t>(e)];
      }
      return true;
    }
    return guarded([&] {
      nlp_.hessian_values(x, sigma, lambda, values);
      return true;
    });
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Index,
                             const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    result_.iterations = iter;
    if (const IterationObserver observe = iteration_observer.load()) observe(iter);
    return !stop_requested.load();
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number* z_L,
                         const Ipopt::Number* z_U, Ipopt::Index m, const Ipopt::Number* g, const Ipopt::Number* lambda,
                         Ipopt::Number obj, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    result_.x = Eigen::Map<const Eigen::VectorXd>(x, n);
    result_.multipliers = Eigen::Map<const Eigen::VectorXd>(lambda, m);
    result_.lower_bound_multipliers = Eigen::Map<const Eigen::VectorXd>(z_L, n);
    result_.upper_bound_multipliers = Eigen::Map<const Eigen::VectorXd>(z_U, n);
    result_.objective = obj;
    double viol = 0.0;
    for (Ipopt::Index i = 0; i < n; ++i) viol = std::max({viol, x_lo_[i] - x[i], x[i] - x_hi_[i]});
    for (Ipopt::Index i = 0; i < m; ++i) viol = std::max({viol, g_lo_[i] - g[i], g[i] - g_hi_[i]});
    result_.max_violation = viol;
  }

  double eval_seconds() const { return eval_seconds_; }

 private:
  // A trial point outside a model's domain (the integrator of a shooting
  // segment failing, a negative density) is an evaluation error: Ipopt then
  // shortens the step instead of the solve aborting.
  template <class F>
  static bool guarded(const F& f) {
    try {
      return f();
    } catch (const std::exception&) {
      return false;
    }
  }

  struct Timer {
    explicit Timer(double& acc) : acc_(acc), start_(Clock::now()) {}
    ~Timer() { acc_ += std::chrono::duration<double>(Clock::now() - start_).count(); }
    double& acc_;
    Clock::time_point start_;
  };
  Nlp& nlp_;
  SolveResult& result_;
  const PrimalDualStart* start_;
  Eigen::VectorXd x_lo_, x_hi_, g_lo_, g_hi_;
  double eval_seconds_ = 0.0;
};

std::string status_words(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "success";
    case Ipopt::Solved_To_Acceptable_Level: return "solved to acceptable level";
    case Ipopt::Infeasible_Problem_Detected: return "infeasible problem detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "search direction becomes too small";
    case Ipopt::Diverging_Iterates: return "diverging iterates";
    case Ipopt::User_Requested_Stop: return "user requested stop";
    case Ipopt::Feasible_Point_Found: return "feasible point found";
    case Ipopt::Maximum_Iterations_Exceeded: return "maximum iterations exceeded";
    case Ipopt::Restoration_Failed: return "restoration failed";
    case Ipopt::Error_In_Step_Computation: return "error in step computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "maximum CPU time exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "not enough degrees of freedom";
    case Ipopt::Invalid_Problem_Definition: return "invalid problem definition";
    case Ipopt::Invalid_Option: return "invalid option";
    case Ipopt::Invalid_Number_Detected: return "invalid number detected";
    default: return "internal error (status " + std::to_string(static_cast<int>(s)) + ")";
  }
}

}  // namespace

void keep_solver_memory_in_heap() {
#if defined(__GLIBC__)
  // Setting either threshold also switches off glibc's dynamic adjustment
  // of the mmap threshold, which is what makes the behaviour repeatable.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#if defined(MADV_HUGEPAGE)
  // The heap grows in 64 MiB steps of address space and asks for
  // transparent huge pages, so what a solve touches faults in 2 MiB at a
  // time, not 4 KiB (as glibc's own glibc.malloc.hugetlb=1 tunable does,
  // which only the environment can set). Pages are still only taken when
  // touched; where THP is off the advice is ignored.
  constexpr std::uintptr_t pad = std::uintptr_t{64} << 20, probe_size = std::uintptr_t{1} << 20;
  constexpr std::uintptr_t huge = std::uintptr_t{2} << 20;
  mallopt(M_TOP_PAD, static_cast<int>(pad));
  void* probe = std::malloc(probe_size);  // below the mmap threshold: grows the heap by it and the pad
  const auto begin = (reinterpret_cast<std::uintptr_t>(probe) + huge - 1) & ~(huge - 1);
  const auto end = reinterpret_cast<std::uintptr_t>(sbrk(0)) & ~(huge - 1);
  // Only a block from the main heap, which the growth just made at most
  // probe + pad long (not a sanitizer's block, nor an mmap'd one).
  if (probe && end > begin && end - begin <= probe_size + pad)
    madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  std::free(probe);
#endif
#endif
}

void request_solver_stop() { stop_requested.store(true); }
void clear_solver_stop() { stop_requested.store(false); }
void set_iteration_observer(IterationObserver observer) { iteration_observer.store(observer); }

SolveResult solve_with_ipopt(Nlp& nlp, const IpoptOptions& options, const PrimalDualStart* point) {
  SolveResult result;
  const auto start = Clock::now();
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", options.print_level);
  app->Options()->SetStringValue("sb", "yes");  // no banner
  app->Options()->SetNumericValue("tol", options.tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", options.constraint_tolerance);
  app->Options()->SetIntegerValue("max_iter", options.max_iterations);
  app->Options()->SetStringValue("nlp_scaling_method", "user-scaling");
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  // With MUMPS's automatic choice of fill-reducing ordering the same RABCC
  // solve took different round-off paths from run to run (its replay error
  // varied by kilometres; the choice may fall on SCOTCH, which seeds its
  // generator); a fixed AMF ordering gives the same answer every run and
  // the same iterations as before on delta2. The YAML's options may
  // override it.
  app->Options()->SetIntegerValue("mumps_pivot_order", 2);
  if (!options.exact_hessian || !nlp.has_exact_hessian()) app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  for (const auto& [k, v] : options.string_options) app->Options()->SetStringValue(k, v);
  for (const auto& [k, v] : options.numeric_options) app->Options()->SetNumericValue(k, v);
  for (const auto& [k, v] : options.integer_options) app->Options()->SetIntegerValue(k, v);
  if (point && !point->fits(nlp.num_variables(), nlp.num_constraints())) point = nullptr;
  if (point) {
    auto set_unless_given = [&](const char* name, double value) {
      if (!options.numeric_options.count(name)) app->Options()->SetNumericValue(name, value);
    };
    app->Options()->SetStringValue("warm_start_init_point", "yes");
    for (const char* name : {"warm_start_bound_push", "warm_start_bound_frac", "warm_start_slack_bound_push",
                             "warm_start_slack_bound_frac", "warm_start_mult_bound_push"})
      set_unless_given(name, 1e-9);
    set_unless_given("mu_init", 1e-6);
  }
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    result.status = "ipopt initialisation failed";
    return result;
  }
  Ipopt::SmartPtr<Adapter> adapter = new Adapter(nlp, result, point);
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(adapter)));
  result.status = status_words(status);
  result.success = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  if (Ipopt::IsValid(app->Statistics())) result.iterations = app->Statistics()->IterationCount();
  result.eval_seconds = adapter->eval_seconds();
  result.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace ascentopt::optim
