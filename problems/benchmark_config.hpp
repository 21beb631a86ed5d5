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
#include "problems/benchmark_ocp.hpp"

namespace ascentopt::problems {

enum class BenchmarkKind { goddard, orbit_raising, ssto };

// The root `kind:` values this loader reads.
bool is_benchmark_kind(const std::string& kind);
// The file's benchmark kind, or nothing when its root `kind:` is absent or
// another kind (a mission). Unreadable or malformed files throw ConfigError.
std::optional<BenchmarkKind> peek_benchmark_kind(const std::string& path);
const char* kind_name(BenchmarkKind kind);

struct BenchmarkSettings {
  optim::Transcription transcription = optim::Transcription::hermite_simpson;
  int intervals = 100;
  // Solves in all: after each, if the largest interval error exceeds the
  // tolerance, the intervals double (up to max_intervals), warm-started from
  // the last solution.
  int mesh_iterations = 1;
  double mesh_tolerance = 1e-6;
  int max_intervals = 2000;
  optim::IpoptOptions ipopt;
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
