#include "app/bench_command.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "problems/bench_suite.hpp"
#include "problems/benchmark_config.hpp"
#include "problems/outputs.hpp"

namespace ascentopt::app {

void register_bench(CLI::App& app, BenchCommand& c) {
  c.subcommand = app.add_subcommand("bench", "Macro benchmark suite: published optimal-control problems and the thesis missions");
  c.subcommand->add_option("--json", c.json_file, "Also write the results as JSON to this file");
  c.subcommand->add_flag("--quick", c.quick, "Smoke test: one run per case, coarse meshes for the missions");
  c.subcommand->add_option("--repeats", c.repeats, "Runs per case (median wall time reported)")->check(CLI::Range(1, 100));
  c.subcommand->add_option("--configs", c.configs_dir, "Directory holding goddard.yaml, delta2.yaml, ...");
  std::vector<std::string> case_names;
  for (const problems::BenchCase& bc : problems::bench_cases()) case_names.push_back(bc.name);
  // An unknown name is a usage error (exit 2) that lists the valid ones.
  c.subcommand->add_option("--case", c.only, "Run only this case (repeatable)")->check(CLI::IsMember(case_names));
  c.subcommand->add_flag("--scaling", c.scaling, "Delta III scaling run: time per iteration and total time against the NLP size");
  c.subcommand->add_option("--sizes", c.scaling_sizes, "Intervals per phase of the scaling run (default 10 20 40 80 160 320)")
      ->check(CLI::Range(2, 2000));
}

int BenchCommand::run() const {
  problems::BenchOptions opt;
  opt.configs_dir = configs_dir;
  opt.quick = quick;
  opt.repeats = repeats;
  opt.only = only;
  if (scaling) {
    fmt::print("ascentopt bench --scaling: Delta III, one cold-start solve per mesh, median of {} run(s), each size in its own process\n",
               quick ? 1 : std::min(repeats, 3));
    const problems::ScalingReport s = problems::run_delta3_scaling(opt, scaling_sizes);
    fmt::print("{}", problems::scaling_table(s));
    if (!json_file.empty()) {
      const std::filesystem::path p(json_file);
      if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
      problems::write_file_atomically(json_file, problems::scaling_json(s).dump(2) + "\n");
      fmt::print("wrote {}\n", json_file);
    }
    bool all = true;
    for (const auto& r : s.rows) all = all && r.converged;
    return all ? 0 : 1;
  }
  fmt::print("ascentopt bench{}: {} run(s) per case, each case in its own process\n", quick ? " --quick" : "",
             quick ? 1 : repeats);
  const problems::BenchReport report = problems::run_bench_suite(opt);
  fmt::print("{}", problems::bench_table(report));
  if (!json_file.empty()) {
    const std::filesystem::path p(json_file);
    if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
    problems::write_file_atomically(json_file, problems::bench_json(report).dump(2) + "\n");
    fmt::print("wrote {}\n", json_file);
  }
  fmt::print("{}\n", report.ok ? "all supported cases converged and passed their checks" : "FAILED: a case did not pass");
  return report.ok ? 0 : 1;
}

int run_benchmark_optimize(const std::string& config, const std::string& out_dir) {
  const problems::BenchmarkConfig cfg = problems::load_benchmark_config(config);
  const problems::BenchmarkResult r = problems::solve_benchmark(cfg);
  fmt::print("benchmark: {} ({})\n", cfg.name, problems::kind_name(cfg.kind));
  fmt::print("solver: {} after {} iterations, {} mesh iteration(s), {} intervals ({} points), max violation {:.2e}, "
             "wall {:.3f} s (evaluations {:.3f} s), max interval error {:.2e}\n",
             r.solver.status, r.solver.iterations, r.mesh_iterations, r.intervals, r.nodes, r.solver.max_violation,
             r.solver.wall_seconds, r.solver.eval_seconds, r.max_defect_error);
  if (!r.mesh_converged)
    fmt::print("note: the largest interval error {:.2e} is above the mesh tolerance {:.2e} after {} mesh iteration(s)\n",
               r.max_defect_error, cfg.optimize.mesh_tolerance, r.mesh_iterations);
  fmt::print("objective {} = {:.9g}", r.objective_name, r.objective);
  if (cfg.reference_objective)
    fmt::print(" (reference {:.9g}, relative difference {:.2e})", *cfg.reference_objective,
               std::abs(r.objective - *cfg.reference_objective) / std::abs(*cfg.reference_objective));
  fmt::print("\n");
  if (!out_dir.empty()) {
    std::filesystem::create_directories(out_dir);
    problems::write_file_atomically(out_dir + "/trajectory.csv", problems::benchmark_trajectory_csv(r));
    problems::write_file_atomically(out_dir + "/summary.json", problems::benchmark_summary_json(cfg, r).dump(2) + "\n");
    fmt::print("wrote {}/summary.json and {}/trajectory.csv\n", out_dir, out_dir);
  }
  return r.solver.success ? 0 : 1;
}

}  // namespace ascentopt::app
