#pragma once
// Benchmark optimal-control problems as YAML files (`kind: goddard`,
// `orbit_raising`, `ssto`; sources in docs/bench.md): the problem's
// constants, an `optimize:` section (transcription, intervals, mesh
// refinement, Ipopt options), the solve with mesh refinement, and the result
// files (summary.json with `objective` and the `solver` block, trajectory.csv).
//
// Each benchmark is one model file (goddard.cpp, ...) that defines its
// BenchmarkDefinition, and one line in registry.cpp; the loader, the
// `optimize` command, the bench suite and the docs' kind list all read the
// registry.
#include <nlohmann/json.hpp>

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "optim/ipopt_solver.hpp"
#include "optim/mesh_refinement.hpp"
#include "problems/common/config_reader.hpp"

namespace ascentopt::problems {

// The shared solve settings with the benchmarks' defaults: one solve (a
// file asks for refinement with mesh_iterations), up to 2000 intervals,
// warm solves with Ipopt's own defaults.
struct BenchmarkSettings : optim::OcpSolveSettings {
  explicit BenchmarkSettings(int default_intervals = 100) {
    intervals_per_phase = default_intervals;
    mesh_iterations = 1;
    max_intervals = 2000;
    warm_options.clear();
  }
};

struct BenchmarkResult {
  optim::SolveResult solver;   // the last solve; iterations, wall_s, eval_s summed over the mesh iterations
  std::string objective_name;  // h_f, r_f or t_f
  double objective = 0.0;      // in the problem's own sense (maximised h_f, r_f; minimised t_f)
  int mesh_iterations = 0;
  int intervals = 0;           // final mesh
  int nodes = 0;               // collocation points of the final mesh
  double max_defect_error = 0.0;
  bool mesh_converged = false;  // the final mesh's largest interval error is within mesh_tolerance
  std::vector<std::string> columns;         // t, states, controls
  std::vector<std::vector<double>> samples;  // one row per collocation point
};

// A benchmark read from its file, ready to solve (OcpBenchmark<Model>).
class BenchmarkProblem {
 public:
  virtual ~BenchmarkProblem() = default;
  virtual BenchmarkResult solve(const BenchmarkSettings& settings) const = 0;
};

struct BenchmarkDefinition {
  std::string kind;          // the root `kind:` value
  std::string title;         // the bench table's case name
  std::string config_file;   // the shipped file under configs/ that the bench suite solves
  double bench_tolerance;    // allowed |objective - published optimum| in the bench suite
  int default_intervals;     // when the file's optimize: section gives none
  // Reads the `constants:` map (nullptr when the file has none: the
  // published constants); problems are recorded on the map.
  std::function<std::shared_ptr<const BenchmarkProblem>(ConfigMap* constants)> load;
};

// Every registered benchmark, in the bench table's order (registry.cpp).
const std::vector<const BenchmarkDefinition*>& benchmark_registry();
// The benchmark of a root `kind:` value, or nullptr (a mission file).
const BenchmarkDefinition* find_benchmark(const std::string& kind);

struct BenchmarkConfig {
  const BenchmarkDefinition* definition = nullptr;
  std::string name, description;
  std::shared_ptr<const BenchmarkProblem> problem;
  std::optional<double> reference_objective;  // the published optimum, for the report
  BenchmarkSettings optimize;
  const std::string& kind() const { return definition->kind; }
};

// Reads and validates a benchmark file (parsed by the command, or by its
// path); every problem is a ConfigError with the key path and line.
BenchmarkConfig load_benchmark_config(ConfigReader& file);
BenchmarkConfig load_benchmark_config(const std::string& path);

BenchmarkResult solve_benchmark(const BenchmarkConfig& config);

std::string benchmark_trajectory_csv(const BenchmarkResult& result);
nlohmann::json benchmark_summary_json(const BenchmarkConfig& config, const BenchmarkResult& result);

}  // namespace ascentopt::problems
