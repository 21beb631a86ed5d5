#pragma once
// `ascentopt simulate CONFIG [--out DIR]`: flies a thesis mission under its
// hand-tuned guidance and prints the events, the orbit and the second-law
// ledger (core/simulate.hpp).
#include <CLI/CLI.hpp>
#include <string>

#include "app/command.hpp"

namespace ascentopt::app {

struct SimulateCommand final : Command {
  explicit SimulateCommand(CLI::App& app);  // adds the subcommand and its options
  std::string config;
  std::string out_dir;
  bool report = false;  // --report: also DIR/report.html (needs --out)
  // Exit 0 in orbit, 1 when the flight failed; bad input throws
  // problems::ConfigError (exit 2 in main).
  int run() const override;
};

}  // namespace ascentopt::app
