#pragma once
// Result files: summary.json (numbers a script can read) and trajectory.csv
// (one row per output time). Files are written to a temporary name and
// renamed, so a reader never sees a half-written file.
#include <nlohmann/json.hpp>
#include <string>

#include "core/mission.hpp"
#include "core/simulate.hpp"
#include "optim/ipopt_solver.hpp"
#include "optim/mesh_refinement.hpp"

namespace ascentopt::problems {

nlohmann::json summary_json(const core::Mission& mission, const core::SimulationResult& result);
// globe: the globe model's columns too (inertial speed, latitude,
// longitude, heading as an azimuth).
std::string trajectory_csv(const core::SimulationResult& result, bool globe = false);
void write_file_atomically(const std::string& path, const std::string& content);

// What the `solver` block of every optimum's summary.json reports: the last
// Ipopt solve, and the meshes that led to it.
struct SolverReport {
  const optim::SolveResult& solver;
  int iterations = 0;                  // all solves
  std::vector<int> iterations_per_mesh;
  double wall_seconds = 0.0, eval_seconds = 0.0;
  int mesh_iterations = 0;
  std::vector<int> intervals;          // per phase, of the last mesh
  int points = 0;                      // collocation points or shooting nodes, all phases
  int variables = 0, constraints = 0;  // of the last NLP; 0: not reported
  double max_defect_error = 0.0;
  bool mesh_converged = false;         // every interval of the last mesh within the tolerance
  const optim::OcpSolveSettings& settings;
};
nlohmann::json solver_json(const SolverReport& report);

}  // namespace ascentopt::problems
