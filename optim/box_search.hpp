#pragma once
// NLopt behind one adapter: derivative-free maximisation over the unit box
// u in [0, 1]^n (callers map u to their own bounds, so that fractions,
// seconds and metres share one trust-region scale), with an optional
// inequality constraint g(u) <= 0, and a status in words. Used by the
// mission tuner and the power-limited mission search.
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace ascentopt::optim {

enum class BoxAlgorithm { bobyqa, cobyla, sbplx, direct_l, crs2, isres };

// Whether the algorithm takes the constraint (the others ignore it).
inline bool takes_constraints(BoxAlgorithm a) { return a == BoxAlgorithm::cobyla || a == BoxAlgorithm::isres; }

struct BoxSearchOptions {
  BoxAlgorithm algorithm = BoxAlgorithm::bobyqa;
  int max_evaluations = 100;
  double max_time_s = 0.0;              // 0: none
  double xtol_rel = 0.0, xtol_abs = 0.0;  // 0: none
  double ftol_rel = 0.0, ftol_abs = 0.0;  // 0: none
  std::vector<double> initial_step;     // per variable; empty: NLopt's choice
  unsigned population = 0;              // CRS2 and ISRES; 0: NLopt's choice
  bool seeded = false;                  // stochastic algorithms: fix the random seed
  unsigned long seed = 0;
};

// Thrown by an objective or constraint to end the search where it stands
// (its evaluation budget spent); status() is the search's status then.
class BoxSearchStop : public std::runtime_error {
 public:
  explicit BoxSearchStop(const std::string& status) : std::runtime_error(status) {}
};

using BoxFunction = std::function<double(const double* u)>;

// Maximises objective from u (updated in place to NLopt's final point; the
// caller keeps the best point it saw, since a stopped search may not
// return it). Returns "success", "stopval_reached", "ftol_reached",
// "xtol_reached", "maxeval_reached", "maxtime_reached", "roundoff_limited",
// a BoxSearchStop's status, or "nlopt failure: ...".
std::string maximize_in_unit_box(const BoxFunction& objective, const BoxFunction& constraint, std::vector<double>& u,
                                 const BoxSearchOptions& options);

}  // namespace ascentopt::optim
