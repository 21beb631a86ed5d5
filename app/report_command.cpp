#include "app/report_command.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "problems/common/html_report.hpp"

namespace ascentopt::app {

ReportCommand::ReportCommand(CLI::App& app) {
  subcommand = app.add_subcommand("report", "One self-contained HTML page from an output folder of simulate, optimize or compare");
  subcommand->add_option("run_dir", run_dir, "The --out folder of simulate, optimize or compare")->required();
  subcommand->add_option("--out", out_file, "HTML file to write (default RUN_DIR/report.html)");
}

void write_report(const std::string& run_dir, const std::string& out_file) {
  const std::string path = problems::write_html_report(run_dir, ASCENTOPT_VERSION, out_file);
  fmt::print("report: {}\n", path);
}

int ReportCommand::run() const {
  if (!out_file.empty()) {
    if (std::filesystem::is_directory(out_file)) throw UsageError("--out " + out_file + ": is a folder; name the HTML file");
    const std::filesystem::path parent = std::filesystem::path(out_file).parent_path();
    prepare_output_dir(parent.empty() ? "." : parent.string(), "--out");
  }
  try {
    (void)problems::run_folder_kind(run_dir);
  } catch (const problems::ReportInputError& e) {
    throw UsageError(e.what());
  }
  if (out_file.empty()) prepare_output_dir(run_dir, "run_dir");
  write_report(run_dir, out_file);
  return 0;
}

}  // namespace ascentopt::app
