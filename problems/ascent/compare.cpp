#include "problems/ascent/compare.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>

#include "problems/ascent/mission_config.hpp"
#include "problems/common/outputs.hpp"
#include "problems/common/report.hpp"

namespace ascentopt::problems {

namespace {

double flight_time(const core::SimulationResult& r) { return r.trajectory.empty() ? 0.0 : r.trajectory.back().time; }

ComparisonColumn simulated_column(const std::string& name, const core::Mission& m, const core::SimulationResult& r) {
  ComparisonColumn c;
  c.name = name;
  c.mission = m;
  c.flight = r;
  c.reached_orbit = r.reached_orbit;
  c.stranded = r.reached_orbit ? stranded_mass(m, r) : 0.0;
  c.final_mass = r.reached_orbit ? r.final_mass : 0.0;
  c.payload_margin = r.payload_margin;
  c.payload_capability = r.reached_orbit ? simulated_payload_capability(m) : -1.0;
  c.lambda = r.energy.lambda;
  c.time_to_orbit = flight_time(r);
  return c;
}

std::string cell(double v, const char* spec) { return fmt::format(fmt::runtime(spec), v); }

}  // namespace

Comparison compare_mission(const TuneInput& input, const OptimizeSettings& optimize, const TuneProgress& progress) {
  Comparison out;
  out.optimize_settings = optimize;
  out.tune = tune_mission(input, progress);
  const core::Mission& hand_mission = input.mission;
  out.hand_tuned = simulated_column("hand_tuned", hand_mission, out.tune.hand_tuned);
  out.tuned = simulated_column("tuned", out.tune.tuned_mission, out.tune.tuned);
  ComparisonColumn& o = out.optimal;
  try {
    out.optimum = optimize_ascent(out.tune.tuned_mission, optimize);
  } catch (const std::exception& e) {
    out.optimum_error = e.what();
    o = simulated_column("optimal", out.tune.tuned_mission, core::SimulationResult{});
    o.reached_orbit = false;
    return out;
  }
  const OptimizeResult& r = out.optimum;
  o = simulated_column("optimal", out.tune.tuned_mission, r.resimulation);
  o.reached_orbit = r.solver.success;
  o.final_mass = r.solver.success ? r.final_mass : 0.0;
  o.stranded = 0.0;  // the NLP keeps what the plan drops after the last burn (OptimizeResult::kept_stages)
  o.lambda = r.lambda;
  o.payload_capability = -1.0;
  if (r.solver.success) {
    // The optimal column's capability: the payload objective, started from
    // the final-mass optimum (a feasible point of it at the configured payload).
    OptimizeSettings ps = optimize;
    ps.objective = AscentObjective::payload;
    try {
      WarmStart w = warm_start_from_json(solution_json(r), "the final-mass optimum");
      w.point.reset();  // another problem's multipliers
      out.payload_optimum = optimize_ascent(out.tune.tuned_mission, ps, &w);
      if (out.payload_optimum.solver.success) o.payload_capability = out.payload_optimum.payload;
    } catch (const std::exception&) {
    }
  }
  double t = 0.0;
  for (const auto& p : r.trajectory) t += p.duration;
  o.time_to_orbit = t;
  return out;
}

std::string comparison_table(const Comparison& c) {
  const ComparisonColumn* cols[3] = {&c.hand_tuned, &c.tuned, &c.optimal};
  std::string out = fmt::format("{:<38}{:>16}{:>16}{:>16}\n", "", "hand-tuned", "NLopt-tuned", "Ipopt-optimal");
  const auto row = [&](const std::string& label, auto value, const char* spec) {
    out += fmt::format("{:<38}", label);
    for (const ComparisonColumn* col : cols) out += fmt::format("{:>16}", col->reached_orbit ? cell(value(*col), spec) : "-");
    out += "\n";
  };
  out += fmt::format("{:<38}", "reached orbit");
  for (const ComparisonColumn* col : cols) out += fmt::format("{:>16}", col->reached_orbit ? "yes" : "no");
  out += "\n";
  row("mass in orbit (kg)", [](const ComparisonColumn& x) { return x.final_mass; }, "{:.2f}");
  row("  gain over hand-tuned (kg)", [&](const ComparisonColumn& x) { return x.final_mass - c.hand_tuned.final_mass; }, "{:+.2f}");
  const double payload = c.hand_tuned.mission.vehicle.payload_mass;
  const auto capability_row = [&](const std::string& label, auto value) {
    out += fmt::format("{:<38}", label);
    for (const ComparisonColumn* col : cols)
      out += fmt::format("{:>16}", col->payload_capability >= 0.0 ? fmt::format("{:.2f}", value(*col)) : "-");
    out += "\n";
  };
  capability_row("payload capability (kg)", [](const ComparisonColumn& x) { return x.payload_capability; });
  capability_row("  margin over the payload (kg)", [&](const ComparisonColumn& x) { return x.payload_capability - payload; });
  row("unused propellant in orbit (kg)", [](const ComparisonColumn& x) { return x.payload_margin; }, "{:.2f}");
  row("lambda_P", [](const ComparisonColumn& x) { return x.lambda.P; }, "{:.4f}");
  row("  lambda_P,KE", [](const ComparisonColumn& x) { return x.lambda.P_KE; }, "{:.4f}");
  row("  lambda_P,PE", [](const ComparisonColumn& x) { return x.lambda.P_PE; }, "{:.4f}");
  row("  lambda_P,LOSS", [](const ComparisonColumn& x) { return x.lambda.P_LOSS; }, "{:.4f}");
  row("lost work: exhaust (GJ)", [](const ComparisonColumn& x) { return x.flight.energy.exhaust * 1e-9; }, "{:.1f}");
  row("lost work: drag (GJ)", [](const ComparisonColumn& x) { return x.flight.energy.drag * 1e-9; }, "{:.1f}");
  row("lost work: steering (GJ)", [](const ComparisonColumn& x) { return x.flight.energy.steering * 1e-9; }, "{:.1f}");
  row("lost work: air-breather cycle (GJ)", [](const ComparisonColumn& x) { return x.flight.energy.airbreather_cycle * 1e-9; }, "{:.1f}");
  row("lost work: accelerator (GJ)", [](const ComparisonColumn& x) { return x.flight.energy.accelerator * 1e-9; }, "{:.1f}");
  row("delta-v ideal (m/s)", [](const ComparisonColumn& x) { return x.flight.energy.dv_ideal; }, "{:.1f}");
  row("delta-v loss: gravity (m/s)", [](const ComparisonColumn& x) { return x.flight.energy.dv_gravity; }, "{:.1f}");
  row("delta-v loss: drag (m/s)", [](const ComparisonColumn& x) { return x.flight.energy.dv_drag; }, "{:.1f}");
  row("delta-v loss: steering (m/s)", [](const ComparisonColumn& x) { return x.flight.energy.dv_steering; }, "{:.1f}");
  row("time to orbit (s)", [](const ComparisonColumn& x) { return x.time_to_orbit; }, "{:.1f}");
  row("max dynamic pressure (kPa)", [](const ComparisonColumn& x) { return x.flight.max_dynamic_pressure * 1e-3; }, "{:.2f}");
  row("max axial acceleration (g)", [](const ComparisonColumn& x) { return x.flight.max_axial_accel_g; }, "{:.2f}");
  return out;
}

nlohmann::json comparison_json(const Comparison& c) {
  nlohmann::json j;
  j["mission"] = c.hand_tuned.mission.name;
  for (const ComparisonColumn* col : {&c.hand_tuned, &c.tuned, &c.optimal}) {
    nlohmann::json s = summary_json(col->mission, col->flight);
    s["reached_orbit"] = col->reached_orbit;
    s["final_mass_kg"] = col->final_mass;
    s["mass_in_orbit_kg"] = col->final_mass;
    s["payload_capability_kg"] = col->payload_capability >= 0.0 ? nlohmann::json(col->payload_capability) : nlohmann::json(nullptr);
    s["payload_capability_margin_kg"] = col->payload_capability >= 0.0
                                            ? nlohmann::json(col->payload_capability - col->mission.vehicle.payload_mass)
                                            : nlohmann::json(nullptr);
    s["simulated_final_mass_kg"] = col->flight.final_mass;
    s["stranded_mass_kg"] = col->stranded;
    s["time_to_orbit_s"] = col->time_to_orbit;
    s["lambda"] = {{"P", col->lambda.P}, {"P_KE", col->lambda.P_KE}, {"P_PE", col->lambda.P_PE},
                   {"P_LOSS", col->lambda.P_LOSS}, {"UP", col->lambda.UP}, {"D", col->lambda.D}, {"PL", col->lambda.PL}};
    j[col->name] = s;
  }
  if (!c.optimum_error.empty()) {
    j["optimal"]["error"] = c.optimum_error;
    j["optimal"]["final_mass_kg"] = nullptr;
  } else {
    j["optimal"]["solver"] = optimum_solver_json(c.optimum, c.optimize_settings);
  }
  nlohmann::json tuned = nlohmann::json::object();
  for (std::size_t i = 0; i < c.tune.settings.parameters.size(); ++i)
    tuned[c.tune.settings.parameters[i].key_path] = c.tune.best.x[i];
  j["tuned"]["tuned"] = tuned;
  j["tuned"]["evaluations"] = c.tune.history.size();
  j["tuned"]["algorithm"] = to_string(c.tune.settings.algorithm);
  return j;
}

std::vector<std::string> plot_comparison(const std::string& dir, const Comparison& c) {
  std::vector<OverlayRun> runs;
  for (const auto& [col, title] : {std::pair{&c.hand_tuned, "hand-tuned"}, std::pair{&c.tuned, "NLopt-tuned"},
                                   std::pair{&c.optimal, "Ipopt-optimal"}}) {
    write_file_atomically(dir + "/" + col->name + ".csv", trajectory_csv(col->flight));
    if (!col->flight.trajectory.empty())  // no optimum: two curves
      runs.push_back({col->name + ".csv", title, col->flight.energy.fuel});
  }
  if (runs.empty()) return {};
  return render_plots(dir, "compare.gp", comparison_plots(runs, read_csv(dir + "/" + runs.front().file)), PlotFormat::png);
}

}  // namespace ascentopt::problems
