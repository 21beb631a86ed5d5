#include "problems/launch3d/launch3d_ocp.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "optim/shooting.hpp"
#include "problems/common/config_reader.hpp"
#include "problems/common/outputs.hpp"
#include "problems/common/staging.hpp"

namespace ascentopt::problems {

namespace {

constexpr double kInf = 1e20;  // Ipopt's "no bound"
using Model = Launch3dModel;
using Nlp = optim::Collocation<Model>;
constexpr int NZ = Model::NX + Model::NQ;
using V3 = core::Vec3T<double>;

// Canonical units: the NLP sees positions in Earth radii, speeds in units of
// the circular speed at the surface and masses in lift-off masses, so every
// state, defect and terminal row is O(1) and Ipopt's unscaled tolerances mean
// the same thing for every component.
struct Units {
  double length = 1, speed = 1, time = 1, mass = 1;
  double accel() const { return speed / time; }
  double force() const { return mass * accel(); }
  double density() const { return mass / (length * length * length); }
};

struct Built {
  Model model;
  optim::OcpSpec spec;
  Units units;
  std::vector<std::vector<core::RocketFlow3d>> flows;  // SI, per phase
  std::vector<double> start_mass, mass_rate;           // canonical, per phase (the guess)
  core::CartesianState launch, arrival;                // canonical
  double structural = 0.0;                             // kg, dry mass of all stages
  // Per stage group: its propellant (kg), the phases it burns in with its
  // flow (kg/s), and where it is dropped; the unused propellant follows from
  // these, independently of the mass jumps of the linkage rows.
  StageLedger stages;
  double attached_inert = 0.0;  // kg, the groups still attached at the orbit
};

V3 scaled(const V3& a, double k) { return {a[0] * k, a[1] * k, a[2] * k}; }
double norm(const V3& a) { return std::sqrt(core::dot3(a, a)); }
V3 unit(const V3& a) { return scaled(a, 1.0 / norm(a)); }

double mass_flow(const Launch3dStage& s) { return s.count * s.mass_flow; }

// A point on the target orbit to aim the cold-start guess at: elements not
// targeted are taken from the launch site (an orbit plane over the site, a
// circle, the periapsis at the site), and the arrival is `downrange` past the
// site along the orbit.
core::CartesianState arrival_point(const Launch3dProblem& pr, double downrange_time) {
  const core::Earth3d& e = pr.body.earth;
  const Launch3dTarget& t = pr.target;
  const bool circular = t.kind == Launch3dTarget::Kind::circular;
  core::OrbitalElements<double> el;
  el.semi_major_axis = circular ? e.radius + t.circular_altitude : t.semi_major_axis.value_or(e.radius + 200e3);
  el.eccentricity = circular ? 0.0 : t.eccentricity.value_or(0.0);
  el.inclination = t.inclination.value_or(std::abs(pr.latitude));
  // Argument of latitude of the site on an orbit of this inclination
  // (ascending pass; the site's latitude as the highest point when it is
  // beyond the inclination).
  const double si = std::sin(el.inclination);
  const double ratio = si > 1e-9 ? std::clamp(std::sin(pr.latitude) / si, -1.0, 1.0) : 0.0;
  const double u_site = std::asin(ratio);
  const double site_raan = pr.longitude - std::atan2(std::cos(el.inclination) * std::sin(u_site), std::cos(u_site));
  el.raan = t.raan.value_or(site_raan);
  el.argument_of_periapsis = t.argument_of_periapsis.value_or(u_site);
  // Downrange: half the flight time at the orbit's mean motion about the
  // periapsis radius (the vehicle is slow early).
  const double rp = el.semi_major_axis * (1.0 - el.eccentricity);
  const double vp = std::sqrt(e.mu * (1.0 + el.eccentricity) / rp);
  const double u_arrival = u_site + 0.5 * downrange_time * vp / rp;
  el.true_anomaly = u_arrival - el.argument_of_periapsis;
  return core::elements_to_cartesian(el, e.mu);
}

Built build(const Launch3dProblem& pr, const Launch3dSettings& st) {
  pr.validate();
  Built b;
  const core::Earth3d& earth = pr.body.earth;
  const double m0 = pr.liftoff_mass();
  Units& U = b.units;
  U.length = earth.radius;
  U.speed = std::sqrt(earth.mu / earth.radius);
  U.time = U.length / U.speed;
  U.mass = m0;

  Model& model = b.model;
  model.length_unit = U.length;
  model.target = pr.target;
  model.body = pr.body;
  model.body.earth.mu = 1.0;
  model.body.earth.radius = 1.0;
  model.body.earth.rotation_rate = earth.rotation_rate * U.time;
  model.body.drag_area = pr.body.drag_area / (U.length * U.length);
  model.body.drag_speed_floor = pr.body.drag_speed_floor / U.speed;
  if (pr.body.atmosphere.kind == core::Atmosphere3d::Kind::exponential) {
    model.body.atmosphere.surface_density = pr.body.atmosphere.surface_density / U.density();
    model.body.atmosphere.scale_height = pr.body.atmosphere.scale_height / U.length;
  } else {
    model.body.atmosphere.metres_per_length_unit = U.length;
    model.body.atmosphere.density_units_per_kg_m3 = 1.0 / U.density();
  }
  const Launch3dTarget& t = pr.target;
  if (t.kind == Launch3dTarget::Kind::circular) {
    model.active = {true, true, true, true, t.raan.has_value()};
    model.goal = {(earth.radius + t.circular_altitude) / U.length, 0.0, 0.0, std::cos(*t.inclination), t.raan.value_or(0.0)};
  } else {
    model.active = {t.semi_major_axis.has_value(), t.eccentricity.has_value(), t.inclination.has_value(), t.raan.has_value(),
                    t.argument_of_periapsis.has_value()};
    model.goal = {t.semi_major_axis.value_or(0.0) / U.length, t.eccentricity.value_or(0.0), t.inclination.value_or(0.0),
                  t.raan.value_or(0.0), t.argument_of_periapsis.value_or(0.0)};
  }

  // Phases: thrust and flows, durations, mass jumps.
  const std::size_t ns = pr.stages.size(), np = pr.phases.size();
  std::vector<double> used(ns, 0.0);     // kg burned in fixed phases
  std::vector<bool> attached(ns, true);
  std::vector<int> free_phase(ns, -1);
  double mass = m0;                      // kg at the phase start (fixed phases exact; free ones at the guess)
  PendingDrop pending("launch3d");  // mass jump into the next phase
  double previous_duration = 0.0;
  for (const auto& s : pr.stages) {
    b.structural += s.count * (s.total_mass - s.propellant);
    b.stages.add_stage(s.count * s.propellant);
  }
  const double r_max = std::max(4.0, 2.0 * (t.semi_major_axis.value_or(earth.radius) / U.length) *
                                         (1.0 + t.eccentricity.value_or(0.0)));
  for (std::size_t p = 0; p < np; ++p) {
    const Launch3dPhase& ph = pr.phases[p];
    core::Propulsion3d prop;
    std::vector<core::RocketFlow3d> flows;
    double depletion = kInf;
    for (std::size_t s : ph.burn) {
      const Launch3dStage& stage = pr.stages[s];
      refuse_burn_after_free_phase("launch3d", p, stage.name, free_phase[s]);
      const double mdot = mass_flow(stage);
      prop.thrust += stage.count * stage.thrust;
      prop.mass_flow += mdot;
      flows.push_back({mdot, stage.exhaust_speed(), 1.0});
      b.stages.burn(s, p, mdot);
      depletion = std::min(depletion, (stage.count * stage.propellant - used[s]) / mdot);
    }
    optim::PhaseSpec spec;
    spec.intervals = st.first_intervals(p);
    double duration = 0.0;
    if (ph.duration) {
      spec.duration_lo = spec.duration_hi = spec.duration_guess = *ph.duration / U.time;
      duration = *ph.duration;
      for (std::size_t s : ph.burn) used[s] += mass_flow(pr.stages[s]) * duration;
    } else {
      const double hi = std::min(ph.max_duration, depletion);
      spec.duration_lo = ph.min_duration / U.time;
      spec.duration_hi = hi / U.time;
      duration = std::max(ph.min_duration, 0.95 * hi);
      spec.duration_guess = duration / U.time;
      for (std::size_t s : ph.burn) free_phase[s] = static_cast<int>(p);
    }
    spec.duration_scale = 1.0;
    spec.jump = Eigen::VectorXd::Zero(NZ);
    spec.jump_per_previous_duration = Eigen::VectorXd::Zero(NZ);
    spec.jump[6] = -pending.mass() / U.mass;
    spec.jump_per_previous_duration[6] = pending.per_second() * U.time / U.mass;
    mass -= pending.mass() - pending.per_second() * previous_duration;
    pending.clear();
    for (std::size_t s : ph.drop) {
      const Launch3dStage& stage = pr.stages[s];
      pending.add(p, stage.name, stage.count * stage.total_mass - used[s], free_phase[s], mass_flow(stage));
      attached[s] = false;
      b.stages.drop(s, p);
    }
    const double m_start = mass, m_end_min = mass - prop.mass_flow * spec.duration_hi * U.time;
    const double slack = 0.01 * (m_start - m_end_min) + 1e-6 * m0;
    spec.z_lo = Eigen::VectorXd::Constant(NZ, -r_max);
    spec.z_hi = Eigen::VectorXd::Constant(NZ, r_max);
    for (int j = 3; j < 6; ++j) {
      spec.z_lo[j] = -3.0;
      spec.z_hi[j] = 3.0;
    }
    spec.z_lo[6] = std::max(0.0, m_end_min - slack) / U.mass;
    spec.z_hi[6] = (m_start + slack) / U.mass;
    spec.z_scale = Eigen::VectorXd::Ones(NZ);
    spec.z_scale[6] = U.mass / m_start;
    spec.u_lo = Eigen::Vector3d::Constant(-1.5);
    spec.u_hi = Eigen::Vector3d::Constant(1.5);
    spec.u_scale = Eigen::Vector3d::Ones();
    spec.c_lo = Eigen::Vector2d(1.0, 1.0);  // |u|^2 = 1, |r|^2 >= R_e^2
    spec.c_hi = Eigen::Vector2d(1.0, kInf);
    spec.c_scale = Eigen::Vector2d(1.0, 1.0);
    b.spec.phases.push_back(spec);
    b.start_mass.push_back(m_start / U.mass);
    b.mass_rate.push_back(prop.mass_flow * U.time / U.mass);
    mass = m_start - prop.mass_flow * duration;
    previous_duration = duration;
    model.propulsion.push_back({prop.thrust / U.force(), prop.mass_flow * U.time / U.mass});
    b.flows.push_back(std::move(flows));
  }
  for (std::size_t s = 0; s < ns; ++s)
    if (attached[s]) b.attached_inert += pr.stages[s].count * (pr.stages[s].total_mass - pr.stages[s].propellant);
  if (!pr.phases.back().drop.empty())
    throw UnsupportedMission("vehicle.phases[" + std::to_string(np - 1) + "].drop",
                             "launch3d: the last phase cannot drop stages (the final mass is what reaches the orbit)");

  optim::OcpSpec& spec = b.spec;
  spec.transcription = st.transcription;
  const core::CartesianState site = earth.site(pr.latitude, pr.longitude, pr.altitude);
  b.launch.position = scaled(site.position, 1.0 / U.length);
  b.launch.velocity = scaled(site.velocity, 1.0 / U.speed);
  spec.initial_lo = Eigen::VectorXd(NZ);
  for (int j = 0; j < 3; ++j) {
    spec.initial_lo[j] = b.launch.position[j];
    spec.initial_lo[3 + j] = b.launch.velocity[j];
  }
  spec.initial_lo[6] = 1.0;
  spec.initial_hi = spec.initial_lo;
  spec.terminal_lo = Eigen::VectorXd::Zero(Model::NT);
  spec.terminal_hi = Eigen::VectorXd::Zero(Model::NT);
  for (int l = 0; l < Model::NT; ++l) {
    if (!model.active[static_cast<std::size_t>(l)]) {
      spec.terminal_lo[l] = -kInf;
      spec.terminal_hi[l] = kInf;
    }
  }
  spec.terminal_scale = Eigen::VectorXd::Ones(Model::NT);
  spec.maximize = true;
  spec.objective_scale = 1.0 / b.start_mass.back();

  double total = 0.0;
  for (const auto& p : spec.phases) total += p.duration_guess * U.time;
  const core::CartesianState a = arrival_point(pr, total);
  b.arrival.position = scaled(a.position, 1.0 / U.length);
  b.arrival.velocity = scaled(a.velocity, 1.0 / U.speed);
  return b;
}

// The cold start: the radius and the direction of the position interpolated
// (linearly, and along the great circle) from the launch site to the arrival
// point on the target orbit over the whole flight, the velocity linearly,
// the mass as the fixed flows give it, and the thrust along the acceleration
// that this velocity history needs against gravity.
optim::GuessFunction cold_guess(const Built& b) {
  return [&b](int p, double tau, double* z, double* u) {
    double start = 0.0, total = 0.0;
    for (std::size_t q = 0; q < b.spec.phases.size(); ++q) {
      if (q < static_cast<std::size_t>(p)) start += b.spec.phases[q].duration_guess;
      total += b.spec.phases[q].duration_guess;
    }
    const auto& ph = b.spec.phases[static_cast<std::size_t>(p)];
    const double s = (start + tau * ph.duration_guess) / total;
    const V3 &r0 = b.launch.position, &r1 = b.arrival.position;
    const double rad = (1.0 - s) * norm(r0) + s * norm(r1);
    const V3 e0 = unit(r0), e1 = unit(r1);
    const double angle = std::acos(std::clamp(core::dot3(e0, e1), -1.0, 1.0));
    V3 dir{};
    for (int j = 0; j < 3; ++j)
      dir[j] = angle > 1e-9 ? (std::sin((1 - s) * angle) * e0[j] + std::sin(s * angle) * e1[j]) / std::sin(angle) : e0[j];
    const V3 r = scaled(unit(dir), rad);
    V3 need{};
    for (int j = 0; j < 3; ++j) {
      z[j] = r[j];
      z[3 + j] = (1.0 - s) * b.launch.velocity[j] + s * b.arrival.velocity[j];
      need[j] = (b.arrival.velocity[j] - b.launch.velocity[j]) / total + r[j] / (rad * rad * rad);
    }
    z[6] = b.start_mass[static_cast<std::size_t>(p)] - b.mass_rate[static_cast<std::size_t>(p)] * tau * ph.duration_guess;
    const V3 d = unit(need);
    for (int j = 0; j < 3; ++j) u[j] = d[j];
  };
}

// Trajectory, ledger and lambda breakdown of a solution, in SI.
void post_process(const Launch3dProblem& pr, const Built& b, const std::vector<optim::PhaseTrajectory>& tr, bool hs,
                  Launch3dResult& out) {
  const Units& U = b.units;
  const core::PointMass3d& body = pr.body;
  const double m0 = pr.liftoff_mass();
  Launch3dEnergy& E = out.energy;
  double fuel = 0, lost = 0, exhaust = 0, steering = 0, drag = 0, accel = 0, dm_ke = 0, dm_pe = 0, work_gravity = 0;
  double kinetic_gain = 0;  // sum over phases of the change of m V^2 / 2 within the phase
  double dropped = 0;
  out.trajectory.clear();
  for (std::size_t p = 0; p < tr.size(); ++p) {
    const optim::PhaseTrajectory& ph = tr[p];
    const double t0 = ph.start_time * U.time, dur = ph.duration * U.time;
    if (p > 0) dropped += (tr[p - 1].z.back()[6] - ph.z.front()[6]) * U.mass;  // the mass jump into the phase
    const core::Propulsion3d prop{b.model.propulsion[p].thrust * U.force(), b.model.propulsion[p].mass_flow * U.mass / U.time};
    struct Point {
      Launch3dSample s;
      core::EnergyRates3d<double> e;
      double gravity_power = 0;  // m g dr/dt
    };
    std::vector<Point> pts;
    for (std::size_t j = 0; j < ph.tau.size(); ++j) {
      Point q;
      Launch3dSample& s = q.s;
      s.phase = static_cast<int>(p);
      s.time = t0 + ph.tau[j] * dur;
      for (int i = 0; i < 3; ++i) {
        s.position[i] = ph.z[j][i] * U.length;
        s.velocity[i] = ph.z[j][3 + i] * U.speed;
        s.thrust_direction[i] = ph.u[j][i];
      }
      s.mass = ph.z[j][6] * U.mass;
      const double rn = norm(s.position);
      s.altitude = rn - body.earth.radius;
      s.speed = norm(s.velocity);
      const V3 vr = body.earth.air_relative_velocity(s.position, s.velocity);
      s.air_speed = norm(vr);
      s.dynamic_pressure = 0.5 * body.atmosphere.density(s.altitude) * s.air_speed * s.air_speed;
      s.latitude = std::asin(s.position[2] / rn);
      s.longitude = std::remainder(std::atan2(s.position[1], s.position[0]) - body.earth.rotation_rate * s.time, 2 * core::kPi);
      const core::PointMass3dRates<double> d = body.rhs(s.position, s.velocity, s.mass, s.thrust_direction, prop);
      q.e = core::energy_rates_3d(s.position, s.velocity, s.mass, s.thrust_direction, d, b.flows[p]);
      q.gravity_power = s.mass * d.gravity * core::dot3(s.position, s.velocity) / rn;
      pts.push_back(q);
    }
    kinetic_gain += 0.5 * (pts.back().s.mass * pts.back().s.speed * pts.back().s.speed -
                           pts.front().s.mass * pts.front().s.speed * pts.front().s.speed);
    // Cumulative integrals: Simpson over (node, midpoint, node) for
    // Hermite-Simpson (what its quadrature defect would give), trapezoid otherwise.
    auto integrate = [&](auto get, std::size_t j_end, std::size_t j_begin) {
      const double h = dur * (ph.tau[j_end] - ph.tau[j_begin]);
      if (hs && j_end - j_begin == 2) return h / 6.0 * (get(pts[j_begin]) + 4.0 * get(pts[j_begin + 1]) + get(pts[j_end]));
      return h / 2.0 * (get(pts[j_begin]) + get(pts[j_end]));
    };
    const std::size_t step = hs ? 2 : 1;
    // The running totals each sample carries, in the order `record` writes them.
    static constexpr double Launch3dSample::*kRunning[] = {
        &Launch3dSample::fuel_energy,   &Launch3dSample::lost_work,  &Launch3dSample::drag_loss,
        &Launch3dSample::steering_loss, &Launch3dSample::exhaust_loss, &Launch3dSample::dm_kinetic,
        &Launch3dSample::dm_potential};
    auto record = [&](Launch3dSample& s) {
      const double totals[] = {fuel, lost, drag, steering, exhaust, dm_ke, dm_pe};
      for (std::size_t i = 0; i < std::size(kRunning); ++i) s.*kRunning[i] = totals[i];
    };
    record(pts[0].s);
    for (std::size_t j = 0; j + step < pts.size(); j += step) {
      const Launch3dSample before = pts[j].s;
      const std::size_t k = j + step;
      fuel += integrate([](const Point& q) { return q.e.fuel_power; }, k, j);
      lost += integrate([](const Point& q) { return q.e.lost_work_rate; }, k, j);
      exhaust += integrate([](const Point& q) { return q.e.exhaust; }, k, j);
      steering += integrate([](const Point& q) { return q.e.steering; }, k, j);
      drag += integrate([](const Point& q) { return q.e.drag; }, k, j);
      accel += integrate([](const Point& q) { return q.e.accelerator; }, k, j);
      dm_ke += integrate([](const Point& q) { return q.e.propellant_to_kinetic; }, k, j);
      dm_pe += integrate([](const Point& q) { return q.e.propellant_to_potential; }, k, j);
      work_gravity += integrate([](const Point& q) { return q.gravity_power; }, k, j);
      record(pts[k].s);
      if (hs) {  // a midpoint's running totals (output only): the mean of its interval's ends
        const Launch3dSample& after = pts[k].s;
        Launch3dSample& mid = pts[j + 1].s;
        for (double Launch3dSample::*total : kRunning) mid.*total = 0.5 * (before.*total + after.*total);
      }
    }
    for (auto& q : pts) out.trajectory.push_back(q.s);
  }
  const Launch3dSample& first = out.trajectory.front();
  const Launch3dSample& last = out.trajectory.back();
  E.fuel = fuel;
  E.lost_work = lost;
  E.exhaust = exhaust;
  E.steering = steering;
  E.drag = drag;
  E.accelerator = accel;
  E.initial_kinetic = 0.5 * first.mass * first.speed * first.speed;
  E.final_kinetic = 0.5 * last.mass * last.speed * last.speed;
  // fuel = lost work + d(m V^2/2) (within each phase) + integral m g dr/dt:
  // the ledger's closure on the collocated trajectory.
  E.closure_rel = std::abs(fuel - (lost + kinetic_gain + work_gravity)) / std::max(1.0, fuel);
  // From the stages' bookkeeping, not from the jumps.
  const double dropped_propellant = b.stages.dropped_propellant([&](std::size_t p) { return tr[p].duration * U.time; });
  core::MassBudget budget;
  budget.liftoff = m0;
  budget.propellant_burned = m0 - last.mass - dropped;
  budget.propellant_to_kinetic = dm_ke;
  budget.propellant_to_potential = dm_pe;
  budget.unused_propellant = last.mass - pr.payload - b.attached_inert + dropped_propellant;
  budget.structural = b.structural;
  budget.payload = pr.payload;
  E.lambda = core::lambda_breakdown(budget);
  const core::LambdaBreakdown& L = E.lambda;
  E.rotation_speed = first.speed;
  E.rotation_share_of_final_ke = last.speed > 0 ? (first.speed * first.speed) / (last.speed * last.speed) : 0.0;
  double mdot = 0, fuel_rate = 0;
  for (const auto& f : b.flows.front()) {
    mdot += f.mass_flow;
    fuel_rate += f.mass_flow * f.heating_value();
  }
  const double h_liftoff = mdot > 0 ? fuel_rate / mdot : 0.0;
  E.rotation_lambda_P_KE = h_liftoff > 0 ? std::log1p(0.5 * first.speed * first.speed / h_liftoff) : 0.0;
  E.rotation_share_of_lambda_P_KE = E.rotation_lambda_P_KE / (E.rotation_lambda_P_KE + L.P_KE);
}

}  // namespace

double Launch3dProblem::liftoff_mass() const {
  double m = payload;
  for (const auto& s : stages) m += s.count * s.total_mass;
  return m;
}

void Launch3dProblem::validate() const {
  body.validate();
  auto fail = [](const std::string& what) { throw std::invalid_argument("launch3d: " + what); };
  if (!(payload >= 0.0)) fail("payload must be >= 0");
  if (stages.empty()) fail("no stages");
  if (phases.empty()) fail("no phases");
  for (const auto& s : stages) {
    if (s.count < 1) fail("stage '" + s.name + "': count must be >= 1");
    if (!(s.total_mass > 0.0 && s.propellant >= 0.0 && s.propellant < s.total_mass))
      fail("stage '" + s.name + "': need 0 <= propellant < total mass");
    if (!(s.thrust >= 0.0 && s.mass_flow >= 0.0 && (s.thrust > 0.0) == (s.mass_flow > 0.0)))
      fail("stage '" + s.name + "': need thrust and mass flow both > 0 (an engine) or both 0 (inert)");
  }
  for (const auto& p : phases) {
    if (p.burn.empty()) fail("phase '" + p.name + "' burns nothing");
    for (std::size_t s : p.burn)
      if (s >= stages.size() || !(stages[s].thrust > 0.0)) fail("phase '" + p.name + "' burns a stage without thrust");
    if (p.duration && !(*p.duration > 0.0)) fail("phase '" + p.name + "': duration must be > 0");
    if (!p.duration && !(p.max_duration > p.min_duration && p.min_duration >= 0.0))
      fail("phase '" + p.name + "': need 0 <= min_duration < max_duration");
  }
  // Fixed burns must fit in the propellant loaded; stages burn only while attached.
  std::vector<double> used(stages.size(), 0.0);
  std::vector<bool> gone(stages.size(), false);
  for (const auto& p : phases) {
    for (std::size_t s : p.burn) {
      if (gone[s]) fail("phase '" + p.name + "' burns stage '" + stages[s].name + "' after it was dropped");
      if (p.duration) used[s] += stages[s].count * stages[s].mass_flow * *p.duration;
      if (used[s] > stages[s].count * stages[s].propellant * (1.0 + 1e-9))
        fail(fmt::format("phase '{}': stage '{}' burns {:.6g} kg of its {:.6g} kg of propellant", p.name, stages[s].name,
                         used[s], stages[s].count * stages[s].propellant));
    }
    for (std::size_t s : p.drop) {
      if (s >= stages.size() || gone[s]) fail("phase '" + p.name + "' drops a stage twice");
      gone[s] = true;
    }
  }
  const Launch3dTarget& t = target;
  if (t.kind == Launch3dTarget::Kind::circular) {
    if (!t.inclination) fail("a circular target needs the inclination");
    if (!(t.circular_altitude > 0.0)) fail("the circular orbit's altitude must be > 0");
  } else {
    if (!(t.semi_major_axis || t.eccentricity || t.inclination || t.raan || t.argument_of_periapsis))
      fail("the target names no orbital element");
    if (t.eccentricity && !(*t.eccentricity > 0.0 && *t.eccentricity < 1.0))
      fail("a targeted eccentricity must be in (0, 1) (use the circular target for e = 0)");
    if (t.argument_of_periapsis && !t.eccentricity)
      fail("the argument of periapsis needs a targeted eccentricity (it is undefined on a circle)");
    if (t.semi_major_axis && t.eccentricity && !(*t.semi_major_axis * (1.0 - *t.eccentricity) > body.earth.radius))
      fail("the target orbit's periapsis is below the Earth's surface");
  }
  if (t.inclination && (*t.inclination < 0.0 || *t.inclination > core::kPi)) fail("inclination must be in [0, 180] deg");
  if ((t.raan || t.argument_of_periapsis) && t.inclination && (std::sin(*t.inclination) < 1e-6))
    fail("node and periapsis angles are undefined on an equatorial orbit");
}

std::unique_ptr<Launch3dNlp> build_launch3d_nlp(const Launch3dProblem& problem, const Launch3dSettings& settings) {
  const Built b = build(problem, settings);
  auto out = std::make_unique<Launch3dNlp>();
  out->model = b.model;
  out->nlp = std::make_unique<Nlp>(out->model, b.spec);
  std::vector<double> durations;
  for (const auto& p : b.spec.phases) durations.push_back(p.duration_guess);
  out->nlp->set_guess(durations, cold_guess(b));
  return out;
}

namespace {
// Solves on refined meshes with one transcription.
template <class NlpT>
std::vector<optim::PhaseTrajectory> solve_meshes(Built& b, const Launch3dSettings& settings, Launch3dResult& out,
                                                 const std::vector<optim::PhaseTrajectory>* warm) {
  auto make = [&](const optim::OcpSpec& spec) {
    if constexpr (std::is_same_v<NlpT, Nlp>) {
      return NlpT(b.model, spec);
    } else {
      optim::ShootingOptions o;
      o.integrator.relative_tolerance = settings.shooting_tolerance;
      return NlpT(b.model, spec, o);
    }
  };
  auto first_guess = [&](NlpT& nlp) {
    std::vector<double> durations;
    if (warm) {
      for (std::size_t p = 0; p < b.spec.phases.size(); ++p)
        durations.push_back(std::clamp((*warm)[p].duration, b.spec.phases[p].duration_lo, b.spec.phases[p].duration_hi));
      nlp.set_guess(durations, optim::guess_from_trajectory(*warm, false));
      return;
    }
    for (const auto& p : b.spec.phases) durations.push_back(p.duration_guess);
    nlp.set_guess(durations, cold_guess(b));
  };
  optim::MeshSolveResult r = optim::solve_on_meshes<NlpT>(b.spec, settings, make, first_guess, warm != nullptr);
  out.solver = std::move(r.solver);
  out.mesh_iterations = r.mesh_iterations;
  out.total_iterations = r.total_iterations();
  out.iterations_per_mesh = std::move(r.iterations_per_mesh);
  out.eval_seconds = r.eval_seconds;
  out.variables = r.variables;
  out.constraints = r.constraints;
  out.intervals = std::move(r.intervals);
  out.nodes = r.points;
  out.max_defect_error = r.max_defect_error;
  return std::move(r.trajectory);
}
}  // namespace

Launch3dResult optimize_launch3d(const Launch3dProblem& problem, const Launch3dSettings& settings,
                                 const std::vector<optim::PhaseTrajectory>* warm) {
  const auto start = std::chrono::steady_clock::now();
  Built b = build(problem, settings);
  Launch3dResult out;
  for (const auto& p : problem.phases) out.phase_names.push_back(p.name);
  const bool hs = optim::is_hermite_simpson(settings.transcription);
  if (warm && warm->size() != b.spec.phases.size()) warm = nullptr;  // not this problem's: a cold start
  const std::vector<optim::PhaseTrajectory> previous =
      settings.transcription == optim::Transcription::multiple_shooting
          ? solve_meshes<optim::MultipleShooting<Model>>(b, settings, out, warm)
          : solve_meshes<Nlp>(b, settings, out, warm);
  if (out.solver.success) out.solution = previous;
  out.success = out.solver.success;
  out.mesh_converged = out.success && out.max_defect_error <= settings.mesh_tolerance;
  if (!previous.empty()) {
    const Eigen::VectorXd& zf = previous.back().z.back();
    out.final_mass = zf[6] * b.units.mass;
    out.objective = out.final_mass;
    out.final_time = (previous.back().start_time + previous.back().duration) * b.units.time;
    for (const auto& p : previous) out.phase_durations.push_back(p.duration * b.units.time);
    const V3 r{zf[0] * b.units.length, zf[1] * b.units.length, zf[2] * b.units.length};
    const V3 v{zf[3] * b.units.speed, zf[4] * b.units.speed, zf[5] * b.units.speed};
    out.final_elements = core::cartesian_to_elements(r, v, problem.body.earth.mu);
    post_process(problem, b, previous, hs, out);
  }
  out.total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

nlohmann::json launch3d_solution_json(const Launch3dResult& r) {
  nlohmann::json phases = nlohmann::json::array();
  for (const optim::PhaseTrajectory& ph : r.solution) {
    nlohmann::json z = nlohmann::json::array(), u = nlohmann::json::array();
    for (const auto& v : ph.z) z.push_back(std::vector<double>(v.data(), v.data() + v.size()));
    for (const auto& v : ph.u) u.push_back(std::vector<double>(v.data(), v.data() + v.size()));
    phases.push_back({{"start_time", ph.start_time}, {"duration", ph.duration}, {"tau", ph.tau}, {"states", z}, {"controls", u}});
  }
  return {{"format", "ascentopt launch3d solution 1"}, {"units", "canonical"}, {"phases", phases}};
}

std::optional<std::vector<optim::PhaseTrajectory>> launch3d_solution_from_json(const nlohmann::json& j) {
  if (!j.is_object() || j.value("format", "") != "ascentopt launch3d solution 1" || !j.contains("phases")) return std::nullopt;
  std::vector<optim::PhaseTrajectory> out;
  try {
    for (const auto& ph : j["phases"]) {
      optim::PhaseTrajectory tr;
      tr.start_time = ph.at("start_time").get<double>();
      tr.duration = ph.at("duration").get<double>();
      tr.tau = ph.at("tau").get<std::vector<double>>();
      for (const auto& row : ph.at("states")) {
        const auto v = row.get<std::vector<double>>();
        if (v.size() != static_cast<std::size_t>(Model::NX + Model::NQ)) return std::nullopt;
        tr.z.push_back(Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
      }
      for (const auto& row : ph.at("controls")) {
        const auto v = row.get<std::vector<double>>();
        if (v.size() != static_cast<std::size_t>(Model::NU)) return std::nullopt;
        tr.u.push_back(Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
      }
      if (tr.tau.size() < 2 || tr.z.size() != tr.tau.size() || tr.u.size() != tr.tau.size()) return std::nullopt;
      out.push_back(std::move(tr));
    }
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
  return out;
}

std::string launch3d_report(const Launch3dProblem& problem, const Launch3dResult& r) {
  std::string s = fmt::format("mission: {}\n", problem.name);
  s += fmt::format("solver: {} after {} iterations (", r.solver.status, r.total_iterations);
  for (std::size_t i = 0; i < r.iterations_per_mesh.size(); ++i) s += fmt::format("{}{}", i ? " + " : "", r.iterations_per_mesh[i]);
  s += fmt::format(") over {} mesh iterations; final mesh", r.mesh_iterations);
  for (int k : r.intervals) s += fmt::format(" {}", k);
  s += fmt::format(" intervals ({} nodes, {} variables), max violation {:.2e}, max defect error {:.2e}\n", r.nodes, r.variables,
                   r.solver.max_violation, r.max_defect_error);
  if (r.success && !r.mesh_converged)
    s += fmt::format("warning: the mesh error {:.2e} is above mesh_tolerance after {} mesh iterations "
                     "(raise optimize.mesh_iterations or max_intervals)\n", r.max_defect_error, r.mesh_iterations);
  s += fmt::format("time: {:.3f} s wall, {:.3f} s in function evaluations\n", r.total_seconds, r.eval_seconds);
  s += fmt::format("final mass {:.6f} kg at t_f = {:.4f} s\n", r.final_mass, r.final_time);
  double t = 0.0;
  for (std::size_t p = 0; p < r.phase_durations.size(); ++p) {
    t += r.phase_durations[p];
    s += fmt::format("  phase {:<28} {:9.4f} s, ends at {:9.4f} s\n", r.phase_names[p], r.phase_durations[p], t);
  }
  const auto& e = r.final_elements;
  s += fmt::format("orbit: a {:.3f} m, e {:.7f}, i {:.5f} deg, Omega {:.5f} deg, omega {:.5f} deg, nu {:.4f} deg\n",
                   e.semi_major_axis, e.eccentricity, e.inclination * core::kRadToDeg, e.raan * core::kRadToDeg,
                   e.argument_of_periapsis * core::kRadToDeg, e.true_anomaly * core::kRadToDeg);
  const Launch3dEnergy& en = r.energy;
  const core::LambdaBreakdown& L = en.lambda;
  s += fmt::format("lambda: P {:.5f} (KE {:.5f}, PE {:.5f}, LOSS {:.5f}), UP {:.5f}, D {:.5f}, PL {:.5f}\n", L.P, L.P_KE,
                   L.P_PE, L.P_LOSS, L.UP, L.D, L.PL);
  s += fmt::format("losses: exhaust {:.4e} J, steering {:.4e} J, drag {:.4e} J of {:.4e} J lost (fuel {:.4e} J, closure {:.1e})\n",
                   en.exhaust, en.steering, en.drag, en.lost_work, en.fuel, en.closure_rel);
  s += fmt::format("earth rotation: {:.2f} m/s at the site, {:.3f} % of the final specific kinetic energy; "
                   "worth lambda_P,KE {:.5f} ({:.2f} % of the kinetic allocation)\n",
                   en.rotation_speed, 100.0 * en.rotation_share_of_final_ke, en.rotation_lambda_P_KE,
                   100.0 * en.rotation_share_of_lambda_P_KE);
  return s;
}

std::string launch3d_trajectory_csv(const Launch3dResult& r) {
  std::string s =
      "time_s,phase,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,mass_kg,altitude_m,speed_m_s,air_speed_m_s,dynamic_pressure_pa,"
      "latitude_deg,longitude_deg,ux,uy,uz,fuel_energy_j,lost_work_j,drag_loss_j,steering_loss_j,exhaust_loss_j,"
      "dm_kinetic_kg,dm_potential_kg\n";
  for (const auto& p : r.trajectory) {
    s += fmt::format("{:.6f},{},{:.6f},{:.6f},{:.6f},{:.9g},{:.9g},{:.9g},{:.9g},{:.6f},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},"
                     "{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n",
                     p.time, r.phase_names[static_cast<std::size_t>(p.phase)], p.position[0], p.position[1], p.position[2],
                     p.velocity[0], p.velocity[1], p.velocity[2], p.mass, p.altitude, p.speed, p.air_speed,
                     p.dynamic_pressure, p.latitude * core::kRadToDeg, p.longitude * core::kRadToDeg,
                     p.thrust_direction[0], p.thrust_direction[1], p.thrust_direction[2], p.fuel_energy, p.lost_work,
                     p.drag_loss, p.steering_loss, p.exhaust_loss, p.dm_kinetic, p.dm_potential);
  }
  return s;
}

std::string launch3d_summary_json(const Launch3dProblem& problem, const Launch3dSettings& settings,
                                  const Launch3dResult& r) {
  using nlohmann::json;
  json j;
  j["mission"] = problem.name;
  j["kind"] = "launch3d";
  j["status"] = r.success ? "optimal" : "failed";
  j["objective"] = r.objective;
  j["final_mass_kg"] = r.final_mass;
  j["final_time_s"] = r.final_time;
  j["liftoff_mass_kg"] = problem.liftoff_mass();
  j["payload_mass_kg"] = problem.payload;
  json phases = json::array();
  for (std::size_t p = 0; p < r.phase_durations.size(); ++p)
    phases.push_back({{"name", r.phase_names[p]}, {"duration_s", r.phase_durations[p]}, {"intervals", r.intervals[p]}});
  j["phases"] = phases;
  const auto& el = r.final_elements;
  j["final_orbit"] = {{"semi_major_axis_m", el.semi_major_axis},
                      {"eccentricity", el.eccentricity},
                      {"inclination_deg", el.inclination * core::kRadToDeg},
                      {"raan_deg", el.raan * core::kRadToDeg},
                      {"argument_of_periapsis_deg", el.argument_of_periapsis * core::kRadToDeg},
                      {"true_anomaly_deg", el.true_anomaly * core::kRadToDeg}};
  j["solver"] = solver_json({.solver = r.solver,
                             .iterations = r.total_iterations,
                             .iterations_per_mesh = r.iterations_per_mesh,
                             .wall_seconds = r.total_seconds,
                             .eval_seconds = r.eval_seconds,
                             .mesh_iterations = r.mesh_iterations,
                             .intervals = r.intervals,
                             .points = r.nodes,
                             .variables = r.variables,
                             .constraints = r.constraints,
                             .max_defect_error = r.max_defect_error,
                             .mesh_converged = r.mesh_converged,
                             .settings = settings});
  const Launch3dEnergy& e = r.energy;
  const core::LambdaBreakdown& L = e.lambda;
  j["lambda"] = {{"P", L.P}, {"P_KE", L.P_KE}, {"P_PE", L.P_PE}, {"P_LOSS", L.P_LOSS},
                 {"UP", L.UP}, {"D", L.D}, {"PL", L.PL}};
  j["energy"] = {{"fuel_j", e.fuel},           {"lost_work_j", e.lost_work},     {"exhaust_j", e.exhaust},
                 {"steering_j", e.steering},   {"drag_j", e.drag},               {"accelerator_j", e.accelerator},
                 {"initial_kinetic_j", e.initial_kinetic}, {"final_kinetic_j", e.final_kinetic},
                 {"closure_rel", e.closure_rel}};
  j["earth_rotation"] = {{"launch_speed_m_s", e.rotation_speed},
                         {"share_of_final_kinetic_energy", e.rotation_share_of_final_ke},
                         {"lambda_P_KE_equivalent", e.rotation_lambda_P_KE},
                         {"share_of_lambda_P_KE", e.rotation_share_of_lambda_P_KE}};
  return j.dump(2) + "\n";
}

}  // namespace ascentopt::problems
