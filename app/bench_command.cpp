#include "app/bench_command.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "bench/bench_suite.hpp"
#include "problems/common/outputs.hpp"

namespace ascentopt::app {

BenchCommand::BenchCommand(CLI::App& app) {
  subcommand = app.add_subcommand("bench", "Macro benchmark suite: published optimal-control problems and the thesis missions");
  subcommand->add_option("--json", json_file, "Also write the results as JSON to this file");
  subcommand->add_flag("--markdown", markdown, "Print the table as Markdown (how docs/bench.md's tables are made)");
  subcommand->add_flag("--quick", quick, "Smoke test: one run per case, coarse meshes for the missions");
  subcommand->add_option("--repeats", repeats, "Runs per case (median wall time reported)")->check(CLI::Range(1, 100));
  subcommand->add_option("--configs", configs_dir, "Directory holding goddard.yaml, delta2.yaml, ...");
  std::vector<std::string> case_names;
  for (const bench::BenchCase& bc : bench::bench_cases()) case_names.push_back(bc.name);
  // An unknown name is a usage error (exit 2) that lists the valid ones.
  subcommand->add_option("--case", only, "Run only this case (repeatable)")->check(CLI::IsMember(case_names));
  subcommand->add_flag("--scaling", scaling, "Delta III scaling run: time per iteration and total time against the NLP size");
  subcommand->add_option("--sizes", scaling_sizes, "Intervals per phase of the scaling run (default 10 20 40 80 160 320)")
      ->check(CLI::Range(2, 2000));
}

int BenchCommand::run() const {
  if (!json_file.empty()) {
    const std::filesystem::path parent = std::filesystem::path(json_file).parent_path();
    prepare_output_dir(parent.empty() ? "." : parent.string(), "--json");
  }
  bench::BenchOptions opt;
  opt.configs_dir = configs_dir;
  opt.quick = quick;
  opt.repeats = repeats;
  opt.only = only;
  if (scaling) {
    fmt::print("ascentopt bench --scaling: Delta III, one cold-start solve per mesh, median of {} run(s), each size in its own process\n",
               quick ? 1 : std::min(repeats, 3));
    const bench::ScalingReport s = bench::run_delta3_scaling(opt, scaling_sizes);
    fmt::print("{}", markdown ? bench::scaling_markdown(s) : bench::scaling_table(s));
    if (!json_file.empty()) {
      const std::filesystem::path p(json_file);
      if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
      problems::write_file_atomically(json_file, bench::scaling_json(s).dump(2) + "\n");
      fmt::print("wrote {}\n", json_file);
    }
    bool all = true;
    for (const auto& r : s.rows) all = all && r.converged;
    return all ? 0 : 1;
  }
  fmt::print("ascentopt bench{}: {} run(s) per case, each case in its own process\n", quick ? " --quick" : "",
             quick ? 1 : repeats);
  const bench::BenchReport report = bench::run_bench_suite(opt);
  fmt::print("{}", markdown ? bench::bench_markdown(report) : bench::bench_table(report));
  if (!json_file.empty()) {
    const std::filesystem::path p(json_file);
    if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
    problems::write_file_atomically(json_file, bench::bench_json(report).dump(2) + "\n");
    fmt::print("wrote {}\n", json_file);
  }
  fmt::print("{}\n", report.ok ? "all supported cases converged and passed their checks" : "FAILED: a case did not pass");
  return report.ok ? 0 : 1;
}

}  // namespace ascentopt::app
