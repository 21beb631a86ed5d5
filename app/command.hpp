#pragma once
// One subcommand of the binary: its constructor adds itself and its options
// to the CLI; run() does the work and returns the exit code (0 success,
// 1 mission failure). Bad input throws problems::ConfigError or
// problems::UnsupportedMission, mapped to exit 2 in main, the one place
// exceptions are caught.
#include <CLI/CLI.hpp>

namespace ascentopt::app {

struct Command {
  virtual ~Command() = default;
  virtual int run() const = 0;
  CLI::App* subcommand = nullptr;  // set by the constructor
};

}  // namespace ascentopt::app
