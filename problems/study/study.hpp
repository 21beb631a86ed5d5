#pragma once
// Trade studies (docs/study.md): one mission file flown or optimised many
// times with some of its scalars changed, as a sweep (a Cartesian grid of
// listed or evenly spaced values) or a Monte Carlo sample (normal or
// uniform dispersions, relative or absolute). A case is the mission file's
// text with the study's keys replaced (tune's key paths and stage splits,
// problems/tuning/tune.hpp), read and validated like any mission file, then
// run by `simulate`, `optimize` or `tune`. Everything a case computes is a
// function of the study file and its index (and, along a sweep, of its
// neighbour's solution), so a study gives the same rows serially, on N
// processes or on N MPI ranks.
#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "problems/tuning/tune.hpp"

namespace ascentopt::problems {

enum class StudyCommand { simulate, optimize, tune };
std::string to_string(StudyCommand c);
enum class Distribution { normal, uniform };

struct StudyKey {
  TuneParameter where;  // in the mission text: one scalar, or a split (A's share of the pair's fueled mass)
  std::string name;     // the key path, or split:A/B; the results column
  // `also:` key paths set to the same value (an orbit's altitude and the
  // burnout altitude that must follow it); plain scalars only.
  std::vector<TuneParameter> also;
  int line = 0;         // of its entry in the study file
  std::vector<double> values;  // sweep: in order
  // Monte Carlo: value = nominal + d (absolute) or nominal * (1 + d)
  // (relative), d ~ N(0, sigma^2) or U(lo, hi).
  Distribution distribution = Distribution::normal;
  double sigma = 0.0, lo = 0.0, hi = 0.0;
  bool relative = true;
};

struct StudySpec {
  std::string file, text;            // the study file and its text
  std::string name;                  // its `name:` (summary.json, the report's title); may be empty
  std::string mission_file, mission_text, mission_kind;  // kind: launch or launch3d
  StudyCommand command = StudyCommand::simulate;
  bool monte_carlo = false;
  std::vector<StudyKey> keys;
  int samples = 0;
  std::uint64_t seed = 1;
  // Along a sweep, an optimize case starts from its converged neighbour
  // along the last key (the one that varies fastest); each line of the grid
  // starts cold at its middle and continues outward both ways.
  bool continuation = true;
  // Where each line's chain starts cold: its middle (two chains outward),
  // its first point or its last (one chain), for a line whose one end is the
  // easy problem.
  enum class ChainStart { middle, first, last } chain_start = ChainStart::middle;
  std::vector<std::string> plot_outputs;  // results columns plotted against each key, or histogrammed
  std::optional<std::array<std::string, 2>> scatter;  // x and y columns
};

// Reads a study file: unknown keys, a mission file that cannot be read or is
// of no kind the command takes, key paths that name no plain number of the
// mission, bad values; every problem in one ConfigError with its line in the
// study file. A sweep's cases are validated here too (a value the mission
// file refuses names the study's line); a Monte Carlo sample the mission
// refuses is a failed case, counted in the statistics.
StudySpec read_study(const std::string& path);

struct StudyCase {
  int index = 0;               // 0-based, the row order
  std::vector<double> values;  // one per key
  int predecessor = -1;        // continuation: starts from this case's solution when it converged
};
std::vector<StudyCase> study_cases(const StudySpec& spec);

// The mission text of a case.
std::string case_text(const StudySpec& spec, const StudyCase& c);

// The outputs of every row, in column order (docs/study.md defines each):
// mass in orbit (everything that reaches it: payload, attached stages and
// their propellant), the payload capability to first order (payload plus
// the propellant left in orbit) and the margin over the configured payload,
// the propellant fraction split of eqs 28-30 (the thesis code's
// allocation), the lost work by mechanism, the dropped propellant, the
// burnout time, the solver's iterations, whether the case was warm started,
// and its wall time.
const std::vector<std::string>& study_output_columns();
// The columns that depend on the machine (wall time), left out when rows
// are compared.
bool timing_column(const std::string& name);

struct CaseOutcome {
  int index = 0;
  bool ok = false;
  std::string reason;                 // failure reason; empty when ok
  std::vector<double> outputs;        // study_output_columns(); NaN where not computed
  std::string solution;               // optimize: the solution JSON, for a neighbour's warm start
};
// Runs one case; never throws for a case's own failure (a mission the
// loader refuses, a failed flight or solve): that is a failed outcome.
CaseOutcome run_study_case(const StudySpec& spec, const StudyCase& c, const std::string* warm_solution);

// results.csv: the header, and one line per case (ending in '\n').
std::string results_header(const StudySpec& spec);
std::string results_row(const StudySpec& spec, const StudyCase& c, const CaseOutcome& o);

struct StudyRow {
  int index = 0;
  std::vector<double> inputs;
  bool ok = false;
  std::vector<double> outputs;
  std::string reason;
};
// Reads results.csv back (a resumed study, the summary, the report). A
// trailing line without its newline (a write cut by SIGKILL) is ignored.
struct StudyTable {
  std::vector<std::string> input_columns, output_columns;
  std::vector<StudyRow> rows;
  std::size_t complete_bytes = 0;  // up to the end of the last complete line
};
StudyTable parse_results(const std::string& text, const std::string& path);

// summary.json: per output column the count, mean, standard deviation,
// percentiles 1/50/99, minimum and maximum over the cases that succeeded;
// the failure rate with the reasons counted.
nlohmann::json study_summary(const StudySpec& spec, const StudyTable& table, std::size_t total_cases);

// Percentile p (0-100) of sorted values, linear between order statistics.
double percentile(const std::vector<double>& sorted, double p);

}  // namespace ascentopt::problems
