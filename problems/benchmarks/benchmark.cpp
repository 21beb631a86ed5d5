#include "problems/benchmarks/benchmark.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "problems/common/config_reader.hpp"
#include "problems/common/optimize_section.hpp"
#include "problems/common/outputs.hpp"

namespace ascentopt::problems {

namespace {

BenchmarkSettings read_optimize(ConfigMap& root, int default_intervals) {
  BenchmarkSettings st(default_intervals);
  auto o = root.map("optimize", false);
  if (!o) return st;
  o->only_keys(solve_setting_keys());
  read_solve_settings(*o, st, 1);
  return st;
}

BenchmarkConfig read_benchmark(ConfigReader& reader) {
  ConfigMap root = reader.root();
  root.only_keys({"kind", "name", "description", "constants", "reference_objective", "optimize"});
  std::vector<std::string> kinds;
  for (const BenchmarkDefinition* d : benchmark_registry()) kinds.push_back(d->kind);
  BenchmarkConfig c;
  c.definition = find_benchmark(root.choice("kind", kinds));
  if (!c.definition) reader.throw_if_errors();
  c.name = root.string("name", c.definition->kind);
  c.description = root.string("description", "");
  if (root.has("reference_objective")) c.reference_objective = root.number("reference_objective", Range::any());
  auto constants = root.map("constants", false);
  c.problem = c.definition->load(constants ? &*constants : nullptr);
  c.optimize = read_optimize(root, c.definition->default_intervals);
  reader.throw_if_errors();
  return c;
}

}  // namespace

BenchmarkConfig load_benchmark_config(ConfigReader& file) { return read_guarded(file, read_benchmark); }

BenchmarkConfig load_benchmark_config(const std::string& path) { return read_file_guarded(path, read_benchmark); }

BenchmarkResult solve_benchmark(const BenchmarkConfig& c) { return c.problem->solve(c.optimize); }

std::string benchmark_trajectory_csv(const BenchmarkResult& r) {
  std::string out;
  for (std::size_t i = 0; i < r.columns.size(); ++i) out += (i ? "," : "") + r.columns[i];
  out += "\n";
  for (const auto& row : r.samples) {
    for (std::size_t i = 0; i < row.size(); ++i) out += fmt::format("{}{:.12g}", i ? "," : "", row[i]);
    out += "\n";
  }
  return out;
}

nlohmann::json benchmark_summary_json(const BenchmarkConfig& c, const BenchmarkResult& r) {
  nlohmann::json j;
  j["kind"] = c.kind();
  j["name"] = c.name;
  j["objective"] = r.objective;
  j["objective_name"] = r.objective_name;
  if (c.reference_objective) {
    j["reference_objective"] = *c.reference_objective;
    j["relative_error"] = std::abs(r.objective - *c.reference_objective) / std::abs(*c.reference_objective);
  }
  j["solver"] = solver_json({.solver = r.solver,
                             .iterations = r.solver.iterations,
                             .iterations_per_mesh = {},
                             .wall_seconds = r.solver.wall_seconds,
                             .eval_seconds = r.solver.eval_seconds,
                             .mesh_iterations = r.mesh_iterations,
                             .intervals = {r.intervals},
                             .points = r.nodes,
                             .variables = 0,
                             .constraints = 0,
                             .max_defect_error = r.max_defect_error,
                             .mesh_converged = r.mesh_converged,
                             .settings = c.optimize});
  if (!r.samples.empty()) {
    nlohmann::json fin;
    for (std::size_t i = 0; i < r.columns.size(); ++i) fin[r.columns[i]] = r.samples.back()[i];
    j["final_point"] = fin;
  }
  return j;
}

}  // namespace ascentopt::problems
