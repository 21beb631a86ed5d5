#pragma once
// One subcommand of the binary: its constructor adds itself and its options
// to the CLI; run() does the work and returns the exit code (0 success,
// 1 mission failure). Bad input throws problems::ConfigError,
// problems::UnsupportedMission or UsageError, mapped to exit 2 in main, the
// one place exceptions are caught.
#include <CLI/CLI.hpp>

#include <stdexcept>
#include <string>
#include <vector>

namespace ascentopt::app {

struct Command {
  virtual ~Command() = default;
  virtual int run() const = 0;
  CLI::App* subcommand = nullptr;  // set by the constructor
};

// A command line that names something unusable (an output folder that
// cannot be written): exit 2, found before any work.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Number checks for options that say their range in words: CLI11's
// PositiveNumber prints its upper end as a 309-digit number.
CLI::Validator positive_number();
CLI::Validator non_negative_number();

// Creates `dir` (an --out folder; empty: none) and checks that a file can be
// written in it, before the command flies or solves anything; UsageError
// naming the option otherwise.
void prepare_output_dir(const std::string& dir, const std::string& option = "--out");

}  // namespace ascentopt::app
