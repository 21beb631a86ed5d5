#pragma once
// `ascentopt compare CONFIG [--out DIR]`: hand-tuned vs NLopt-tuned vs
// Ipopt-optimal on one mission (problems/ascent/compare.hpp).
#include <CLI/CLI.hpp>
#include <string>

#include "app/command.hpp"

namespace ascentopt::app {

struct CompareCommand final : Command {
  explicit CompareCommand(CLI::App& app);  // adds the subcommand and its options
  std::string config;
  std::string out_dir;
  bool report = false;  // --report: also DIR/report.html (needs --out)
  // Exit 0 when all three reach the orbit, 1 otherwise; bad input throws
  // problems::ConfigError (exit 2 in main).
  int run() const override;
};

}  // namespace ascentopt::app
