#include "problems/launch3d/launch3d_config.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <set>

#include "core/scalar.hpp"
#include "problems/common/config_reader.hpp"
#include "problems/common/optimize_section.hpp"

namespace ascentopt::problems {

using core::kDegToRad;

namespace {

using namespace sanity;  // the bounds every mission file shares (config_reader.hpp)
constexpr int kMaxCount = 1000;

void read_earth(ConfigMap& root, Launch3dProblem& p, double& g0) {
  core::Earth3d& e = p.body.earth;
  if (auto m = root.map("earth", false)) {
    m->only_keys({"mu_m3_s2", "radius_m", "rotation_rate_rad_s", "g0_m_s2"});
    e.mu = m->number("mu_m3_s2", Range::positive_up_to(1e22, "m^3/s^2"), e.mu);
    e.radius = m->number("radius_m", Range::positive_up_to(1e9, "m"), e.radius);
    e.rotation_rate = m->number("rotation_rate_rad_s", Range::closed(-1e-2, 1e-2, "rad/s"), e.rotation_rate);
    g0 = m->number("g0_m_s2", Range::positive_up_to(1e3, "m/s^2"), g0);
  }
}

void read_atmosphere(ConfigMap& root, Launch3dProblem& p) {
  core::Atmosphere3d& a = p.body.atmosphere;
  if (auto m = root.map("atmosphere", false)) {
    m->only_keys({"model", "surface_density_kg_m3", "scale_height_m", "density_scale"});
    const std::string model = m->choice("model", {"exponential", "seven_region", "none"}, "exponential");
    // Density at every altitude times this factor (an air-density
    // dispersion), as models.density_scale of a launch mission.
    if (model == "none" && m->has("density_scale")) m->error("density_scale", "not for model: none");
    const double scale = model == "none" ? 1.0 : m->number("density_scale", Range::positive_up_to(10.0), 1.0);
    if (model == "seven_region") {
      if (m->has("surface_density_kg_m3")) m->error("surface_density_kg_m3", "only for model: exponential");
      if (m->has("scale_height_m")) m->error("scale_height_m", "only for model: exponential");
      a.kind = core::Atmosphere3d::Kind::seven_region;
      a.seven_region.smooth = true;  // C1 for the optimiser
      a.seven_region.kind = core::AtmosphereKind::seven_region;
      a.seven_region.density_scale = scale;
      return;
    }
    a.surface_density = model == "none" ? 0.0 : m->number("surface_density_kg_m3", Range::closed(0.0, 1e3, "kg/m^3"), 1.225);
    a.surface_density *= scale;  // rho0 exp(-h/H): scaling rho0 scales every altitude
    a.scale_height = m->number("scale_height_m", Range::positive_up_to(1e7, "m"), 7200.0);
  }
}

void read_vehicle(ConfigMap& root, Launch3dProblem& p, double g0) {
  auto v = root.map("vehicle", true);
  if (!v) return;
  v->only_keys({"payload_kg", "liftoff_mass_kg", "drag_coefficient", "reference_area_m2", "stages", "phases"});
  p.payload = v->number("payload_kg", Range::closed(0.0, kMaxMass, "kg"));
  const double cd = v->number("drag_coefficient", Range::closed(0.0, 100.0), 0.5);
  const double area = v->number("reference_area_m2", Range::closed(0.0, kMaxArea, "m^2"), 4.0 * core::kPi);
  p.body.drag_area = cd * area;
  std::map<std::string, std::size_t> index;
  std::set<std::size_t> unreadable_engine;  // thrust_n already reported: no follow-on errors
  for (ConfigMap& s : v->list_of_maps("stages", true)) {
    s.only_keys({"name", "count", "total_mass_kg", "propellant_kg", "thrust_n", "isp_s", "burn_time_s"});
    Launch3dStage st;
    st.name = s.string("name");
    if (index.count(st.name)) s.error("name", "duplicate stage name '" + st.name + "'");
    st.count = s.integer("count", 1, kMaxCount, 1);
    st.total_mass = s.number("total_mass_kg", Range::positive_up_to(kMaxMass, "kg"));
    st.propellant = s.number("propellant_kg", Range::closed(0.0, kMaxMass, "kg"));
    if (s.valid("total_mass_kg") && s.valid("propellant_kg") && !(st.propellant < st.total_mass))
      s.error("propellant_kg", "must be below total_mass_kg (the stage has dry mass)");
    st.thrust = s.number("thrust_n", Range::closed(0.0, kMaxForce, "N"), 0.0);
    if (!s.valid("thrust_n")) unreadable_engine.insert(p.stages.size());
    // The mass flow: from the burn time (the propellant over it), or the Isp
    // (thrust / (Isp g0)). With both, the burn time sets the flow and the
    // Isp must agree with it to 1e-4 (a published statement rounds one of them).
    const std::optional<double> isp = s.optional_number("isp_s", Range::positive_up_to(kMaxIsp, "s"));
    const std::optional<double> burn = s.optional_number("burn_time_s", Range::positive_up_to(kMaxDuration, "s"));
    if (st.thrust > 0.0) {
      if (burn && st.propellant > 0.0) {
        st.mass_flow = st.propellant / *burn;
        if (isp) {
          const double implied = st.thrust / (st.mass_flow * g0);
          if (std::abs(implied - *isp) > 1e-4 * *isp)
            s.error("isp_s", fmt::format("disagrees with thrust_n / (propellant_kg / burn_time_s) / g0 = {:.6g} s", implied));
        }
      } else if (burn) {
        s.error("burn_time_s", "needs propellant_kg > 0");
      } else if (isp) {
        st.mass_flow = st.thrust / (*isp * g0);
      } else if (s.valid("thrust_n")) {
        s.error("thrust_n", "an engine needs isp_s or burn_time_s");
      }
    } else if ((isp || burn) && s.valid("thrust_n")) {
      s.error(isp ? "isp_s" : "burn_time_s", "needs thrust_n > 0");
    }
    index[st.name] = p.stages.size();
    p.stages.push_back(st);
  }
  if (v->has("liftoff_mass_kg")) {
    const double m0 = v->number("liftoff_mass_kg", Range::positive_up_to(kMaxMass, "kg"));
    if (v->valid("liftoff_mass_kg") && std::abs(m0 - p.liftoff_mass()) > 1e-6 * m0)
      v->error("liftoff_mass_kg", fmt::format("the stages and payload add up to {:.6f} kg", p.liftoff_mass()));
  }
  auto names = [&](ConfigMap& ph, const std::string& key, bool required) {
    std::vector<std::size_t> out;
    std::set<std::size_t> seen;
    for (const std::string& n : ph.string_list(key, required)) {
      const auto it = index.find(n);
      if (it == index.end()) {
        ph.error(key, "no stage named '" + n + "'");
      } else if (!seen.insert(it->second).second) {
        ph.error(key, "stage '" + n + "' is listed twice");
      } else {
        out.push_back(it->second);
      }
    }
    return out;
  };
  auto phases = v->list_of_maps("phases", true);
  for (std::size_t i = 0; i < phases.size(); ++i) {
    ConfigMap& ph = phases[i];
    ph.only_keys({"name", "burn", "drop", "duration_s", "min_duration_s", "max_duration_s"});
    Launch3dPhase out;
    out.name = ph.string("name");
    out.burn = names(ph, "burn", true);
    out.drop = names(ph, "drop", false);
    for (std::size_t s : out.burn)
      if (!(p.stages[s].thrust > 0.0) && !unreadable_engine.count(s))
        ph.error("burn", "stage '" + p.stages[s].name + "' has no engine (thrust_n)");
    if (ph.has("duration_s")) {
      out.duration = ph.number("duration_s", Range::positive_up_to(kMaxDuration, "s"));
      if (ph.has("max_duration_s") || ph.has("min_duration_s"))
        ph.error("duration_s", "give either duration_s (fixed) or min/max_duration_s (free), not both");
    } else {
      out.min_duration = ph.number("min_duration_s", Range::closed(0.0, kMaxDuration, "s"), 0.0);
      out.max_duration = ph.number("max_duration_s", Range::positive_up_to(kMaxDuration, "s"));
      if (ph.valid("min_duration_s") && ph.valid("max_duration_s") && !(out.max_duration > out.min_duration))
        ph.error("max_duration_s", "must exceed min_duration_s");
    }
    if (i + 1 == phases.size() && !out.drop.empty()) ph.error("drop", "the last phase cannot drop stages");
    p.phases.push_back(out);
  }
}

void read_target(ConfigMap& root, Launch3dProblem& p) {
  auto t = root.map("target", true);
  if (!t) return;
  t->only_keys({"semi_major_axis_m", "eccentricity", "inclination_deg", "raan_deg", "argument_of_periapsis_deg",
                "circular_altitude_m"});
  Launch3dTarget& g = p.target;
  const auto deg = [&](const std::string& key, double lo, double hi) -> std::optional<double> {
    const auto v = t->optional_number(key, Range::closed(lo, hi, "deg"));
    return v ? std::optional<double>(*v * kDegToRad) : std::nullopt;
  };
  g.inclination = deg("inclination_deg", 0.0, 180.0);
  g.raan = deg("raan_deg", -360.0, 360.0);
  if (t->has("circular_altitude_m")) {
    g.kind = Launch3dTarget::Kind::circular;
    g.circular_altitude = t->number("circular_altitude_m", Range::positive_up_to(kMaxLength, "m"));
    for (const char* k : {"semi_major_axis_m", "eccentricity", "argument_of_periapsis_deg"})
      if (t->has(k)) t->error(k, "not with circular_altitude_m (a circular orbit is its altitude, inclination and node)");
    if (!t->has("inclination_deg")) t->error("inclination_deg", "missing required key (a circular target needs it)");
    return;
  }
  g.semi_major_axis = t->optional_number("semi_major_axis_m", Range::positive_up_to(kMaxLength, "m"));
  g.eccentricity = t->optional_number("eccentricity", {0.0, 1.0, true, true, ""});
  g.argument_of_periapsis = deg("argument_of_periapsis_deg", -360.0, 360.0);
  if (!t->has("semi_major_axis_m") && !t->has("eccentricity") && !t->has("inclination_deg") && !t->has("raan_deg") &&
      !t->has("argument_of_periapsis_deg"))
    t->error("", "name at least one element (semi_major_axis_m, eccentricity, inclination_deg, raan_deg, "
                 "argument_of_periapsis_deg) or circular_altitude_m");
  if (g.argument_of_periapsis && !t->has("eccentricity"))
    t->error("argument_of_periapsis_deg", "needs eccentricity (the periapsis is undefined on a circle)");
}

void read_optimize(ConfigMap& root, Launch3dSettings& st, std::size_t phases) {
  auto o = root.map("optimize", false);
  if (!o) return;
  o->only_keys(solve_setting_keys());
  read_solve_settings(*o, st, phases);
}

LoadedLaunch3d load(ConfigReader& reader) {
  ConfigMap root = reader.root();
  root.only_keys({"kind", "name", "description", "earth", "atmosphere", "launch", "vehicle", "target", "optimize"});
  if (!root.has("kind")) root.error("kind", "missing required key (kind: launch3d)");
  root.choice("kind", {"launch3d"}, "launch3d");
  LoadedLaunch3d out;
  Launch3dProblem& p = out.problem;
  p.name = root.string("name", "launch3d");
  if (root.has("description")) root.string("description");
  double g0 = 9.80665;
  read_earth(root, p, g0);
  read_atmosphere(root, p);
  if (auto l = root.map("launch", true)) {
    l->only_keys({"latitude_deg", "longitude_deg", "altitude_m"});
    p.latitude = l->number("latitude_deg", Range::closed(-90.0, 90.0, "deg")) * kDegToRad;
    p.longitude = l->number("longitude_deg", Range::closed(-360.0, 360.0, "deg"), 0.0) * kDegToRad;
    p.altitude = l->number("altitude_m", Range::closed(0.0, 1e5, "m"), 0.0);
  }
  read_vehicle(root, p, g0);
  read_target(root, p);
  read_optimize(root, out.settings, p.phases.size());
  reader.throw_if_errors();
  // Cross-section checks of the whole problem (burns within the propellant,
  // reachable target), with the section they concern.
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    const std::string section = what.find("target") != std::string::npos || what.find("orbit") != std::string::npos ||
                                        what.find("inclination") != std::string::npos
                                    ? "target"
                                    : "vehicle";
    const YAML::Node doc = root.node();
    reader.add(section, doc[section], what);
    reader.throw_if_errors();
  }
  out.warnings = reader.warnings;
  return out;
}


}  // namespace

LoadedLaunch3d load_launch3d(ConfigReader& file) { return read_guarded(file, load); }

LoadedLaunch3d load_launch3d(const std::string& path) { return read_file_guarded(path, load); }

LoadedLaunch3d load_launch3d_from_string(const std::string& text, const std::string& name) {
  return read_text_guarded(text, name, load);
}

}  // namespace ascentopt::problems
