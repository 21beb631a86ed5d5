#include "optim/box_search.hpp"

#include <nlopt.hpp>

#include <optional>

namespace ascentopt::optim {
namespace {

nlopt::algorithm to_nlopt(BoxAlgorithm a) {
  switch (a) {
    case BoxAlgorithm::bobyqa: return nlopt::LN_BOBYQA;
    case BoxAlgorithm::cobyla: return nlopt::LN_COBYLA;
    case BoxAlgorithm::sbplx: return nlopt::LN_SBPLX;
    case BoxAlgorithm::direct_l: return nlopt::GN_DIRECT_L;
    case BoxAlgorithm::crs2: return nlopt::GN_CRS2_LM;
    case BoxAlgorithm::isres: return nlopt::GN_ISRES;
  }
  return nlopt::LN_BOBYQA;
}

const char* result_name(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval_reached";
    case nlopt::FTOL_REACHED: return "ftol_reached";
    case nlopt::XTOL_REACHED: return "xtol_reached";
    case nlopt::MAXEVAL_REACHED: return "maxeval_reached";
    case nlopt::MAXTIME_REACHED: return "maxtime_reached";
    default: return "failure";
  }
}

struct Callbacks {
  const BoxFunction& objective;
  const BoxFunction& constraint;
  std::optional<std::string> stopped;  // a BoxSearchStop's status

  double call(const BoxFunction& f, const double* u) {
    try {
      return f(u);
    } catch (const BoxSearchStop& s) {
      stopped = s.what();
      throw nlopt::forced_stop();
    }
  }
  static double objective_cb(unsigned, const double* u, double*, void* data) {
    auto* c = static_cast<Callbacks*>(data);
    return c->call(c->objective, u);
  }
  static double constraint_cb(unsigned, const double* u, double*, void* data) {
    auto* c = static_cast<Callbacks*>(data);
    return c->call(c->constraint, u);
  }
};

}  // namespace

std::string maximize_in_unit_box(const BoxFunction& objective, const BoxFunction& constraint, std::vector<double>& u,
                                 const BoxSearchOptions& o) {
  const auto n = static_cast<unsigned>(u.size());
  if (o.seeded) nlopt::srand(o.seed);
  nlopt::opt opt(to_nlopt(o.algorithm), n);
  Callbacks callbacks{objective, constraint, std::nullopt};
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_max_objective(&Callbacks::objective_cb, &callbacks);
  if (constraint && takes_constraints(o.algorithm)) opt.add_inequality_constraint(&Callbacks::constraint_cb, &callbacks, 0.0);
  opt.set_maxeval(o.max_evaluations);
  if (o.max_time_s > 0) opt.set_maxtime(o.max_time_s);
  if (o.xtol_rel > 0) opt.set_xtol_rel(o.xtol_rel);
  if (o.xtol_abs > 0) opt.set_xtol_abs(std::vector<double>(n, o.xtol_abs));
  if (o.ftol_rel > 0) opt.set_ftol_rel(o.ftol_rel);
  if (o.ftol_abs > 0) opt.set_ftol_abs(o.ftol_abs);
  if (!o.initial_step.empty()) opt.set_initial_step(o.initial_step);
  if (o.population > 0) opt.set_population(o.population);
  double f = 0;
  try {
    return result_name(opt.optimize(u, f));
  } catch (const nlopt::forced_stop&) {
    return callbacks.stopped.value_or("forced_stop");
  } catch (const nlopt::roundoff_limited&) {
    return "roundoff_limited";
  } catch (const std::runtime_error& e) {
    if (callbacks.stopped) return *callbacks.stopped;
    return std::string("nlopt failure: ") + e.what();
  }
}

}  // namespace ascentopt::optim
