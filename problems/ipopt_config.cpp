#include "problems/ipopt_config.hpp"

#include <cmath>

namespace ascentopt::problems {

void read_ipopt_section(ConfigMap& ip, optim::IpoptOptions& o) {
  ip.only_keys({"tol", "constr_viol_tol", "max_iter", "print_level", "hessian", "options"});
  o.tolerance = ip.number("tol", {1e-14, 1.0, false, false, ""}, o.tolerance);
  o.constraint_tolerance = ip.number("constr_viol_tol", {1e-14, 1.0, false, false, ""}, o.constraint_tolerance);
  o.max_iterations = ip.integer("max_iter", 1, 100000, o.max_iterations);
  o.print_level = ip.integer("print_level", 0, 12, 0);
  o.exact_hessian = ip.choice("hessian", {"exact", "lbfgs"}, "exact") == "exact";
  auto opts = ip.map("options", false);
  if (!opts) return;
  for (auto it = opts->node().begin(); it != opts->node().end(); ++it) {
    const std::string key = it->first.Scalar();
    const YAML::Node val = it->second;
    if (!val.IsScalar()) {
      opts->error(key, "expected a number or a string");
      continue;
    }
    try {
      const double d = val.as<double>();
      if (!std::isfinite(d)) {
        opts->error(key, "must be finite");
      } else if (std::floor(d) == d && std::abs(d) < 2e9 && val.Scalar().find_first_of(".eE") == std::string::npos) {
        o.integer_options[key] = static_cast<int>(d);
      } else {
        o.numeric_options[key] = d;
      }
    } catch (const YAML::Exception&) {
      o.string_options[key] = val.Scalar();
    }
  }
}

}  // namespace ascentopt::problems
