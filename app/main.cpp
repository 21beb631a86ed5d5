// ascentopt: one binary, subcommands, one file each (app/*_command.cpp).
// main parses the arguments, runs the chosen command and maps errors to exit
// codes (0 success, 1 mission failure, 2 bad input or usage): the only place
// exceptions are caught.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "app/bench_command.hpp"
#include "app/compare_command.hpp"
#include "app/interrupt.hpp"
#include "app/limits_command.hpp"
#include "app/optimize_command.hpp"
#include "app/powerlimited_command.hpp"
#include "app/report_command.hpp"
#include "app/simulate_command.hpp"
#include "app/study_command.hpp"
#include "app/tune_command.hpp"
#include "core/errors.hpp"
#include "optim/ipopt_solver.hpp"
#include "problems/common/config_reader.hpp"
#include "problems/common/csv_table.hpp"

int main(int argc, char** argv) {
  using namespace ascentopt;
  optim::keep_solver_memory_in_heap();
  CLI::App cli{"ascentopt: access-to-space trajectory simulation, second-law analysis and optimisation"};
  cli.require_subcommand(1);

  // One entry per subcommand (app/<name>_command.cpp), in the order --help lists them.
  const std::unique_ptr<app::Command> commands[] = {
      std::make_unique<app::SimulateCommand>(cli), std::make_unique<app::LimitsCommand>(cli),
      std::make_unique<app::OptimizeCommand>(cli), std::make_unique<app::PowerLimitedCommand>(cli),
      std::make_unique<app::BenchCommand>(cli),    std::make_unique<app::TuneCommand>(cli),
      std::make_unique<app::CompareCommand>(cli),  std::make_unique<app::StudyCommand>(cli),
      std::make_unique<app::ReportCommand>(cli)};

  cli.set_version_flag("--version", std::string("ascentopt ") + ASCENTOPT_VERSION);
  // A first word that is no subcommand: CLI11 would only say "A subcommand
  // is required".
  if (argc > 1 && argv[1][0] != '-') {
    std::vector<std::string> names;
    for (const CLI::App* sub : cli.get_subcommands([](CLI::App*) { return true; })) names.push_back(sub->get_name());
    if (std::find(names.begin(), names.end(), argv[1]) == names.end()) {
      const std::string guess = problems::did_you_mean(argv[1], names);
      std::string list;
      for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
      fmt::print(stderr, "error: unknown subcommand '{}'{}; the subcommands are {} (ascentopt --help)\n", argv[1],
                 guess.empty() ? "" : " (did you mean '" + guess + "'?)", list);
      return 2;
    }
  }
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = cli.exit(e);
    return code == 0 ? 0 : 2;
  }

  app::install_interrupt_injection();
  try {
    for (const auto& command : commands)
      if (*command->subcommand) return command->run();
  } catch (const problems::ConfigError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const app::UsageError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const problems::UnsupportedMission& e) {
    fmt::print(stderr, "error: the optimiser cannot take this mission: {}\n", e.what());
    return 2;
  } catch (const problems::ReportInputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const core::ModelDomainError& e) {
    fmt::print(stderr, "error: model domain: {} at t = {} s {}\n", e.what(), e.time_s(), e.state());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 2;
}
