#pragma once
// Derivative-free outer tuning: the scalar constants of a mission
// file named in its `tune:` section (the launch angle, the burnout altitude,
// guidance constants, phase end conditions, the propellant split between two
// stages) are searched by NLopt to maximise the final mass in orbit of the
// forward simulation under the hand-tuned guidance, as the thesis did by hand
// run after run (section 4.2.8).
//
// A trial point is the file's text with the tuned scalars replaced (nothing
// else changes, comments included), loaded by load_mission_from_string and
// flown by core::simulate. A run that fails is never a NaN: it scores
//   objective = mass in orbit (everything that reaches it: payload, attached
//               stages and their unburned propellant, as optimize counts it) on success,
//   objective = -(1 kg + shortfall),  shortfall = (e_circ - e_end)+ / V_circ  [m/s -> kg, 1 kg per m/s]
// with e = V^2/2 - mu/r the specific orbital energy at the end of the flight
// and e_circ that of the target circular orbit, so every failure lies below
// every success (final masses are >= 0) and the search is pulled toward the
// orbit. A trial the loader rejects (an end altitude above the burnout
// altitude, say) scores as if it had not left the pad (shortfall V_circ).
// COBYLA and ISRES also get the inequality constraint shortfall + 1 <= 0 on
// failed points (0 on successful ones). Every failure's reason is kept in the
// history.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "optim/box_search.hpp"
#include "core/mission.hpp"
#include "core/simulate.hpp"
#include "problems/ascent/ascent_ocp.hpp"
#include "problems/ascent/mission_config.hpp"

namespace ascentopt::problems {

using TuneAlgorithm = optim::BoxAlgorithm;  // bobyqa, cobyla, sbplx, direct_l, crs2, isres
std::string to_string(TuneAlgorithm a);

// A byte range of the file holding one plain scalar, and the value it held.
struct ScalarSlot {
  std::size_t pos = 0, length = 0;
  double original = 0;
};

struct TuneParameter {
  // The key path (`guidance.launch_angle_deg`, `vehicle.phases[0].end.altitude_m`,
  // `vehicle.stages.stage1.fueled_mass_kg`), or for a split
  // `split:A/B`: the share of the two stages' combined fueled mass carried
  // by A, at a fixed sum and fixed inert fraction of each (each engine keeps
  // its mass flow: a burn_time_s scales with the propellant).
  std::string key_path;
  double lo = 0, hi = 0;
  double initial = 0;  // the value in the file (for a split, A's share)
  bool split = false;
  int count_a = 1, count_b = 1;          // split: identical units per stage
  std::vector<ScalarSlot> slots;         // plain: 1; split: fueled, empty, [burn time] of A then B
  std::size_t slots_a = 0;               // split: how many of slots belong to A
  int line = 0;                          // where the parameter is declared in `tune:`
};

struct TuneSettings {
  std::vector<TuneParameter> parameters;
  TuneAlgorithm algorithm = TuneAlgorithm::bobyqa;
  int max_evaluations = 200;
  double max_time_s = 120.0;
  double xtol_rel = 1e-4;   // on the scaled parameters in [0, 1]
  double ftol_rel = 1e-9;
  unsigned seed = 1;        // NLopt's generator (CRS2, ISRES, random starts)
  // `simulation` (default): the hand-tuned guidance flown forward. `optimal`:
  // every trial is solved by Ipopt (optimize_ascent with the file's
  // `optimize:` settings) — the staging problem with free staging and coast
  // times inside, tens of seconds per evaluation.
  bool inner_optimal = false;
};

// Reads and checks the `tune:` section of a mission file's text: unknown or
// missing keys, key paths that name no numeric plain scalar of the file,
// lo > hi, a file value outside [lo, hi], unknown algorithms; all as one
// ConfigError with key paths and lines. Throws too when there is no `tune:`.
TuneSettings read_tune_settings(ConfigReader& file);
TuneSettings read_tune_settings(const std::string& text, const std::string& name);

// The text with each parameter set to x (same order as settings.parameters).
std::string apply_tuned_values(const std::string& text, const TuneSettings& settings, const std::vector<double>& x);
std::string apply_parameter_values(const std::string& text, const std::vector<TuneParameter>& parameters,
                                   const std::vector<double>& x);

// A mission text parsed and checked once, whose copies differ only in the
// parameters' plain numeric scalars (tune's trials, a study's cases). A copy
// is the parsed document with those scalars set to the text
// apply_parameter_values writes, so the loaders read exactly what they
// would read from that text, without its YAML parse (on delta2 the parse
// took 1.4 ms, more than half a trial: docs/bench.md). Not for concurrent
// use: the copies share one document, each valid until the next is made.
class MissionTemplate {
 public:
  // Throws ConfigError as ConfigReader does when `text` does not parse.
  MissionTemplate(std::string text, std::string name, std::vector<TuneParameter> parameters);
  // The copy at x (x[i] for parameters[i]); `name` stands for it in messages.
  ConfigReader reader(const std::vector<double>& x, const std::string& name);
  const std::string& text() const { return text_; }
  const std::vector<TuneParameter>& parameters() const { return parameters_; }

 private:
  std::string text_;
  std::vector<TuneParameter> parameters_;
  YAML::Node document_;
  std::vector<std::vector<YAML::Node>> slot_nodes_;  // per parameter, per slot
};

// Where a parameter lives in a mission file's text (doc: its parsed root):
// a key path naming a plain numeric scalar, or the split of two stages'
// fueled mass. Without one, `problem` says why (from the key path on), for
// the caller to attach to its own key; lo, hi and line are the caller's.
std::optional<TuneParameter> locate_parameter(const std::string& text, const YAML::Node& doc, const std::string& key_path,
                                              std::string& problem);
std::optional<TuneParameter> locate_split_parameter(const std::string& text, const YAML::Node& doc, const std::string& a,
                                                    const std::string& b, std::string& problem);
// A parameter entry of a tune: or study file: exactly one of `key` (a key
// path) or `split` (two different stage names), located in the mission
// text; errors on the entry's own keys (`context` is appended to a location
// problem, e.g. the mission file's name). line is the entry's line.
std::optional<TuneParameter> read_parameter_entry(ConfigMap& entry, const std::string& text, const YAML::Node& doc,
                                                  const std::string& context = "");

struct TuneEvaluation {
  int index = 0;                   // 1-based
  std::vector<double> x;
  double objective = 0;            // kg; the documented penalty on failures
  bool feasible = false;
  double final_mass = 0;           // kg mass in orbit (0 when failed): the simulation's final mass
  double stranded = 0;             // kg of it the phase plan would have dropped (stranded_mass), for information
  double shortfall = 0;            // m/s (see the header comment); 0 when feasible
  std::string reason;              // failure reason or loader message; empty when feasible
  double seconds = 0;              // since the start of the search
};

using TuneProgress = std::function<void(const TuneEvaluation& latest, const TuneEvaluation& best)>;

struct TuneResult {
  TuneSettings settings;
  TuneEvaluation initial, best;    // the file as written, and the best trial
  std::vector<TuneEvaluation> history;
  std::string status;              // NLopt's stop reason
  std::string tuned_text;          // the input with the best values
  core::Mission tuned_mission;
  core::SimulationResult hand_tuned, tuned;  // simulations of the file as written and tuned
  double seconds = 0;
};

// Mass that reached the orbit still attached although the phase plan drops
// it (a stage cut off at the burnout altitude before its phase ended): its
// inert mass and the propellant left in it (rocket stages: mass flow times
// the time burned; an air-breather stage counts its inert mass only). It is
// part of the mass in orbit (the optimum keeps the stages the plan drops
// after its last burn too); reported, not subtracted.
double stranded_mass(const core::Mission& mission, const core::SimulationResult& result);

// Evaluates one point (no search): for tests and the history.
TuneEvaluation evaluate_tune_point(const std::string& text, const std::string& name, const TuneSettings& settings,
                                   const std::vector<double>& x, const OptimizeSettings* optimize = nullptr);

// Runs the search from the file's values. `optimize` is needed only for
// settings.inner_optimal.
TuneResult tune_mission(const std::string& text, const std::string& name, const TuneSettings& settings,
                        const TuneProgress& progress = {}, const OptimizeSettings* optimize = nullptr);
// A mission file with its `tune:` section read (and its `optimize:` section
// when the objective is `optimal`).
struct TuneInput {
  std::string text, name;
  core::Mission mission;  // the file as written
  TuneSettings settings;
  std::optional<OptimizeSettings> optimize;
};
// A thesis mission file read whole, whichever command reads it: the mission,
// its optimize: section and its tune: section when it has one, every problem
// of all three reported together in one ConfigError.
struct MissionSections {
  LoadedMission mission;
  OptimizeSettings optimize;
  std::optional<TuneSettings> tune;
};
// read_tune false: a tune: section is left unread (a study's simulate and
// optimize cases, whose values move away from its bounds).
MissionSections read_mission_sections(ConfigReader& file, bool read_tune = true);
// The tuning input of a file read whole; a ConfigError when it has no tune:.
TuneInput tune_input(ConfigReader& file, const MissionSections& sections);
// From a file the command has parsed (read_mission_sections, then
// tune_input), or by its path.
TuneInput read_tune_input(ConfigReader& file);
TuneInput read_tune_input(const std::string& path);
TuneResult tune_mission(const TuneInput& input, const TuneProgress& progress = {});
// Reads the file and its `tune:` section and runs the search.
TuneResult tune_mission_file(const std::string& path, const TuneProgress& progress = {});

// The history as CSV: evaluation, time, objective, feasible, final mass,
// shortfall, one column per parameter, reason.
std::string tune_history_csv(const TuneResult& result);

}  // namespace ascentopt::problems
