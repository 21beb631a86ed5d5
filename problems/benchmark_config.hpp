#pragma once
// Benchmark optimal-control problems as YAML files (`kind: goddard`,
// `orbit_raising`, `ssto`; sources in docs/bench.md): the problem's
// constants, an `optimize:` section (transcription, intervals, mesh
// refinement, Ipopt options), the solve with mesh refinement, and the result
// files (summary.json with `objective` and the `solver` block, trajectory.csv).
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "optim/collocation.hpp"
#include "optim/ipopt_solver.hpp"
#include "optim/mesh_refinement.hpp"
#include "problems/benchmark_ocp.hpp"

namespace ascentopt::problems {

enum class BenchmarkKind { goddard, orbit_raising, ssto };

// The root `kind:` values this loader reads.
bool is_benchmark_kind(const std::string& kind);
// The file's benchmark kind, or nothing when its root `kind:` is absent or
// another kind (a mission). Unreadable or malformed files throw ConfigError.
std::optional<BenchmarkKind> peek_benchmark_kind(const std::string& path);
const char* kind_name(BenchmarkKind kind);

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

struct BenchmarkConfig {
  BenchmarkKind kind = BenchmarkKind::goddard;
  std::string name, description;
  GoddardModel goddard;
  OrbitRaisingModel orbit_raising;
  SstoParameters ssto;
  std::optional<double> reference_objective;  // the published optimum, for the report
  BenchmarkSettings optimize;
};

// Reads and validates a benchmark file; every problem is a ConfigError with
// the key path and line.
BenchmarkConfig load_benchmark_config(const std::string& path);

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

BenchmarkResult solve_benchmark(const BenchmarkConfig& config);

std::string benchmark_trajectory_csv(const BenchmarkResult& result);
nlohmann::json benchmark_summary_json(const BenchmarkConfig& config, const BenchmarkResult& result);

}  // namespace ascentopt::problems
