// ascentopt: one binary, subcommands. Parses arguments, calls the library,
// prints, and maps errors to exit codes (0 success, 1 mission failure,
// 2 bad input or usage). The only place exceptions are caught.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>

#include "app/compare_command.hpp"
#include "app/bench_command.hpp"
#include "app/powerlimited_command.hpp"
#include "app/tune_command.hpp"
#include "core/errors.hpp"
#include "core/simulate.hpp"
#include "optim/ipopt_solver.hpp"
#include "problems/config_reader.hpp"
#include "problems/ascent_ocp.hpp"
#include "problems/benchmark_config.hpp"
#include "problems/launch3d_config.hpp"
#include "problems/mission_config.hpp"
#include "problems/outputs.hpp"
#include "problems/report.hpp"

namespace {

using namespace ascentopt;

void print_summary(const core::Mission& mission, const core::SimulationResult& r) {
  fmt::print("mission: {}\n", mission.name);
  for (const auto& e : r.events) {
    fmt::print("  {:>9.2f} s  {:<40} h = {:>10.1f} m  V = {:>8.1f} m/s  m = {:>11.1f} kg\n", e.time, e.name,
               e.altitude, e.speed, e.mass);
  }
  if (r.reached_orbit) {
    fmt::print("reached the {:.0f} m circular orbit: final mass {:.1f} kg (payload {:.1f} kg, margin {:+.1f} kg)\n",
               mission.target.orbital_altitude, r.final_mass, mission.vehicle.payload_mass, r.payload_margin);
    fmt::print("circularisation dV {:.1f} m/s using {:.1f} kg; burnout at {:.1f} s, {:.0f} m, {:.1f} m/s\n",
               r.circularisation_delta_v, r.circularisation_propellant, r.burnout_time, r.burnout_altitude,
               r.burnout_speed);
  } else {
    fmt::print("FAILED: {}\n  advice: {}\n", r.failure_message, core::failure_advice(r.failure));
  }
  fmt::print("max q {:.0f} Pa, max axial acceleration {:.2f} g; {} RHS evaluations, {} steps, {:.3f} s\n",
             r.max_dynamic_pressure, r.max_axial_accel_g, r.stats.rhs_evaluations, r.stats.accepted_steps,
             r.wall_seconds);
  const core::EnergyReport& e = r.energy;
  fmt::print("energy: fuel {:.4e} J = kinetic {:.4e} + potential {:.4e} + lost work {:.4e} + dropped {:.4e} (closure {:.1e})\n",
             e.fuel, e.kinetic, e.potential, e.lost_work, e.dropped, e.closure_rel);
  fmt::print("lambda: P {:.4f} (KE {:.4f}, PE {:.4f}, LOSS {:.4f}), UP {:.4f}, D {:.4f}, PL {:.4f}; eta_mission {:.3f}\n",
             e.lambda.P, e.lambda.P_KE, e.lambda.P_PE, e.lambda.P_LOSS, e.lambda.UP, e.lambda.D, e.lambda.PL, e.eta_mission);
  fmt::print("losses: exhaust {:.3e} J, drag {:.3e} J, steering {:.3e} J, air-breather cycle {:.3e} J, accelerator {:.3e} J\n",
             e.exhaust, e.drag, e.steering, e.airbreather_cycle, e.accelerator);
  fmt::print("delta-v: ideal {:.1f} = achieved {:.1f} + gravity {:.1f} + drag {:.1f} + steering {:.1f} m/s\n", e.dv_ideal,
             e.dv_achieved, e.dv_gravity, e.dv_drag, e.dv_steering);
  for (const auto& w : r.warnings) fmt::print("warning: {}\n", w);
}

int run_simulate(const std::string& config, const std::string& out_dir) {
  const problems::LoadedMission loaded = problems::load_mission(config);
  for (const auto& w : loaded.warnings) fmt::print(stderr, "warning: {}\n", w);
  const core::SimulationResult result = core::simulate(loaded.mission);
  print_summary(loaded.mission, result);
  if (!out_dir.empty()) {
    std::filesystem::create_directories(out_dir);
    problems::write_file_atomically(out_dir + "/trajectory.csv", problems::trajectory_csv(result));
    problems::write_file_atomically(out_dir + "/summary.json",
                                    problems::summary_json(loaded.mission, result).dump(2) + "\n");
    fmt::print("wrote {}/summary.json and {}/trajectory.csv\n", out_dir, out_dir);
    for (const auto& png : problems::plot_mission_report(out_dir, result)) fmt::print("plot: {}\n", png);
  }
  return result.reached_orbit ? 0 : 1;
}

// Ctrl-C: the solver stops at its next iteration; the best point is written.
void on_interrupt(int) { optim::request_solver_stop(); }

// Fault injection for the tests of the interrupt path: with
// ASCENTOPT_INTERRUPT_AT_ITERATION=N the process sends itself SIGINT when an
// Ipopt solve reaches iteration N, so a test interrupts at a known point of
// the solve rather than after a timer.
int interrupt_at_iteration = -1;
void raise_interrupt_at_iteration(int iteration) {
  if (iteration == interrupt_at_iteration) std::raise(SIGINT);
}
void install_interrupt_injection() {
  const char* value = std::getenv("ASCENTOPT_INTERRUPT_AT_ITERATION");
  if (!value || !*value) return;
  char* end = nullptr;
  const long n = std::strtol(value, &end, 10);
  if (*end != '\0' || n < 0 || n > 1000000) return;
  interrupt_at_iteration = static_cast<int>(n);
  optim::set_iteration_observer(raise_interrupt_at_iteration);
}

// `kind: launch3d`: the 3-D rotating-Earth launch (docs/launch3d.md).
int run_launch3d(const std::string& config, const std::string& out_dir) {
  const problems::LoadedLaunch3d loaded = problems::load_launch3d(config);
  for (const auto& w : loaded.warnings) fmt::print(stderr, "warning: {}\n", w);
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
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

int run_optimize(const std::string& config, const std::string& out_dir, const std::string& warm_dir, bool from_tuned) {
  if (problems::peek_kind(config) == "launch3d") return run_launch3d(config, out_dir);
  if (problems::is_benchmark_kind(problems::peek_kind(config))) {  // kind: goddard | orbit_raising | ssto
    std::signal(SIGINT, on_interrupt);
    return app::run_benchmark_optimize(config, out_dir);
  }
  problems::LoadedMission loaded = problems::load_mission(config);
  const problems::OptimizeSettings settings = problems::load_optimize_settings(config);
  if (from_tuned) loaded.mission = app::tune_for_optimize(config);  // seeds Ipopt with the tuned flight
  std::optional<problems::WarmStart> warm;
  if (!warm_dir.empty()) warm = problems::load_warm_start(warm_dir);
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  const problems::OptimizeResult r = problems::optimize_ascent(loaded.mission, settings, warm ? &*warm : nullptr);
  fmt::print("mission: {}\n", loaded.mission.name);
  fmt::print("solver: {} after {} iterations, {} mesh iterations (intervals per phase:", r.solver.status, r.solver.iterations,
             r.mesh_iterations);
  for (int k : r.intervals) fmt::print(" {}", k);
  fmt::print("), max violation {:.2e}, wall {:.3f} s (evaluations {:.3f} s), max defect error {:.2e}\n",
             r.solver.max_violation, r.solver.wall_seconds, r.solver.eval_seconds, r.max_defect_error);
  fmt::print("final mass in orbit: optimal {:.2f} kg, {} {:.2f} kg ({:+.2f} kg)\n", r.final_mass,
             from_tuned ? "tuned seed" : "hand-tuned",
             r.hand_tuned_final_mass, r.final_mass - r.hand_tuned_final_mass);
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
    j["objective"] = r.final_mass;
    j["hand_tuned_final_mass_kg"] = r.hand_tuned_final_mass;
    j["lambda_optimal_nlp"] = {{"P", r.lambda.P}, {"P_KE", r.lambda.P_KE}, {"P_PE", r.lambda.P_PE},
                               {"P_LOSS", r.lambda.P_LOSS}, {"UP", r.lambda.UP}, {"D", r.lambda.D}, {"PL", r.lambda.PL}};
    j["solver"] = problems::optimum_solver_json(r, settings);
    j["resimulation"] = {{"altitude_error_m", r.resim_altitude_error}, {"speed_error_m_s", r.resim_speed_error},
                         {"final_mass_difference_kg", r.resim_mass_difference}};
    problems::write_file_atomically(out_dir + "/trajectory.csv", problems::trajectory_csv(r.resimulation));
    problems::write_file_atomically(out_dir + "/solution.json", problems::solution_json(r).dump() + "\n");
    problems::write_file_atomically(out_dir + "/summary.json", j.dump(2) + "\n");
    fmt::print("wrote {}/summary.json and {}/trajectory.csv\n", out_dir, out_dir);
    for (const auto& png : problems::plot_mission_report(out_dir, r.resimulation)) fmt::print("plot: {}\n", png);
  }
  return r.solver.success ? 0 : 1;
}

int run_limits(double h_prop, double altitude, double speed, double g0, const std::string& out_dir) {
  const problems::LimitsTable t = problems::ssto_limits_table(h_prop, altitude, speed, g0, 200);
  fmt::print("smallest thermodynamically possible propellant fraction (eqs 28-30, lambda_P,LOSS = 0): {:.4f}\n",
             t.minimum_propellant_fraction);
  fmt::print("  H_prop {:.4g} J/kg, altitude {:.0f} m, speed {:.1f} m/s, g {:.4g} m/s^2\n", h_prop, altitude, speed, g0);
  if (t.minimum_propellant_fraction >= 1.0) fmt::print("  no propellant fraction below 1 can reach this state\n");
  if (!out_dir.empty()) {
    std::filesystem::create_directories(out_dir);
    problems::write_file_atomically(out_dir + "/lambda_breakdown.csv", t.csv);
    fmt::print("wrote {}/lambda_breakdown.csv\n", out_dir);
    for (const auto& png : problems::plot_limits(out_dir, t.minimum_propellant_fraction)) fmt::print("plot: {}\n", png);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ascentopt: access-to-space trajectory simulation, second-law analysis and optimisation"};
  app.require_subcommand(1);

  std::string config, out_dir;
  auto* simulate = app.add_subcommand("simulate", "Fly a mission under its hand-tuned guidance (thesis models)");
  simulate->add_option("config", config, "Mission YAML file")->required();
  simulate->add_option("--out", out_dir, "Directory for summary.json and trajectory.csv");

  double h_prop = 0, limit_altitude = 0, limit_speed = 0, limit_g0 = 9.81;
  std::string limits_out = "out/limits";
  auto* limits = app.add_subcommand("limits", "Second-law SSTO limit: smallest propellant fraction (eqs 28-30)");
  limits->add_option("--h-prop", h_prop, "Propellant heating value, J/kg")->required()->check(CLI::PositiveNumber);
  limits->add_option("--altitude", limit_altitude, "Final altitude, m")->required()->check(CLI::NonNegativeNumber);
  limits->add_option("--speed", limit_speed, "Final speed, m/s")->required()->check(CLI::NonNegativeNumber);
  limits->add_option("--g0", limit_g0, "Gravity, m/s^2 (thesis 9.81)")->check(CLI::PositiveNumber);
  limits->add_option("--out", limits_out, "Directory for lambda_breakdown.csv and limits.png");

  std::string opt_config, opt_out, opt_warm;
  auto* optimize = app.add_subcommand("optimize", "Optimal ascent with Ipopt (multi-phase direct collocation)");
  optimize->add_option("config", opt_config, "Mission YAML file (its optimize: section)")->required();
  optimize->add_option("--out", opt_out, "Directory for summary.json, trajectory.csv and solution.json");
  optimize->add_option("--warm", opt_warm, "Start from an earlier solution: a directory with solution.json");
  bool opt_from_tuned = false;
  optimize->add_flag("--from-tuned", opt_from_tuned, "Run the tune: section first and seed Ipopt with the tuned flight");

  app::PowerLimitedCommand powerlimited;
  app::register_powerlimited(app, powerlimited);
  app::BenchCommand bench;
  app::register_bench(app, bench);
  app::TuneCommand tune;
  app::register_tune(app, tune);
  app::CompareCommand compare;
  app::register_compare(app, compare);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  install_interrupt_injection();
  try {
    if (*simulate) return run_simulate(config, out_dir);
    if (*optimize) return run_optimize(opt_config, opt_out, opt_warm, opt_from_tuned);
    if (*limits) return run_limits(h_prop, limit_altitude, limit_speed, limit_g0, limits_out);
    if (*powerlimited.subcommand) return powerlimited.run();
    if (*bench.subcommand) return bench.run();
    if (*tune.subcommand) return tune.run();
    if (*compare.subcommand) return compare.run();
  } catch (const problems::ConfigError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const problems::UnsupportedMission& e) {
    fmt::print(stderr, "error: the optimiser cannot take this mission: {}\n", e.what());
    return 2;
  } catch (const core::ModelDomainError& e) {
    fmt::print(stderr, "error: model domain: {} at t = {} s {}\n", e.what(), e.time_s(), e.state());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 2;
}
