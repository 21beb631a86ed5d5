#include "problems/common/outputs.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "core/scalar.hpp"

namespace ascentopt::problems {

using core::kRadToDeg;

nlohmann::json summary_json(const core::Mission& mission, const core::SimulationResult& r) {
  using nlohmann::json;
  const core::Vehicle& v = mission.vehicle;
  json j;
  j["mission"] = mission.name;
  j["status"] = r.reached_orbit ? "orbit" : "failed";
  j["failure"] = r.reached_orbit ? json(nullptr) : json{{"reason", core::to_string(r.failure)},
                                                         {"message", r.failure_message},
                                                         {"advice", core::failure_advice(r.failure)}};
  j["final_mass_kg"] = r.final_mass;
  // Everything that reaches the orbit: payload, attached stages and their
  // unburned propellant (the one definition simulate, tune, optimize and
  // compare share).
  j["mass_in_orbit_kg"] = r.reached_orbit ? r.final_mass : 0.0;
  j["payload_mass_kg"] = v.payload_mass;
  j["payload_margin_kg"] = r.payload_margin;
  j["deliverable_payload_kg"] = r.reached_orbit ? v.payload_mass + r.payload_margin : 0.0;
  j["liftoff_mass_kg"] = v.liftoff_mass();
  j["structural_fraction"] = v.structural_mass() / v.liftoff_mass();
  j["propellant_fraction"] = v.propellant_mass() / v.liftoff_mass();
  j["attached_inert_mass_kg"] = r.attached_inert_mass;
  j["unused_propellant_kg"] = r.unused_propellant;
  j["dropped_propellant_kg"] = r.dropped_propellant;
  j["orbit"] = {{"target_altitude_m", mission.target.orbital_altitude},
                {"reached", r.reached_orbit},
                {"circular_speed_m_s", r.circular_speed},
                {"circularisation_delta_v_m_s", r.circularisation_delta_v},
                {"circularisation_propellant_kg", r.circularisation_propellant},
                {"perigee_altitude_m", r.reached_orbit ? nlohmann::json(r.perigee_altitude) : nlohmann::json(nullptr)},
                {"apogee_altitude_m", r.reached_orbit && std::isfinite(r.apogee_altitude) ? nlohmann::json(r.apogee_altitude)
                                                                                         : nlohmann::json(nullptr)},
                {"gravitational_parameter_m3_s2", mission.models.constants.mu()}};
  if (mission.models.globe) {
    // The globe model's site, plane and orbit plane; its velocities: `speed`
    // is relative to the Earth, `inertial_speed` includes omega x r.
    j["globe"] = {{"earth_rotation_rate_rad_s", mission.models.earth_rotation_rate},
                  {"latitude_deg", mission.launch.latitude * kRadToDeg},
                  {"longitude_deg", mission.launch.longitude * kRadToDeg},
                  {"launch_azimuth_deg", r.launch_azimuth * kRadToDeg},
                  {"target_inclination_deg", mission.target.inclination ? nlohmann::json(*mission.target.inclination * kRadToDeg)
                                                                        : nlohmann::json(nullptr)},
                  {"inclination_deg", r.reached_orbit ? nlohmann::json(r.inclination * kRadToDeg) : nlohmann::json(nullptr)},
                  {"earth_rotation_speed_m_s", r.energy.earth_rotation_speed},
                  {"rotation_share_of_final_kinetic_energy", r.energy.rotation_share_of_final_kinetic}};
  }
  j["burnout"] = {{"time_s", r.burnout_time}, {"altitude_m", r.burnout_altitude}, {"speed_m_s", r.burnout_speed}};
  j["max_dynamic_pressure_pa"] = r.max_dynamic_pressure;
  j["max_axial_accel_g"] = r.max_axial_accel_g;
  json events = json::array();
  for (const auto& e : r.events) {
    json ev = {{"name", e.name}, {"time_s", e.time}, {"altitude_m", e.altitude}, {"speed_m_s", e.speed},
               {"downrange_m", e.downrange}, {"mass_kg", e.mass}};
    if (mission.models.globe) {
      ev["inertial_speed_m_s"] = e.inertial_speed;
      ev["latitude_deg"] = e.latitude * kRadToDeg;
      ev["longitude_deg"] = e.longitude * kRadToDeg;
    }
    events.push_back(std::move(ev));
  }
  j["events"] = events;
  const core::EnergyReport& e = r.energy;
  j["energy"] = {{"fuel_J", e.fuel},
                 {"kinetic_J", e.kinetic},
                 {"potential_J", e.potential},
                 {"lost_work_J", e.lost_work},
                 {"dropped_mass_J", e.dropped},
                 {"dropped_mass_potential_J", e.dropped_potential},
                 {"closure_rel", e.closure_rel},
                 {"mean_heating_value_J_kg", e.mean_heating_value}};
  if (mission.models.globe) j["energy"]["rotating_air_work_J"] = e.rotating_air_work;
  auto lambda_json = [](const core::LambdaBreakdown& l) {
    return json{{"P", l.P}, {"P_KE", l.P_KE}, {"P_PE", l.P_PE}, {"P_LOSS", l.P_LOSS},
                {"UP", l.UP}, {"D", l.D}, {"PL", l.PL}};
  };
  j["lambda"] = lambda_json(e.lambda);
  j["lambda_velocity_change"] = lambda_json(e.lambda_velocity_change);
  // The same fractions by eqs 24-26 as written (core/simulate.hpp): `lambda`
  // is the thesis code's allocation, the one its figures show.
  j["lambda_eqs_24_26"] = lambda_json(e.lambda_energy_integrals);
  j["lambda_eqs_24_26"]["dropped_kinetic_share"] = e.dropped_kinetic_share;
  j["eta_mission"] = e.eta_mission;
  j["vehicle_exergy_J"] = e.vehicle_exergy;
  j["losses_J"] = {{"exhaust", e.exhaust},
                   {"drag", e.drag},
                   {"steering", e.steering},
                   {"airbreather_cycle", e.airbreather_cycle},
                   {"other", e.accelerator}};
  j["delta_v_m_s"] = {{"ideal", e.dv_ideal},
                      {"achieved", e.dv_achieved},
                      {"gravity", e.dv_gravity},
                      {"drag", e.dv_drag},
                      {"steering", e.dv_steering}};
  if (mission.models.globe) j["delta_v_m_s"]["rotating_air"] = e.dv_rotating_air;
  json stages = json::array();
  for (const auto& st : e.stages) {
    stages.push_back({{"name", st.name},
                      {"H_J_kg", st.heating_value},
                      {"Vi_m_s", st.initial_speed},
                      {"Vf_m_s", st.final_speed},
                      {"dm_kg", st.propellant_used},
                      {"m_i_kg", st.initial_mass},
                      {"hi_m", st.initial_altitude},
                      {"hf_m", st.final_altitude},
                      {"lost_work_integrated_J", st.lost_work_integrated},
                      {"airbreather_cycle_J", st.airbreather_cycle},
                      {"lost_work_eq81_J", st.lost_work_eq81}});
  }
  j["stages"] = stages;
  j["warnings"] = r.warnings;
  j["integrator"] = {{"method", mission.simulation.integrator.method == core::IntegrationMethod::adaptive ? "adaptive" : "fixed_step"},
                     {"rhs_evaluations", r.stats.rhs_evaluations},
                     {"accepted_steps", r.stats.accepted_steps},
                     {"rejected_steps", r.stats.rejected_steps},
                     {"wall_s", r.wall_seconds}};
  return j;
}

std::string trajectory_csv(const core::SimulationResult& r, bool globe) {
  std::string out =
      "time_s,downrange_m,altitude_m,speed_m_s,flight_path_angle_deg,body_angle_deg,angle_of_attack_deg,"
      "thrust_angle_deg,mach,dynamic_pressure_pa,thrust_n,lift_n,drag_n,mass_kg,axial_accel_g,phase,"
      "fuel_energy_j,kinetic_energy_j,potential_energy_j,lost_work_j,dropped_energy_j,"
      "d_fuel_energy_j,d_kinetic_energy_j,d_potential_energy_j,d_lost_work_j,"
      "fuel_power_w,lost_work_rate_w,exhaust_loss_w,drag_loss_w,steering_loss_w,airbreather_cycle_loss_w,"
      "accelerator_loss_w,effectiveness";
  out += globe ? ",inertial_speed_m_s,latitude_deg,longitude_deg,heading_deg\n" : "\n";
  const core::TrajectoryRow* previous = nullptr;
  for (const auto& x : r.trajectory) {
    const std::string phase = x.phase < static_cast<int>(r.phase_names.size()) ? r.phase_names[static_cast<std::size_t>(x.phase)] : "coast";
    out += fmt::format("{:.6f},{:.6f},{:.6f},{:.6f},{:.8f},{:.8f},{:.8f},{:.8f},{:.6f},{:.6f},{:.3f},{:.3f},{:.3f},{:.6f},{:.6f},\"{}\"\n",
                       x.time, x.downrange, x.altitude, x.speed, x.flight_path_angle * kRadToDeg,
                       x.body_angle * kRadToDeg, x.angle_of_attack * kRadToDeg, x.thrust_angle * kRadToDeg, x.mach,
                       x.dynamic_pressure, x.thrust, x.lift, x.drag, x.mass, x.axial_accel_g, phase);
    out.pop_back();  // the energy columns follow on the same line
    const core::TrajectoryRow& p = previous ? *previous : x;
    out += fmt::format(",{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{}\n",
                       x.fuel_energy, x.kinetic_energy, x.potential_energy, x.lost_work, x.dropped_energy,
                       x.fuel_energy - p.fuel_energy, x.kinetic_energy - p.kinetic_energy,
                       x.potential_energy - p.potential_energy, x.lost_work - p.lost_work, x.fuel_power,
                       x.lost_work_rate, x.exhaust_loss_rate, x.drag_loss_rate, x.steering_loss_rate, x.cycle_loss_rate,
                       x.accelerator_loss_rate, std::isnan(x.effectiveness) ? std::string() : fmt::format("{:.6f}", x.effectiveness));
    if (globe) {
      out.pop_back();
      // heading as an azimuth, clockwise from north like launch.azimuth_deg
      out += fmt::format(",{:.6f},{:.8f},{:.8f},{:.6f}\n", x.inertial_speed, x.latitude * kRadToDeg,
                         x.longitude * kRadToDeg, std::remainder(90.0 - x.heading * kRadToDeg, 360.0));
    }
    previous = &x;
  }
  return out;
}

nlohmann::json solver_json(const SolverReport& r) {
  nlohmann::json j = {{"status", r.solver.status},
                      {"iterations", r.iterations},
                      {"wall_s", r.wall_seconds},
                      {"eval_s", r.eval_seconds},
                      {"max_violation", r.solver.max_violation},
                      {"transcription", optim::transcription_name(r.settings.transcription)},
                      {"mesh_iterations", r.mesh_iterations},
                      {"nodes", r.points},
                      {"max_defect_error", r.max_defect_error},
                      {"mesh_tolerance", r.settings.mesh_tolerance},
                      {"mesh_converged", r.mesh_converged}};
  if (!r.iterations_per_mesh.empty()) j["iterations_per_mesh"] = r.iterations_per_mesh;
  if (r.intervals.size() == 1) j["intervals"] = r.intervals.front();
  else j["intervals"] = r.intervals;
  if (r.variables > 0) {
    j["variables"] = r.variables;
    j["constraints"] = r.constraints;
  }
  return j;
}

void write_file_atomically(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  std::error_code ec;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp);
    out << content;
    out.flush();
    if (!out) {
      out.close();
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error("failed writing " + tmp);
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
  }
}

}  // namespace ascentopt::problems
