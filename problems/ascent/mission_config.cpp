#include "problems/ascent/mission_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "core/scalar.hpp"

namespace ascentopt::problems {

using core::kDegToRad;

namespace {

// The shared sanity bounds (config_reader.hpp; a Saturn V is 3e6 kg and
// 3.5e7 N): unit slips, grams for kilograms, are caught.
using namespace sanity;
constexpr double kMaxTrajectoryRows = 1e7;     // max_time_s / output_interval_s, a warning
// core/simulate.cpp holds the engine flows of one phase in a fixed array of
// this size (kMaxBurning there): more stages burning together would overrun it.
constexpr std::size_t kMaxBurningStages = 16;
// Thesis Appendix A: "TRANSITION MACH NUMBER OUTSIDE RANGE" for the
// air-breather-to-rocket transition.
constexpr double kThesisMinTransitionMach = 4.0, kThesisMaxTransitionMach = 15.0;

// Things read early that later sections check against; nullopt when the
// value itself was wrong (its error is already reported).
struct Known {
  std::optional<double> launch_altitude, orbital_altitude, burnout_altitude;
};

std::optional<double> if_valid(const ConfigMap& map, const std::string& key, double value) {
  return map.valid(key) ? std::optional<double>(value) : std::nullopt;
}

void read_models(ConfigMap& root, core::Mission& m) {
  auto models = root.map("models", false);
  if (!models) return;
  models->only_keys({"atmosphere", "smooth_atmosphere", "density_scale", "earth", "earth_rotation_rate_rad_s", "gravity",
                     "wing_aerodynamics", "prandtl_meyer_inverse"});
  m.models.atmosphere.kind = models->choice("atmosphere", {"seven_region", "exponential"}, "seven_region") == "exponential"
                                 ? core::AtmosphereKind::exponential
                                 : core::AtmosphereKind::seven_region;
  m.models.atmosphere.smooth = models->boolean("smooth_atmosphere", false);
  // Pressure and density at every altitude times this factor, temperature
  // unchanged (core/atmosphere.hpp): an air-density dispersion.
  m.models.atmosphere.density_scale = models->number("density_scale", Range::positive_up_to(10.0), 1.0);
  const std::string earth = models->choice("earth", {"round", "flat", "rotating"}, "round");
  m.models.earth = earth == "flat" ? core::EarthShape::flat : core::EarthShape::round;
  // rotating: the globe model, a spherical Earth turning about its axis
  // (the IERS rate by default; 0 flies the same globe without rotation).
  m.models.globe = earth == "rotating";
  if (m.models.globe) {
    m.models.earth_rotation_rate =
        models->number("earth_rotation_rate_rad_s", Range::closed(-1e-2, 1e-2, "rad/s"), 7.292115e-5);
  } else if (models->has("earth_rotation_rate_rad_s")) {
    models->error("earth_rotation_rate_rad_s", "needs models.earth: rotating (the planar model does not rotate)");
  }
  m.models.gravity.kind = models->choice("gravity", {"inverse_square", "constant"}, "inverse_square") == "constant"
                              ? core::GravityModel::Kind::constant
                              : core::GravityModel::Kind::inverse_square;
  m.models.aero.wing = models->choice("wing_aerodynamics", {"shock_expansion", "linearised"}, "shock_expansion") ==
                               "linearised"
                           ? core::WingModel::linearised
                           : core::WingModel::shock_expansion;
  m.models.aero.pm_inverse = models->choice("prandtl_meyer_inverse", {"exact", "thesis_fit"}, "exact") == "thesis_fit"
                                 ? core::PrandtlMeyerInverse::thesis_fit
                                 : core::PrandtlMeyerInverse::exact;
}

void read_constants(ConfigMap& root, core::Mission& m) {
  core::PhysicalConstants& c = m.models.constants;
  if (auto k = root.map("constants", false)) {
    k->only_keys({"g0_m_s2", "earth_radius_m", "gas_constant_j_kg_k", "gamma", "gravitational_parameter_m3_s2"});
    c.g0 = k->number("g0_m_s2", Range::positive_up_to(1000.0, "m/s^2"), c.g0);
    c.earth_radius = k->number("earth_radius_m", Range::positive_up_to(1e10, "m"), c.earth_radius);
    c.gas_constant = k->number("gas_constant_j_kg_k", Range::positive_up_to(1e5, "J/(kg K)"), c.gas_constant);
    c.gamma = k->number("gamma", {1.0, 5.0 / 3.0, true, false, ""}, c.gamma);
    if (auto mu = k->optional_number("gravitational_parameter_m3_s2", Range::positive_up_to(1e22, "m^3/s^2")))
      c.gravitational_parameter = *mu;
  }
  m.models.atmosphere.g0 = c.g0;
  m.models.atmosphere.gas_constant = c.gas_constant;
  m.models.atmosphere.top_altitude = c.atmosphere_top;
  m.models.gravity.g0 = c.surface_gravity();  // inverse-square: g0 Re^2 = mu
  m.models.gravity.earth_radius = c.earth_radius;
  m.models.aero.gamma = c.gamma;
  m.models.aero.gas_constant = c.gas_constant;
}

// Launch and target first: the vehicle's transition altitudes are checked
// against them (thesis Appendix A's input checks).
void read_launch_target(ConfigMap& root, core::Mission& m, Known& known) {
  known.launch_altitude = m.launch.altitude;
  bool azimuth_given = false;
  if (auto launch = root.map("launch", false)) {
    launch->only_keys({"altitude_m", "speed_m_s", "latitude_deg", "longitude_deg", "azimuth_deg"});
    m.launch.altitude = launch->number("altitude_m", Range::closed(0.0, kMaxAltitude, "m"), 0.0);
    m.launch.speed = launch->number("speed_m_s", Range::positive_up_to(kMaxSpeed, "m/s"), 1.0);
    known.launch_altitude = if_valid(*launch, "altitude_m", m.launch.altitude);
    // The launch site and plane exist only on the globe.
    for (const char* key : {"latitude_deg", "longitude_deg", "azimuth_deg"})
      if (!m.models.globe && launch->has(key))
        launch->error(key, "needs models.earth: rotating (the planar model has no launch site or plane)");
    if (m.models.globe) {
      // Short of the poles, where the globe's coordinates are singular.
      m.launch.latitude = launch->number("latitude_deg", Range::closed(-89.0, 89.0, "deg"), 0.0) * kDegToRad;
      m.launch.longitude = launch->number("longitude_deg", Range::closed(-360.0, 360.0, "deg"), 0.0) * kDegToRad;
      m.launch.azimuth = launch->number("azimuth_deg", Range::closed(-360.0, 360.0, "deg"), 90.0) * kDegToRad;
      azimuth_given = launch->has("azimuth_deg");
    }
  }
  auto target = root.map("target", true);
  if (!target) return;
  target->only_keys({"orbital_altitude_m", "burnout_altitude_m", "inclination_deg"});
  if (target->has("inclination_deg")) {
    if (!m.models.globe) {
      target->error("inclination_deg", "needs models.earth: rotating (the planar model has no orbit plane)");
    } else if (azimuth_given) {
      target->error("inclination_deg", "give launch.azimuth_deg or target.inclination_deg, not both");
    } else {
      const double i = target->number("inclination_deg", Range::closed(0.0, 180.0, "deg")) * kDegToRad;
      if (target->valid("inclination_deg")) {
        const double latitude = std::abs(m.launch.latitude);
        if (std::cos(i) * std::cos(i) > std::cos(latitude) * std::cos(latitude) * (1.0 + 1e-12))
          target->error("inclination_deg",
                        fmt::format("inclination {:g} deg cannot be reached by a direct ascent from latitude {:g} deg "
                                    "(it must lie between the latitude and 180 deg less it)",
                                    i / kDegToRad, m.launch.latitude / kDegToRad));
        else
          m.target.inclination = i;
      }
    }
  }
  m.target.orbital_altitude = target->number("orbital_altitude_m", Range::positive_up_to(kMaxAltitude, "m"));
  known.orbital_altitude = if_valid(*target, "orbital_altitude_m", m.target.orbital_altitude);
  m.target.burnout_altitude = target->number("burnout_altitude_m", Range::positive_up_to(kMaxAltitude, "m"),
                                             m.target.orbital_altitude);
  known.burnout_altitude = target->valid("burnout_altitude_m") && (target->has("burnout_altitude_m") || known.orbital_altitude)
                               ? std::optional<double>(m.target.burnout_altitude)
                               : std::nullopt;
  if (known.burnout_altitude && known.launch_altitude && *known.burnout_altitude <= *known.launch_altitude)
    target->error("burnout_altitude_m", fmt::format("burnout altitude {:g} m must be above the launch altitude {:g} m",
                                                    *known.burnout_altitude, *known.launch_altitude));
  if (known.burnout_altitude && known.orbital_altitude && *known.burnout_altitude > *known.orbital_altitude)
    target->error("burnout_altitude_m", fmt::format("burnout altitude {:g} m must not exceed the orbital altitude {:g} m",
                                                    *known.burnout_altitude, *known.orbital_altitude));
  if (known.orbital_altitude && *known.orbital_altitude < m.models.constants.atmosphere_top)
    target->warning("orbital_altitude_m", fmt::format("orbital altitude {:g} m lies within the atmosphere (top {:g} m)",
                                                      m.target.orbital_altitude, m.models.constants.atmosphere_top));
}

core::Engine read_engine(ConfigMap& e, const core::PhysicalConstants& c, double cross_section, double propellant,
                         bool propellant_known) {
  core::Engine engine;
  const std::string type = e.choice("type", {"rocket", "air_breather"});
  if (!e.valid("type")) return engine;  // which keys belong here is unknown
  if (type == "rocket") {
    e.only_keys({"type", "isp_s", "exhaust_speed_m_s", "thrust_n", "mass_flow_kg_s", "burn_time_s",
                 "accelerator_efficiency", "accelerator_energy", "min_throttle"});
    engine.kind = core::EngineKind::rocket;
    const bool has_isp = e.has("isp_s"), has_c = e.has("exhaust_speed_m_s");
    if (has_isp == has_c) e.error("", "give exactly one of isp_s or exhaust_speed_m_s");
    double exhaust = has_c ? e.number("exhaust_speed_m_s", Range::positive_up_to(kMaxExhaustSpeed, "m/s"))
                           : e.number("isp_s", Range::positive_up_to(kMaxIsp, "s"), 300.0) * c.g0;
    const int given = int(e.has("thrust_n")) + int(e.has("mass_flow_kg_s")) + int(e.has("burn_time_s"));
    if (given != 1) e.error("", "give exactly one of thrust_n, mass_flow_kg_s or burn_time_s");
    double flow = 1.0;
    if (e.has("thrust_n")) flow = e.number("thrust_n", Range::positive_up_to(kMaxForce, "N")) / exhaust;
    if (e.has("mass_flow_kg_s")) flow = e.number("mass_flow_kg_s", Range::positive_up_to(kMaxMassFlow, "kg/s"));
    if (e.has("burn_time_s")) {
      const double burn = e.number("burn_time_s", Range::positive_up_to(kMaxDuration, "s"));
      if (propellant > 0.0) flow = propellant / burn;
      else if (propellant_known) e.error("burn_time_s", "burn_time_s needs a stage with propellant");
    }
    engine.rocket.exhaust_speed = exhaust;
    engine.rocket.mass_flow = flow;
    engine.rocket.accelerator_efficiency = e.number("accelerator_efficiency", {0.0, 1.0, true, false, ""}, 1.0);
    engine.rocket.accelerator_energy = e.choice("accelerator_energy", {"second_law", "thesis_code"}, "second_law") == "thesis_code"
                                           ? core::AcceleratorEnergy::thesis_code
                                           : core::AcceleratorEnergy::second_law;
    engine.rocket.min_throttle = e.number("min_throttle", {0.0, 1.0, true, false, ""}, 1.0);
  } else {
    e.only_keys({"type", "capture_area_m2", "capture_to_cross_section", "burner_exit_temperature_k", "cp_j_kg_k",
                 "heating_value_j_kg"});
    engine.kind = core::EngineKind::air_breather;
    const bool has_area = e.has("capture_area_m2"), has_ratio = e.has("capture_to_cross_section");
    if (has_area == has_ratio) e.error("", "give exactly one of capture_area_m2 or capture_to_cross_section");
    engine.air_breather.capture_area =
        has_area ? e.number("capture_area_m2", Range::positive_up_to(kMaxArea, "m^2"))
                 : e.number("capture_to_cross_section", Range::positive_up_to(1000.0), 10.0) * cross_section;
    engine.air_breather.burner_exit_temperature =
        e.number("burner_exit_temperature_k", Range::positive_up_to(kMaxTemperature, "K"));
    engine.air_breather.cp = e.number("cp_j_kg_k", Range::positive_up_to(1e5, "J/(kg K)"), 1005.0);
    engine.air_breather.fuel_heating_value =
        e.number("heating_value_j_kg", Range::positive_up_to(kMaxSpecificEnergy, "J/kg"));
  }
  return engine;
}

core::WingLeg read_wing(std::optional<ConfigMap> w) {
  core::WingLeg leg;
  if (!w) return leg;
  w->only_keys({"law", "angle_deg", "rate_deg_s", "peak_deg", "hold_deg", "decay_s"});
  const std::string law = w->choice("law", {"limiter", "track", "balance_weight", "transition"}, "limiter");
  const Range rate = Range::positive_up_to(kMaxRate, "deg/s");
  if (law == "limiter") {
    leg.law = core::WingLaw::limiter;
  } else if (law == "track") {
    leg.law = core::WingLaw::track;
    leg.angle = w->number("angle_deg", Range::closed(-45, 45, "deg")) * kDegToRad;
    leg.rate = w->number("rate_deg_s", rate) * kDegToRad;
  } else if (law == "balance_weight") {
    leg.law = core::WingLaw::balance_weight;
    leg.rate = w->number("rate_deg_s", rate, 1.0) * kDegToRad;
  } else {
    leg.law = core::WingLaw::transition;
    leg.peak_angle = w->number("peak_deg", Range::closed(0, 45, "deg")) * kDegToRad;
    leg.hold_angle = w->number("hold_deg", Range::closed(0, 45, "deg")) * kDegToRad;
    leg.rate = w->number("rate_deg_s", rate) * kDegToRad;
    leg.decay_time = w->number("decay_s", Range::positive_up_to(kMaxDuration, "s"), 100.0);
    if (w->valid("peak_deg") && w->valid("hold_deg")) {
      // Appendix A: "ABSOLUTE MAXIMUM WING ANGLE SCALE FACTOR LESS THAN ONE!"
      if (leg.hold_angle > leg.peak_angle)
        w->error("hold_deg", fmt::format("hold_deg {:g} must not exceed peak_deg {:g}", leg.hold_angle / kDegToRad,
                                         leg.peak_angle / kDegToRad));
      // Appendix A: "WARNING!! NEGATIVE OR ZERO TRANSITION ROCKET WING ANGLE!"
      else if (leg.hold_angle <= 0.0)
        w->warning("hold_deg", "zero transition rocket wing angle (the thesis warns)");
    }
  }
  return leg;
}

void read_vehicle(ConfigMap& root, core::Mission& m, const Known& known) {
  auto aero = root.map("aerodynamics", true);
  core::Vehicle& v = m.vehicle;
  bool cross_section_known = false;
  if (aero) {
    aero->only_keys({"wing_area_m2", "cross_section_m2", "body_drag_coefficient", "airbreather_body_factor"});
    v.geometry.wing_area = aero->number("wing_area_m2", Range::closed(0.0, kMaxArea, "m^2"));
    v.geometry.cross_section = aero->number("cross_section_m2", Range::positive_up_to(kMaxArea, "m^2"));
    v.geometry.body_drag_coefficient = aero->number("body_drag_coefficient", Range::closed(0.0, 10.0), 0.34);
    v.airbreather_body_factor = aero->number("airbreather_body_factor", {0.0, 1.0, true, false, ""}, 1.0);
    cross_section_known = aero->valid("cross_section_m2");
  }
  auto veh = root.map("vehicle", true);
  if (!veh) return;
  veh->only_keys({"payload_kg", "stages", "phases", "circularisation_stage", "liftoff_mass_kg"});
  v.payload_mass = veh->number("payload_kg", Range::closed(0.0, kMaxMass, "kg"));
  bool masses_known = veh->valid("payload_kg");

  std::map<std::string, std::size_t> index;
  const auto stage_list = veh->list_of_maps("stages", true);
  masses_known &= veh->valid("stages");
  // A name that failed to read could be the one a phase refers to: then
  // "no stage named" would be a second message for the same mistake.
  bool names_known = veh->valid("stages");
  for (ConfigMap s : stage_list) {
    s.only_keys({"name", "count", "fueled_mass_kg", "empty_mass_kg", "engine"});
    core::Stage stage;
    stage.name = s.string("name");
    if (s.valid("name") && stage.name.empty()) s.error("name", "a stage name must not be empty");
    names_known &= s.valid("name");
    if (index.count(stage.name) && s.valid("name"))
      s.error("name", "duplicate stage name " + quoted_value(stage.name) + ": stage names must be unique");
    stage.count = s.integer("count", 1, 1000, 1);
    const double fueled = s.number("fueled_mass_kg", Range::positive_up_to(kMaxMass, "kg"));
    const double empty = s.number("empty_mass_kg", Range::closed(0.0, kMaxMass, "kg"));
    const bool stage_masses_known = s.valid("fueled_mass_kg") && s.valid("empty_mass_kg");
    masses_known &= stage_masses_known && s.valid("count");
    if (stage_masses_known && empty > fueled)
      s.error("empty_mass_kg", fmt::format("empty mass {:g} kg exceeds the fueled mass {:g} kg", empty, fueled));
    stage.inert_mass = std::min(empty, fueled);
    stage.propellant_mass = fueled - stage.inert_mass;
    if (auto e = s.map("engine", false)) {
      stage.engine = read_engine(*e, m.models.constants, v.geometry.cross_section, stage.propellant_mass,
                                 stage_masses_known && cross_section_known);
      if (stage_masses_known && empty <= fueled && stage.propellant_mass <= 0.0)
        s.error("fueled_mass_kg", fmt::format("a stage with an engine needs propellant: fueled mass {:g} kg must exceed "
                                              "the empty mass {:g} kg",
                                              fueled, empty));
    }
    if (!index.count(stage.name)) index[stage.name] = v.stages.size();
    v.stages.push_back(stage);
  }
  if (auto given = veh->optional_number("liftoff_mass_kg", Range::positive("kg")); given && masses_known) {
    if (std::abs(*given - v.liftoff_mass()) > 1e-6 * *given)
      veh->error("liftoff_mass_kg", fmt::format("stage and payload masses add up to {:.3f} kg, not {:.3f} kg",
                                                 v.liftoff_mass(), *given));
  }
  // Appendix A: "PROPELLANT MASS IS GREATER THAN OR EQUAL TO TOTAL MASS!"
  if (masses_known && !v.stages.empty()) {
    double dry = v.payload_mass;
    for (const auto& s : v.stages) dry += s.count * s.inert_mass;
    if (dry <= 0.0) veh->error("payload_kg", "the vehicle has no dry mass: the payload and every empty mass are zero");
  }

  // For "no stage named" messages: the nearest name and all of them.
  std::vector<std::string> stage_names;
  std::string defined_stages;
  for (const auto& s : v.stages) {
    stage_names.push_back(s.name);
    defined_stages += (defined_stages.empty() ? "" : ", ") + s.name;
  }
  auto lookup = [&](ConfigMap& where, const std::string& key, const std::string& name) -> std::optional<std::size_t> {
    auto it = index.find(name);
    if (it == index.end()) {
      if (names_known) where.error(key, "no stage named " + quoted_value(name) + did_you_mean_suffix(name, stage_names) +
                                            "; the stages are " + defined_stages);
      return std::nullopt;
    }
    return it->second;
  };

  std::vector<bool> dropped(v.stages.size(), false);
  std::optional<double> last_end_altitude;
  std::string last_end_phase;
  const auto phase_list = veh->list_of_maps("phases", true);
  for (ConfigMap p : phase_list) {
    p.only_keys({"name", "burn", "end", "drop", "wing", "min_altitude_m"});
    core::Phase phase;
    phase.name = p.string("name");
    if (p.valid("name") && phase.name.empty()) p.error("name", "a phase name must not be empty");
    const auto burn = p.string_list("burn", true);
    if (p.has("burn") && p.valid("burn") && burn.empty()) p.error("burn", "a phase burns at least one stage: give its name");
    std::set<std::size_t> burning;
    bool air_breathing = false;
    for (const auto& n : burn) {
      auto s = lookup(p, "burn", n);
      if (!s) continue;
      if (!burning.insert(*s).second) p.error("burn", "stage " + quoted_value(n) + " is listed twice");
      else if (!v.stages[*s].engine) p.error("burn", "stage " + quoted_value(n) + " has no engine");
      else if (dropped[*s]) p.error("burn", "stage " + quoted_value(n) + " was dropped in an earlier phase");
      else {
        phase.burning.push_back(*s);
        air_breathing |= v.stages[*s].engine->kind == core::EngineKind::air_breather;
      }
    }
    if (phase.burning.size() > kMaxBurningStages) {
      p.error("burn", fmt::format("{} stages burn together; at most {} may", phase.burning.size(), kMaxBurningStages));
      phase.burning.resize(kMaxBurningStages);
    }
    for (const auto& n : p.string_list("drop", false)) {
      auto s = lookup(p, "drop", n);
      if (!s) continue;
      if (dropped[*s]) {
        p.error("drop", "stage " + quoted_value(n) + " is dropped twice");
        continue;
      }
      dropped[*s] = true;
      phase.drop_at_end.push_back(*s);
    }
    if (auto e = p.map("end", false)) {
      e->only_keys({"depletion", "duration_s", "altitude_m", "mach", "horizon_angle_below_deg", "horizon_angle_above_deg",
                    "speed_m_s"});
      phase.end.on_depletion = e->boolean("depletion", true);
      phase.end.duration = e->optional_number("duration_s", Range::positive_up_to(kMaxDuration, "s"));
      phase.end.altitude_above = e->optional_number("altitude_m", Range::positive_up_to(kMaxAltitude, "m"));
      phase.end.mach_above = e->optional_number("mach", Range::closed(0.0, 30.0));
      if (auto a = e->optional_number("horizon_angle_below_deg", Range::closed(-90, 90, "deg"))) phase.end.horizon_angle_below = *a * kDegToRad;
      if (auto a = e->optional_number("horizon_angle_above_deg", Range::closed(-90, 90, "deg"))) phase.end.horizon_angle_above = *a * kDegToRad;
      phase.end.speed_above = e->optional_number("speed_m_s", Range::positive_up_to(kMaxSpeed, "m/s"));
      // The thesis's transition-altitude checks (Appendix A): each above the
      // launch altitude, not decreasing, and below the burnout altitude.
      if (const auto& h = phase.end.altitude_above) {
        if (known.launch_altitude && *h <= *known.launch_altitude)
          e->error("altitude_m", fmt::format("transition altitude {:g} m must be above the launch altitude {:g} m", *h,
                                             *known.launch_altitude));
        if (known.burnout_altitude && *h >= *known.burnout_altitude)
          e->error("altitude_m", fmt::format("transition altitude {:g} m must be below the burnout altitude {:g} m", *h,
                                             *known.burnout_altitude));
        if (last_end_altitude && *h < *last_end_altitude)
          e->error("altitude_m", fmt::format("transition altitudes must not decrease from phase to phase: {:g} m after "
                                             "{:g} m in phase {}",
                                             *h, *last_end_altitude, quoted_value(last_end_phase)));
        last_end_altitude = h;
        last_end_phase = phase.name;
      }
      if (air_breathing && phase.end.mach_above &&
          (*phase.end.mach_above < kThesisMinTransitionMach || *phase.end.mach_above > kThesisMaxTransitionMach))
        e->warning("mach", fmt::format("air-breathing leg ends at Mach {:g}, outside the thesis's air-breather-to-rocket "
                                       "transition range {:g} to {:g}",
                                       *phase.end.mach_above, kThesisMinTransitionMach, kThesisMaxTransitionMach));
      if (!phase.end.on_depletion && !phase.end.duration && !phase.end.altitude_above && !phase.end.mach_above &&
          !phase.end.horizon_angle_below && !phase.end.horizon_angle_above && !phase.end.speed_above && e->valid(""))
        e->error("", "a phase needs at least one end condition");
    }
    phase.wing = read_wing(p.map("wing", false));
    phase.min_altitude = p.optional_number("min_altitude_m", Range::closed(0.0, kMaxAltitude, "m"));
    v.phases.push_back(phase);
  }

  const std::string circ = veh->string("circularisation_stage");
  if (auto s = index.find(circ); s != index.end()) {
    v.circularisation_stage = s->second;
    const auto& stage = v.stages[s->second];
    if (!stage.engine || stage.engine->kind != core::EngineKind::rocket)
      veh->error("circularisation_stage", "stage " + quoted_value(circ) + " needs a rocket engine for the circularisation burn");
    if (dropped[s->second]) veh->error("circularisation_stage", "stage " + quoted_value(circ) + " is dropped before orbit");
  } else if (veh->valid("circularisation_stage") && names_known) {
    veh->error("circularisation_stage", "no stage named " + quoted_value(circ) + did_you_mean_suffix(circ, stage_names) +
                                            "; the stages are " + defined_stages);
  }
}

void read_guidance(ConfigMap& root, core::Mission& m, const Known& known) {
  auto g = root.map("guidance", true);
  if (!g) return;
  g->only_keys({"launch_angle_deg", "initial_wing_angle_deg", "max_wing_angle_deg", "max_horizon_angle_deg",
                "min_horizon_angle_deg", "wing_correction_rate_deg_s", "limiter_band_deg", "thrust_vector_control"});
  core::Guidance& gd = m.guidance;
  gd.max_horizon_angle = g->number("max_horizon_angle_deg", {0.0, 90.0, true, false, "deg"}, 90.0) * kDegToRad;
  gd.min_horizon_angle = g->number("min_horizon_angle_deg", Range::closed(-90.0, 90.0, "deg"), 0.0) * kDegToRad;
  const bool limits_known = g->valid("max_horizon_angle_deg") && g->valid("min_horizon_angle_deg");
  // Appendix A: "MAX LESS THAN OR EQUAL TO MIN ANGLE TO HORIZON!"
  if (limits_known && gd.max_horizon_angle <= gd.min_horizon_angle)
    g->error("max_horizon_angle_deg", fmt::format("max_horizon_angle_deg {:g} must exceed min_horizon_angle_deg {:g}",
                                                  gd.max_horizon_angle / kDegToRad, gd.min_horizon_angle / kDegToRad));
  if (g->valid("min_horizon_angle_deg") && gd.min_horizon_angle < 0.0)
    g->warning("min_horizon_angle_deg", "negative minimum angle to the horizon");
  gd.launch_angle = g->number("launch_angle_deg", Range::closed(0.0, 90.0, "deg")) * kDegToRad;
  // Appendix A: "LAUNCH ANGLE IS GREATER THAN MAX ANGLE TO HORIZON!"
  if (limits_known && g->valid("launch_angle_deg") &&
      (gd.launch_angle > gd.max_horizon_angle + 1e-12 || gd.launch_angle < gd.min_horizon_angle - 1e-12))
    g->error("launch_angle_deg", fmt::format("launch angle {:g} deg must lie between min_horizon_angle_deg {:g} and "
                                             "max_horizon_angle_deg {:g}",
                                             gd.launch_angle / kDegToRad, gd.min_horizon_angle / kDegToRad,
                                             gd.max_horizon_angle / kDegToRad));
  gd.initial_wing_angle = g->number("initial_wing_angle_deg", Range::closed(0.0, 45.0, "deg"), 0.0) * kDegToRad;
  gd.max_wing_angle = g->number("max_wing_angle_deg", {0.0, 45.0, true, false, "deg"}, 30.0) * kDegToRad;
  const bool wing_known = g->valid("initial_wing_angle_deg") && g->valid("max_wing_angle_deg");
  // Appendix A: "MAX WING ALPHA LESS THAN OR EQUAL TO INITIAL WING ALPHA!"
  if (wing_known && gd.max_wing_angle <= gd.initial_wing_angle)
    g->error("max_wing_angle_deg", fmt::format("max wing angle {:g} deg must exceed the initial wing angle {:g} deg",
                                               gd.max_wing_angle / kDegToRad, gd.initial_wing_angle / kDegToRad));
  if (g->valid("initial_wing_angle_deg") && g->valid("launch_angle_deg") && gd.initial_wing_angle > 0.0 &&
      std::abs(gd.launch_angle - core::kPi / 2) < 1e-12)
    g->error("initial_wing_angle_deg", "positive wing angle with a vertical launch");
  gd.wing_correction_rate =
      g->number("wing_correction_rate_deg_s", Range::positive_up_to(kMaxRate, "deg/s"), 0.1 * core::kRadToDeg) * kDegToRad;
  gd.limiter_band = g->number("limiter_band_deg", Range::positive_up_to(90.0, "deg"), 0.05) * kDegToRad;
  if (g->valid("max_wing_angle_deg")) {
    for (const auto& phase : m.vehicle.phases) {
      for (double a : {phase.wing.angle, phase.wing.peak_angle, phase.wing.hold_angle})
        if (std::abs(a) >= gd.max_wing_angle)
          g->error("max_wing_angle_deg", fmt::format("phase {} wing angle {:g} deg is not below the max wing angle {:g} deg",
                                                     quoted_value(phase.name), a * core::kRadToDeg,
                                                     gd.max_wing_angle * core::kRadToDeg));
    }
  }
  if (auto t = g->map("thrust_vector_control", false)) {
    t->only_keys({"start_altitude_m", "target_altitude_m", "altitude_time_constant_s", "path_time_constant_s",
                  "max_climb_rate_m_s", "max_angle_deg"});
    core::ThrustVectorControl tvc;
    tvc.start_altitude = t->number("start_altitude_m", Range::positive_up_to(kMaxAltitude, "m"));
    tvc.target_altitude = t->number("target_altitude_m", Range::positive_up_to(kMaxAltitude, "m"));
    tvc.altitude_time_constant = t->number("altitude_time_constant_s", Range::positive_up_to(kMaxDuration, "s"), 60.0);
    tvc.path_time_constant = t->number("path_time_constant_s", Range::positive_up_to(kMaxDuration, "s"), 10.0);
    tvc.max_climb_rate = t->number("max_climb_rate_m_s", Range::positive_up_to(kMaxSpeed, "m/s"), 500.0);
    tvc.max_angle = t->number("max_angle_deg", {0.0, 90.0, true, false, "deg"}, 20.0) * kDegToRad;
    const bool start_known = t->valid("start_altitude_m");
    if (start_known && t->valid("target_altitude_m") && tvc.target_altitude < tvc.start_altitude)
      t->error("target_altitude_m", fmt::format("target altitude {:g} m must not be below the start altitude {:g} m",
                                                tvc.target_altitude, tvc.start_altitude));
    // It switches on when the vehicle climbs through the start altitude, so
    // a start at or below the launch (or at or above the burnout) never acts.
    if (start_known && known.launch_altitude && tvc.start_altitude <= *known.launch_altitude)
      t->error("start_altitude_m", fmt::format("start altitude {:g} m must be above the launch altitude {:g} m",
                                               tvc.start_altitude, *known.launch_altitude));
    if (start_known && known.burnout_altitude && tvc.start_altitude >= *known.burnout_altitude)
      t->error("start_altitude_m", fmt::format("start altitude {:g} m must be below the burnout altitude {:g} m",
                                               tvc.start_altitude, *known.burnout_altitude));
    gd.thrust_vector = tvc;
  }
}

void read_simulation(ConfigMap& root, core::Mission& m) {
  auto s = root.map("simulation", false);
  if (!s) return;
  s->only_keys({"method", "relative_tolerance", "fixed_step_s", "max_step_s", "max_time_s", "output_interval_s"});
  auto& io = m.simulation.integrator;
  io.method = s->choice("method", {"adaptive", "fixed_step"}, "adaptive") == "fixed_step"
                  ? core::IntegrationMethod::fixed_step
                  : core::IntegrationMethod::adaptive;
  io.relative_tolerance = s->number("relative_tolerance", {1e-14, 1e-2, false, false, ""}, io.relative_tolerance);
  io.fixed_step = s->number("fixed_step_s", {1e-5, 10.0, false, false, "s"}, io.fixed_step);
  io.max_step = s->number("max_step_s", {1e-3, 1000.0, false, false, "s"}, io.max_step);
  m.simulation.max_time = s->number("max_time_s", Range::positive_up_to(kMaxDuration, "s"), m.simulation.max_time);
  // Appendix A: "TIME STEP GREATER THAN OR EQUAL TO TOTAL TIME!"
  if (io.method == core::IntegrationMethod::fixed_step && s->valid("fixed_step_s") && s->valid("max_time_s") &&
      io.fixed_step >= m.simulation.max_time)
    s->error("fixed_step_s", fmt::format("time step {:g} s must be smaller than max_time_s {:g} s", io.fixed_step,
                                         m.simulation.max_time));
  m.simulation.output_interval = s->number("output_interval_s", {1e-3, 1e4, false, false, "s"}, 1.0);
  if (s->valid("output_interval_s") && s->valid("max_time_s") &&
      m.simulation.max_time / m.simulation.output_interval > kMaxTrajectoryRows)
    s->warning("output_interval_s", fmt::format("up to {:.3g} trajectory rows (max_time_s / output_interval_s)",
                                                m.simulation.max_time / m.simulation.output_interval));
}

LoadedMission load(ConfigReader& reader) {
  ConfigMap root = reader.root();
  // "optimize" and "tune" belong to the optimiser, which reads them itself.
  root.only_keys({"kind", "name", "description", "models", "constants", "launch", "target", "guidance", "aerodynamics",
                  "vehicle", "simulation", "optimize", "tune"});
  // Other kinds of mission file (power-limited) share the YAML layout but
  // not this loader.
  root.choice("kind", {"launch"}, "launch");
  LoadedMission out;
  core::Mission& m = out.mission;
  m.name = root.string("name", "mission");
  Known known;
  read_models(root, m);
  read_constants(root, m);
  read_launch_target(root, m, known);
  read_vehicle(root, m, known);
  read_guidance(root, m, known);
  read_simulation(root, m);
  reader.throw_if_errors();
  try {
    m.models.atmosphere.validate();
    m.models.gravity.validate();
    m.simulation.integrator.validate();
  } catch (const std::invalid_argument& e) {
    reader.add("models", 0, 0, e.what());
    reader.throw_if_errors();
  }
  out.warnings = reader.warnings;
  return out;
}


}  // namespace

LoadedMission load_mission(ConfigReader& file) { return read_guarded(file, load); }

LoadedMission load_mission(const std::string& path) { return read_file_guarded(path, load); }

LoadedMission load_mission_from_string(const std::string& text, const std::string& name) {
  return read_text_guarded(text, name, load);
}

}  // namespace ascentopt::problems
