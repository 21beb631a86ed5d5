#include "core/simulate.hpp"

#include <algorithm>
#include <chrono>
#include <span>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/energy.hpp"
#include "core/engine_flows.hpp"
#include "core/errors.hpp"
#include "core/guidance.hpp"
#include "core/orbit.hpp"

namespace ascentopt::core {

namespace {

// State vector layout.
// Range is the central angle along the track; latitude, longitude and
// heading move only under the globe model (Models::globe).
constexpr int kRadius = 0, kRange = 1, kSpeed = 2, kPath = 3, kMass = 4, kWing = 5, kLatitude = 6, kLongitude = 7,
              kHeading = 8, kStageBase = 9;
// The energy ledger follows the per-stage propellant states.
enum Ledger {
  kFuel, kPotential, kLostWork, kExhaust, kDragLoss, kSteering, kCycle, kAccelerator,
  kDmKinetic, kDmPotential, kDvIdeal, kDvDrag, kDvGravity, kDvSteering, kAirWork, kDvAirWork, kLedgerSize
};
constexpr std::size_t kMaxBurning = 16;  // stages burning together in one phase

enum EventId {
  kPhaseEnd = 1,
  kBurnoutAltitude,
  kOrbitalAltitude,
  kThrustVectorStart,
  kApex,
  kFailGround,
  kFailNinetyPercent,
  kFailWing,
  kFailBelowBurnout,
  kFailPhaseMinAltitude,
  kFailBurner,
};

struct FlightMode {
  std::size_t phase = 0;
  bool cut_off = false;             // burnout altitude reached
  bool thrust_vector_active = false;
  double phase_start_time = 0.0;
  double phase_start_wing = 0.0;
};

struct Derived {
  double altitude, gravity, mach, dynamic_pressure, lift, drag, thrust, thrust_angle;
  double wing_angle, wing_rate, mass_rate;
  bool shock_detached, air_breathing;
  EngineFlows<double, kMaxBurning> engines;  // each flow tagged with its stage index
};

struct PhaseSnapshot {
  double time, speed, altitude, mass, fuel, lost_work, propellant_used, airbreather_cycle;
};

class MissionSimulator {
 public:
  MissionSimulator(const Mission& m, const SimulationOptions& options)
      : mission_(m), options_(options), vehicle_(m.vehicle), models_(m.models), re_(m.models.constants.earth_radius),
        n_stages_(m.vehicle.stages.size()), integrator_(m.simulation.integrator) {
    // Absolute tolerances per state, sized for the default relative
    // tolerance 1e-10 and scaled with it: fixed ones would set a floor that
    // a tighter relative_tolerance could not get below.
    const double scale = m.simulation.integrator.relative_tolerance / 1e-10;
    StateVector atol(static_cast<Eigen::Index>(kStageBase + n_stages_ + kLedgerSize));
    atol[kRadius] = 1e-3;
    atol[kRange] = 1e-10;
    atol[kSpeed] = 1e-5;
    atol[kPath] = 1e-9;
    atol[kMass] = 1e-3;
    atol[kWing] = 1e-9;
    atol[kLatitude] = atol[kLongitude] = 1e-10;
    atol[kHeading] = 1e-9;
    for (std::size_t s = 0; s < n_stages_; ++s) atol[kStageBase + static_cast<Eigen::Index>(s)] = 1e-3;
    for (int k = kFuel; k <= kAccelerator; ++k) atol[ledger(k)] = 1e2;  // J
    atol[ledger(kDmKinetic)] = atol[ledger(kDmPotential)] = 1e-3;     // kg
    for (int k = kDvIdeal; k <= kDvSteering; ++k) atol[ledger(k)] = 1e-5;  // m/s
    atol[ledger(kAirWork)] = 1e2;
    atol[ledger(kDvAirWork)] = 1e-5;
    integrator_.set_absolute_tolerances(atol * scale);
  }

  SimulationResult run();

 private:
  Eigen::Index ledger(int k) const { return static_cast<Eigen::Index>(kStageBase + n_stages_) + k; }
  double propellant_used(const StateVector& y) const {
    return y.segment(kStageBase, static_cast<Eigen::Index>(n_stages_)).sum();
  }
  PhaseSnapshot snapshot(double t, const StateVector& y) const {
    return {t, inertial_speed(y), y[kRadius] - re_, y[kMass], y[ledger(kFuel)], y[ledger(kLostWork)], propellant_used(y),
            y[ledger(kCycle)]};
  }
  void fill_energy_report(const StateVector& y);
  void close_stage_entry(const std::string& name, const PhaseSnapshot& a, const PhaseSnapshot& b);
  void derivatives(const StateVector& y, const Derived& d, StateVector& dy, EnergyRates<double>* rates) const;
  bool powered(const FlightMode& mode) const { return !mode.cut_off && mode.phase < vehicle_.phases.size(); }
  double remaining(std::size_t s, const StateVector& y) const {
    return vehicle_.stages[s].total_propellant() - y[kStageBase + static_cast<Eigen::Index>(s)];
  }
  Derived evaluate(double t, const StateVector& y, const FlightMode& mode) const;
  bool globe() const { return models_.globe; }
  // The globe turning: without rotation the inertial velocity is the
  // Earth-relative one, and the planar ledger's own arithmetic is kept (its
  // states enter the step-size control, so even a rounding would move steps).
  bool rotating() const { return models_.globe && models_.earth_rotation_rate != 0.0; }
  PlanarState<double> planar(const StateVector& y) const { return {y[kRadius], y[kRange], y[kSpeed], y[kPath], y[kMass]}; }
  GlobeState<double> site(const StateVector& y) const { return {y[kLatitude], y[kLongitude], y[kHeading]}; }
  // The speed and flight-path angle in the inertial frame, which the energy
  // ledger, the circularisation and the orbit read: the state's own under
  // the planar model, which has no rotation.
  double inertial_speed(const StateVector& y) const {
    if (!rotating()) return y[kSpeed];
    const LocalVelocity<double> v = inertial_velocity(planar(y), site(y), models_.earth_rotation_rate);
    return std::sqrt(v.up * v.up + v.east * v.east + v.north * v.north);
  }
  double inertial_path_angle(const StateVector& y) const {
    if (!rotating()) return y[kPath];
    const LocalVelocity<double> v = inertial_velocity(planar(y), site(y), models_.earth_rotation_rate);
    return std::atan2(v.up, std::hypot(v.east, v.north));
  }
  double dynamic_pressure(double radius, double speed) const {
    return 0.5 * models_.atmosphere.at(radius - re_).density * speed * speed;  // as aero_forces has it
  }
  std::vector<EventFunction> events(const FlightMode& mode) const;
  TrajectoryRow row(double t, const StateVector& y, const FlightMode& mode) const;
  void log_event(const std::string& name, double t, const StateVector& y);
  void fail(FailureReason reason, double t, const StateVector& y);

  const Mission& mission_;
  SimulationOptions options_;
  const Vehicle& vehicle_;
  const Models& models_;
  double re_;
  std::size_t n_stages_;
  Integrator integrator_;
  SimulationResult result_;
  std::vector<bool> dropped_;
  double max_altitude_ = 0.0;  // running maximum, for the thesis's 90 % check
  double dropped_energy_ = 0.0; // kinetic and potential energy carried off by jettisoned masses
  double dropped_potential_ = 0.0;  // its potential part
  double initial_kinetic_ = 0.0;
  double initial_speed_ = 0.0;  // inertial, at liftoff
  long negative_cycle_steps_ = 0;  // steps where eq 54 returns more jet power than the fuel supplies
};

Derived MissionSimulator::evaluate(double t, const StateVector& y, const FlightMode& mode) const {
  Derived d{};
  const double radius = y[kRadius];
  const double speed = y[kSpeed];
  const double mass = y[kMass];
  if (!std::isfinite(radius) || !std::isfinite(speed) || !std::isfinite(mass) || speed <= 0.0 || mass <= 0.0) {
    std::ostringstream os;
    os << "r=" << radius << " V=" << speed << " m=" << mass;
    throw ModelDomainError("non-physical state (speed and mass must stay positive)", t, os.str());
  }
  if (globe() && std::abs(y[kLatitude]) > 89.9 * kDegToRad) {
    // The spherical coordinates of globe_rates are singular at the poles.
    throw ModelDomainError("the track passes within 0.1 deg of a pole, where the globe model's coordinates are singular",
                           t, "latitude " + std::to_string(y[kLatitude] / kDegToRad) + " deg");
  }
  d.altitude = radius - re_;
  const AtmosphereState<double> atm = models_.atmosphere.at(d.altitude);
  d.gravity = models_.gravity.at(d.altitude);
  const double gamma = models_.aero.gamma;
  d.mach = speed / models_.atmosphere.speed_of_sound(atm.temperature, gamma);

  const ControlSchedule* schedule = mission_.schedule ? &*mission_.schedule : nullptr;
  if (powered(mode)) {
    const std::vector<std::size_t>& burning = vehicle_.phases[mode.phase].burning;
    if (burning.size() > kMaxBurning)
      throw ModelDomainError("more than " + std::to_string(kMaxBurning) + " stages burn together", t);
    auto rocket = [&](std::size_t s) {
      const Stage& stage = vehicle_.stages[s];
      const RocketEngine& r = stage.engine->rocket;
      const double throttle =
          schedule && r.throttleable() ? std::clamp(schedule->throttle_at(t), r.min_throttle, 1.0) : 1.0;
      return RocketBurn<double>{double(stage.count), r.mass_flow,          r.exhaust_speed,     r.accelerator_efficiency,
                                throttle,           static_cast<int>(s), r.accelerator_energy};
    };
    auto air_breather = [this](std::size_t s) {
      const Stage& stage = vehicle_.stages[s];
      return AirBreatherBurn{stage.count, stage.engine->air_breather, static_cast<int>(s)};
    };
    // Fixed arrays, not range adaptors: no allocation per right-hand side,
    // and clang 14 (the fuzz build) cannot compile libstdc++ 12's views.
    std::array<RocketBurn<double>, kMaxBurning> rockets;
    std::array<AirBreatherBurn, kMaxBurning> airbreathers;
    std::size_t n_rockets = 0, n_airbreathers = 0;
    for (std::size_t s : burning) {
      if (vehicle_.stages[s].engine->kind == EngineKind::rocket) rockets[n_rockets++] = rocket(s);
      else airbreathers[n_airbreathers++] = air_breather(s);
    }
    d.engines = engine_flows<kMaxBurning>(std::span(rockets.data(), n_rockets), std::span(airbreathers.data(), n_airbreathers),
                                          atm, speed, d.mach, gamma, AirBreatherEngine::PastBurnerLimit::cut_off);
    d.thrust = d.engines.thrust;
    d.mass_rate = -d.engines.mass_flow;
    d.air_breathing = d.engines.air_breathing;
  }
  const double body_factor = d.air_breathing ? vehicle_.airbreather_body_factor : 1.0;
  d.wing_angle = schedule ? schedule->wing_angle_at(t) : y[kWing];
  const auto aero = aero_forces(atm, speed, d.wing_angle, vehicle_.geometry, body_factor, models_.aero);
  d.lift = aero.lift;
  d.drag = aero.drag;
  d.dynamic_pressure = aero.dynamic_pressure;
  d.shock_detached = aero.shock_detached;
  if (!mode.cut_off && !schedule) {
    const WingLeg* leg = powered(mode) ? &vehicle_.phases[mode.phase].wing : nullptr;
    const WingFlight flight{t, y[kWing], y[kPath], atm, speed, mass * d.gravity, body_factor};
    d.wing_rate = wing_command_rate(mission_.guidance, leg, {mode.phase_start_time, mode.phase_start_wing}, flight,
                                    {vehicle_.geometry, models_.aero});
  }
  if (schedule) {
    if (d.thrust > 0.0) d.thrust_angle = schedule->thrust_angle_at(t);
    if (globe() && d.thrust > 0.0 && t < schedule->vertical_rise) {
      // dgamma/dt = 0: the in-plane thrust's normal component, T sin(eps) /
      // (m V) in dgamma/dt, cancels the path's turn without it (planar_rhs
      // and globe_rates at eps = 0).
      const PlanarState<double> s = planar(y);
      const GlobeThrust<double> split = globe_thrust(s, site(y), d.thrust, models_.earth_rotation_rate);
      const PlanarForces<double> unsteered{split.in_plane, 0.0, d.lift, d.drag, d.gravity, d.mass_rate};
      const double turn = planar_rhs(s, unsteered, models_.earth, re_).flight_path_angle +
                          globe_rates(s, site(y), split.side_force, split.holds_plane, models_.earth_rotation_rate).path_rotation;
      d.thrust_angle = std::asin(std::clamp(-turn * mass * speed / split.in_plane, -1.0, 1.0));
    }
    return d;
  }

  // Only rocket nozzles gimbal: an air-breathing leg flies on its wing.
  if (mode.thrust_vector_active && d.thrust > 0.0 && !d.air_breathing && mission_.guidance.thrust_vector) {
    const double apparent_turn =
        globe() ? globe_rates(planar(y), site(y), 0.0, true, models_.earth_rotation_rate).path_rotation : 0.0;
    d.thrust_angle = thrust_vector_angle(*mission_.guidance.thrust_vector, {radius, y[kRange], speed, y[kPath], mass},
                                         d.altitude, d.gravity, d.lift, d.thrust, models_.earth, apparent_turn);
  }
  return d;
}

void MissionSimulator::derivatives(const StateVector& y, const Derived& d, StateVector& dy,
                                   EnergyRates<double>* rates_out) const {
  const PlanarState<double> s = planar(y);
  // Globe model: under thrust the guidance holds the launch plane with a
  // side component of the thrust (its yaw), so the thesis's laws keep
  // acting in that plane; a coast cannot, and the rotation turns it.
  const double omega = models_.earth_rotation_rate;
  GlobeThrust<double> split;
  split.in_plane = d.thrust;
  if (globe()) split = globe_thrust(s, site(y), d.thrust, omega);
  const PlanarForces<double> f{split.in_plane, d.thrust_angle, d.lift, d.drag, d.gravity, d.mass_rate};
  PlanarState<double> ds = planar_rhs(s, f, models_.earth, re_);
  dy.setZero(y.size());
  if (globe()) {
    const GlobeRates<double> g = globe_rates(s, site(y), split.side_force, split.holds_plane, omega);
    ds.speed += g.speed_rotation;
    ds.flight_path_angle += g.path_rotation;
    dy[kLatitude] = g.latitude;
    dy[kLongitude] = g.longitude;
    dy[kHeading] = g.heading;
  }
  dy[kRadius] = ds.radius;
  dy[kRange] = ds.range_angle;
  dy[kSpeed] = ds.speed;
  dy[kPath] = ds.flight_path_angle;
  dy[kMass] = ds.mass;
  dy[kWing] = d.wing_rate;
  for (std::size_t i = 0; i < d.engines.size; ++i)
    dy[kStageBase + static_cast<Eigen::Index>(d.engines.slot[i])] = d.engines.flow[i].mass_flow;
  // Over the rotating Earth the ledger is the inertial one (core::inertial_ledger).
  EnergyRates<double> e;
  double ledger_speed = s.speed, air_work = 0.0;
  if (rotating()) {
    const InertialLedger<double> l =
        inertial_ledger(s, site(y), ds.radius, d.thrust, d.thrust_angle, split, d.lift, d.drag, d.gravity, omega);
    ledger_speed = l.speed;
    air_work = l.air_work;
    e = energy_rates_cos(s.mass, l.speed, ds.radius, l.speed_rate, d.gravity, l.cos_thrust_angle, l.drag, d.engines);
  } else {
    e = energy_rates(s.mass, s.speed, ds.radius, ds.speed, d.gravity, d.thrust_angle, d.drag, d.engines);
  }
  dy[ledger(kFuel)] = e.fuel_power;
  dy[ledger(kPotential)] = e.potential_power;
  dy[ledger(kLostWork)] = e.lost_work_rate;
  dy[ledger(kExhaust)] = e.exhaust;
  dy[ledger(kDragLoss)] = e.drag;
  dy[ledger(kSteering)] = e.steering;
  dy[ledger(kCycle)] = e.airbreather_cycle;
  dy[ledger(kAccelerator)] = e.accelerator;
  dy[ledger(kDmKinetic)] = e.propellant_to_kinetic;
  dy[ledger(kDmPotential)] = e.propellant_to_potential;
  dy[ledger(kDvIdeal)] = e.ideal_accel;
  dy[ledger(kDvDrag)] = e.drag_accel;
  dy[ledger(kDvGravity)] = e.gravity_accel;
  dy[ledger(kDvSteering)] = e.steering_accel;
  dy[ledger(kAirWork)] = air_work;
  dy[ledger(kDvAirWork)] = rotating() ? air_work / (s.mass * ledger_speed) : 0.0;
  if (rates_out) *rates_out = e;
}

void MissionSimulator::close_stage_entry(const std::string& name, const PhaseSnapshot& a, const PhaseSnapshot& b) {
  StageEnergy st;
  st.name = name;
  st.propellant_used = b.propellant_used - a.propellant_used;
  st.heating_value = st.propellant_used > 0.0 ? (b.fuel - a.fuel) / st.propellant_used : 0.0;
  st.initial_speed = a.speed;
  st.final_speed = b.speed;
  st.initial_mass = a.mass;
  st.initial_altitude = a.altitude;
  st.final_altitude = b.altitude;
  st.lost_work_integrated = b.lost_work - a.lost_work;
  st.airbreather_cycle = b.airbreather_cycle - a.airbreather_cycle;
  st.lost_work_eq81 = lost_work_eq81(st.heating_value, a.speed, b.speed, st.propellant_used, a.mass, a.altitude,
                                     b.altitude, models_.constants.g0);
  result_.energy.stages.push_back(st);
}

void MissionSimulator::fill_energy_report(const StateVector& y) {
  EnergyReport& e = result_.energy;
  const double m0 = vehicle_.liftoff_mass();
  e.fuel = y[ledger(kFuel)];
  const double final_speed = inertial_speed(y);
  e.kinetic = 0.5 * y[kMass] * final_speed * final_speed - initial_kinetic_;
  if (globe()) {
    // The launch site's speed omega r cos(latitude) is inertial kinetic
    // energy the vehicle has before it burns anything (launch3d's figures).
    const double site_speed = models_.earth_rotation_rate * (re_ + mission_.launch.altitude) * std::cos(mission_.launch.latitude);
    e.earth_rotation_speed = site_speed;
    e.rotation_share_of_final_kinetic = final_speed > 0.0 ? (site_speed * site_speed) / (final_speed * final_speed) : 0.0;
  }
  e.potential = y[ledger(kPotential)];
  e.lost_work = y[ledger(kLostWork)];
  e.dropped = dropped_energy_;
  e.dropped_potential = dropped_potential_;
  e.rotating_air_work = y[ledger(kAirWork)];
  e.closure_rel =
      e.fuel > 0.0
          ? std::abs(e.fuel + e.rotating_air_work - e.kinetic - e.potential - e.lost_work - e.dropped) / e.fuel
          : 0.0;
  e.exhaust = y[ledger(kExhaust)];
  e.drag = y[ledger(kDragLoss)];
  e.steering = y[ledger(kSteering)];
  e.airbreather_cycle = y[ledger(kCycle)];
  e.accelerator = y[ledger(kAccelerator)];
  e.eta_mission = e.fuel > 0.0 ? 1.0 - e.lost_work / e.fuel : 0.0;
  e.vehicle_exergy = e.fuel - e.lost_work;
  const double used = propellant_used(y) - result_.dropped_propellant;
  // Propellant states of dropped stages were set to "all used" at the drop;
  // the leftover they carried is counted as dropped, not used.
  MassBudget budget;
  budget.liftoff = m0;
  budget.propellant_burned = used;
  budget.propellant_to_kinetic = y[ledger(kDmKinetic)];
  budget.propellant_to_potential = y[ledger(kDmPotential)];
  budget.unused_propellant = result_.unused_propellant + result_.dropped_propellant;
  budget.structural = vehicle_.structural_mass();
  budget.payload = vehicle_.payload_mass;
  e.lambda = lambda_breakdown(budget);
  e.mean_heating_value = used > 0.0 ? e.fuel / used : 0.0;
  e.lambda_energy_integrals = e.lambda;  // P, UP, D, PL are the same mass fractions
  if (e.mean_heating_value > 0.0) {
    const double hm = e.mean_heating_value * m0;  // eqs 24-26: each energy over H m_i
    e.lambda_energy_integrals.P_KE = e.kinetic / hm;
    e.lambda_energy_integrals.P_PE = (e.potential + e.dropped_potential) / hm;
    e.lambda_energy_integrals.P_LOSS = e.lost_work / hm;
    e.dropped_kinetic_share = (e.dropped - e.dropped_potential) / hm;
  }
  e.lambda_velocity_change = velocity_change_breakdown(e.lambda, e.mean_heating_value, initial_speed_, final_speed,
                                                       mission_.launch.altitude, y[kRadius] - re_, models_.constants.g0,
                                                       e.lost_work, m0);
  e.dv_ideal = y[ledger(kDvIdeal)];
  e.dv_drag = y[ledger(kDvDrag)];
  e.dv_gravity = y[ledger(kDvGravity)];
  e.dv_steering = y[ledger(kDvSteering)];
  e.dv_rotating_air = y[ledger(kDvAirWork)];
  e.dv_achieved = final_speed - initial_speed_;
}

std::vector<EventFunction> MissionSimulator::events(const FlightMode& mode) const {
  std::vector<EventFunction> ev;
  const Target& target = mission_.target;
  auto altitude = [this](const StateVector& y) { return y[kRadius] - re_; };
  if (mission_.schedule) {
    // The schedule decides the phase ends and the moment of the impulse.
    const ControlSchedule& sc = *mission_.schedule;
    ev.push_back({kOrbitalAltitude, +1, [=](double t, const StateVector&) { return t - sc.end_time; }});
    ev.push_back({kFailGround, -1, [=](double, const StateVector& y) { return altitude(y) + 1.0; }});
    if (powered(mode)) {
      const double t_end = mode.phase_start_time + std::max(sc.phase_durations[mode.phase], 1e-9);
      ev.push_back({kPhaseEnd, +1, [=](double t, const StateVector&) { return t - t_end; }});
    }
    return ev;
  }
  ev.push_back({kOrbitalAltitude, +1, [=](double, const StateVector& y) { return altitude(y) - target.orbital_altitude; }});
  ev.push_back({kFailGround, -1, [=](double, const StateVector& y) { return altitude(y) + 1.0; }});
  ev.push_back({kFailNinetyPercent, -1, [this, altitude](double, const StateVector& y) {
                  return altitude(y) - 0.9 * max_altitude_;
                }});
  if (powered(mode)) {
    const Phase& phase = vehicle_.phases[mode.phase];
    if (phase.wing.law == WingLaw::balance_weight) {
      const double max_wing = mission_.guidance.max_wing_angle;
      ev.push_back({kFailWing, +1, [=](double, const StateVector& y) { return std::abs(y[kWing]) - max_wing; }});
    }
    ev.push_back({kBurnoutAltitude, +1, [=](double, const StateVector& y) { return altitude(y) - target.burnout_altitude; }});
    if (phase.end.on_depletion) {
      for (std::size_t s : phase.burning) {
        ev.push_back({kPhaseEnd, -1, [this, s](double, const StateVector& y) { return remaining(s, y); }});
      }
    }
    if (phase.end.duration) {
      const double t_end = mode.phase_start_time + *phase.end.duration;
      ev.push_back({kPhaseEnd, +1, [=](double t, const StateVector&) { return t - t_end; }});
    }
    if (phase.end.altitude_above) {
      const double h = *phase.end.altitude_above;
      ev.push_back({kPhaseEnd, +1, [=](double, const StateVector& y) { return altitude(y) - h; }});
    }
    if (phase.end.mach_above) {
      const double mach = *phase.end.mach_above;
      ev.push_back({kPhaseEnd, +1, [this, mach, mode](double t, const StateVector& y) {
                      return evaluate(t, y, mode).mach - mach;
                    }});
    }
    if (phase.end.horizon_angle_below) {
      const double a = *phase.end.horizon_angle_below;
      ev.push_back({kPhaseEnd, -1, [=](double, const StateVector& y) { return y[kPath] - a; }});
    }
    if (phase.end.horizon_angle_above) {
      const double a = *phase.end.horizon_angle_above;
      ev.push_back({kPhaseEnd, +1, [=](double, const StateVector& y) { return y[kPath] - a; }});
    }
    if (phase.end.speed_above) {
      const double v = *phase.end.speed_above;
      // The inertial speed, the orbit's (the Earth-relative one in the planar
      // model, which has no rotation): a cut-off at orbital speed means the
      // same on the globe.
      ev.push_back({kPhaseEnd, +1, [this, v](double, const StateVector& y) { return inertial_speed(y) - v; }});
    }
    if (phase.min_altitude) {
      const double h = *phase.min_altitude;
      ev.push_back({kFailPhaseMinAltitude, -1, [=](double, const StateVector& y) { return altitude(y) - h; }});
    }
    bool air_breathing = false;
    for (std::size_t s : phase.burning) air_breathing |= vehicle_.stages[s].engine->kind == EngineKind::air_breather;
    if (air_breathing) {
      ev.push_back({kFailBurner, +1, [this, mode](double t, const StateVector& y) {
                      const Derived d = evaluate(t, y, mode);
                      return d.engines.inlet_total_temperature - d.engines.burner_exit_temperature;
                    }});
    }
    if (mission_.guidance.thrust_vector && !mode.thrust_vector_active) {
      const double h = mission_.guidance.thrust_vector->start_altitude;
      ev.push_back({kThrustVectorStart, +1, [=](double, const StateVector& y) { return altitude(y) - h; }});
    }
  } else {
    ev.push_back({kApex, -1, [](double, const StateVector& y) { return y[kPath]; }});
    if (mode.cut_off && target.burnout_altitude < target.orbital_altitude) {
      ev.push_back({kFailBelowBurnout, -1, [=](double, const StateVector& y) {
                      return altitude(y) - target.burnout_altitude + 1e-6;
                    }});
    }
  }
  return ev;
}

TrajectoryRow MissionSimulator::row(double t, const StateVector& y, const FlightMode& mode) const {
  const Derived d = evaluate(t, y, mode);
  TrajectoryRow r;
  r.time = t;
  r.downrange = re_ * y[kRange];
  r.altitude = d.altitude;
  r.speed = y[kSpeed];
  r.inertial_speed = inertial_speed(y);
  r.flight_path_angle = y[kPath];
  r.latitude = y[kLatitude];
  r.longitude = y[kLongitude];
  r.heading = y[kHeading];
  r.body_angle = y[kPath] + d.thrust_angle;
  r.angle_of_attack = d.wing_angle;
  r.thrust_angle = d.thrust_angle;
  r.mach = d.mach;
  r.dynamic_pressure = d.dynamic_pressure;
  r.thrust = d.thrust;
  r.lift = d.lift;
  r.drag = d.drag;
  r.mass = y[kMass];
  r.axial_accel_g = (d.thrust * std::cos(d.thrust_angle) - d.drag) / y[kMass] / models_.constants.g0;
  r.phase = static_cast<int>(powered(mode) ? mode.phase : vehicle_.phases.size());
  StateVector dy;
  EnergyRates<double> e;
  derivatives(y, d, dy, &e);
  r.fuel_energy = y[ledger(kFuel)];
  r.kinetic_energy = 0.5 * y[kMass] * r.inertial_speed * r.inertial_speed - initial_kinetic_;
  r.potential_energy = y[ledger(kPotential)];
  r.lost_work = y[ledger(kLostWork)];
  r.dropped_energy = dropped_energy_;
  r.fuel_power = e.fuel_power;
  r.lost_work_rate = e.lost_work_rate;
  r.exhaust_loss_rate = e.exhaust;
  r.drag_loss_rate = e.drag;
  r.steering_loss_rate = e.steering;
  r.cycle_loss_rate = e.airbreather_cycle;
  r.accelerator_loss_rate = e.accelerator;
  r.effectiveness = e.fuel_power > 0.0 ? 1.0 - e.lost_work_rate / e.fuel_power : std::nan("");
  return r;
}

void MissionSimulator::log_event(const std::string& name, double t, const StateVector& y) {
  result_.events.push_back({name, t, y[kRadius] - re_, y[kSpeed], re_ * y[kRange], y[kMass], inertial_speed(y),
                            y[kLatitude], y[kLongitude]});
}

void MissionSimulator::fail(FailureReason reason, double t, const StateVector& y) {
  result_.failure = reason;
  std::ostringstream os;
  os << to_string(reason) << " at t = " << t << " s, altitude " << (y[kRadius] - re_) << " m, speed "
     << y[kSpeed] << " m/s";
  result_.failure_message = os.str();
  log_event("failure: " + to_string(reason), t, y);
}


SimulationResult MissionSimulator::run() {
  const auto wall_start = std::chrono::steady_clock::now();
  const Guidance& guidance = mission_.guidance;
  for (const auto& phase : vehicle_.phases) result_.phase_names.push_back(phase.name);
  dropped_.assign(n_stages_, false);

  StateVector y = StateVector::Zero(static_cast<Eigen::Index>(kStageBase + n_stages_ + kLedgerSize));
  y[kRadius] = re_ + mission_.launch.altitude;
  y[kSpeed] = mission_.launch.speed;
  y[kPath] = mission_.schedule ? mission_.schedule->launch_angle : guidance.launch_angle;
  y[kMass] = vehicle_.liftoff_mass();
  y[kWing] = guidance.initial_wing_angle;
  if (globe()) {
    y[kLatitude] = mission_.launch.latitude;
    y[kLongitude] = mission_.launch.longitude;
    // A target inclination was turned into this azimuth by simulate().
    const double azimuth = mission_.launch.azimuth;
    result_.launch_azimuth = azimuth;
    y[kHeading] = 0.5 * kPi - azimuth;
    // The launch angle is measured from the horizon of the plumb line: on a
    // rotating Earth the centrifugal acceleration tilts it off the radius,
    // by delta in the launch plane (toward the heading in the north when
    // heading north), and a gravity turn falls away from the plumb line.
    // A control schedule (an optimum's) gives its launch angle from the
    // local horizontal, as the NLP's state is.
    const double w2r = models_.earth_rotation_rate * models_.earth_rotation_rate * y[kRadius];
    const double cl = std::cos(y[kLatitude]), sl = std::sin(y[kLatitude]);
    const double along_heading = -w2r * cl * sl * std::sin(y[kHeading]);
    const double tilt = std::atan2(-along_heading, models_.gravity.at(mission_.launch.altitude) - w2r * cl * cl);
    if (!mission_.schedule) y[kPath] -= tilt;
  }
  max_altitude_ = mission_.launch.altitude;
  initial_speed_ = inertial_speed(y);
  initial_kinetic_ = 0.5 * y[kMass] * initial_speed_ * initial_speed_;
  PhaseSnapshot phase_start = snapshot(0.0, y);

  FlightMode mode;
  double t = 0.0;
  double next_row = 0.0;
  const double dt_row = mission_.simulation.output_interval;
  const double t_max = mission_.simulation.max_time;
  bool burnout_recorded = false;
  auto record_burnout = [&](double time, const StateVector& state) {
    if (burnout_recorded) return;
    burnout_recorded = true;
    result_.burnout_time = time;
    result_.burnout_altitude = state[kRadius] - re_;
    result_.burnout_speed = state[kSpeed];
  };
  const bool interval_rows = options_.rows == TrajectoryRows::every_output_interval;
  auto note_extremes = [&](const Derived& d, double mass) {
    result_.max_dynamic_pressure = std::max(result_.max_dynamic_pressure, d.dynamic_pressure);
    result_.max_axial_accel_g =
        std::max(result_.max_axial_accel_g, (d.thrust * std::cos(d.thrust_angle) - d.drag) / mass / models_.constants.g0);
  };
  // Each right-hand side keeps what it derived: the step observer is called
  // at the point of the step's last right-hand side (its end slope), so its
  // maxima and counters cost no second evaluation there. Valid within one
  // segment (one flight mode).
  struct LastEvaluation {
    double t = std::numeric_limits<double>::quiet_NaN();
    StateVector y;
    Derived d{};
  } last;
  auto derived_at = [&](double time, const StateVector& state, const FlightMode& m) -> const Derived& {
    if (!(time == last.t && state.size() == last.y.size() && state == last.y)) {
      last.d = evaluate(time, state, m);
      last.t = time;
      last.y = state;
    }
    return last.d;
  };

  // The last accepted step: where a flight stopped by a model-domain error ends.
  struct AcceptedStep {
    double t = 0.0;
    StateVector y;
    FlightMode mode;
  } accepted{t, y, mode};

  log_event("liftoff", t, y);
  result_.trajectory.push_back(row(t, y, mode));
  next_row = dt_row;

  try {
    while (true) {
      const FlightMode segment_mode = mode;
      last.t = std::numeric_limits<double>::quiet_NaN();  // what was derived belongs to the last segment's mode
      RightHandSide rhs = [&, segment_mode](double time, const StateVector& state, StateVector& dy) {
        derivatives(state, derived_at(time, state, segment_mode), dy, nullptr);
      };
      StepObserver observer = [&](double t0, const StateVector& y0, const StateVector& f0, double t1,
                                  const StateVector& y1, const StateVector& f1) {
        while (next_row <= t1 && next_row > t0) {
          // q on the step's cubic (the row's interpolant), on the two
          // components it needs: the same samples whether or not rows are kept.
          auto at = [&](Eigen::Index k) { return hermite_interpolate(t0, y0, f0, t1, y1, f1, next_row, k); };
          result_.max_dynamic_pressure = std::max(result_.max_dynamic_pressure, dynamic_pressure(at(kRadius), at(kSpeed)));
          if (interval_rows) {
            // A row samples the flight; an interpolated point outside a
            // model's domain is no reason to end a flight whose steps are fine.
            try {
              result_.trajectory.push_back(row(next_row, hermite_interpolate(t0, y0, f0, t1, y1, f1, next_row), segment_mode));
            } catch (const ModelDomainError&) {
            }
          }
          next_row += dt_row;
        }
        const Derived& d = derived_at(t1, y1, segment_mode);
        accepted.t = t1;
        accepted.y = y1;
        accepted.mode = segment_mode;
        note_extremes(d, y1[kMass]);
        if (d.shock_detached) ++result_.shock_detached_steps;
        if (d.air_breathing) {
          StateVector dy;
          EnergyRates<double> e;
          derivatives(y1, d, dy, &e);
          if (e.airbreather_cycle < 0.0) ++negative_cycle_steps_;
        }
        max_altitude_ = std::max(max_altitude_, d.altitude);
      };

      // A speed cut-off already passed when its phase starts ends the phase
      // there (a burn "to orbital speed" after a stage that overshot it):
      // no crossing is left for the event to find.
      const bool cut_off_passed = !mission_.schedule && powered(mode) && vehicle_.phases[mode.phase].end.speed_above &&
                                  inertial_speed(y) >= *vehicle_.phases[mode.phase].end.speed_above;
      const IntegrationOutcome out = cut_off_passed ? IntegrationOutcome{t, y, kPhaseEnd}
                                                    : integrator_.integrate(rhs, t, y, t_max, events(mode), observer,
                                                                            result_.stats);
      t = out.t;
      y = out.y;
      if (out.event_id < 0) {
        fail(FailureReason::time_limit, t, y);
        if (result_.trajectory.back().time < t) result_.trajectory.push_back(row(t, y, mode));
        break;
      }
      note_extremes(derived_at(t, y, mode), y[kMass]);
      result_.trajectory.push_back(row(t, y, mode));

      bool finished = false;
      switch (out.event_id) {
        case kPhaseEnd: {
          const Phase& phase = vehicle_.phases[mode.phase];
          log_event(phase.name + " end", t, y);
          close_stage_entry(phase.name, phase_start, snapshot(t, y));
          const double carried_speed = inertial_speed(y);
          const double specific_energy = 0.5 * carried_speed * carried_speed +
                                         specific_potential(models_.gravity, y[kRadius] - re_, mission_.launch.altitude);
          for (std::size_t s : phase.drop_at_end) {
            const double left = remaining(s, y);
            const double dropped_mass = vehicle_.stages[s].total_inert() + left;
            // The jettisoned mass takes its kinetic energy and its share of the
            // potential integral with it: its own ledger line.
            dropped_energy_ += dropped_mass * specific_energy;
            const double carried_potential =
                dropped_mass * specific_potential(models_.gravity, y[kRadius] - re_, mission_.launch.altitude);
            dropped_potential_ += carried_potential;
            y[ledger(kPotential)] -= carried_potential;
            y[kMass] -= dropped_mass;
            result_.dropped_propellant += left;
            y[kStageBase + static_cast<Eigen::Index>(s)] = vehicle_.stages[s].total_propellant();
            dropped_[s] = true;
            log_event(vehicle_.stages[s].name + " jettison", t, y);
          }
          ++mode.phase;
          phase_start = snapshot(t, y);
          mode.phase_start_time = t;
          mode.phase_start_wing = y[kWing];
          if (mode.phase < vehicle_.phases.size()) {
            log_event(vehicle_.phases[mode.phase].name + " start", t, y);
          } else {
            bool depleted = false;
            for (std::size_t s : phase.burning) depleted |= remaining(s, y) <= 1e-6 * vehicle_.stages[s].total_propellant();
            // A last phase ended by a cut-off condition is an engine cut-off,
            // not an empty tank: a later coast failure is not "out of fuel".
            mode.cut_off = !depleted;
            log_event(depleted ? "propellant exhausted" : "engine cut-off", t, y);
            record_burnout(t, y);
          }
          break;
        }
        case kBurnoutAltitude:
          if (mode.phase < vehicle_.phases.size())
            close_stage_entry(vehicle_.phases[mode.phase].name + " (to burnout altitude)", phase_start, snapshot(t, y));
          mode.cut_off = true;
          y[kWing] = 0.0;  // thesis: wing angle zero after burnout
          log_event("burnout altitude cut-off", t, y);
          record_burnout(t, y);
          break;
        case kThrustVectorStart:
          mode.thrust_vector_active = true;
          log_event("thrust-vector altitude targeting on", t, y);
          break;
        case kOrbitalAltitude: {
          if (powered(mode))
            close_stage_entry(vehicle_.phases[mode.phase].name + " (to orbital altitude)", phase_start, snapshot(t, y));
          record_burnout(t, y);
          const std::size_t cs = vehicle_.circularisation_stage;
          const double exhaust = vehicle_.stages[cs].engine->rocket.exhaust_speed;
          const double speed_i = inertial_speed(y), path_i = inertial_path_angle(y);
          const CircularisationBurn burn =
              circularise(models_.constants.mu(), y[kRadius], speed_i, path_i, y[kMass], exhaust);
          result_.circular_speed = burn.circular_speed;
          result_.circularisation_delta_v = burn.delta_v;
          result_.circularisation_propellant = burn.propellant;
          const double available = dropped_[cs] ? 0.0 : std::max(0.0, remaining(cs, y));
          log_event("orbital altitude reached", t, y);
          if (burn.propellant > available) {
            fail(FailureReason::circularisation_propellant, t, y);
            std::ostringstream os;
            os << "; needs " << burn.propellant << " kg of " << vehicle_.stages[cs].name << " propellant, has "
               << available << " kg";
            result_.failure_message += os.str();
          } else {
            const RocketEngine& rocket = vehicle_.stages[cs].engine->rocket;
            const ImpulseLedger imp = impulse_ledger(y[kMass], speed_i, path_i, burn.circular_speed,
                                                     rocket.exhaust_speed, rocket.heating_value());
            const PhaseSnapshot before = snapshot(t, y);
            y[ledger(kFuel)] += imp.fuel;
            y[ledger(kLostWork)] += imp.lost_work;
            y[ledger(kExhaust)] += imp.exhaust;
            y[ledger(kSteering)] += imp.steering;
            y[ledger(kAccelerator)] += imp.accelerator;
            y[ledger(kDmKinetic)] += imp.propellant_to_kinetic;
            y[ledger(kDvIdeal)] += imp.ideal_delta_v;
            y[ledger(kDvSteering)] += imp.steering_delta_v;
            y[kMass] = burn.final_mass;
            y[kStageBase + static_cast<Eigen::Index>(cs)] += burn.propellant;
            if (globe()) {
              // The impulse turns the inertial velocity horizontal, its
              // direction kept; the state keeps the Earth-relative velocity.
              const LocalVelocity<double> v = inertial_velocity(planar(y), site(y), models_.earth_rotation_rate);
              const double horizontal = std::hypot(v.east, v.north);
              const double cl = std::cos(y[kLatitude]);
              result_.inclination = std::acos(std::clamp(v.east * cl / horizontal, -1.0, 1.0));
              const double east = burn.circular_speed * v.east / horizontal - models_.earth_rotation_rate * y[kRadius] * cl;
              const double north = burn.circular_speed * v.north / horizontal;
              y[kSpeed] = std::hypot(east, north);
              y[kHeading] = std::atan2(north, east);
            } else {
              y[kSpeed] = burn.circular_speed;
            }
            y[kPath] = 0.0;
            result_.final_mass = burn.final_mass;
            result_.reached_orbit = true;
            // In the field the dynamics fly (the gravity model's mu), so a
            // circular speed from another mu would show as an ellipse here.
            const ApsisAltitudes apses =
                apsis_altitudes(models_.gravity.mu(), re_, y[kRadius], inertial_speed(y), inertial_path_angle(y));
            result_.perigee_altitude = apses.perigee;
            result_.apogee_altitude = apses.apogee;
            log_event("circularisation", t, y);
            close_stage_entry("circularisation", before, snapshot(t, y));
            mode.cut_off = true;
            result_.trajectory.push_back(row(t, y, mode));
          }
          finished = true;
          break;
        }
        case kApex:
          fail(burnout_recorded && !mode.cut_off ? FailureReason::out_of_fuel : FailureReason::apex_below_orbit, t, y);
          finished = true;
          break;
        case kFailGround: fail(FailureReason::ground_impact, t, y); finished = true; break;
        case kFailNinetyPercent: fail(FailureReason::below_90_percent_of_max_altitude, t, y); finished = true; break;
        case kFailWing: fail(FailureReason::wing_angle_too_large, t, y); finished = true; break;
        case kFailBelowBurnout: fail(FailureReason::below_burnout_altitude, t, y); finished = true; break;
        case kFailPhaseMinAltitude: fail(FailureReason::below_phase_min_altitude, t, y); finished = true; break;
        case kFailBurner: fail(FailureReason::burner_overheated, t, y); finished = true; break;
        default: break;
      }
      if (finished) break;
    }
  } catch (const ModelDomainError& e) {
    result_.failure = FailureReason::model_domain;
    std::ostringstream os;
    os << e.what() << " at t = " << e.time_s() << " s";
    if (!e.state().empty()) os << " (" << e.state() << ")";
    result_.failure_message = os.str();
    // The flight ends on its last accepted step in every row mode (tune's
    // shortfall of a failed trial reads the last row).
    if (accepted.t > result_.trajectory.back().time) {
      try {
        result_.trajectory.push_back(row(accepted.t, accepted.y, accepted.mode));
      } catch (const ModelDomainError&) {
      }
    }
  }

  for (std::size_t s = 0; s < n_stages_; ++s) {
    if (dropped_[s]) continue;
    result_.attached_inert_mass += vehicle_.stages[s].total_inert();
    result_.unused_propellant += remaining(s, y);
  }
  if (result_.reached_orbit) {
    // Propellant carried into orbit unused could have been payload instead
    // (to first order): the thesis's lambda_UP, in kilograms.
    result_.payload_margin = result_.unused_propellant;
  }
  fill_energy_report(y);
  if (result_.shock_detached_steps > 0) {
    result_.warnings.push_back("oblique shock detached from the wing on " + std::to_string(result_.shock_detached_steps) +
                               " steps: consider increasing the wing area");
  }
  if (negative_cycle_steps_ > 0) {
    // Eq 54's exit speed sqrt(2 cp Tt4) expands the captured air to 0 K, so
    // near its limit speed the jet power exceeds mdot_f (H + V^2/2): the
    // cycle "loss" turns negative. A limit of the thesis model, not of the ledger.
    result_.warnings.push_back("air-breather (eq 54) returned more jet power than its fuel supplies on " +
                               std::to_string(negative_cycle_steps_) +
                               " steps: its ideal expansion to 0 K spends the captured air's enthalpy (negative cycle loss)");
  }
  if (mission_.target.orbital_altitude < models_.atmosphere.top_altitude) {
    result_.warnings.push_back("orbital altitude lies within the atmosphere");
  }
  result_.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return std::move(result_);
}

}  // namespace

SimulationResult simulate(const Mission& mission, const SimulationOptions& options) {
  if (!(mission.models.globe && mission.target.inclination)) return MissionSimulator(mission, options).run();
  // The launch azimuth that ends the flight in the target inclination: the
  // closed form (core/orbit.hpp) is exact for a vehicle that reaches orbital
  // speed over its site; the flown ascent moves the insertion point east and
  // north of it, so whole flights correct it by a secant iteration
  // (d inclination / d azimuth is near -1 for a northbound launch).
  const double target = *mission.target.inclination;
  Mission m = mission;
  m.target.inclination.reset();
  const double re = mission.models.constants.earth_radius;
  const double r0 = re + mission.launch.altitude;
  m.launch.azimuth = launch_azimuth(mission.launch.latitude, target,
                                    circular_speed(mission.models.constants.mu(), re + mission.target.orbital_altitude),
                                    mission.models.earth_rotation_rate * r0 * std::cos(mission.launch.latitude));
  if (!std::isfinite(m.launch.azimuth))
    throw ModelDomainError("no direct ascent from this latitude into this inclination", 0.0);
  // Scheduled controls fly as given: no search.
  if (mission.schedule) return MissionSimulator(m, options).run();
  const SimulationOptions summary_only{TrajectoryRows::events_only};
  auto miss = [&](double azimuth) {
    m.launch.azimuth = azimuth;
    const SimulationResult r = MissionSimulator(m, summary_only).run();
    return r.reached_orbit ? r.inclination - target : std::numeric_limits<double>::quiet_NaN();
  };
  constexpr double kInclinationTolerance = 1e-9;  // rad, 2e-4 arc seconds
  double a0 = m.launch.azimuth, f0 = miss(a0);
  double best = a0, best_miss = f0;
  if (std::isfinite(f0) && std::abs(f0) > kInclinationTolerance) {
    double a1 = a0 + f0, f1 = miss(a1);
    for (int k = 0; k < 12 && std::isfinite(f1); ++k) {
      if (std::abs(f1) < std::abs(best_miss)) best = a1, best_miss = f1;
      if (std::abs(f1) <= kInclinationTolerance || f1 == f0) break;
      const double a2 = a1 - f1 * (a1 - a0) / (f1 - f0);
      a0 = a1, f0 = f1, a1 = a2, f1 = miss(a2);
    }
  }
  m.launch.azimuth = best;
  SimulationResult r = MissionSimulator(m, options).run();
  if (r.reached_orbit && std::abs(r.inclination - target) > 1e-5) {
    r.warnings.push_back("the flown ascent ends in inclination " + std::to_string(r.inclination * kRadToDeg) +
                         " deg, not the target " + std::to_string(target * kRadToDeg) +
                         " deg: no launch azimuth of this guidance reaches it (a target near the site's latitude, or "
                         "flights that fail near it)");
  }
  return r;
}

TrajectoryRow trajectory_at(const std::vector<TrajectoryRow>& rows, double t) {
  if (rows.empty()) return {};
  if (t <= rows.front().time) return rows.front();
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].time >= t) {
      const TrajectoryRow& a = rows[i - 1];
      const TrajectoryRow& b = rows[i];
      const double w = b.time > a.time ? (t - a.time) / (b.time - a.time) : 1.0;
      auto mix = [w](double u, double v) { return u + w * (v - u); };
      TrajectoryRow r = a;
      r.time = t;
      r.downrange = mix(a.downrange, b.downrange);
      r.altitude = mix(a.altitude, b.altitude);
      r.speed = mix(a.speed, b.speed);
      r.flight_path_angle = mix(a.flight_path_angle, b.flight_path_angle);
      r.mass = mix(a.mass, b.mass);
      r.inertial_speed = mix(a.inertial_speed, b.inertial_speed);
      r.latitude = mix(a.latitude, b.latitude);
      r.longitude = mix(a.longitude, b.longitude);
      r.heading = mix(a.heading, b.heading);
      return r;
    }
  }
  return rows.back();
}

}  // namespace ascentopt::core
