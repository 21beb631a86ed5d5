#pragma once
// The macro benchmark suite behind `ascentopt bench`: each case (the
// published benchmarks Goddard, orbit raising, SSTO; the thesis missions
// optimised; Betts' Delta III) is solved several times in a child process of
// its own, so a crash or an unsupported mission becomes a row and each row's
// peak memory (the child's ru_maxrss) is its own. Correctness is checked per
// case (the published optimum within a stated tolerance; a mission's optimum
// at least its hand-tuned flight); timings are reported, never asserted.
#include <nlohmann/json.hpp>

#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace ascentopt::bench {

struct BenchOptions {
  std::string configs_dir = "configs";  // where goddard.yaml, delta2.yaml, ... are
  // Smoke-test mode: one run per case, thesis missions on a coarse single
  // mesh; benchmark problems keep their configured meshes (they are small).
  bool quick = false;
  int repeats = 5;                      // runs per case (the median is reported); quick: 1
  std::vector<std::string> only;        // case names to run (empty: all)
};

struct BenchRow {
  std::string name;            // case
  std::string objective_name;  // h_f, r_f, t_f, final mass kg
  std::string reference_kind;  // "published" or "hand-tuned" (a mission: the optimum must not be below it)
  bool supported = true;       // false: the optimiser does not handle this case (the note says why)
  bool converged = false;      // every run's solver converged
  bool correct = false;        // the objective met the case's check
  double objective = std::numeric_limits<double>::quiet_NaN();
  double reference = std::numeric_limits<double>::quiet_NaN();
  double relative_error = std::numeric_limits<double>::quiet_NaN();  // |obj - ref| / |ref| (missions: signed gain)
  double tolerance = 0.0;       // allowed |obj - ref| for published references
  int iterations = 0;           // Ipopt iterations of one run (all mesh iterations)
  int nodes = 0;                // intervals of the final mesh, all phases
  int runs = 0;
  double median_wall_s = 0.0, min_wall_s = 0.0, max_wall_s = 0.0;
  double eval_share = 0.0;      // function-evaluation time / solver wall time, over all runs
  long peak_rss_kb = 0;         // the case's child process
  double cpu_s = 0.0;           // CPU time of one run (the child's user + system time / runs)
  std::string note;
};

struct BenchCase {
  std::string name;
  // One run: fills everything but the timing aggregates and the memory.
  std::function<BenchRow(const BenchOptions&)> run;
};

// The suite's cases, in table order.
std::vector<BenchCase> bench_cases();

struct BenchReport {
  std::vector<BenchRow> rows;
  bool ok = true;  // every supported case converged and passed its check
};

BenchReport run_bench_suite(const BenchOptions& options);
std::string bench_table(const BenchReport& report);
// The same rows as a Markdown table (docs/bench.md is made from it).
std::string bench_markdown(const BenchReport& report);
nlohmann::json bench_json(const BenchReport& report);

// Scaling run on Betts' Delta III: one cold-start solve per mesh (the same
// intervals in each of the four phases, no refinement), each size in its own
// process; the exponents are least-squares slopes of log(time) against
// log(number of NLP variables) over the converged sizes.
struct ScalingRow {
  int intervals_per_phase = 0, nodes = 0, variables = 0, constraints = 0, iterations = 0;
  bool converged = false;
  double objective = 0.0, wall_s = 0.0, eval_s = 0.0, per_iteration_s = 0.0;
  long peak_rss_kb = 0;
  double cpu_s = 0.0;  // per run
  std::string status;
};
struct ScalingReport {
  std::vector<ScalingRow> rows;
  double exponent_per_iteration = std::numeric_limits<double>::quiet_NaN();
  double exponent_total = std::numeric_limits<double>::quiet_NaN();
};
ScalingReport run_delta3_scaling(const BenchOptions& options, const std::vector<int>& intervals_per_phase);
std::string scaling_table(const ScalingReport& report);
std::string scaling_markdown(const ScalingReport& report);  // as a Markdown table
nlohmann::json scaling_json(const ScalingReport& report);

// What a child process used: peak resident memory and CPU time (user +
// system), which unlike the wall time does not grow when other work shares
// the cores.
struct ChildUsage {
  long peak_rss_kb = 0;
  double cpu_s = 0.0;
};
// Runs fn in a forked child and returns its JSON answer and usage; a child
// that dies gives {"error": ...}.
nlohmann::json run_isolated(const std::function<nlohmann::json()>& fn, ChildUsage& usage);

}  // namespace ascentopt::bench
