#pragma once
// Plots made by gnuplot (a Debian package) from a run folder's files: the
// thesis's report figures for one flight (trajectory, on-board energy usage
// Fig 5.5, the energy pie Fig 5.6, the mass-fraction pies Figs 5.7/5.8, lost
// work by mechanism), the overlays of a comparison, and the SSTO limit
// breakdown (Figs 3.3, 3.4). PNGs go beside the data; the HTML report
// (problems/common/html_report.hpp) embeds the same plots as SVG. Plotting is
// optional: without gnuplot the data files and the script are still written.
#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

#include "problems/common/csv_table.hpp"

namespace ascentopt::problems {

enum class PlotFormat { png, svg };

// One figure: gnuplot commands that draw it once its output is set; every
// plot starts from `reset`, so no setting leaks into the next.
struct Plot {
  std::string name;      // file stem: NAME.png or NAME.svg
  std::string caption;   // what it shows, with the thesis figure it follows
  std::string commands;
  int width = 900, height = 520;
};

// A unit with an SI prefix sized to the data: the largest |value| shows as a
// number between 1 and 1000 (kJ to TJ, kW to TW, kN to GN); below 1 the
// unit itself.
struct Scale {
  double factor = 1.0;  // value / factor is in `unit`
  std::string unit;
};
Scale si_scale(double largest, const std::string& unit);

// A pie of named shares (drawn from the positive ones; the key lists each
// with its value and percentage of the sum of the positive ones).
struct PieSlice {
  std::string label;  // gnuplot enhanced text
  double value = 0;
};
// How a slice's value is written in the key.
using ValueText = std::function<std::string(double)>;
ValueText decimals(int digits);               // fixed, e.g. 0.3281
ValueText prefixed_value(const std::string& unit);  // 4 digits with the value's own prefix: 182 GJ, 1.752 TJ
std::string pie_commands(const std::string& title, const std::vector<PieSlice>& slices, const ValueText& value_text);

// The flight's figures from its summary.json (problems/common/outputs.hpp
// summary_json) and its trajectory.csv, columns found by name.
std::vector<Plot> mission_plots(const nlohmann::json& summary, const CsvTable& trajectory);

// Overlays of several flights of one mission: RUNS pairs a CSV file name in
// the folder with its legend; TRAJECTORY is any one of them (for the column
// numbers and scales).
struct OverlayRun {
  std::string file, title;
  double largest_fuel_energy = 0;  // J
};
std::vector<Plot> comparison_plots(const std::vector<OverlayRun>& runs, const CsvTable& trajectory);

// Every column of a CSV file against its first (benchmarks, launch3d).
std::vector<Plot> column_plots(const CsvTable& table, const std::string& file);

// Writes DIR/SCRIPT_NAME and runs gnuplot on it in DIR; returns the paths of
// the plot files it made, in the order of PLOTS (none when gnuplot is
// missing or fails: the script and the data stay for the user to run).
std::vector<std::string> render_plots(const std::string& dir, const std::string& script_name,
                                      const std::vector<Plot>& plots, PlotFormat format);

// Writes DIR/report.gp and renders trajectory.png, energy.png and lambda.png
// from DIR/summary.json and DIR/trajectory.csv (written first). Returns the
// PNGs made.
std::vector<std::string> plot_mission_report(const std::string& dir);

// The lambda breakdown over lambda_P (eqs 28-30) as CSV, and its plot.
struct LimitsTable {
  double minimum_propellant_fraction = 0;
  std::string csv;
};
LimitsTable ssto_limits_table(double heating_value, double altitude, double speed, double g0, int points);
std::vector<std::string> plot_limits(const std::string& dir, double minimum_propellant_fraction);

// Runs gnuplot on DIR/SCRIPT_NAME (written from SCRIPT) in DIR; returns the
// listed output files it made.
std::vector<std::string> run_gnuplot(const std::string& dir, const std::string& script_name, const std::string& script,
                                     const std::vector<std::string>& outputs);

// Reads a JSON file of a run folder; a missing or malformed file is a
// ReportInputError naming it.
nlohmann::json read_json_file(const std::string& path);

}  // namespace ascentopt::problems
