// `ascentopt compare CONFIG [--out DIR]`: runs the file as written, the
// NLopt tuning of its `tune:` section and the Ipopt optimum seeded with the
// tuned flight; prints one table and writes DIR/comparison.json, the three
// trajectories, the tuning outputs (tuned.yaml, tune_history.csv) and the
// overlay plots.
#include "app/compare_command.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "app/file_kinds.hpp"
#include "app/report_command.hpp"
#include "app/tune_command.hpp"
#include "problems/ascent/compare.hpp"
#include "problems/common/outputs.hpp"

namespace ascentopt::app {

CompareCommand::CompareCommand(CLI::App& app) {
  subcommand =
      app.add_subcommand("compare", "Hand-tuned vs NLopt-tuned vs Ipopt-optimal (tune: and optimize: sections)");
  subcommand->add_option("config", config, "Mission YAML file with a tune: section")->required();
  CLI::Option* out = subcommand->add_option("--out", out_dir, "Directory for comparison.json, trajectories and plots");
  subcommand->add_flag("--report", report, "Also write DIR/report.html, one self-contained page (ascentopt report)")->needs(out);
}

int CompareCommand::run() const {
  prepare_output_dir(out_dir);
  problems::ConfigReader file(config);  // the one parse of the file
  require_kind(file, "compare", {"launch"});
  const problems::MissionSections sections = problems::read_mission_sections(file);
  const problems::TuneInput input = problems::tune_input(file, sections);
  const problems::OptimizeSettings& optimize = sections.optimize;
  const problems::Comparison c = problems::compare_mission(input, optimize, tune_progress_printer(input.settings));
  print_tune_result(c.tune);
  if (c.optimum_error.empty()) {
    fmt::print("optimum: Ipopt {} after {} iterations ({:.2f} s), seeded with the tuned flight\n", c.optimum.solver.status,
               c.optimum.solver.iterations, c.optimum.solver.wall_seconds);
  } else {
    fmt::print("optimum: none: {}\n", c.optimum_error);
  }
  fmt::print("\n{}\n", c.hand_tuned.mission.name);
  fmt::print("{}", problems::comparison_table(c));
  if (!out_dir.empty()) {
    std::filesystem::create_directories(out_dir);
    problems::write_file_atomically(out_dir + "/comparison.json", problems::comparison_json(c).dump(2) + "\n");
    problems::write_file_atomically(out_dir + "/tuned.yaml", c.tune.tuned_text);
    problems::write_file_atomically(out_dir + "/tune_history.csv", problems::tune_history_csv(c.tune));
    fmt::print("wrote {0}/comparison.json, {0}/tuned.yaml, {0}/tune_history.csv and {0}/{{hand_tuned,tuned,optimal}}.csv\n",
               out_dir);
    for (const auto& png : problems::plot_comparison(out_dir, c)) fmt::print("plot: {}\n", png);
    if (report) write_report(out_dir);
  }
  return c.hand_tuned.reached_orbit && c.tuned.reached_orbit && c.optimal.reached_orbit ? 0 : 1;
}

}  // namespace ascentopt::app
