#pragma once
// Hand-tuned (the file as written), NLopt-tuned (problems/tuning/tune.hpp) and
// Ipopt-optimal (problems/ascent/ascent_ocp.hpp, seeded with the tuned flight) on one
// mission: one table, comparison.json and overlay plots.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/simulate.hpp"
#include "problems/ascent/ascent_ocp.hpp"
#include "problems/tuning/tune.hpp"

namespace ascentopt::problems {

struct ComparisonColumn {
  std::string name;                 // hand_tuned, tuned, optimal
  core::Mission mission;            // the vehicle and guidance it flew
  core::SimulationResult flight;    // the flown trajectory (the optimum: its controls re-flown open loop)
  bool reached_orbit = false;
  double final_mass = 0;            // kg mass in orbit: payload, attached stages, their propellant (the optimum: the NLP's)
  double stranded = 0;              // kg of it the phase plan drops (stranded_mass), for information
  double payload_margin = 0;        // kg unused propellant in orbit (the first-order margin)
  // The largest payload into the orbit: the column's guidance flown with
  // heavier payloads (simulated_payload_capability), or the optimum of the
  // payload objective; < 0 when unknown (no optimum).
  double payload_capability = -1;
  core::LambdaBreakdown lambda;     // the optimum: from the NLP's ledger states
  double time_to_orbit = 0;         // s
};

struct Comparison {
  ComparisonColumn hand_tuned, tuned, optimal;
  TuneResult tune;
  OptimizeResult optimum;
  OptimizeResult payload_optimum;      // optimize.objective: payload on the tuned mission, warm from the optimum
  OptimizeSettings optimize_settings;  // what the optimum was solved with
  std::string optimum_error;  // why there is no optimum (a model the NLP does not cover), else empty
};

// Runs the three. The optimum is optimize_ascent on the tuned mission; when
// the NLP cannot be built for the mission (ConfigError or a model it does
// not cover, e.g. air-breathing legs) the optimal column is marked not
// reached and optimum_error says why.
Comparison compare_mission(const TuneInput& input, const OptimizeSettings& optimize, const TuneProgress& progress = {});

// One row per quantity, one column per run.
std::string comparison_table(const Comparison& c);
// `hand_tuned`, `tuned`, `optimal`: each summary_json of its flight with
// final_mass_kg and lambda as in the table; plus `tuned_parameters`.
nlohmann::json comparison_json(const Comparison& c);
// Writes DIR/{hand_tuned,tuned,optimal}.csv (trajectory_csv) and renders
// DIR/compare_altitude.png, compare_speed.png, compare_mass.png,
// compare_dynamic_pressure.png, compare_altitude_downrange.png and
// compare_energy.png (problems/common/report.hpp comparison_plots) with
// gnuplot (empty when gnuplot is missing).
std::vector<std::string> plot_comparison(const std::string& dir, const Comparison& c);

}  // namespace ascentopt::problems
