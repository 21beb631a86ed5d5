#pragma once
// Report plots made by gnuplot (a Debian package): the trajectory, the
// on-board energy usage history (thesis Fig 5.5) and the mass fractions
// (Fig 5.7), and the SSTO limit breakdown (Figs 3.3, 3.4). Plotting is
// optional: without gnuplot the data files are still written.
#include <string>
#include <vector>

#include "core/mission.hpp"
#include "core/simulate.hpp"

namespace ascentopt::problems {

// Writes DIR/SCRIPT_NAME and runs gnuplot on it in DIR; returns the paths of
// the expected PNGs it made (none when gnuplot is missing or fails: the
// script and the data stay for the user to run).
std::vector<std::string> run_gnuplot(const std::string& dir, const std::string& script_name, const std::string& script,
                                     const std::vector<std::string>& pngs);

// Writes DIR/report.gp and renders DIR/trajectory.png, DIR/energy.png and
// DIR/lambda.png from DIR/trajectory.csv. Returns the PNGs made (empty when
// gnuplot is missing or fails).
std::vector<std::string> plot_mission_report(const std::string& dir, const core::SimulationResult& result);

// The lambda breakdown over lambda_P (eqs 28-30) as CSV, and its plot.
struct LimitsTable {
  double minimum_propellant_fraction = 0;
  std::string csv;
};
LimitsTable ssto_limits_table(double heating_value, double altitude, double speed, double g0, int points);
std::vector<std::string> plot_limits(const std::string& dir, double minimum_propellant_fraction);

}  // namespace ascentopt::problems
