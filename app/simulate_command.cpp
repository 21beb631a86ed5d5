#include "app/simulate_command.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "app/file_kinds.hpp"
#include "app/report_command.hpp"
#include "core/simulate.hpp"
#include "problems/ascent/ascent_ocp.hpp"
#include "problems/ascent/mission_config.hpp"
#include "problems/tuning/tune.hpp"
#include "problems/common/outputs.hpp"
#include "problems/common/report.hpp"

namespace ascentopt::app {

namespace {

using core::kRadToDeg;

void print_summary(const core::Mission& mission, const core::SimulationResult& r, double capability) {
  fmt::print("mission: {}\n", mission.name);
  for (const auto& e : r.events) {
    fmt::print("  {:>9.2f} s  {:<40} h = {:>10.1f} m  V = {:>8.1f} m/s  m = {:>11.1f} kg\n", e.time, e.name,
               e.altitude, e.speed, e.mass);
  }
  if (r.reached_orbit) {
    fmt::print("reached the {:.0f} m circular orbit: final mass {:.1f} kg (payload {:.1f} kg, margin {:+.1f} kg)\n",
               mission.target.orbital_altitude, r.final_mass, mission.vehicle.payload_mass, r.payload_margin);
    fmt::print("payload capability of this guidance: {:.1f} kg (margin {:+.1f} kg; the margin above is its first-order "
               "estimate, the unused propellant)\n",
               capability, capability - mission.vehicle.payload_mass);
    fmt::print("circularisation dV {:.1f} m/s using {:.1f} kg; burnout at {:.1f} s, {:.0f} m, {:.1f} m/s\n",
               r.circularisation_delta_v, r.circularisation_propellant, r.burnout_time, r.burnout_altitude,
               r.burnout_speed);
  } else {
    fmt::print("FAILED: {}\n  advice: {}\n", r.failure_message, core::failure_advice(r.failure));
  }
  if (mission.models.globe) {
    fmt::print("globe: from {:.3f} deg, {:.3f} deg at azimuth {:.3f} deg, Earth turning at {:.4e} rad/s", mission.launch.latitude * kRadToDeg,
               mission.launch.longitude * kRadToDeg, r.launch_azimuth * kRadToDeg, mission.models.earth_rotation_rate);
    if (r.reached_orbit) fmt::print("; orbit inclination {:.3f} deg", r.inclination * kRadToDeg);
    fmt::print("\n  the site's rotation gives {:.1f} m/s, {:.3f} % of the final specific kinetic energy\n",
               r.energy.earth_rotation_speed, 100.0 * r.energy.rotation_share_of_final_kinetic);
  }
  fmt::print("max q {:.0f} Pa, max axial acceleration {:.2f} g; {} RHS evaluations, {} steps, {:.3f} s\n",
             r.max_dynamic_pressure, r.max_axial_accel_g, r.stats.rhs_evaluations, r.stats.accepted_steps,
             r.wall_seconds);
  const core::EnergyReport& e = r.energy;
  if (mission.models.globe) {
    fmt::print("energy: fuel {:.4e} J + rotating air's work {:.4e} = kinetic {:.4e} + potential {:.4e} + lost work {:.4e} + "
               "dropped {:.4e} (closure {:.1e})\n",
               e.fuel, e.rotating_air_work, e.kinetic, e.potential, e.lost_work, e.dropped, e.closure_rel);
  } else {
    fmt::print("energy: fuel {:.4e} J = kinetic {:.4e} + potential {:.4e} + lost work {:.4e} + dropped {:.4e} (closure {:.1e})\n",
               e.fuel, e.kinetic, e.potential, e.lost_work, e.dropped, e.closure_rel);
  }
  fmt::print("lambda: P {:.4f} (KE {:.4f}, PE {:.4f}, LOSS {:.4f}), UP {:.4f}, D {:.4f}, PL {:.4f}; eta_mission {:.3f}\n",
             e.lambda.P, e.lambda.P_KE, e.lambda.P_PE, e.lambda.P_LOSS, e.lambda.UP, e.lambda.D, e.lambda.PL, e.eta_mission);
  fmt::print("losses: exhaust {:.3e} J, drag {:.3e} J, steering {:.3e} J, air-breather cycle {:.3e} J, accelerator {:.3e} J\n",
             e.exhaust, e.drag, e.steering, e.airbreather_cycle, e.accelerator);
  fmt::print("delta-v: ideal {:.1f} = achieved {:.1f} + gravity {:.1f} + drag {:.1f} + steering {:.1f} m/s\n", e.dv_ideal,
             e.dv_achieved, e.dv_gravity, e.dv_drag, e.dv_steering);
  if (mission.models.globe) fmt::print("  (plus {:.1f} m/s from the rotating air's work; achieved is inertial)\n", e.dv_rotating_air);
  for (const auto& w : r.warnings) fmt::print("warning: {}\n", w);
}

}  // namespace

SimulateCommand::SimulateCommand(CLI::App& app) {
  subcommand = app.add_subcommand("simulate", "Fly a mission under its hand-tuned guidance (thesis models)");
  subcommand->add_option("config", config, "Mission YAML file")->required();
  CLI::Option* out = subcommand->add_option("--out", out_dir, "Directory for summary.json and trajectory.csv");
  subcommand->add_flag("--report", report, "Also write DIR/report.html, one self-contained page (ascentopt report)")->needs(out);
}

int SimulateCommand::run() const {
  prepare_output_dir(out_dir);
  problems::ConfigReader file(config);
  require_kind(file, "simulate", {"launch"});
  const problems::LoadedMission loaded = problems::read_mission_sections(file).mission;
  for (const auto& w : loaded.warnings) fmt::print(stderr, "warning: {}\n", w);
  const core::SimulationResult result = core::simulate(loaded.mission);
  const double capability = result.reached_orbit ? problems::simulated_payload_capability(loaded.mission) : 0.0;
  print_summary(loaded.mission, result, capability);
  if (!out_dir.empty()) {
    std::filesystem::create_directories(out_dir);
    problems::write_file_atomically(out_dir + "/trajectory.csv", problems::trajectory_csv(result, loaded.mission.models.globe));
    nlohmann::json summary = problems::summary_json(loaded.mission, result);
    summary["payload_capability_kg"] = capability;
    summary["payload_capability_margin_kg"] = result.reached_orbit ? capability - loaded.mission.vehicle.payload_mass : 0.0;
    problems::write_file_atomically(out_dir + "/summary.json", summary.dump(2) + "\n");
    fmt::print("wrote {}/summary.json and {}/trajectory.csv\n", out_dir, out_dir);
    for (const auto& png : problems::plot_mission_report(out_dir)) fmt::print("plot: {}\n", png);
    if (report) write_report(out_dir);
  }
  return result.reached_orbit ? 0 : 1;
}

}  // namespace ascentopt::app
