#pragma once
// `ascentopt tune CONFIG [--out DIR]`: NLopt outer tuning of the scalars the
// mission's `tune:` section names (problems/tuning/tune.hpp), and the progress line.
#include <CLI/CLI.hpp>
#include <string>

#include "app/command.hpp"

#include "problems/tuning/tune.hpp"

namespace ascentopt::app {

struct TuneCommand final : Command {
  explicit TuneCommand(CLI::App& app);  // adds the subcommand and its options
  std::string config;
  std::string out_dir;
  // Runs the command; returns the exit code (0 tuned and in orbit, 1 no
  // trial reached the orbit). Bad input throws problems::ConfigError.
  int run() const override;
};

// Progress on stderr: one line rewritten with \r on a terminal, plain lines
// (every evaluation that improves the best, and every 25th) otherwise.
problems::TuneProgress tune_progress_printer(const problems::TuneSettings& settings);

// Prints the tuning outcome (start, best, each parameter) on stdout.
void print_tune_result(const problems::TuneResult& r);

// For `optimize --from-tuned`: tunes the input (progress and outcome
// printed) and returns the tuned mission.
core::Mission tune_for_optimize(const problems::TuneInput& input);

// Writes DIR/tuned.yaml, DIR/summary.json and DIR/tune_history.csv.
void write_tune_outputs(const std::string& dir, const problems::TuneResult& r);

}  // namespace ascentopt::app
