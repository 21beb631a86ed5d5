// Derivative-free outer tuning of a mission file's scalars with NLopt (see
// tune.hpp for the objective and the failure penalty).
#include "problems/tuning/tune.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "core/errors.hpp"
#include "problems/common/config_reader.hpp"
#include "problems/ascent/mission_config.hpp"

namespace ascentopt::problems {

std::string to_string(TuneAlgorithm a) {
  switch (a) {
    case TuneAlgorithm::bobyqa: return "bobyqa";
    case TuneAlgorithm::cobyla: return "cobyla";
    case TuneAlgorithm::sbplx: return "sbplx";
    case TuneAlgorithm::direct_l: return "direct_l";
    case TuneAlgorithm::crs2: return "crs2";
    case TuneAlgorithm::isres: return "isres";
  }
  return "?";
}

namespace {

const std::vector<std::string> kAlgorithms = {"bobyqa", "cobyla", "sbplx", "direct_l", "crs2", "isres"};

TuneAlgorithm algorithm_from(const std::string& s) {
  for (std::size_t i = 0; i < kAlgorithms.size(); ++i)
    if (kAlgorithms[i] == s) return static_cast<TuneAlgorithm>(i);
  return TuneAlgorithm::bobyqa;
}

// One step of a key path: a map key, optionally followed by list indices.
struct PathStep {
  std::string key;
  std::vector<std::size_t> indices;
};

std::optional<std::vector<PathStep>> split_path(const std::string& path) {
  std::vector<PathStep> steps;
  std::size_t i = 0;
  while (i <= path.size()) {
    const std::size_t dot = path.find('.', i);
    std::string seg = path.substr(i, dot == std::string::npos ? std::string::npos : dot - i);
    PathStep step;
    const std::size_t br = seg.find('[');
    step.key = seg.substr(0, br);
    if (step.key.empty()) return std::nullopt;
    std::size_t j = br;
    while (j != std::string::npos && j < seg.size()) {
      if (seg[j] != '[') return std::nullopt;
      const std::size_t close = seg.find(']', j);
      if (close == std::string::npos || close == j + 1) return std::nullopt;
      const std::string num = seg.substr(j + 1, close - j - 1);
      if (num.find_first_not_of("0123456789") != std::string::npos || num.size() > 6) return std::nullopt;
      step.indices.push_back(static_cast<std::size_t>(std::stoul(num)));
      j = close + 1;
    }
    steps.push_back(std::move(step));
    if (dot == std::string::npos) break;
    i = dot + 1;
  }
  return steps;
}

// Walks a key path through the document. In a list, a step is an index
// (`stages[2]`) or the `name` of an element (`stages.stage1`). Returns the
// node or a message saying where the walk stopped. (Node::reset rebinds; a
// yaml-cpp Node's operator= would overwrite the document.)
struct Located {
  YAML::Node node;
  std::string problem;
};

Located locate(const YAML::Node& root, const std::string& path) {
  const auto steps = split_path(path);
  if (!steps) return {{}, "is not a key path (keys separated by '.', list elements as [index] or by name)"};
  YAML::Node n = root;
  std::string walked;
  for (const PathStep& s : *steps) {
    if (n.IsSequence()) {
      // A name step into a list of named maps.
      YAML::Node found;
      for (std::size_t k = 0; k < n.size(); ++k) {
        const YAML::Node& cn0 = n;
        const YAML::Node e = cn0[k];
        if (e.IsMap() && e["name"].IsDefined() && e["name"].IsScalar() && e["name"].Scalar() == s.key) {
          found.reset(e);
          break;
        }
      }
      if (!found.IsDefined()) return {{}, fmt::format("no element named '{}' in {}", s.key, walked)};
      n.reset(found);
    } else {
      if (!n.IsMap()) return {{}, fmt::format("{} is not a map", walked.empty() ? "the document" : walked)};
      const YAML::Node& cn = n;
      const YAML::Node c = cn[s.key];
      if (!c.IsDefined()) return {{}, fmt::format("no key '{}'{}{} in the file (a default value must be written out to be tuned)",
                                                 s.key, walked.empty() ? "" : " under ", walked)};
      n.reset(c);
    }
    walked += (walked.empty() ? "" : ".") + s.key;
    for (std::size_t idx : s.indices) {
      if (!n.IsSequence()) return {{}, fmt::format("{} is not a list", walked)};
      if (idx >= n.size()) return {{}, fmt::format("{} has {} elements, no [{}]", walked, n.size(), idx)};
      const YAML::Node& cn2 = n;
      n.reset(cn2[idx]);
      walked += fmt::format("[{}]", idx);
    }
  }
  return {n, {}};
}

// The byte range of a plain numeric scalar, or a message.
std::optional<ScalarSlot> scalar_slot(const std::string& text, const YAML::Node& n, std::string& problem) {
  if (!n.IsScalar()) {
    problem = "does not name a number (it is a map or a list)";
    return std::nullopt;
  }
  if (n.Tag() != "?") {
    problem = "must be a plain (unquoted) number to be tuned, got " + quoted_value(n.Scalar());
    return std::nullopt;
  }
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    problem = "does not name a number: " + quoted_value(n.Scalar());
    return std::nullopt;
  }
  if (!std::isfinite(v)) {
    problem = "does not name a finite number";
    return std::nullopt;
  }
  const std::size_t pos = static_cast<std::size_t>(n.Mark().pos);
  const std::string& s = n.Scalar();
  if (n.Mark().pos < 0 || text.compare(pos, s.size(), s) != 0) {
    problem = "its value could not be located in the text";
    return std::nullopt;
  }
  return ScalarSlot{pos, s.size(), v};
}

std::string number_text(double x) { return fmt::format("{}", x); }

// The slot values of a parameter at value x.
std::vector<double> slot_values(const TuneParameter& p, double x) {
  std::vector<double> out;
  if (!p.split) {
    out.push_back(x);
    return out;
  }
  const double fa0 = p.slots[0].original, fb0 = p.slots[p.slots_a].original;
  const double total = p.count_a * fa0 + p.count_b * fb0;
  const double ra = x * total / p.count_a / fa0;
  const double rb = (1.0 - x) * total / p.count_b / fb0;
  for (std::size_t i = 0; i < p.slots.size(); ++i) out.push_back(p.slots[i].original * (i < p.slots_a ? ra : rb));
  return out;
}

double specific_orbit_energy(double mu, double r, double v) { return 0.5 * v * v - mu / r; }

struct Context {
  const std::string& text;
  const std::string& name;
  const TuneSettings& settings;
  const OptimizeSettings* optimize;
  double mu = 0, earth_radius = 0, orbit_radius = 0, circular_speed = 0;
  std::shared_ptr<MissionTemplate> mission;  // the text parsed once; each trial sets its values
};

Context make_context(const std::string& text, const std::string& name, const TuneSettings& settings,
                     const OptimizeSettings* optimize, const core::Mission& original) {
  Context c{text, name, settings, optimize, 0, 0, 0, 0, nullptr};
  c.mission = std::make_shared<MissionTemplate>(text, name, settings.parameters);
  c.mu = original.models.constants.mu();
  c.earth_radius = original.models.constants.earth_radius;
  c.orbit_radius = c.earth_radius + original.target.orbital_altitude;
  c.circular_speed = std::sqrt(c.mu / c.orbit_radius);
  return c;
}

// Shortfall (m/s) of a failed flight: the specific orbital energy missing at
// its end over the circular speed.
double shortfall_of(const Context& c, const core::SimulationResult& s) {
  if (s.trajectory.empty()) return c.circular_speed;
  const core::TrajectoryRow& last = s.trajectory.back();
  const double e = specific_orbit_energy(c.mu, c.earth_radius + last.altitude, last.speed);
  const double e_circ = -c.mu / (2.0 * c.orbit_radius);
  const double d = std::max(0.0, e_circ - e) / c.circular_speed;
  return std::isfinite(d) ? d : c.circular_speed;
}

}  // namespace

double stranded_mass(const core::Mission& m, const core::SimulationResult& r) {
  const auto& v = m.vehicle;
  const std::size_t n = v.stages.size(), np = v.phases.size();
  std::vector<bool> droppable(n, false), jettisoned(n, false);
  for (const auto& ph : v.phases)
    for (std::size_t s : ph.drop_at_end) droppable[s] = true;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> end(np, kInf);
  std::size_t next = 0;
  double cutoff = kInf;
  for (const auto& e : r.events) {
    if (next < np && e.name == v.phases[next].name + " end") end[next++] = e.time;
    if (e.name == "burnout altitude cut-off") cutoff = std::min(cutoff, e.time);
    for (std::size_t s = 0; s < n; ++s)
      if (e.name == v.stages[s].name + " jettison") jettisoned[s] = true;
  }
  const double t_final = r.trajectory.empty() ? 0.0 : r.trajectory.back().time;
  double stranded = 0.0;
  for (std::size_t s = 0; s < n; ++s) {
    if (!droppable[s] || jettisoned[s]) continue;
    const core::Stage& st = v.stages[s];
    double remaining = 0.0;
    if (st.engine && st.engine->kind == core::EngineKind::rocket) {
      double burned = 0.0;
      for (std::size_t p = 0; p < np; ++p) {
        const auto& b = v.phases[p].burning;
        if (std::find(b.begin(), b.end(), s) == b.end()) continue;
        const double start = p == 0 ? 0.0 : end[p - 1];
        const double stop = std::min({end[p], cutoff, t_final});
        if (std::isfinite(start) && stop > start) burned += st.count * st.engine->rocket.mass_flow * (stop - start);
      }
      remaining = std::clamp(st.total_propellant() - burned, 0.0, st.total_propellant());
    }
    stranded += st.total_inert() + remaining;
  }
  return stranded;
}


namespace {

TuneEvaluation evaluate(const Context& c, const std::vector<double>& x) {
  TuneEvaluation ev;
  ev.x = x;
  try {
    ConfigReader trial = c.mission->reader(x, c.name);
    const LoadedMission lm = load_mission(trial);
    if (c.settings.inner_optimal && c.optimize) {
      const OptimizeResult r = optimize_ascent(lm.mission, *c.optimize);
      if (r.solver.success && std::isfinite(r.final_mass)) {
        ev.feasible = true;
        ev.final_mass = r.final_mass;
      } else {
        ev.reason = "Ipopt: " + r.solver.status;
        ev.shortfall = r.resimulation.reached_orbit ? 0.0 : shortfall_of(c, r.resimulation);
      }
    } else {
      const core::SimulationResult s = core::simulate(lm.mission, {core::TrajectoryRows::events_only});
      if (s.reached_orbit && std::isfinite(s.final_mass)) {
        ev.feasible = true;
        ev.stranded = stranded_mass(lm.mission, s);
        ev.final_mass = s.final_mass;
      } else {
        ev.reason = core::to_string(s.failure) + (s.failure_message.empty() ? "" : ": " + s.failure_message);
        ev.shortfall = shortfall_of(c, s);
      }
    }
  } catch (const ConfigError& e) {
    const auto& is = e.issues();
    ev.reason = "rejected by the loader: " + (is.empty() ? std::string(e.what()) : is.front().key_path + ": " + is.front().message);
    ev.shortfall = c.circular_speed;
  } catch (const std::exception& e) {
    ev.reason = std::string("error: ") + e.what();
    ev.shortfall = c.circular_speed;
  }
  ev.objective = ev.feasible ? ev.final_mass : -(1.0 + ev.shortfall);
  return ev;
}

// The search runs on u in [0, 1]^n, x = lo + u (hi - lo).
struct Search {
  const Context& c;
  const TuneProgress& progress;
  std::chrono::steady_clock::time_point start;
  std::vector<TuneEvaluation> history;
  TuneEvaluation best;
  bool have_best = false;
  int limit = 0;

  std::vector<double> to_x(const double* u) const {
    const auto& ps = c.settings.parameters;
    std::vector<double> x(ps.size());
    for (std::size_t i = 0; i < ps.size(); ++i) x[i] = ps[i].lo + std::clamp(u[i], 0.0, 1.0) * (ps[i].hi - ps[i].lo);
    return x;
  }
  // NLopt calls the objective and the constraint at the same point: the last
  // evaluation is reused.
  const TuneEvaluation& at(const double* u) { return record(to_x(u)); }
  const TuneEvaluation& record(const std::vector<double>& x) {
    if (!history.empty() && history.back().x == x) return history.back();
    if (static_cast<int>(history.size()) >= limit) throw optim::BoxSearchStop("maxeval_reached");
    TuneEvaluation ev = evaluate(c, x);
    ev.index = static_cast<int>(history.size()) + 1;
    ev.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!have_best || ev.objective > best.objective) {
      best = ev;
      have_best = true;
    }
    history.push_back(std::move(ev));
    if (progress) progress(history.back(), best);
    return history.back();
  }
  double objective(const double* u) { return at(u).objective; }
  double constraint(const double* u) {
    const TuneEvaluation& ev = at(u);
    return ev.feasible ? 0.0 : 1.0 + ev.shortfall;
  }
};

}  // namespace

std::optional<TuneParameter> locate_parameter(const std::string& text, const YAML::Node& doc, const std::string& key_path,
                                              std::string& problem) {
  const Located l = locate(doc, key_path);
  problem = l.problem;
  std::optional<ScalarSlot> slot;
  if (problem.empty()) slot = scalar_slot(text, l.node, problem);
  if (!slot) {
    problem = fmt::format("'{}' {}", key_path, problem);
    return std::nullopt;
  }
  TuneParameter tp;
  tp.key_path = key_path;
  tp.slots.push_back(*slot);
  tp.slots_a = 1;
  tp.initial = slot->original;
  return tp;
}

std::optional<TuneParameter> locate_split_parameter(const std::string& text, const YAML::Node& doc, const std::string& a,
                                                    const std::string& b, std::string& problem) {
  TuneParameter tp;
  tp.split = true;
  tp.key_path = "split:" + a + "/" + b;
  const std::string names[2] = {a, b};
  for (int k = 0; k < 2; ++k) {
    const std::string stage_path = "vehicle.stages." + names[k];
    const Located st_node = locate(doc, stage_path);
    if (!st_node.problem.empty()) {
      problem = fmt::format("{}: {}", stage_path, st_node.problem);
      return std::nullopt;
    }
    const YAML::Node& sn = st_node.node;
    if (!sn["engine"].IsDefined()) {
      problem = fmt::format("stage '{}' has no engine: it carries no propellant to split", names[k]);
      return std::nullopt;
    }
    int count = 1;
    if (sn["count"].IsDefined()) {
      try {
        count = sn["count"].as<int>();
      } catch (const YAML::Exception&) {
        problem = fmt::format("{}.count is not an integer", stage_path);
        return std::nullopt;
      }
    }
    (k == 0 ? tp.count_a : tp.count_b) = std::max(count, 1);
    std::vector<std::string> keys = {"fueled_mass_kg", "empty_mass_kg"};
    if (sn["engine"].IsMap() && sn["engine"]["burn_time_s"].IsDefined()) keys.push_back("engine.burn_time_s");
    for (const std::string& key : keys) {
      const Located l = locate(sn, key);
      std::string slot_problem = l.problem;
      std::optional<ScalarSlot> slot;
      if (slot_problem.empty()) slot = scalar_slot(text, l.node, slot_problem);
      if (!slot || slot->original <= 0.0) {
        problem = fmt::format("{}.{} {}", stage_path, key, slot_problem.empty() ? "must be positive" : slot_problem);
        return std::nullopt;
      }
      tp.slots.push_back(*slot);
    }
    if (k == 0) tp.slots_a = tp.slots.size();
  }
  const double fa = tp.slots[0].original, fb = tp.slots[tp.slots_a].original;
  tp.initial = tp.count_a * fa / (tp.count_a * fa + tp.count_b * fb);
  return tp;
}

std::optional<TuneParameter> read_parameter_entry(ConfigMap& entry, const std::string& text, const YAML::Node& doc,
                                                  const std::string& context) {
  const int line = entry.node().Mark().line + 1;
  const bool is_split = entry.has("split");
  if (is_split == entry.has("key")) {
    entry.error("", "give exactly one of `key` (a key path) or `split` (two stage names)");
    return std::nullopt;
  }
  std::string problem;
  std::optional<TuneParameter> found;
  if (is_split) {
    const std::vector<std::string> names = entry.string_list("split", true);
    if (!entry.valid("split")) return std::nullopt;
    if (names.size() != 2 || names[0] == names[1]) {
      entry.error("split", "expected two different stage names: [first, second]");
      return std::nullopt;
    }
    found = locate_split_parameter(text, doc, names[0], names[1], problem);
  } else {
    const std::string key = entry.string("key");
    if (!entry.valid("key")) return std::nullopt;
    found = locate_parameter(text, doc, key, problem);
  }
  if (!found) {
    entry.error(is_split ? "split" : "key", problem + context);
    return std::nullopt;
  }
  found->line = line;
  return found;
}

namespace {
TuneSettings read_tune_section(ConfigReader& reader) {
  const std::string& text = reader.text();
  ConfigMap root = reader.root();
  TuneSettings st;
  auto t = root.map("tune", true);
  if (!t) reader.throw_if_errors();
  t->only_keys({"algorithm", "max_evaluations", "max_time_s", "xtol_rel", "ftol_rel", "seed", "objective", "parameters"});
  st.algorithm = algorithm_from(t->choice("algorithm", kAlgorithms, "bobyqa"));
  st.max_evaluations = t->integer("max_evaluations", 1, 100000, st.max_evaluations);
  st.max_time_s = t->number("max_time_s", Range::positive_up_to(86400.0, "s"), st.max_time_s);
  st.xtol_rel = t->number("xtol_rel", Range::closed(0.0, 1.0), st.xtol_rel);
  st.ftol_rel = t->number("ftol_rel", Range::closed(0.0, 1.0), st.ftol_rel);
  st.seed = static_cast<unsigned>(t->integer("seed", 0, 1000000000, static_cast<int>(st.seed)));
  st.inner_optimal = t->choice("objective", {"simulation", "optimal"}, "simulation") == "optimal";

  std::map<std::size_t, std::string> used;  // slot position -> key path that tunes it
  for (ConfigMap& p : t->list_of_maps("parameters", true)) {
    p.only_keys({"key", "split", "lo", "hi"});
    const double lo = p.number("lo", Range::any());
    const double hi = p.number("hi", Range::any());
    const bool bounds_ok = p.valid("lo") && p.valid("hi");
    if (bounds_ok && !(lo < hi)) p.error("hi", fmt::format("hi ({}) must be above lo ({})", hi, lo));
    std::optional<TuneParameter> found = read_parameter_entry(p, text, root.node());
    if (!found) continue;
    TuneParameter& tp = *found;
    if (!tp.split && tp.key_path.rfind("tune", 0) == 0) {
      p.error("key", "the tune section itself cannot be tuned");
      continue;
    }
    tp.lo = lo;
    tp.hi = hi;
    if (tp.split && bounds_ok && (lo <= 0.0 || hi >= 1.0))
      p.error(lo <= 0.0 ? "lo" : "hi", "a split is the first stage's share of the pair's fueled mass: lo and hi must lie in (0, 1)");
    bool overlap = false;
    for (const ScalarSlot& s : tp.slots) {
      const auto it = used.find(s.pos);
      if (it != used.end()) {
        p.error(tp.split ? "split" : "key", fmt::format("'{}' is already tuned by '{}'", tp.key_path, it->second));
        overlap = true;
        break;
      }
    }
    if (overlap) continue;
    for (const ScalarSlot& s : tp.slots) used[s.pos] = tp.key_path;
    if (bounds_ok && lo < hi && (tp.initial < lo || tp.initial > hi))
      p.error(tp.split ? "split" : "key", fmt::format("the value in the file, {}, lies outside [lo, hi] = [{}, {}]: the search starts from it",
                                                      number_text(tp.initial), number_text(lo), number_text(hi)));
    st.parameters.push_back(std::move(tp));
  }
  reader.throw_if_errors();
  return st;
}
}  // namespace

TuneSettings read_tune_settings(ConfigReader& file) { return read_guarded(file, read_tune_section); }

TuneSettings read_tune_settings(const std::string& text, const std::string& name) {
  return read_text_guarded(text, name, read_tune_section);
}

std::string apply_tuned_values(const std::string& text, const TuneSettings& settings, const std::vector<double>& x) {
  return apply_parameter_values(text, settings.parameters, x);
}

std::string apply_parameter_values(const std::string& text, const std::vector<TuneParameter>& parameters,
                                   const std::vector<double>& x) {
  std::vector<std::pair<ScalarSlot, double>> edits;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const TuneParameter& p = parameters[i];
    const std::vector<double> v = slot_values(p, x.at(i));
    for (std::size_t k = 0; k < p.slots.size(); ++k) edits.emplace_back(p.slots[k], v[k]);
  }
  std::sort(edits.begin(), edits.end(), [](const auto& a, const auto& b) { return a.first.pos > b.first.pos; });
  std::string out = text;
  for (const auto& [slot, value] : edits) out.replace(slot.pos, slot.length, number_text(value));
  return out;
}

namespace {
// Every scalar of the document by its byte offset in the text.
void index_scalars(const YAML::Node& n, std::map<std::size_t, YAML::Node>& out) {
  if (n.IsScalar()) {
    if (n.Mark().pos >= 0) out.emplace(static_cast<std::size_t>(n.Mark().pos), n);
  } else if (n.IsMap()) {
    for (const auto& kv : n) index_scalars(kv.second, out);
  } else if (n.IsSequence()) {
    for (const auto& e : n) index_scalars(e, out);
  }
}
}  // namespace

MissionTemplate::MissionTemplate(std::string text, std::string name, std::vector<TuneParameter> parameters)
    : text_(std::move(text)), parameters_(std::move(parameters)) {
  ConfigReader base(ConfigReader::FromText{}, text_, name);
  document_ = base.root().node();
  std::map<std::size_t, YAML::Node> scalars;
  index_scalars(document_, scalars);
  for (const TuneParameter& p : parameters_) {
    std::vector<YAML::Node>& nodes = slot_nodes_.emplace_back();
    for (const ScalarSlot& slot : p.slots) {
      const auto it = scalars.find(slot.pos);
      // A slot comes from a parse of this same text: it is always found.
      if (it == scalars.end()) throw std::logic_error("MissionTemplate: a parameter's value is not a scalar of its text");
      nodes.push_back(it->second);
    }
  }
}

ConfigReader MissionTemplate::reader(const std::vector<double>& x, const std::string& name) {
  for (std::size_t i = 0; i < parameters_.size(); ++i) {
    const std::vector<double> v = slot_values(parameters_[i], x.at(i));
    for (std::size_t k = 0; k < slot_nodes_[i].size(); ++k) slot_nodes_[i][k] = number_text(v[k]);
  }
  return ConfigReader(ConfigReader::FromDocument{}, document_, apply_parameter_values(text_, parameters_, x), name);
}

TuneEvaluation evaluate_tune_point(const std::string& text, const std::string& name, const TuneSettings& settings,
                                   const std::vector<double>& x, const OptimizeSettings* optimize) {
  const LoadedMission original = load_mission_from_string(text, name);
  const Context c = make_context(text, name, settings, optimize, original.mission);
  TuneEvaluation ev = evaluate(c, x);
  ev.index = 1;
  return ev;
}

namespace {

// The search over a file already read: `original` is its mission as written.
TuneResult tune_loaded(const std::string& text, const std::string& name, const core::Mission& original,
                       const TuneSettings& settings, const TuneProgress& progress, const OptimizeSettings* optimize) {
  const auto t0 = std::chrono::steady_clock::now();
  const Context c = make_context(text, name, settings, optimize, original);
  TuneResult out;
  out.settings = settings;
  const std::size_t n = settings.parameters.size();
  Search search{c, progress, t0, {}, {}, false, settings.max_evaluations};

  std::vector<double> u0(n);
  for (std::size_t i = 0; i < n; ++i) {
    const TuneParameter& p = settings.parameters[i];
    u0[i] = std::clamp((p.initial - p.lo) / (p.hi - p.lo), 0.0, 1.0);
  }
  // The file as written is the first evaluation: the tuned result is never worse.
  std::vector<double> x0(n);
  for (std::size_t i = 0; i < n; ++i) x0[i] = settings.parameters[i].initial;
  out.initial = search.record(x0);

  if (n > 0 && settings.max_evaluations > 1) {
    optim::BoxSearchOptions o;
    o.algorithm = settings.algorithm;
    o.seeded = true;
    o.seed = settings.seed;
    o.max_evaluations = settings.max_evaluations;  // the evaluation cap in Search stops it exactly
    o.max_time_s = settings.max_time_s;
    if (settings.xtol_rel > 0) {
      o.xtol_rel = settings.xtol_rel;
      o.xtol_abs = settings.xtol_rel * 1e-2;
    }
    o.ftol_rel = settings.ftol_rel;
    o.initial_step.assign(n, 0.1);
    if (settings.algorithm == TuneAlgorithm::crs2 || settings.algorithm == TuneAlgorithm::isres)
      o.population = static_cast<unsigned>(std::max<std::size_t>(10 * (n + 1), 20));
    std::vector<double> u = u0;
    out.status = optim::maximize_in_unit_box([&](const double* v) { return search.objective(v); },
                                             [&](const double* v) { return search.constraint(v); }, u, o);
  } else {
    out.status = "evaluated";
  }
  out.history = std::move(search.history);
  out.best = search.best;
  out.tuned_text = apply_tuned_values(text, settings, out.best.x);
  out.tuned_mission = load_mission_from_string(out.tuned_text, name).mission;
  out.hand_tuned = core::simulate(original);
  out.tuned = core::simulate(out.tuned_mission);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace

TuneResult tune_mission(const std::string& text, const std::string& name, const TuneSettings& settings,
                        const TuneProgress& progress, const OptimizeSettings* optimize) {
  return tune_loaded(text, name, load_mission_from_string(text, name).mission, settings, progress, optimize);
}

MissionSections read_mission_sections(ConfigReader& file, bool read_tune) {
  // Each section's reader records its problems on the one ConfigReader and
  // throws at its end; the next still runs, and the last check throws them
  // all. An error not recorded there (none expected) is kept and rethrown.
  std::optional<LoadedMission> mission;
  MissionSections out;
  std::exception_ptr unrecorded;
  auto read = [&](auto&& section) {
    try {
      section();
    } catch (const ConfigError&) {
      if (!file.has_errors() && !unrecorded) unrecorded = std::current_exception();
    }
  };
  read([&] { mission = load_mission(file); });
  read([&] { out.optimize = load_optimize_settings(file); });
  const YAML::Node root = file.root().node();
  if (read_tune && root.IsMap() && root["tune"]) read([&] { out.tune = read_tune_settings(file); });
  file.throw_if_errors();
  if (unrecorded) std::rethrow_exception(unrecorded);
  out.mission = std::move(*mission);
  return out;
}

TuneInput tune_input(ConfigReader& file, const MissionSections& sections) {
  TuneInput input;
  input.text = file.text();
  input.name = file.file();
  input.mission = sections.mission.mission;
  // Without a tune: section, its reader gives the "missing required section" error.
  input.settings = sections.tune ? *sections.tune : read_tune_settings(file);
  if (input.settings.inner_optimal) input.optimize = sections.optimize;
  return input;
}

TuneInput read_tune_input(ConfigReader& file) { return tune_input(file, read_mission_sections(file)); }

TuneInput read_tune_input(const std::string& path) {
  ConfigReader file(path);
  return read_tune_input(file);
}

TuneResult tune_mission(const TuneInput& input, const TuneProgress& progress) {
  return tune_loaded(input.text, input.name, input.mission, input.settings, progress,
                     input.optimize ? &*input.optimize : nullptr);
}

TuneResult tune_mission_file(const std::string& path, const TuneProgress& progress) {
  return tune_mission(read_tune_input(path), progress);
}

std::string tune_history_csv(const TuneResult& r) {
  std::string out = "evaluation,time_s,objective_kg,feasible,final_mass_kg,stranded_kg,shortfall_m_s";
  for (const auto& p : r.settings.parameters) out += "," + p.key_path;
  out += ",reason\n";
  for (const auto& e : r.history) {
    out += fmt::format("{},{:.4f},{:.9g},{},{:.9g},{:.9g},{:.6g}", e.index, e.seconds, e.objective, e.feasible ? 1 : 0,
                       e.final_mass, e.stranded, e.shortfall);
    for (double v : e.x) out += fmt::format(",{:.12g}", v);
    std::string reason = e.reason;
    std::replace(reason.begin(), reason.end(), '"', '\'');
    std::replace(reason.begin(), reason.end(), '\n', ' ');
    out += ",\"" + reason + "\"\n";
  }
  return out;
}

}  // namespace ascentopt::problems
