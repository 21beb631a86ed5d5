#include "problems/common/optimize_section.hpp"

#include <fmt/format.h>

#include <cmath>

namespace ascentopt::problems {

std::vector<std::string> solve_setting_keys() {
  return {"transcription", "intervals_per_phase", "intervals", "mesh_iterations", "mesh_tolerance", "mesh_refinement",
          "max_intervals", "shooting_tolerance", "ipopt"};
}

void read_solve_settings(ConfigMap& o, optim::OcpSolveSettings& st, std::size_t phases) {
  const std::string transcription =
      o.choice("transcription", {"hermite_simpson", "hermite_simpson_compressed", "trapezoidal", "multiple_shooting"},
               optim::transcription_name(st.transcription));
  st.transcription = transcription == "trapezoidal"                  ? optim::Transcription::trapezoidal
                     : transcription == "multiple_shooting"          ? optim::Transcription::multiple_shooting
                     : transcription == "hermite_simpson_compressed" ? optim::Transcription::hermite_simpson_compressed
                                                                     : optim::Transcription::hermite_simpson;
  st.intervals_per_phase = o.integer("intervals_per_phase", 1, 2000, st.intervals_per_phase);
  // `intervals`: one count for every phase, or a list of one per phase.
  if (o.has("intervals")) {
    const YAML::Node n = o.node()["intervals"];
    if (n.IsScalar()) {
      st.intervals_per_phase = o.integer("intervals", 1, 2000, st.intervals_per_phase);
    } else if (!n.IsSequence() || n.size() != phases) {
      o.error("intervals", fmt::format("expected an interval count, or a list of {} (one per phase)", phases));
    } else {
      st.intervals.clear();
      for (std::size_t i = 0; i < n.size(); ++i) {
        int k = 0;
        try {
          k = n[i].as<int>();
        } catch (const YAML::Exception&) {
          k = 0;
        }
        if (k < 1 || k > 2000) {
          o.error("intervals", fmt::format("element {} must be an integer in [1, 2000]", i));
          break;
        }
        st.intervals.push_back(k);
      }
    }
  }
  st.mesh_iterations = o.integer("mesh_iterations", 1, 20, st.mesh_iterations);
  st.mesh_tolerance = o.number("mesh_tolerance", {1e-14, 1.0, false, false, ""}, st.mesh_tolerance);
  const char* policy = st.refinement == optim::RefinementPolicy::bisect_intervals ? "bisect"
                       : st.refinement == optim::RefinementPolicy::error_order    ? "error_order"
                                                                                  : "double";
  const std::string refinement = o.choice("mesh_refinement", {"double", "bisect", "error_order"}, policy);
  st.refinement = refinement == "bisect"        ? optim::RefinementPolicy::bisect_intervals
                  : refinement == "error_order" ? optim::RefinementPolicy::error_order
                                                : optim::RefinementPolicy::double_intervals;
  st.max_intervals = o.integer("max_intervals", 1, 4000, st.max_intervals);
  int first_max = st.intervals_per_phase;
  for (int k : st.intervals) first_max = std::max(first_max, k);
  if (o.valid("max_intervals") && st.max_intervals < first_max)
    o.error("max_intervals", fmt::format("must not be below the first mesh's {} intervals", first_max));
  st.shooting_tolerance = o.number("shooting_tolerance", {1e-13, 1e-3, false, false, ""}, st.shooting_tolerance);
  if (auto ip = o.map("ipopt", false)) read_ipopt_section(*ip, st.ipopt);
}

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
