#pragma once
// `ascentopt limits --h-prop J/kg --altitude m --speed m/s [--g0] [--out DIR]`:
// the second-law SSTO limit, the smallest propellant fraction that can reach
// a state (thesis eqs 28-30, lambda_P,LOSS = 0).
#include <CLI/CLI.hpp>
#include <string>

#include "app/command.hpp"

namespace ascentopt::app {

struct LimitsCommand final : Command {
  explicit LimitsCommand(CLI::App& app);  // adds the subcommand and its options
  double h_prop = 0, altitude = 0, speed = 0, g0 = 9.81;
  std::string out_dir = "out/limits";
  int run() const override;  // exit 0
};

}  // namespace ascentopt::app
