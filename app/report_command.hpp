#pragma once
// `ascentopt report RUN_DIR [--out FILE]`: one self-contained HTML page
// (problems/common/html_report.hpp) from the output folder of simulate,
// optimize or compare; RUN_DIR/report.html unless --out says otherwise.
#include <CLI/CLI.hpp>
#include <string>

#include "app/command.hpp"

namespace ascentopt::app {

struct ReportCommand final : Command {
  explicit ReportCommand(CLI::App& app);
  std::string run_dir, out_file;
  int run() const override;  // exit 0; a folder that is no run folder: UsageError (exit 2)
};

// The page for RUN_DIR written to OUT_FILE (empty: RUN_DIR/report.html);
// prints where. For --report on simulate, optimize and compare.
void write_report(const std::string& run_dir, const std::string& out_file = "");

}  // namespace ascentopt::app
