#include "problems/benchmark_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "problems/config_reader.hpp"
#include "problems/ipopt_config.hpp"

namespace ascentopt::problems {

namespace {

BenchmarkSettings read_optimize(ConfigMap& root, int default_intervals) {
  BenchmarkSettings st;
  st.intervals = default_intervals;
  auto o = root.map("optimize", false);
  if (!o) return st;
  o->only_keys({"transcription", "intervals", "mesh_iterations", "mesh_tolerance", "max_intervals", "ipopt"});
  st.transcription = o->choice("transcription", {"hermite_simpson", "trapezoidal"}, "hermite_simpson") == "trapezoidal"
                         ? optim::Transcription::trapezoidal
                         : optim::Transcription::hermite_simpson;
  st.intervals = o->integer("intervals", 2, 2000, st.intervals);
  st.mesh_iterations = o->integer("mesh_iterations", 1, 10, st.mesh_iterations);
  st.mesh_tolerance = o->number("mesh_tolerance", {1e-14, 1.0, false, false, ""}, st.mesh_tolerance);
  st.max_intervals = o->integer("max_intervals", 2, 4000, st.max_intervals);
  if (o->valid("intervals") && o->valid("max_intervals") && st.max_intervals < st.intervals)
    o->error("max_intervals", "must not be below intervals");
  if (auto ip = o->map("ipopt", false)) read_ipopt_section(*ip, st.ipopt);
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

// Linear interpolation of the previous mesh's point values at tau.
Eigen::VectorXd interpolate(const optim::PhaseTrajectory& tr, double tau, bool controls) {
  const auto& v = controls ? tr.u : tr.z;
  const auto it = std::upper_bound(tr.tau.begin(), tr.tau.end(), tau);
  if (it == tr.tau.begin()) return v.front();
  if (it == tr.tau.end()) return v.back();
  const std::size_t j = static_cast<std::size_t>(it - tr.tau.begin());
  const double a = tr.tau[j - 1], b = tr.tau[j];
  const double s = b > a ? (tau - a) / (b - a) : 0.0;
  return (1.0 - s) * v[j - 1] + s * v[j];
}

template <class Model>
BenchmarkResult solve_collocation(const Model& model, optim::OcpSpec spec, double duration_guess,
                                  const optim::GuessFunction& guess, const BenchmarkSettings& st,
                                  std::vector<std::string> state_names, std::vector<std::string> control_names,
                                  std::string objective_name) {
  using Nlp = optim::Collocation<Model>;
  constexpr int NZ = Model::NX + Model::NQ;
  BenchmarkResult out;
  out.objective_name = std::move(objective_name);
  std::vector<optim::PhaseTrajectory> previous;
  int iterations = 0;
  double wall = 0.0, eval = 0.0;
  for (int it = 0; it < st.mesh_iterations; ++it) {
    Nlp nlp(model, spec);
    if (it == 0) {
      nlp.set_guess({duration_guess}, guess);
    } else {
      Eigen::VectorXd x = Eigen::VectorXd::Zero(nlp.num_variables());
      x[nlp.duration_var(0)] = previous.front().duration;
      for (int j = 0; j < nlp.points(0); ++j) {
        const double tau = nlp.tau(0, j);
        x.segment(nlp.var(0, j, 0), NZ) = interpolate(previous.front(), tau, false);
        x.segment(nlp.var(0, j, NZ), Model::NU) = interpolate(previous.front(), tau, true);
      }
      nlp.set_start(x);
    }
    out.solver = optim::solve_with_ipopt(nlp, st.ipopt);
    iterations += out.solver.iterations;
    wall += out.solver.wall_seconds;
    eval += out.solver.eval_seconds;
    out.mesh_iterations = it + 1;
    out.intervals = nlp.intervals(0);
    out.nodes = nlp.points(0);
    if (out.solver.x.size() != nlp.num_variables()) break;  // no point came back
    previous = nlp.trajectory(out.solver.x);
    const std::vector<double> err = nlp.interval_errors(out.solver.x, 0);
    out.max_defect_error = err.empty() ? 0.0 : *std::max_element(err.begin(), err.end());
    out.mesh_converged = out.max_defect_error <= st.mesh_tolerance;
    if (!out.solver.success || out.max_defect_error <= st.mesh_tolerance) break;
    if (spec.phases[0].intervals * 2 > st.max_intervals) break;
    spec.phases[0].intervals *= 2;
  }
  out.solver.iterations = iterations;
  out.solver.wall_seconds = wall;
  out.solver.eval_seconds = eval;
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
      return solve_collocation(c.goddard, goddard_spec(c.goddard, st.intervals, st.transcription), 0.2, goddard_guess, st,
                               {"h", "v", "m"}, {"thrust"}, "h_f");
    case BenchmarkKind::orbit_raising:
      return solve_collocation(c.orbit_raising, orbit_raising_spec(c.orbit_raising, st.intervals, st.transcription),
                               c.orbit_raising.duration, orbit_raising_guess, st, {"r", "u", "v", "m", "theta"},
                               {"phi"}, "r_f");
    case BenchmarkKind::ssto: {
      const SstoModel model{c.ssto};
      return solve_collocation(model, ssto_spec(c.ssto, st.intervals, st.transcription), ssto_duration_guess(c.ssto),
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
  j["solver"] = {{"status", r.solver.status},
                 {"iterations", r.solver.iterations},
                 {"wall_s", r.solver.wall_seconds},
                 {"eval_s", r.solver.eval_seconds},
                 {"max_violation", r.solver.max_violation},
                 {"mesh_iterations", r.mesh_iterations},
                 {"nodes", r.nodes},
                 {"intervals", r.intervals},
                 {"max_defect_error", r.max_defect_error},
                 {"mesh_converged", r.mesh_converged},
                 {"mesh_tolerance", c.optimize.mesh_tolerance},
                 {"transcription", c.optimize.transcription == optim::Transcription::trapezoidal ? "trapezoidal"
                                                                                                 : "hermite_simpson"}};
  if (!r.samples.empty()) {
    nlohmann::json fin;
    for (std::size_t i = 0; i < r.columns.size(); ++i) fin[r.columns[i]] = r.samples.back()[i];
    j["final_point"] = fin;
  }
  return j;
}

}  // namespace ascentopt::problems
