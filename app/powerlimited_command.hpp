#pragma once
// `ascentopt powerlimited CONFIG [--out DIR]`: the power-limited
// (electric-propulsion) mission models of the note "Mission Analysis Models
// for Power-Limited Systems" (eqs 1-6).
#include <CLI/CLI.hpp>
#include <string>

#include "app/command.hpp"

namespace ascentopt::app {

struct PowerLimitedCommand final : Command {
  explicit PowerLimitedCommand(CLI::App& app);  // adds the subcommand and its options
  std::string config;
  std::string out_dir;
  // Runs the command; returns the exit code. Bad input throws
  // problems::ConfigError (exit 2, mapped by main).
  int run() const override;
};

}  // namespace ascentopt::app
