#pragma once
// `ascentopt simulate CONFIG [--out DIR]`: flies a thesis mission under its
// hand-tuned guidance and prints the events, the orbit and the second-law
// ledger (core/simulate.hpp).
#include <CLI/CLI.hpp>
#include <string>

namespace ascentopt::app {

struct SimulateCommand {
  CLI::App* subcommand = nullptr;
  std::string config;
  std::string out_dir;
  // Exit 0 in orbit, 1 when the flight failed; bad input throws
  // problems::ConfigError (exit 2 in main).
  int run() const;
};

void register_simulate(CLI::App& app, SimulateCommand& command);

}  // namespace ascentopt::app
