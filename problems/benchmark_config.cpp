#include "problems/benchmark_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "optim/shooting.hpp"
#include "problems/config_reader.hpp"
#include "problems/optimize_section.hpp"
#include "problems/outputs.hpp"

namespace ascentopt::problems {

namespace {

BenchmarkSettings read_optimize(ConfigMap& root, int default_intervals) {
  BenchmarkSettings st(default_intervals);
  auto o = root.map("optimize", false);
  if (!o) return st;
  o->only_keys(solve_setting_keys());
  read_solve_settings(*o, st, 1);
  return st;
}

void read_goddard(ConfigMap& c, GoddardModel& m) {
  c.only_keys({"drag_coefficient", "drag_scale", "exhaust_speed", "max_thrust", "final_mass"});
  m.drag_coefficient = c.number("drag_coefficient", Range::non_negative(), m.drag_coefficient);
  m.drag_scale = c.number("drag_scale", Range::non_negative(), m.drag_scale);
  m.exhaust_speed = c.number("exhaust_speed", Range::positive(), m.exhaust_speed);
  m.max_thrust = c.number("max_thrust", Range::positive(), m.max_thrust);
  // Dimensionless: the initial mass is 1.
  m.final_mass = c.number("final_mass", {0.0, 1.0, true, true, "(initial mass 1)"}, m.final_mass);
}

void read_orbit_raising(ConfigMap& c, OrbitRaisingModel& m) {
  c.only_keys({"thrust", "mass_rate", "duration"});
  m.thrust = c.number("thrust", Range::positive(), m.thrust);
  m.mass_rate = c.number("mass_rate", Range::non_negative(), m.mass_rate);
  m.duration = c.number("duration", Range::positive_up_to(100.0), m.duration);
  // Dimensionless: the initial mass is 1 and the spec keeps m >= 0.1.
  if (c.valid("mass_rate") && c.valid("duration") && m.mass_rate * m.duration >= 0.9)
    c.error("mass_rate", fmt::format("mass_rate x duration = {:.4g} would burn below the mass floor 0.1", m.mass_rate * m.duration));
}

void read_ssto(ConfigMap& c, SstoParameters& p) {
  c.only_keys({"initial_mass_kg", "thrust_n", "isp_s", "g0_m_s2", "drag_coefficient", "reference_area_m2",
               "sea_level_density_kg_m3", "scale_height_m", "target_altitude_m", "target_speed_m_s", "vacuum"});
  p.initial_mass = c.number("initial_mass_kg", Range::positive_up_to(1e10, "kg"), p.initial_mass);
  p.thrust = c.number("thrust_n", Range::positive_up_to(1e11, "N"), p.thrust);
  p.isp = c.number("isp_s", Range::positive_up_to(1e5, "s"), p.isp);
  p.g0 = c.number("g0_m_s2", Range::positive_up_to(100.0, "m/s^2"), p.g0);
  p.drag_coefficient = c.number("drag_coefficient", Range::positive_up_to(100.0), p.drag_coefficient);
  p.reference_area = c.number("reference_area_m2", Range::positive_up_to(1e6, "m^2"), p.reference_area);
  p.sea_level_density = c.number("sea_level_density_kg_m3", Range::positive_up_to(1e3, "kg/m^3"), p.sea_level_density);
  p.scale_height = c.number("scale_height_m", Range::positive_up_to(1e6, "m"), p.scale_height);
  p.target_altitude = c.number("target_altitude_m", Range::positive_up_to(1e9, "m"), p.target_altitude);
  p.target_speed = c.number("target_speed_m_s", Range::positive_up_to(1e5, "m/s"), p.target_speed);
  p.vacuum = c.boolean("vacuum", false);
  if (c.valid("thrust_n") && c.valid("initial_mass_kg") && c.valid("g0_m_s2") && p.thrust <= p.initial_mass * p.g0)
    c.error("thrust_n", fmt::format("{:.6g} N does not lift the initial weight {:.6g} N", p.thrust, p.initial_mass * p.g0));
}

template <class Model>
BenchmarkResult solve_ocp(const Model& model, optim::OcpSpec spec, double duration_guess, const optim::GuessFunction& guess,
                          const BenchmarkSettings& st, std::vector<std::string> state_names,
                          std::vector<std::string> control_names, std::string objective_name) {
  constexpr int NZ = Model::NX + Model::NQ;
  BenchmarkResult out;
  out.objective_name = std::move(objective_name);
  auto solve = [&]<class NlpT>(const auto& make) {
    auto first_guess = [&](NlpT& nlp) { nlp.set_guess({duration_guess}, guess); };
    return optim::solve_on_meshes<NlpT>(spec, st, make, first_guess);
  };
  optim::MeshSolveResult r;
  if (st.transcription == optim::Transcription::multiple_shooting) {
    optim::ShootingOptions o;
    o.integrator.relative_tolerance = st.shooting_tolerance;
    r = solve.template operator()<optim::MultipleShooting<Model>>(
        [&](const optim::OcpSpec& s) { return optim::MultipleShooting<Model>(model, s, o); });
  } else {
    r = solve.template operator()<optim::Collocation<Model>>(
        [&](const optim::OcpSpec& s) { return optim::Collocation<Model>(model, s); });
  }
  out.solver = std::move(r.solver);
  out.solver.iterations = r.total_iterations();
  out.solver.wall_seconds = r.wall_seconds;
  out.solver.eval_seconds = r.eval_seconds;
  out.mesh_iterations = r.mesh_iterations;
  out.intervals = r.intervals.empty() ? spec.phases[0].intervals : r.intervals[0];
  out.nodes = r.points;
  out.max_defect_error = r.max_defect_error;
  out.mesh_converged = !r.trajectory.empty() && r.max_defect_error <= st.mesh_tolerance;
  const std::vector<optim::PhaseTrajectory>& previous = r.trajectory;
  if (previous.empty()) return out;
  const optim::PhaseTrajectory& tr = previous.front();
  out.objective = model.objective(tr.z.back().data());
  out.columns = {"t"};
  for (auto& n : state_names) out.columns.push_back(n);
  for (auto& n : control_names) out.columns.push_back(n);
  for (std::size_t j = 0; j < tr.tau.size(); ++j) {
    std::vector<double> row{tr.start_time + tr.tau[j] * tr.duration};
    for (int i = 0; i < NZ; ++i) row.push_back(tr.z[j][i]);
    for (int i = 0; i < Model::NU; ++i) row.push_back(tr.u[j][i]);
    out.samples.push_back(std::move(row));
  }
  return out;
}

}  // namespace

bool is_benchmark_kind(const std::string& kind) {
  return kind == "goddard" || kind == "orbit_raising" || kind == "ssto";
}

std::optional<BenchmarkKind> peek_benchmark_kind(const std::string& path) {
  ConfigReader reader(path);
  const YAML::Node root = reader.root().node();
  if (!root.IsMap() || !root["kind"] || !root["kind"].IsScalar()) return std::nullopt;
  const std::string kind = root["kind"].Scalar();
  if (kind == "goddard") return BenchmarkKind::goddard;
  if (kind == "orbit_raising") return BenchmarkKind::orbit_raising;
  if (kind == "ssto") return BenchmarkKind::ssto;
  return std::nullopt;
}

const char* kind_name(BenchmarkKind kind) {
  switch (kind) {
    case BenchmarkKind::goddard: return "goddard";
    case BenchmarkKind::orbit_raising: return "orbit_raising";
    case BenchmarkKind::ssto: return "ssto";
  }
  return "?";
}

BenchmarkConfig load_benchmark_config(const std::string& path) {
  ConfigReader reader(path);
  ConfigMap root = reader.root();
  root.only_keys({"kind", "name", "description", "constants", "reference_objective", "optimize"});
  BenchmarkConfig c;
  const std::string kind = root.choice("kind", {"goddard", "orbit_raising", "ssto"});
  c.kind = kind == "orbit_raising" ? BenchmarkKind::orbit_raising : kind == "ssto" ? BenchmarkKind::ssto : BenchmarkKind::goddard;
  c.name = root.string("name", kind);
  c.description = root.string("description", "");
  if (root.has("reference_objective")) c.reference_objective = root.number("reference_objective", Range::any());
  if (auto k = root.map("constants", false)) {
    switch (c.kind) {
      case BenchmarkKind::goddard: read_goddard(*k, c.goddard); break;
      case BenchmarkKind::orbit_raising: read_orbit_raising(*k, c.orbit_raising); break;
      case BenchmarkKind::ssto: read_ssto(*k, c.ssto); break;
    }
  }
  c.optimize = read_optimize(root, c.kind == BenchmarkKind::goddard ? 200 : 100);
  reader.throw_if_errors();
  return c;
}

BenchmarkResult solve_benchmark(const BenchmarkConfig& c) {
  const BenchmarkSettings& st = c.optimize;
  switch (c.kind) {
    case BenchmarkKind::goddard:
      return solve_ocp(c.goddard, goddard_spec(c.goddard, st.intervals_per_phase, st.transcription), 0.2, goddard_guess, st,
                               {"h", "v", "m"}, {"thrust"}, "h_f");
    case BenchmarkKind::orbit_raising:
      return solve_ocp(c.orbit_raising, orbit_raising_spec(c.orbit_raising, st.intervals_per_phase, st.transcription),
                               c.orbit_raising.duration, orbit_raising_guess, st, {"r", "u", "v", "m", "theta"},
                               {"phi"}, "r_f");
    case BenchmarkKind::ssto: {
      const SstoModel model{c.ssto};
      return solve_ocp(model, ssto_spec(c.ssto, st.intervals_per_phase, st.transcription), ssto_duration_guess(c.ssto),
                               ssto_guess(c.ssto), st, {"x_m", "y_m", "vx_m_s", "vy_m_s", "m_kg", "t_s"},
                               {"theta_rad"}, "t_f");
    }
  }
  throw std::logic_error("solve_benchmark: unknown kind");
}

std::string benchmark_trajectory_csv(const BenchmarkResult& r) {
  std::string out;
  for (std::size_t i = 0; i < r.columns.size(); ++i) out += (i ? "," : "") + r.columns[i];
  out += "\n";
  for (const auto& row : r.samples) {
    for (std::size_t i = 0; i < row.size(); ++i) out += fmt::format("{}{:.12g}", i ? "," : "", row[i]);
    out += "\n";
  }
  return out;
}

nlohmann::json benchmark_summary_json(const BenchmarkConfig& c, const BenchmarkResult& r) {
  nlohmann::json j;
  j["kind"] = kind_name(c.kind);
  j["name"] = c.name;
  j["objective"] = r.objective;
  j["objective_name"] = r.objective_name;
  if (c.reference_objective) {
    j["reference_objective"] = *c.reference_objective;
    j["relative_error"] = std::abs(r.objective - *c.reference_objective) / std::abs(*c.reference_objective);
  }
  j["solver"] = solver_json({.solver = r.solver,
                             .iterations = r.solver.iterations,
                             .iterations_per_mesh = {},
                             .wall_seconds = r.solver.wall_seconds,
                             .eval_seconds = r.solver.eval_seconds,
                             .mesh_iterations = r.mesh_iterations,
                             .intervals = {r.intervals},
                             .points = r.nodes,
                             .variables = 0,
                             .constraints = 0,
                             .max_defect_error = r.max_defect_error,
                             .mesh_converged = r.mesh_converged,
                             .settings = c.optimize});
  if (!r.samples.empty()) {
    nlohmann::json fin;
    for (std::size_t i = 0; i < r.columns.size(); ++i) fin[r.columns[i]] = r.samples.back()[i];
    j["final_point"] = fin;
  }
  return j;
}

}  // namespace ascentopt::problems
