#pragma once
// `ascentopt bench [--json FILE] [--quick] [--repeats N] [--configs DIR]
// [--case NAME] [--markdown] [--scaling [--sizes N...]]`: the macro benchmark suite or the
// Delta III scaling run (bench/bench_suite.hpp).
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "app/command.hpp"

namespace ascentopt::app {

struct BenchCommand final : Command {
  explicit BenchCommand(CLI::App& app);  // adds the subcommand and its options
  std::string json_file;
  std::string configs_dir = "configs";
  bool quick = false;
  bool markdown = false;  // the table as Markdown
  bool scaling = false;  // the Delta III scaling run instead of the suite
  std::vector<int> scaling_sizes = {10, 20, 40, 80, 160, 320};
  int repeats = 5;
  std::vector<std::string> only;
  // Runs the suite, prints the table; exit 0 when every supported case
  // converged and passed its check, else 1.
  int run() const override;
};

}  // namespace ascentopt::app
