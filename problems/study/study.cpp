#include "problems/study/study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <random>

#include "core/errors.hpp"
#include "problems/ascent/ascent_ocp.hpp"
#include "problems/ascent/mission_config.hpp"
#include "problems/common/config_reader.hpp"
#include "problems/common/csv_table.hpp"
#include "problems/launch3d/launch3d_config.hpp"

namespace ascentopt::problems {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kMaxCases = 1000000;

// One sequence per case, from the study's seed and the case's index alone
// (std::mt19937_64 and std::seed_seq are specified to the bit), so a sample
// does not depend on which process draws it or in which order.
double unit_uniform(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }
double standard_normal(std::mt19937_64& g) {
  const double u1 = 1.0 - unit_uniform(g);  // (0, 1]
  const double u2 = unit_uniform(g);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

std::string case_name(const StudySpec& spec, int index) { return fmt::format("{} (case {})", spec.mission_file, index); }

// The first message of a ConfigError, for a case's reason or a study error.
std::string first_issue(const ConfigError& e) {
  const auto& is = e.issues();
  if (is.empty()) return e.what();
  return (is.front().key_path.empty() ? "" : is.front().key_path + ": ") + is.front().message;
}

// A case's file as its command reads it: the mission and its optimize:
// section, and the tune: section only for tune cases (its bounds are about
// the file as written, which a sweep moves away from).
MissionSections read_case_sections(const StudySpec& spec, ConfigReader& file) {
  return read_mission_sections(file, spec.command == StudyCommand::tune);
}

// Loads a case's text as its command would, whole-file validation included.
void validate_case_text(const StudySpec& spec, const std::string& text, const std::string& name) {
  ConfigReader file(ConfigReader::FromText{}, text, name);
  if (spec.mission_kind == "launch3d") {
    (void)load_launch3d(file);
    return;
  }
  const MissionSections sections = read_case_sections(spec, file);
  if (spec.command == StudyCommand::tune) (void)tune_input(file, sections);
}

void read_key(ConfigMap& entry, const StudySpec& spec, const YAML::Node& mission_doc, StudyKey& key) {
  key.line = entry.node().Mark().line + 1;
  std::string problem;
  std::optional<TuneParameter> where =
      read_parameter_entry(entry, spec.mission_text, mission_doc, " (in " + spec.mission_file + ")");
  if (!where) return;
  key.where = std::move(*where);
  if (entry.has("also")) {
    if (key.where.split) {
      entry.error("also", "a split sets its stages' masses; `also` goes with a `key`");
      return;
    }
    for (const std::string& path : entry.string_list("also", false)) {
      std::optional<TuneParameter> other = locate_parameter(spec.mission_text, mission_doc, path, problem);
      if (!other) {
        entry.error("also", problem + " (in " + spec.mission_file + ")");
        return;
      }
      key.also.push_back(std::move(*other));
    }
  }
  key.name = key.where.key_path;
}

std::vector<double> read_values(ConfigMap& entry) {
  std::vector<double> values;
  const bool listed = entry.has("values");
  const bool ranged = entry.has("from") || entry.has("to") || entry.has("count");
  if (listed == ranged) {
    entry.error("", "give either `values: [...]` or `from`, `to` and `count`");
    return values;
  }
  if (listed) {
    const YAML::Node list = entry.node()["values"];
    if (!list.IsSequence() || list.size() == 0) {
      entry.error("values", "expected a non-empty list of numbers");
      return values;
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YAML::Node& cl = list;
      const YAML::Node v = cl[i];
      double x = kNaN;
      try {
        if (v.IsScalar()) x = v.as<double>();
      } catch (const YAML::Exception&) {
      }
      if (!std::isfinite(x)) {
        entry.error("values", fmt::format("element {} is not a finite number", i));
        return {};
      }
      values.push_back(x);
    }
    return values;
  }
  const double from = entry.number("from", Range::any());
  const double to = entry.number("to", Range::any());
  const int count = entry.integer("count", 1, kMaxCases);
  if (!entry.valid("from") || !entry.valid("to") || !entry.valid("count")) return values;
  if (count == 1 && from != to) {
    entry.error("count", "a single value needs from = to");
    return values;
  }
  for (int i = 0; i < count; ++i)
    values.push_back(count == 1 ? from : from + (to - from) * static_cast<double>(i) / (count - 1));
  return values;
}

StudySpec read_study_file(ConfigReader& reader) {
  StudySpec spec;
  spec.file = reader.file();
  spec.text = reader.text();
  ConfigMap root = reader.root();
  root.only_keys({"kind", "name", "mission", "command", "sweep", "monte_carlo", "continuation", "continuation_from", "plots"});
  if (root.has("kind")) {
    const std::string kind = root.string("kind");
    if (root.valid("kind") && kind != "study") root.error("kind", "a study file is kind: study, not " + quoted_value(kind));
  } else {
    root.error("", "a study file starts with `kind: study`");
  }
  if (root.has("name")) spec.name = root.string("name");
  const std::string mission = root.string("mission");
  spec.command = [&] {
    const std::string c = root.choice("command", {"simulate", "optimize", "tune"}, "simulate");
    return c == "optimize" ? StudyCommand::optimize : c == "tune" ? StudyCommand::tune : StudyCommand::simulate;
  }();
  spec.continuation = root.boolean("continuation", true);
  {
    const std::string from = root.choice("continuation_from", {"middle", "first", "last"}, "middle");
    spec.chain_start = from == "first" ? StudySpec::ChainStart::first
                       : from == "last" ? StudySpec::ChainStart::last
                                        : StudySpec::ChainStart::middle;
  }
  const bool has_sweep = root.has("sweep"), has_mc = root.has("monte_carlo");
  if (has_sweep == has_mc) root.error("", "give exactly one of `sweep:` (a grid) or `monte_carlo:` (dispersed samples)");
  if (!root.valid("mission")) reader.throw_if_errors();

  // The mission, relative to the study file.
  const std::filesystem::path study_dir = std::filesystem::path(spec.file).parent_path();
  std::filesystem::path mp(mission);
  if (mp.is_relative()) mp = study_dir / mp;
  spec.mission_file = mp.lexically_normal().string();
  std::optional<ConfigReader> mission_reader;
  try {
    mission_reader.emplace(spec.mission_file);
    spec.mission_kind = file_kind(*mission_reader);
  } catch (const ConfigError& e) {
    root.error("mission", "cannot read the mission file " + spec.mission_file + ": " + first_issue(e));
    reader.throw_if_errors();
  }
  spec.mission_text = mission_reader->text();
  if (spec.mission_kind != "launch" && spec.mission_kind != "launch3d")
    root.error("mission", fmt::format("{} is kind {}: a study runs thesis missions (simulate, optimize, tune) and "
                                      "kind launch3d (optimize)", spec.mission_file, spec.mission_kind));
  else if (spec.mission_kind == "launch3d" && spec.command != StudyCommand::optimize)
    root.error("command", "a kind: launch3d mission is only optimised: use command: optimize");
  if (root.valid("mission")) {
    // The mission as written must be valid: a case's error then is the study's value.
    try {
      validate_case_text(spec, spec.mission_text, spec.mission_file);
    } catch (const ConfigError& e) {
      root.error("mission", spec.mission_file + " is not a valid mission file: " + first_issue(e));
    }
  }
  reader.throw_if_errors();
  const YAML::Node mission_doc = mission_reader->root().node();

  std::map<std::size_t, std::string> used;  // slot position -> key that sets it
  auto add_key = [&](ConfigMap& entry, StudyKey& key, const std::string& field) {
    std::vector<ScalarSlot> slots = key.where.slots;
    for (const TuneParameter& a : key.also) slots.insert(slots.end(), a.slots.begin(), a.slots.end());
    for (const ScalarSlot& s : slots) {
      const auto it = used.find(s.pos);
      if (it != used.end()) {
        entry.error(field, fmt::format("'{}' is already set by '{}'", key.name, it->second));
        return false;
      }
    }
    for (const ScalarSlot& s : slots) used[s.pos] = key.name;
    return true;
  };

  if (has_sweep) {
    std::size_t total = 1;
    for (ConfigMap& entry : root.list_of_maps("sweep", true)) {
      entry.only_keys({"key", "split", "also", "values", "from", "to", "count"});
      StudyKey key;
      read_key(entry, spec, mission_doc, key);
      key.values = read_values(entry);
      if (key.name.empty() || key.values.empty()) continue;
      if (key.where.split)
        for (double v : key.values)
          if (!(v > 0.0 && v < 1.0)) {
            entry.error("values", "a split is the first stage's share of the pair's fueled mass: values in (0, 1)");
            break;
          }
      if (!add_key(entry, key, entry.has("split") ? "split" : "key")) continue;
      total *= key.values.size();
      if (total > static_cast<std::size_t>(kMaxCases)) {
        entry.error("", fmt::format("the grid has more than {} cases", kMaxCases));
        break;
      }
      spec.keys.push_back(std::move(key));
    }
  } else if (auto mc = root.map("monte_carlo", true)) {
    mc->only_keys({"samples", "seed", "dispersions"});
    spec.monte_carlo = true;
    spec.samples = mc->integer("samples", 1, kMaxCases);
    spec.seed = static_cast<std::uint64_t>(mc->integer("seed", 0, 2000000000, 1));
    for (ConfigMap& entry : mc->list_of_maps("dispersions", true)) {
      entry.only_keys({"key", "split", "also", "distribution", "sigma", "bounds", "relative"});
      StudyKey key;
      read_key(entry, spec, mission_doc, key);
      const std::string d = entry.choice("distribution", {"normal", "uniform"});
      key.distribution = d == "uniform" ? Distribution::uniform : Distribution::normal;
      key.relative = entry.boolean("relative", true);
      if (entry.valid("distribution")) {
        if (key.distribution == Distribution::normal) {
          if (entry.has("bounds")) entry.error("bounds", "a normal dispersion takes `sigma`, not `bounds`");
          key.sigma = entry.number("sigma", Range::positive());
        } else {
          if (entry.has("sigma")) entry.error("sigma", "a uniform dispersion takes `bounds: [lo, hi]`, not `sigma`");
          const YAML::Node b = entry.node()["bounds"];
          bool ok = b.IsSequence() && b.size() == 2;
          try {
            if (ok) {
              key.lo = b[0].as<double>();
              key.hi = b[1].as<double>();
              ok = std::isfinite(key.lo) && std::isfinite(key.hi) && key.lo < key.hi;
            }
          } catch (const YAML::Exception&) {
            ok = false;
          }
          if (!ok) entry.error("bounds", "expected [lo, hi], two finite numbers with lo < hi");
        }
      }
      if (key.name.empty()) continue;
      if (key.relative && key.where.initial == 0.0) {
        entry.error(entry.has("split") ? "split" : "key",
                    fmt::format("'{}' is 0 in the mission file: a relative dispersion of it changes nothing (relative: false "
                                "disperses it by an absolute amount)", key.name));
        continue;
      }
      if (!add_key(entry, key, entry.has("split") ? "split" : "key")) continue;
      spec.keys.push_back(std::move(key));
    }
  }

  if (auto plots = root.map("plots", false)) {
    plots->only_keys({"outputs", "scatter"});
    const std::vector<std::string>& cols = study_output_columns();
    auto known = [&](const std::string& c) {
      if (std::find(cols.begin(), cols.end(), c) != cols.end()) return true;
      return std::any_of(spec.keys.begin(), spec.keys.end(), [&](const StudyKey& k) { return k.name == c; });
    };
    if (plots->has("outputs")) {
      spec.plot_outputs = plots->string_list("outputs", false);
      for (const std::string& c : spec.plot_outputs)
        if (!known(c)) plots->error("outputs", "unknown column " + quoted_value(c) + did_you_mean_suffix(c, cols));
    }
    if (plots->has("scatter")) {
      const std::vector<std::string> xy = plots->string_list("scatter", false);
      if (xy.size() != 2) plots->error("scatter", "expected two column names: [x, y]");
      else {
        for (const std::string& c : xy)
          if (!known(c)) plots->error("scatter", "unknown column " + quoted_value(c) + did_you_mean_suffix(c, cols));
        spec.scatter = std::array<std::string, 2>{xy[0], xy[1]};
      }
    }
  }
  if (spec.plot_outputs.empty()) spec.plot_outputs = {"mass_in_orbit_kg"};
  reader.throw_if_errors();

  // A sweep's values are the user's: each case must be a valid mission file.
  if (!spec.monte_carlo) {
    const YAML::Node sweep = root.node()["sweep"];
    for (const StudyCase& c : study_cases(spec)) {
      try {
        validate_case_text(spec, case_text(spec, c), case_name(spec, c.index));
      } catch (const ConfigError& e) {
        std::string values;
        for (std::size_t k = 0; k < spec.keys.size(); ++k)
          values += fmt::format("{}{} = {}", k ? ", " : "", spec.keys[k].name, c.values[k]);
        reader.add("sweep", sweep, fmt::format("case {} ({}) is not a valid mission: {}", c.index, values, first_issue(e)));
        break;
      }
    }
    reader.throw_if_errors();
  }
  return spec;
}

}  // namespace

std::string to_string(StudyCommand c) {
  switch (c) {
    case StudyCommand::simulate: return "simulate";
    case StudyCommand::optimize: return "optimize";
    case StudyCommand::tune: return "tune";
  }
  return "?";
}

StudySpec read_study(const std::string& path) { return read_file_guarded(path, read_study_file); }

std::vector<StudyCase> study_cases(const StudySpec& spec) {
  std::vector<StudyCase> cases;
  if (spec.monte_carlo) {
    for (int i = 0; i < spec.samples; ++i) {
      StudyCase c;
      c.index = i;
      std::seed_seq seq{static_cast<std::uint32_t>(spec.seed), static_cast<std::uint32_t>(spec.seed >> 32),
                        static_cast<std::uint32_t>(i)};
      std::mt19937_64 g(seq);
      for (const StudyKey& k : spec.keys) {
        const double d = k.distribution == Distribution::normal ? k.sigma * standard_normal(g)
                                                                : k.lo + (k.hi - k.lo) * unit_uniform(g);
        const double nominal = k.where.initial;
        c.values.push_back(k.relative ? nominal * (1.0 + d) : nominal + d);
      }
      cases.push_back(std::move(c));
    }
    return cases;
  }
  std::size_t total = 1;
  for (const StudyKey& k : spec.keys) total *= k.values.size();
  const std::size_t line = spec.keys.empty() ? 1 : spec.keys.back().values.size();
  const bool chained = spec.continuation && spec.command == StudyCommand::optimize;
  for (std::size_t i = 0; i < total; ++i) {
    StudyCase c;
    c.index = static_cast<int>(i);
    std::size_t rest = i;
    c.values.resize(spec.keys.size());
    for (std::size_t k = spec.keys.size(); k-- > 0;) {
      const std::size_t n = spec.keys[k].values.size();
      c.values[k] = spec.keys[k].values[rest % n];
      rest /= n;
    }
    if (chained && line > 1) {
      const std::size_t j = i % line;
      const std::size_t middle = spec.chain_start == StudySpec::ChainStart::first  ? 0
                                 : spec.chain_start == StudySpec::ChainStart::last ? line - 1
                                                                                   : (line - 1) / 2;
      if (j > middle) c.predecessor = static_cast<int>(i - 1);
      if (j < middle) c.predecessor = static_cast<int>(i + 1);
    }
    cases.push_back(std::move(c));
  }
  return cases;
}

namespace {
// Every place a case writes a value: each key, then the keys it sets too.
struct CaseEdits {
  std::vector<TuneParameter> parameters;
  std::vector<double> values;
};
CaseEdits case_edits(const StudySpec& spec, const StudyCase& c) {
  CaseEdits e;
  for (std::size_t i = 0; i < spec.keys.size(); ++i) {
    e.parameters.push_back(spec.keys[i].where);
    e.values.push_back(c.values[i]);
    for (const TuneParameter& a : spec.keys[i].also) {
      e.parameters.push_back(a);
      e.values.push_back(c.values[i]);
    }
  }
  return e;
}

// A case's mission as its text would read: the study's mission is parsed
// once per worker (thread), and each case sets its values in that document.
ConfigReader case_reader(const StudySpec& spec, const StudyCase& c) {
  CaseEdits e = case_edits(spec, c);
  // A tune case locates its tune: parameters by their offsets in the text
  // it reads; the parsed document's marks are the study mission's, which a
  // value of another length would shift. It reads its own text.
  if (spec.command == StudyCommand::tune)
    return ConfigReader(ConfigReader::FromText{}, apply_parameter_values(spec.mission_text, e.parameters, e.values),
                        case_name(spec, c.index));
  thread_local std::unique_ptr<MissionTemplate> cached;
  auto same_keys = [&] {
    const auto& ps = cached->parameters();
    if (ps.size() != e.parameters.size()) return false;
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps[i].key_path != e.parameters[i].key_path) return false;
    return true;
  };
  if (!cached || cached->text() != spec.mission_text || !same_keys())
    cached = std::make_unique<MissionTemplate>(spec.mission_text, spec.mission_file, std::move(e.parameters));
  return cached->reader(e.values, case_name(spec, c.index));
}
}  // namespace

std::string case_text(const StudySpec& spec, const StudyCase& c) {
  const CaseEdits e = case_edits(spec, c);
  return apply_parameter_values(spec.mission_text, e.parameters, e.values);
}

const std::vector<std::string>& study_output_columns() {
  static const std::vector<std::string> columns = {
      "mass_in_orbit_kg",     "payload_capability_kg",  "payload_margin_kg",    "lambda_P",
      "lambda_P_KE",          "lambda_P_PE",            "lambda_P_LOSS",        "lost_work_exhaust_J",
      "lost_work_drag_J",     "lost_work_steering_J",   "lost_work_airbreather_cycle_J", "lost_work_other_J",
      "dropped_propellant_kg", "burnout_time_s",        "max_dynamic_pressure_pa", "iterations",
      "warm_start",           "wall_s"};
  return columns;
}

bool timing_column(const std::string& name) { return name == "wall_s"; }

namespace {

enum Column {
  kMass, kCapability, kMargin, kLambdaP, kLambdaKE, kLambdaPE, kLambdaLoss, kExhaust, kDrag, kSteering, kCycle,
  kOther, kDropped, kBurnout, kMaxQ, kIterations, kWarm, kWall
};

void fill_energy(CaseOutcome& o, const core::SimulationResult& s) {
  const core::EnergyReport& e = s.energy;
  o.outputs[kExhaust] = e.exhaust;
  o.outputs[kDrag] = e.drag;
  o.outputs[kSteering] = e.steering;
  o.outputs[kCycle] = e.airbreather_cycle;
  o.outputs[kOther] = e.accelerator;
  o.outputs[kDropped] = s.dropped_propellant;
  o.outputs[kBurnout] = s.burnout_time;
  o.outputs[kMaxQ] = s.max_dynamic_pressure;
}

void fill_lambda(CaseOutcome& o, const core::LambdaBreakdown& l) {
  o.outputs[kLambdaP] = l.P;
  o.outputs[kLambdaKE] = l.P_KE;
  o.outputs[kLambdaPE] = l.P_PE;
  o.outputs[kLambdaLoss] = l.P_LOSS;
}

void fill_simulation(CaseOutcome& o, const core::Mission& m, const core::SimulationResult& s) {
  fill_energy(o, s);
  if (!s.reached_orbit) return;
  o.outputs[kMass] = s.final_mass;
  o.outputs[kCapability] = m.vehicle.payload_mass + s.payload_margin;
  o.outputs[kMargin] = s.payload_margin;
  fill_lambda(o, s.energy.lambda);
}

std::string failure_text(const core::SimulationResult& s) {
  return core::to_string(s.failure) + (s.failure_message.empty() ? "" : ": " + s.failure_message);
}

void run_launch(const StudySpec& spec, ConfigReader& file, const std::string* warm_solution, CaseOutcome& o) {
  const MissionSections sections = read_case_sections(spec, file);
  const core::Mission& m = sections.mission.mission;
  switch (spec.command) {
    case StudyCommand::simulate: {
      const core::SimulationResult s = core::simulate(m, {core::TrajectoryRows::events_only});
      fill_simulation(o, m, s);
      o.ok = s.reached_orbit && std::isfinite(s.final_mass);
      if (!o.ok) o.reason = failure_text(s);
      o.outputs[kWarm] = 0.0;
      break;
    }
    case StudyCommand::tune: {
      const TuneResult r = tune_mission(tune_input(file, sections));
      fill_simulation(o, r.tuned_mission, r.tuned);
      o.outputs[kIterations] = static_cast<double>(r.history.size());
      o.outputs[kWarm] = 0.0;
      o.ok = r.best.feasible && r.tuned.reached_orbit;
      if (!o.ok) o.reason = r.best.reason.empty() ? failure_text(r.tuned) : r.best.reason;
      break;
    }
    case StudyCommand::optimize: {
      std::optional<WarmStart> warm;
      if (warm_solution) warm = warm_start_from_json(nlohmann::json::parse(*warm_solution), "the neighbour's solution");
      const OptimizeResult r = optimize_ascent(m, sections.optimize, warm ? &*warm : nullptr);
      o.outputs[kIterations] = 0.0;
      for (int k : r.iterations_per_mesh) o.outputs[kIterations] += k;
      o.outputs[kWarm] = warm ? 1.0 : 0.0;
      fill_energy(o, r.resimulation);
      o.ok = r.solver.success && std::isfinite(r.final_mass);
      if (!o.ok) {
        o.reason = "Ipopt: " + r.solver.status;
        break;
      }
      o.outputs[kMass] = r.final_mass;
      if (r.objective == AscentObjective::payload) {  // exact: the optimum's payload
        o.outputs[kCapability] = r.payload;
        o.outputs[kMargin] = r.payload - m.vehicle.payload_mass;
      } else {  // first order: the propellant left in orbit as payload
        o.outputs[kCapability] = r.final_mass - r.attached_inert_mass;
        o.outputs[kMargin] = r.final_mass - r.attached_inert_mass - m.vehicle.payload_mass;
      }
      fill_lambda(o, r.lambda);
      o.solution = solution_json(r).dump();
      break;
    }
  }
}

void run_launch3d(ConfigReader& file, const std::string* warm_solution, CaseOutcome& o) {
  const LoadedLaunch3d loaded = load_launch3d(file);
  std::optional<std::vector<optim::PhaseTrajectory>> warm;
  if (warm_solution) warm = launch3d_solution_from_json(nlohmann::json::parse(*warm_solution));
  const Launch3dResult r = optimize_launch3d(loaded.problem, loaded.settings, warm ? &*warm : nullptr);
  o.outputs[kIterations] = r.total_iterations;
  o.outputs[kWarm] = warm ? 1.0 : 0.0;
  o.ok = r.success && std::isfinite(r.final_mass);
  if (!o.ok) {
    o.reason = "Ipopt: " + r.solver.status;
    return;
  }
  // Stages the phase plan never drops reach the orbit with the payload.
  const Launch3dProblem& p = loaded.problem;
  std::vector<bool> dropped(p.stages.size(), false);
  for (const auto& ph : p.phases)
    for (std::size_t s : ph.drop) dropped[s] = true;
  double attached_inert = 0.0;
  for (std::size_t s = 0; s < p.stages.size(); ++s)
    if (!dropped[s]) attached_inert += p.stages[s].count * (p.stages[s].total_mass - p.stages[s].propellant);
  o.outputs[kMass] = r.final_mass;
  o.outputs[kCapability] = r.final_mass - attached_inert;
  o.outputs[kMargin] = r.final_mass - attached_inert - p.payload;
  fill_lambda(o, r.energy.lambda);
  o.outputs[kExhaust] = r.energy.exhaust;
  o.outputs[kDrag] = r.energy.drag;
  o.outputs[kSteering] = r.energy.steering;
  o.outputs[kOther] = r.energy.accelerator;
  o.outputs[kBurnout] = r.final_time;
  o.solution = launch3d_solution_json(r).dump();
}

std::string csv_number(double x) { return std::isfinite(x) ? fmt::format("{:.12g}", x) : ""; }

std::string csv_text(std::string s) {
  std::replace(s.begin(), s.end(), '"', '\'');
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  return "\"" + s + "\"";
}

}  // namespace

CaseOutcome run_study_case(const StudySpec& spec, const StudyCase& c, const std::string* warm_solution) {
  const auto t0 = std::chrono::steady_clock::now();
  CaseOutcome o;
  o.index = c.index;
  o.outputs.assign(study_output_columns().size(), kNaN);
  try {
    ConfigReader file = case_reader(spec, c);
    read_guarded(file, [&](ConfigReader& f) {
      if (spec.mission_kind == "launch3d") run_launch3d(f, warm_solution, o);
      else run_launch(spec, f, warm_solution, o);
      return 0;
    });
  } catch (const ConfigError& e) {
    o.ok = false;
    o.reason = "rejected by the mission file: " + first_issue(e);
  } catch (const UnsupportedMission& e) {
    o.ok = false;
    o.reason = std::string("the optimiser cannot take it: ") + e.what();
  } catch (const core::ModelDomainError& e) {
    o.ok = false;
    o.reason = std::string("model domain: ") + e.what();
  } catch (const std::exception& e) {
    o.ok = false;
    o.reason = std::string("error: ") + e.what();
  }
  if (!o.ok) {
    o.solution.clear();
    if (o.reason.empty()) o.reason = "failed";
  }
  o.outputs[kWall] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return o;
}

std::string results_header(const StudySpec& spec) {
  std::string h = "case";
  for (const StudyKey& k : spec.keys) h += "," + k.name;
  h += ",status";
  for (const std::string& c : study_output_columns()) h += "," + c;
  return h + ",reason\n";
}

std::string results_row(const StudySpec& spec, const StudyCase& c, const CaseOutcome& o) {
  std::string row = std::to_string(c.index);
  for (std::size_t k = 0; k < spec.keys.size(); ++k) fmt::format_to(std::back_inserter(row), ",{:.12g}", c.values[k]);
  row += o.ok ? ",ok" : ",failed";
  for (double v : o.outputs) fmt::format_to(std::back_inserter(row), ",{}", csv_number(v));
  fmt::format_to(std::back_inserter(row), ",{}\n", csv_text(o.reason));
  return row;
}

namespace {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  bool quoted = false;
  for (char ch : line) {
    if (ch == '"') quoted = !quoted;
    else if (ch == ',' && !quoted) {
      out.push_back(field);
      field.clear();
    } else {
      field += ch;
    }
  }
  out.push_back(field);
  return out;
}

double parse_number(const std::string& s) {
  if (s.empty()) return kNaN;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return end && *end == '\0' ? v : kNaN;
}

}  // namespace

StudyTable parse_results(const std::string& text, const std::string& path) {
  StudyTable t;
  std::size_t pos = 0;
  bool header = true;
  std::size_t status_col = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) break;  // cut mid-line: not a row
    const std::vector<std::string> f = split_csv_line(text.substr(pos, nl - pos));
    if (header) {
      const auto it = std::find(f.begin(), f.end(), "status");
      if (f.empty() || f.front() != "case" || it == f.end() || f.back() != "reason")
        throw ReportInputError(path + ": not a study's results.csv (expected case, ..., status, ..., reason)");
      status_col = static_cast<std::size_t>(it - f.begin());
      t.input_columns.assign(f.begin() + 1, it);
      t.output_columns.assign(it + 1, f.end() - 1);
      header = false;
    } else {
      if (f.size() != t.input_columns.size() + t.output_columns.size() + 3)
        throw ReportInputError(fmt::format("{}: row at byte {} has {} fields, the header {}", path, pos, f.size(),
                                           t.input_columns.size() + t.output_columns.size() + 3));
      StudyRow r;
      r.index = static_cast<int>(parse_number(f[0]));
      for (std::size_t k = 1; k < status_col; ++k) r.inputs.push_back(parse_number(f[k]));
      r.ok = f[status_col] == "ok";
      for (std::size_t k = status_col + 1; k + 1 < f.size(); ++k) r.outputs.push_back(parse_number(f[k]));
      r.reason = f.back();
      t.rows.push_back(std::move(r));
    }
    pos = nl + 1;
    t.complete_bytes = pos;
  }
  if (header) throw ReportInputError(path + ": no header line");
  return t;
}

double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return kNaN;
  const double h = (static_cast<double>(sorted.size()) - 1.0) * p / 100.0;
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

nlohmann::json study_summary(const StudySpec& spec, const StudyTable& table, std::size_t total_cases) {
  using nlohmann::json;
  json j;
  j["study"] = spec.file;
  if (!spec.name.empty()) j["name"] = spec.name;
  j["mission"] = spec.mission_file;
  j["command"] = to_string(spec.command);
  j["design"] = spec.monte_carlo ? "monte_carlo" : "sweep";
  if (spec.monte_carlo) j["seed"] = spec.seed;
  j["cases"] = total_cases;
  j["finished"] = table.rows.size();
  std::size_t failed = 0;
  std::map<std::string, std::size_t> reasons;
  for (const StudyRow& r : table.rows) {
    if (r.ok) continue;
    ++failed;
    // The reason's kind (before its first ": "), so that the numbers in the
    // messages do not make every failure its own.
    std::string kind = r.reason.substr(0, r.reason.find(": "));
    ++reasons[kind];
  }
  j["succeeded"] = table.rows.size() - failed;
  j["failed"] = failed;
  j["failure_rate"] = table.rows.empty() ? 0.0 : static_cast<double>(failed) / static_cast<double>(table.rows.size());
  j["failure_reasons"] = reasons;
  json keys = json::array();
  for (const StudyKey& k : spec.keys) {
    json e = {{"key", k.name}, {"line", k.line}, {"nominal", k.where.initial}};
    if (spec.monte_carlo) {
      e["distribution"] = k.distribution == Distribution::normal ? "normal" : "uniform";
      e["relative"] = k.relative;
      if (k.distribution == Distribution::normal) e["sigma"] = k.sigma;
      else e["bounds"] = {k.lo, k.hi};
    } else {
      e["values"] = k.values;
    }
    keys.push_back(e);
  }
  j["keys"] = keys;
  j["plots"] = {{"outputs", spec.plot_outputs},
                {"scatter", spec.scatter ? json{(*spec.scatter)[0], (*spec.scatter)[1]} : json::array()}};
  json outputs = json::object();
  for (std::size_t c = 0; c < table.output_columns.size(); ++c) {
    std::vector<double> v;
    for (const StudyRow& r : table.rows)
      if (r.ok && c < r.outputs.size() && std::isfinite(r.outputs[c])) v.push_back(r.outputs[c]);
    json s = {{"count", v.size()}};
    if (!v.empty()) {
      std::sort(v.begin(), v.end());
      double mean = 0.0;
      for (double x : v) mean += x;
      mean /= static_cast<double>(v.size());
      double var = 0.0;
      for (double x : v) var += (x - mean) * (x - mean);
      const double sd = v.size() > 1 ? std::sqrt(var / static_cast<double>(v.size() - 1)) : 0.0;
      s.update({{"mean", mean}, {"std", sd}, {"p1", percentile(v, 1)}, {"p50", percentile(v, 50)},
                {"p99", percentile(v, 99)}, {"min", v.front()}, {"max", v.back()}});
    }
    outputs[table.output_columns[c]] = s;
  }
  j["outputs"] = outputs;
  return j;
}

}  // namespace ascentopt::problems
