#pragma once
// The figures of a study folder, drawn by gnuplot from its results.csv (rows
// that failed have empty outputs, which gnuplot skips): each plotted output
// against each swept key, a histogram of each plotted output over a Monte
// Carlo sample, and a scatter of two chosen columns.
#include <string>
#include <vector>

#include "problems/common/report.hpp"
#include "problems/study/study.hpp"

namespace ascentopt::problems {

// Column names and what to plot, as summary.json records them (the report
// draws a folder without its study file).
struct StudyPlotRequest {
  bool monte_carlo = false;
  std::vector<std::string> inputs;        // the varied keys (results columns)
  std::vector<std::string> outputs;       // plotted
  std::vector<std::string> scatter;       // empty or {x, y}
};
StudyPlotRequest plot_request(const StudySpec& spec);
StudyPlotRequest plot_request(const nlohmann::json& summary);

std::vector<Plot> study_plots(const StudyPlotRequest& request, const StudyTable& table, const std::string& results_file);

// Writes DIR/study.gp and renders the PNGs beside results.csv; returns them.
std::vector<std::string> plot_study(const std::string& dir, const StudyPlotRequest& request);

}  // namespace ascentopt::problems
