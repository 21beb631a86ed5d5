#include "app/optimize_command.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <optional>

#include "app/file_kinds.hpp"
#include "app/report_command.hpp"
#include "app/interrupt.hpp"
#include "app/tune_command.hpp"
#include "core/scalar.hpp"
#include "problems/ascent/ascent_ocp.hpp"
#include "problems/ascent/mission_config.hpp"
#include "problems/benchmarks/benchmark.hpp"
#include "problems/common/config_reader.hpp"
#include "problems/common/outputs.hpp"
#include "problems/common/report.hpp"
#include "problems/launch3d/launch3d_config.hpp"

namespace ascentopt::app {

namespace {

// `kind: launch3d`: the 3-D rotating-Earth launch (docs/launch3d.md).
int run_launch3d(problems::ConfigReader& file, const std::string& out_dir) {
  const problems::LoadedLaunch3d loaded = problems::load_launch3d(file);
  for (const auto& w : loaded.warnings) fmt::print(stderr, "warning: {}\n", w);
  stop_solver_on_interrupt();
  const problems::Launch3dResult r = problems::optimize_launch3d(loaded.problem, loaded.settings);
  fmt::print("{}", problems::launch3d_report(loaded.problem, r));
  if (!out_dir.empty() && !r.trajectory.empty()) {
    std::filesystem::create_directories(out_dir);
    problems::write_file_atomically(out_dir + "/trajectory.csv", problems::launch3d_trajectory_csv(r));
    problems::write_file_atomically(out_dir + "/summary.json", problems::launch3d_summary_json(loaded.problem, loaded.settings, r));
    fmt::print("wrote {}/summary.json and {}/trajectory.csv\n", out_dir, out_dir);
  }
  return r.success ? 0 : 1;
}

// A registered benchmark.
int run_benchmark(problems::ConfigReader& file, const std::string& out_dir) {
  const problems::BenchmarkConfig cfg = problems::load_benchmark_config(file);
  stop_solver_on_interrupt();
  const problems::BenchmarkResult r = problems::solve_benchmark(cfg);
  fmt::print("benchmark: {} ({})\n", cfg.name, cfg.kind());
  fmt::print("solver: {} after {} iterations, {} mesh iteration(s), {} intervals ({} points), max violation {:.2e}, "
             "wall {:.3f} s (evaluations {:.3f} s), max interval error {:.2e}\n",
             r.solver.status, r.solver.iterations, r.mesh_iterations, r.intervals, r.nodes, r.solver.max_violation,
             r.solver.wall_seconds, r.solver.eval_seconds, r.max_defect_error);
  if (!r.mesh_converged)
    fmt::print("note: the largest interval error {:.2e} is above the mesh tolerance {:.2e} after {} mesh iteration(s)\n",
               r.max_defect_error, cfg.optimize.mesh_tolerance, r.mesh_iterations);
  fmt::print("objective {} = {:.9g}", r.objective_name, r.objective);
  if (cfg.reference_objective)
    fmt::print(" (reference {:.9g}, relative difference {:.2e})", *cfg.reference_objective,
               std::abs(r.objective - *cfg.reference_objective) / std::abs(*cfg.reference_objective));
  fmt::print("\n");
  if (!out_dir.empty()) {
    std::filesystem::create_directories(out_dir);
    problems::write_file_atomically(out_dir + "/trajectory.csv", problems::benchmark_trajectory_csv(r));
    problems::write_file_atomically(out_dir + "/summary.json", problems::benchmark_summary_json(cfg, r).dump(2) + "\n");
    fmt::print("wrote {}/summary.json and {}/trajectory.csv\n", out_dir, out_dir);
  }
  return r.solver.success ? 0 : 1;
}


// A thesis mission.
int run_ascent(problems::ConfigReader& file, const std::string& out_dir, const std::string& warm_dir, bool from_tuned) {
  const problems::MissionSections sections = problems::read_mission_sections(file);
  problems::LoadedMission loaded = sections.mission;
  const problems::OptimizeSettings& settings = sections.optimize;
  if (from_tuned) loaded.mission = tune_for_optimize(problems::tune_input(file, sections));  // seeds Ipopt with the tuned flight
  std::optional<problems::WarmStart> warm;
  if (!warm_dir.empty()) warm = problems::load_warm_start(warm_dir);
  stop_solver_on_interrupt();
  const problems::OptimizeResult r = problems::optimize_ascent(loaded.mission, settings, warm ? &*warm : nullptr);
  fmt::print("mission: {}\n", loaded.mission.name);
  fmt::print("solver: {} after {} iterations, {} mesh iterations (intervals per phase:", r.solver.status, r.solver.iterations,
             r.mesh_iterations);
  for (int k : r.intervals) fmt::print(" {}", k);
  fmt::print("), max violation {:.2e}, wall {:.3f} s (evaluations {:.3f} s), max defect error {:.2e}\n",
             r.solver.max_violation, r.solver.wall_seconds, r.solver.eval_seconds, r.max_defect_error);
  const char* reference = from_tuned ? "tuned seed" : "hand-tuned";
  const bool payload_objective = r.objective == problems::AscentObjective::payload;
  const bool liftoff_objective = r.objective == problems::AscentObjective::liftoff_mass;
  if (r.solver.success) {
    if (liftoff_objective) {
      fmt::print("lightest vehicle: liftoff mass {:.2f} kg, the stages' loaded masses {:.6f} times the configured "
                 "({:.2f} kg liftoff, {:+.2f} kg)\n",
                 r.liftoff_mass, r.liftoff_scale, loaded.mission.vehicle.liftoff_mass(),
                 r.liftoff_mass - loaded.mission.vehicle.liftoff_mass());
      fmt::print("mass in orbit: {:.2f} kg (payload {:.2f} kg)\n", r.final_mass, r.payload);
    } else if (payload_objective) {
      fmt::print("payload capability: optimal {:.2f} kg, {} guidance {:.2f} kg ({:+.2f} kg); configured payload {:.2f} kg, "
                 "margin {:+.2f} kg\n",
                 r.payload, reference, r.hand_tuned_payload_capability, r.payload - r.hand_tuned_payload_capability,
                 loaded.mission.vehicle.payload_mass, r.payload - loaded.mission.vehicle.payload_mass);
      fmt::print("mass in orbit with that payload: {:.2f} kg\n", r.final_mass);
    } else {
      fmt::print("mass in orbit: optimal {:.2f} kg, {} {:.2f} kg ({:+.2f} kg)\n", r.final_mass, reference,
                 r.hand_tuned_final_mass, r.final_mass - r.hand_tuned_final_mass);
    }
  } else {
    // A failed or infeasible solve has no optimum: its last iterate is
    // reported as what it is, never as "optimal".
    fmt::print("no optimum: Ipopt stopped with \"{}\"; its last iterate ({:.2f} kg in orbit, max violation {:.2e}) is not "
               "an optimum; {} {:.2f} kg\n",
               r.solver.status, r.final_mass, r.solver.max_violation, reference, r.hand_tuned_final_mass);
  }
  if (r.globe) {
    const auto& target = loaded.mission.target.inclination;
    fmt::print("globe: launch azimuth {:.4f} deg (hand-tuned {:.4f} deg), orbit inclination {:.5f} deg{}\n",
               r.launch_azimuth * core::kRadToDeg, r.hand_tuned_launch_azimuth * core::kRadToDeg,
               r.inclination * core::kRadToDeg,
               target ? fmt::format(" (target {:.5f} deg)", *target * core::kRadToDeg) : std::string(" (azimuth given)"));
  }
  if (r.finite_burn_fallback)
    fmt::print("terminal: with the circularisation stage unfired the circular terminal gave no orbit at or above the "
               "hand-tuned flight; solved again with its finite burn (terminal: finite_burn)\n");
  for (const auto& d : r.design)
    fmt::print("design: {} propellant {:.2f} kg (configured {:.2f} kg), inert {:.2f} kg (configured {:.2f} kg)\n", d.name,
               d.propellant, d.configured_propellant, d.inert, d.configured_inert);
  if (!r.design.empty() && !liftoff_objective)
    fmt::print("design: liftoff mass {:.2f} kg (configured {:.2f} kg)\n", r.liftoff_mass, loaded.mission.vehicle.liftoff_mass());
  for (const std::string& s : r.kept_stages)
    fmt::print("kept into orbit: {} (the phase plan drops it after the last burn; kept, its inert mass and unburned "
               "propellant are in the mass in orbit)\n", s);
  if (r.dropped_propellant > 0.01) fmt::print("propellant dropped unburned with jettisoned stages: {:.2f} kg\n", r.dropped_propellant);
  if (r.below_hand_tuned)
    fmt::print("not an optimum: Ipopt ended below the {} flight of the same file on the same definition ({}); "
               "try --from-tuned or a finer first mesh\n",
               reference, liftoff_objective ? "liftoff mass" : payload_objective ? "payload capability" : "mass in orbit");
  double t = 0.0;
  for (std::size_t p = 0; p < r.trajectory.size(); ++p) {
    t += r.trajectory[p].duration;
    const auto& z = r.trajectory[p].z.back();
    fmt::print("  phase {:<44} {:8.2f} s, ends at {:8.2f} s: h {:9.0f} m, V {:8.2f} m/s, gamma {:7.3f} deg, m {:10.1f} kg\n",
               r.phase_names[p], r.trajectory[p].duration, t, z[0], z[1], z[2] * core::kRadToDeg, z[3]);
  }
  fmt::print("lambda at the optimum: P {:.4f} (KE {:.4f}, PE {:.4f}, LOSS {:.4f}), UP {:.4f}, D {:.4f}, PL {:.4f}\n",
             r.lambda.P, r.lambda.P_KE, r.lambda.P_PE, r.lambda.P_LOSS, r.lambda.UP, r.lambda.D, r.lambda.PL);
  fmt::print("re-simulation with the exact models: altitude error {:.1f} m, speed error {:.3f} m/s, final mass {:+.2f} kg\n",
             r.resim_altitude_error, r.resim_speed_error, r.resim_mass_difference);
  if (!out_dir.empty()) {
    std::filesystem::create_directories(out_dir);
    nlohmann::json j = problems::summary_json(loaded.mission, r.resimulation);
    j["final_mass_kg"] = r.final_mass;
    j["mass_in_orbit_kg"] = r.final_mass;
    j["objective_kind"] = liftoff_objective ? "liftoff_mass" : payload_objective ? "payload" : "final_mass";
    j["objective"] = liftoff_objective ? r.liftoff_mass : payload_objective ? r.payload : r.final_mass;
    // false: the last iterate of a failed solve, or one below the hand-tuned flight: not an optimum
    j["optimal"] = r.solver.success && !r.below_hand_tuned;
    j["below_hand_tuned"] = r.below_hand_tuned;
    j["hand_tuned_final_mass_kg"] = r.hand_tuned_final_mass;
    j["payload_mass_kg"] = r.payload;
    j["configured_payload_kg"] = loaded.mission.vehicle.payload_mass;
    if (payload_objective) {
      j["payload_capability_kg"] = r.payload;
      j["payload_capability_margin_kg"] = r.payload - loaded.mission.vehicle.payload_mass;
      j["hand_tuned_payload_capability_kg"] = r.hand_tuned_payload_capability;
    } else {
      j["payload_capability_kg"] = nullptr;  // the payload objective's (optimize.objective: payload)
    }
    j["kept_stages"] = r.kept_stages;
    j["finite_burn_fallback"] = r.finite_burn_fallback;
    nlohmann::json design = nlohmann::json::array();
    for (const auto& d : r.design)
      design.push_back({{"stage", d.name}, {"propellant_kg", d.propellant}, {"inert_kg", d.inert},
                        {"configured_propellant_kg", d.configured_propellant}, {"configured_inert_kg", d.configured_inert}});
    j["design"] = std::move(design);
    j["liftoff_mass_kg"] = r.liftoff_mass;
    j["dropped_propellant_kg"] = r.dropped_propellant;
    j["lambda_optimal_nlp"] = {{"P", r.lambda.P}, {"P_KE", r.lambda.P_KE}, {"P_PE", r.lambda.P_PE},
                               {"P_LOSS", r.lambda.P_LOSS}, {"UP", r.lambda.UP}, {"D", r.lambda.D}, {"PL", r.lambda.PL}};
    j["solver"] = problems::optimum_solver_json(r, settings);
    if (r.globe)  // the NLP's; the `globe` block is the re-simulation's
      j["globe_optimum"] = {{"launch_azimuth_deg", r.launch_azimuth * core::kRadToDeg},
                            {"hand_tuned_launch_azimuth_deg", r.hand_tuned_launch_azimuth * core::kRadToDeg},
                            {"inclination_deg", r.inclination * core::kRadToDeg}};
    j["resimulation"] = {{"altitude_error_m", r.resim_altitude_error}, {"speed_error_m_s", r.resim_speed_error},
                         {"final_mass_difference_kg", r.resim_mass_difference}};
    problems::write_file_atomically(out_dir + "/trajectory.csv", problems::trajectory_csv(r.resimulation, loaded.mission.models.globe));
    problems::write_file_atomically(out_dir + "/solution.json", problems::solution_json(r).dump() + "\n");
    problems::write_file_atomically(out_dir + "/summary.json", j.dump(2) + "\n");
    fmt::print("wrote {}/summary.json and {}/trajectory.csv\n", out_dir, out_dir);
    for (const auto& png : problems::plot_mission_report(out_dir)) fmt::print("plot: {}\n", png);
  }
  return r.solver.success && !r.below_hand_tuned ? 0 : 1;
}

}  // namespace

OptimizeCommand::OptimizeCommand(CLI::App& app) {
  subcommand = app.add_subcommand("optimize", "Optimal ascent with Ipopt (multi-phase direct collocation)");
  subcommand->add_option("config", config, "Mission YAML file (its optimize: section)")->required();
  CLI::Option* out = subcommand->add_option("--out", out_dir, "Directory for summary.json, trajectory.csv and solution.json");
  subcommand->add_flag("--report", report, "Also write DIR/report.html, one self-contained page (ascentopt report)")->needs(out);
  subcommand->add_option("--warm", warm_dir, "Start from an earlier solution: a directory with solution.json");
  subcommand->add_flag("--from-tuned", from_tuned, "Run the tune: section first and seed Ipopt with the tuned flight");
}

int OptimizeCommand::run() const {
  prepare_output_dir(out_dir);
  problems::ConfigReader file(config);  // the one parse of the file; every loader reads it
  std::vector<std::string> kinds{"launch", "launch3d"};
  for (const problems::BenchmarkDefinition* d : problems::benchmark_registry()) kinds.push_back(d->kind);
  const std::string kind = require_kind(file, "optimize", kinds);
  if (kind != "launch" && (!warm_dir.empty() || from_tuned)) {
    file.add("kind", file.root().node()["kind"],
             "--warm and --from-tuned apply to thesis missions (no kind, or kind: launch); this file is kind: " + kind);
    file.throw_if_errors();
  }
  const int code = kind == "launch3d"                ? run_launch3d(file, out_dir)
                   : problems::find_benchmark(kind) ? run_benchmark(file, out_dir)
                                                    : run_ascent(file, out_dir, warm_dir, from_tuned);
  if (report && std::filesystem::exists(out_dir + "/summary.json")) write_report(out_dir);
  return code;
}

}  // namespace ascentopt::app
