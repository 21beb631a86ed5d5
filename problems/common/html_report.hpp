#pragma once
// `ascentopt report RUN_DIR`: one self-contained HTML page from the files of
// a run folder, readable offline (styles inline, plots as SVG data URIs, no
// script, no network). What the page holds follows what the folder holds:
//   - a flight (simulate, or optimize of a thesis mission): summary.json and
//     trajectory.csv of problems/common/outputs.hpp. The summary (mass in
//     orbit, payload, margin, orbit reached), the events, the mass fractions
//     of both analyses with the thesis's figures beside them for a thesis
//     vehicle, the energy ledger (eq 14), losses by mechanism, the delta-v
//     budget, eq 81 per stage beside the integral, the solver block of an
//     optimum, and the figures of problems/common/report.hpp mission_plots;
//   - a comparison (compare): comparison.json and the three trajectories:
//     the comparison table, the tuned parameters, the optimum's solver block
//     and the overlays;
//   - any other optimum (benchmarks, launch3d): summary.json and
//     trajectory.csv: the summary's figures, the solver block and every
//     trajectory column against time;
//   - a study (study): study.json, results.csv and summary.json: the design,
//     the failures by reason, the statistics of every output, the rows (the
//     first 200) and the figures of problems/study/study_plots.hpp.
#include <optional>
#include <string>
#include <vector>

#include "problems/common/csv_table.hpp"

namespace ascentopt::problems {

enum class RunFolderKind { flight, comparison, optimum, study };

// What the folder holds; ReportInputError (naming the folder) when it is no
// run folder (no summary.json, no comparison.json).
RunFolderKind run_folder_kind(const std::string& run_dir);

struct HtmlReport {
  std::string html;
  int figures = 0;          // embedded plots
  bool plotted = false;     // false: gnuplot missing or failed, the page says so
};

// Builds the page from RUN_DIR's files. Plots are rendered by gnuplot in a
// temporary folder that is removed again; RUN_DIR is only read.
HtmlReport html_report(const std::string& run_dir, const std::string& version);

// Writes the page atomically to OUT_FILE (default RUN_DIR/report.html) and
// returns its path.
std::string write_html_report(const std::string& run_dir, const std::string& version,
                              const std::string& out_file = "");

// The thesis's published figures for its own vehicles, recognised by the
// table a mission's name cites ("thesis Table 5.1" Apollo 11, "5.6" Delta II,
// "5.7" RABCC): what the report prints beside the computed values.
struct ThesisFigure {
  std::string quantity, source;
  double value = 0;
};
struct ThesisReference {
  std::string vehicle;
  std::vector<ThesisFigure> mass_fractions;   // structural and propellant fractions of the liftoff mass
  std::vector<ThesisFigure> lost_work_eq81;   // J per stage, in stage order
};
std::optional<ThesisReference> thesis_reference(const std::string& mission_name);

std::string html_escape(const std::string& text);
std::string base64(const std::string& bytes);

}  // namespace ascentopt::problems
