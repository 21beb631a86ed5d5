#pragma once
// The optimal ascent: a mission's point-mass dynamics and energy ledger as a
// multi-phase collocation model (maximise the final mass in orbit), built
// from the same templated core models the simulator flies, in their smooth
// variants (C1 atmosphere, blended body-drag regime switch).
#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <ranges>
#include <string>
#include <utility>
#include <vector>

#include "core/aero.hpp"
#include "core/dynamics.hpp"
#include "core/energy.hpp"
#include "core/engine_flows.hpp"
#include "core/mission.hpp"
#include "core/simulate.hpp"
#include "optim/collocation.hpp"
#include "optim/ipopt_solver.hpp"
#include "optim/mesh_refinement.hpp"
#include "problems/common/config_reader.hpp"

namespace ascentopt::problems {

// impulsive: eqs 77-79's impulse of the circularisation stage at the end;
// circular: reach the circular orbit on the phases' own burns; finite_burn:
// as circular, with a coast and the circularisation stage's own burn
// closing the ascent.
enum class TerminalCondition { impulsive, circular, finite_burn };

// What the ascent maximises (`optimize.objective`): the mass in orbit of the
// configured vehicle (everything that reaches the target orbit: payload,
// attached stages, their unburned propellant), or the payload it can carry
// there (the liftoff mass follows the payload; the stages are fixed).
// Or the lightest vehicle for the configured payload (liftoff_mass): every
// rocket stage's loaded mass scaled by one factor, inert fractions fixed.
enum class AscentObjective { final_mass, payload, liftoff_mass };

// `optimize.design:` the staging as NLP variables: each named stage's
// propellant load (all its units together) within bounds, its inert mass
// fixed or a fixed fraction of its loaded mass, the liftoff mass fixed
// (the loads trade against each other) or free.
struct DesignStage {
  std::string name;
  double min_propellant = 0.0, max_propellant = 0.0;  // kg
};
struct DesignSettings {
  std::vector<DesignStage> stages;  // empty: the vehicle as configured
  bool inert_fraction = true;       // false: the inert masses stay as configured
  bool liftoff_fixed = true;
};

// The mission's optimize section: the shared transcription, mesh and Ipopt
// settings (optim::OcpSolveSettings: 20 intervals per phase, three solves,
// every interval of a phase doubled up to 320) and the ascent's own bounds.
struct OptimizeSettings : optim::OcpSolveSettings {
  double max_thrust_angle = 0.5;       // rad
  double min_wing_angle = 0.0, max_wing_angle = 0.0;  // rad; [0, 0] keeps the wing at zero incidence
  double max_dynamic_pressure = 1e20;  // Pa
  double max_axial_accel_g = 1e20;
  double max_q_alpha = 1e20;           // Pa rad, |q alpha| (AscentModel::path c[3])
  // rad/s; infinite: none (optim::PhaseSpec::u_rate_max)
  double max_thrust_angle_rate = std::numeric_limits<double>::infinity();
  double max_wing_rate = std::numeric_limits<double>::infinity();
  double max_coast = 1000.0;           // s, the coast to the orbit after the last burn
  double max_altitude = 2.0e6;         // m, a ceiling on the whole ascent (no lofting above it)
  // Air-breathing legs: Tt0/Tt4 at most this. At the burner limit eq 54
  // still gives thrust (the free stream's static enthalpy) for no fuel, so a
  // leg flown on it is a free-energy cruise whose length the optimum cannot
  // fix; a margin keeps each second of it costing fuel.
  double max_inlet_temperature_ratio = 1.0;
  // kg per rad^2 of the integral of (du/dtau)^2 over each phase's normalised
  // time, for the thrust and wing angles (optim::PhaseSpec::control_smoothing).
  double control_smoothing = 0.0;
  // Half-width (in Mach number) of the C1 blends across the aerodynamic
  // regime edges inside the NLP (core::AeroOptions::regime_blend). The
  // re-simulation flies the thesis's switches: a vehicle that crosses the
  // transonic bands at several g feels the difference.
  double mach_blend = 0.1;
  // A vertical rise opens the first burn: the flight-path dynamics are
  // singular at the launch speed (dgamma/dt ~ g/V), so the pitch-over starts
  // from a vertical climb at a few tens of m/s, as real ascents do.
  double vertical_rise = 10.0;         // s
  // The ledger's lost work and propellant-fraction states (nothing in the
  // NLP reads them) integrated after the solve by the transcription's rule
  // (optim::OcpSpec::passengers), or carried as NLP variables and rows.
  // The same answer; the smaller NLP takes fewer and cheaper iterations on
  // most missions, but its solve takes another path through Ipopt.
  bool ledger_after_solve = true;
  TerminalCondition terminal = TerminalCondition::impulsive;
  AscentObjective objective = AscentObjective::final_mass;
  double max_payload = 0.0;  // kg, the payload objective's upper bound; 0: the configured liftoff mass
  DesignSettings design;
  // kg of the circularisation stage's propellant the NLP's burns leave for
  // the re-flight's residual impulse; < 0: 0.1 % of its load with the
  // payload and liftoff-mass objectives (which burn it dry), 0 with final_mass.
  double circularisation_reserve = -1.0;
};

// One NLP phase: which engines burn (per-group flows), aerodynamic body
// factor, and how its duration may vary.
struct AscentPhase {
  std::string name;
  struct Rocket {
    double mass_flow, exhaust_speed, accelerator_efficiency;  // mass_flow: the stage's, all its engines
    // A throttleable stage (slot >= 0) flies at the phase's throttle u[2]
    // and books its propellant on the variable-flow state z[9 + slot]; a
    // fixed-thrust one burns at mass_flow (its propellant follows from the
    // durations).
    int slot = -1;
    core::AcceleratorEnergy accelerator_energy = core::AcceleratorEnergy::second_law;
    bool throttled() const { return slot >= 0; }
    template <class T>
    T throttle(const T* u) const { return throttled() ? u[2] : T(1.0); }
    // As the engine-flow builder takes it: one group whose flow is the stage's.
    template <class T>
    core::RocketBurn<T> burn(const T* u) const {
      return {1.0, mass_flow, exhaust_speed, accelerator_efficiency, throttle(u), slot, accelerator_energy};
    }
  };
  std::vector<Rocket> rockets;
  // Air-breathers (eq 54): thrust and fuel flow follow the air state, so the
  // phase's mass rate is not constant; the fuel they burn is a
  // variable-flow state too (slot).
  std::vector<core::AirBreatherBurn> airbreathers;
  double body_factor = 1.0;  // eq 65 while an air-breather burns
};

// What the collocation model carries beside its state layout: the models,
// the vehicle, the phases and the terminal's constants.
struct AscentModelParameters {
  core::Models models;
  core::Vehicle vehicle;
  std::vector<AscentPhase> phases;
  double earth_radius = 6378137.0, mu = 3.98e14;
  double orbit_radius = 0.0;
  double circularisation_exhaust_speed = 3000.0;
  // What must remain after the circularisation burn: mass_floor +
  // floor_per_final_mass * z[3] (with a stage kept into orbit whose unburned
  // propellant the circularisation cannot use: the final mass less what the
  // circularisation stage has left, -mass_floor), plus the payload when it
  // is a variable (OcpSpec::terminal_per_initial_state).
  double mass_floor = 0.0;
  double floor_per_final_mass = 0.0;
  TerminalCondition terminal_condition = TerminalCondition::impulsive;
  // The objective is on the first point (the payload or the liftoff mass,
  // OcpSpec::objective_per_initial_state), not the mass in orbit.
  bool first_point_objective = false;
  // Once the orbit can be reached without the circularisation burn the final
  // mass saturates and the optimum is a flat manifold; this tie-breaker
  // (1e-4 kg per kg of propellant burned) picks the solution that burns least.
  // The same holds for a coast along the circular orbit; a second tie-breaker
  // (1e-3 kg per radian of range) prefers the earliest insertion.
  double propellant_tiebreak = 0.0;  // kg per GJ of fuel energy
  double range_tiebreak = 1e-3;      // kg per rad
  // The globe model (AscentGlobeModel): the Earth's rotation rate (rad/s)
  // and the target inclination's cosine (terminal row psi[4]).
  double earth_rotation_rate = 0.0;
  double target_cos_inclination = 0.0;
};

// Collocation model: x = (h, V, gamma, m), q = (range angle, fuel energy GJ,
// lost work GJ, dm_KE, dm_PE, and per variable-flow stage (an air-breather
// or a throttleable rocket, kVariableFlowSlots of them) the propellant it
// burned since its stage was last dropped, kg), u = (thrust angle, wing
// angle, throttle: the fraction of the rated mass flow of the phase's
// throttleable rockets, 1 where none burns), c = (q_dyn, axial
// acceleration in g, inlet total temperature over the burner exit
// temperature while an air-breather burns, q times the angle of attack:
// the wing angle on a winged vehicle, else the thrust angle, the body being
// aligned with its engines), psi = (h - h_orbit, V - V_circ,
// gamma, final mass above the floor).
//
// Globe (the globe model, `models.earth: rotating`): x gains the latitude
// and the heading (rad, from east toward north; the longitude does not
// enter the dynamics), V and gamma are relative to the turning Earth (the
// airspeed, as the simulator's), the powered phases hold the launch plane
// with the side force core::globe_thrust gives (so the first heading is the
// launch azimuth's), the ledger is the inertial one (core::inertial_ledger),
// and psi is (h - h_orbit, V_inertial - V_circ, gamma_inertial, final mass
// above the floor, cos(inclination) - cos(target)).
template <bool Globe>
struct AscentModelT : AscentModelParameters {
  // One variable-flow stage per vehicle. A second state, even unused, made
  // delta2 2.1 and apollo11 3 times slower (more iterations and a costlier
  // factorisation); vehicles with two such stages need the model templated
  // on the count.
  static constexpr int kVariableFlowSlots = 1;
  static constexpr int NX = Globe ? 6 : 4, NQ = 5 + kVariableFlowSlots, NU = 3, NC = 4, NT = Globe ? 5 : 4;
  static constexpr int kLatitude = 4, kHeading = 5;  // z indices, globe only
  // z indices of the quadratures
  static constexpr int kRange = NX, kFuel = NX + 1, kLostWork = NX + 2, kDmKinetic = NX + 3, kDmPotential = NX + 4;
  static constexpr int kFirstSlotState = NX + 5;  // z index of slot 0
  // The NLP bounds Tt0/Tt4 itself (path constraint c[2]).
  static constexpr auto kExtend = core::AirBreatherEngine::PastBurnerLimit::extend;

  AscentModelT() = default;
  explicit AscentModelT(const AscentModelParameters& p) : AscentModelParameters(p) {}

  // The engines of a phase at (h, V) = x[0], x[1] under the throttle u[2].
  template <class T>
  core::EngineFlows<T, 9> engines(const AscentPhase& ph, const core::AtmosphereState<T>& atm, const T* x,
                                  const T* u) const {
    const T mach = ph.airbreathers.empty() ? T(0.0)
                                           : x[1] / models.atmosphere.speed_of_sound(atm.temperature, models.aero.gamma);
    return core::engine_flows<9>(ph.rockets | std::views::transform([u](const AscentPhase::Rocket& r) { return r.burn(u); }),
                                 ph.airbreathers, atm, x[1], mach, models.aero.gamma, kExtend);  // 8 rockets, one air-breather
  }

  template <class T>
  void rates(int phase, const T* x, const T* u, T* dx, T* dq) const {
    const AscentPhase& ph = phases[static_cast<std::size_t>(phase)];
    const T& h = x[0];
    const T& speed = x[1];
    const T& path = x[2];
    const T& mass = x[3];
    const core::AtmosphereState<T> atm = models.atmosphere.at(h);
    const T g = models.gravity.at(h);
    const core::EngineFlows<T, 9> flows = engines(ph, atm, x, u);
    const core::AeroForces<T> aero = core::aero_forces(atm, speed, u[1], vehicle.geometry, ph.body_factor, models.aero);
    const core::PlanarState<T> s{T(earth_radius) + h, T(0.0), speed, path, mass};
    core::EnergyRates<T> e;
    core::PlanarState<T> d;
    if constexpr (Globe) {
      const core::GlobeState<T> site{x[kLatitude], T(0.0), x[kHeading]};
      const double omega = earth_rotation_rate;
      const core::GlobeThrust<T> split = core::globe_thrust(s, site, flows.thrust, omega);
      const core::PlanarForces<T> f{split.in_plane, u[0], aero.lift, aero.drag, g, -flows.mass_flow};
      d = core::planar_rhs(s, f, models.earth, earth_radius);
      const core::GlobeRates<T> gr = core::globe_rates(s, site, split.side_force, split.holds_plane, omega);
      d.speed += gr.speed_rotation;
      d.flight_path_angle += gr.path_rotation;
      dx[kLatitude] = gr.latitude;
      dx[kHeading] = gr.heading;
      const core::InertialLedger<T> l =
          core::inertial_ledger(s, site, d.radius, flows.thrust, u[0], split, aero.lift, aero.drag, g, omega);
      e = core::energy_rates_cos(mass, l.speed, d.radius, l.speed_rate, g, l.cos_thrust_angle, l.drag, flows);
    } else {
      const core::PlanarForces<T> f{flows.thrust, u[0], aero.lift, aero.drag, g, -flows.mass_flow};
      d = core::planar_rhs(s, f, models.earth, earth_radius);
      e = core::energy_rates(mass, speed, d.radius, d.speed, g, u[0], aero.drag, flows);
    }
    dx[0] = d.radius;
    dx[1] = d.speed;
    dx[2] = d.flight_path_angle;
    dx[3] = d.mass;
    // Energies in GJ: in joules (~1e12) their defects would carry round-off
    // larger than any absolute constraint tolerance.
    dq[0] = d.range_angle;
    dq[1] = e.fuel_power * 1e-9;
    dq[2] = e.lost_work_rate * 1e-9;
    dq[3] = e.propellant_to_kinetic;
    dq[4] = e.propellant_to_potential;
    for (int k = 0; k < kVariableFlowSlots; ++k) dq[5 + k] = flows.slot_flow(k);
  }

  template <class T>
  void path(int phase, const T* x, const T* u, T* c) const {
    using std::cos;
    const AscentPhase& ph = phases[static_cast<std::size_t>(phase)];
    const core::AtmosphereState<T> atm = models.atmosphere.at(x[0]);
    const core::AeroForces<T> aero = core::aero_forces(atm, x[1], u[1], vehicle.geometry, ph.body_factor, models.aero);
    const core::EngineFlows<T, 9> flows = engines(ph, atm, x, u);
    c[0] = aero.dynamic_pressure;
    c[1] = (flows.thrust * cos(u[0]) - aero.drag) / x[3] / models.constants.g0;
    // Past Tt0 = Tt4 the burner can add no heat and eq 54 gives no thrust:
    // the flight stays where the engine works.
    c[2] = flows.air_breathing ? flows.inlet_total_temperature / flows.burner_exit_temperature : T(0.0);
    c[3] = aero.dynamic_pressure * (vehicle.geometry.wing_area > 0.0 ? u[1] : u[0]);
  }

  template <class T>
  T circular_speed(const T& h) const {
    using std::sqrt;
    return sqrt(mu / (T(earth_radius) + h));
  }
  // The inertial velocity at a point: (up, east, north), m/s; the planar
  // model's is its (up, horizontal, 0).
  template <class T>
  core::LocalVelocity<T> inertial_velocity(const T* z) const {
    using std::cos;
    using std::sin;
    if constexpr (Globe) {
      const core::PlanarState<T> s{T(earth_radius) + z[0], T(0.0), z[1], z[2], z[3]};
      return core::inertial_velocity(s, core::GlobeState<T>{z[kLatitude], T(0.0), z[kHeading]}, earth_rotation_rate);
    } else {
      return {z[1] * sin(z[2]), z[1] * cos(z[2]), T(0.0)};
    }
  }
  // The inertial speed and flight-path angle (the planar model's are z[1], z[2]).
  template <class T>
  std::pair<T, T> inertial_speed_and_path(const T* z) const {
    using std::atan2;
    using std::sqrt;
    if constexpr (Globe) {
      const core::LocalVelocity<T> v = inertial_velocity(z);
      const T horizontal = sqrt(v.east * v.east + v.north * v.north);
      return {sqrt(horizontal * horizontal + v.up * v.up), atan2(v.up, horizontal)};
    } else {
      return {z[1], z[2]};
    }
  }
  // cos(inclination) of the orbit through the point (the impulsive
  // circularisation keeps the horizontal direction, so also after it).
  template <class T>
  T cos_inclination(const T* z) const {
    using std::cos;
    using std::sqrt;
    const core::LocalVelocity<T> v = inertial_velocity(z);
    if constexpr (Globe) return cos(z[kLatitude]) * v.east / sqrt(v.east * v.east + v.north * v.north);
    else return T(1.0);
  }
  // Eq 78: the impulse that turns (V, gamma), inertial, into the circular velocity.
  template <class T>
  T circularisation_delta_v(const T* z) const {
    using std::cos;
    using std::sqrt;
    const T vc = circular_speed(z[0]);
    const auto [v, gamma] = inertial_speed_and_path(z);
    return sqrt(vc * vc + v * v - 2.0 * vc * v * cos(gamma) + 1e-6);
  }
  template <class T>
  T mass_in_orbit(const T* z) const {
    using std::exp;
    if (terminal_condition != TerminalCondition::impulsive) return z[3];
    return z[3] * exp(-circularisation_delta_v(z) / circularisation_exhaust_speed);  // eq 79
  }
  template <class T>
  void terminal(const T* z, T* psi) const {
    const auto [v, gamma] = inertial_speed_and_path(z);
    psi[0] = z[0] + earth_radius - orbit_radius;
    psi[1] = v - circular_speed(z[0]);
    psi[2] = gamma;
    psi[3] = mass_in_orbit(z) - mass_floor - floor_per_final_mass * z[3];
    if constexpr (Globe) psi[4] = cos_inclination(z) - target_cos_inclination;
  }
  template <class T>
  T objective(const T* z) const {
    const T tiebreaks = propellant_tiebreak * z[kFuel] + range_tiebreak * z[kRange];
    return first_point_objective ? T(0.0) - tiebreaks : mass_in_orbit(z) - tiebreaks;
  }
};
using AscentModel = AscentModelT<false>;
using AscentGlobeModel = AscentModelT<true>;

struct OptimizeResult {
  optim::SolveResult solver;
  int mesh_iterations = 0;
  std::vector<int> iterations_per_mesh;  // Ipopt iterations of each solve
  std::vector<int> intervals;            // final mesh, per phase
  int points = 0;                        // collocation points or shooting nodes of the final mesh
  double final_mass = 0.0;               // mass in orbit, from the NLP (payload, attached stages, their propellant)
  double hand_tuned_final_mass = 0.0;    // the file's own flight, the same definition (0: it does not reach the orbit)
  AscentObjective objective = AscentObjective::final_mass;
  double payload = 0.0;                  // kg the optimum carries: the configured payload, or the payload objective's optimum
  double hand_tuned_payload_capability = 0.0;  // the payload objective: the hand-tuned guidance's (problems::simulated_payload_capability)
  // Stages the phase plan drops after the last burn that the optimum keeps
  // into orbit instead (their unburned propellant and inert mass are in
  // final_mass; the re-simulation keeps them too).
  std::vector<std::string> kept_stages;
  double dropped_propellant = 0.0;       // kg thrown away unburned with dropped stages
  // optimize.design: the optimum's stages (the configured vehicle otherwise),
  // and the vehicle it re-flew.
  struct DesignedStage {
    std::string name;
    double propellant = 0.0, inert = 0.0;  // kg, all units
    double configured_propellant = 0.0, configured_inert = 0.0;
  };
  std::vector<DesignedStage> design;
  double liftoff_mass = 0.0;             // kg, the optimum's
  double liftoff_scale = 1.0;            // objective liftoff_mass: the stages' loaded masses over the configured
  // The optimum is below the hand-tuned flight of the same file on the same
  // definition (mass in orbit, or payload) by more than the NLP's model
  // error: not an optimum (optimize exits 1).
  bool below_hand_tuned = false;
  // terminal circular failed (or ended below the hand-tuned flight) with the
  // circularisation stage unfired; this is the solve with its finite burn.
  bool finite_burn_fallback = false;
  std::vector<optim::PhaseTrajectory> trajectory;
  std::vector<std::string> phase_names;
  core::SimulationResult resimulation;   // the optimal controls flown with the exact models
  double resim_altitude_error = 0.0, resim_speed_error = 0.0, resim_mass_difference = 0.0;
  core::LambdaBreakdown lambda;          // from the NLP's ledger states
  double max_defect_error = 0.0;
  double total_seconds = 0.0;
  // The globe model (AscentGlobeModel): the launch azimuth the optimum
  // flies (rad from north, its first heading), the orbit's inclination (rad),
  // and per phase and point the latitude and heading states (rad; the
  // trajectory's states are the planar model's, these beside them).
  bool globe = false;
  double launch_azimuth = std::numeric_limits<double>::quiet_NaN();
  double inclination = std::numeric_limits<double>::quiet_NaN();
  double hand_tuned_launch_azimuth = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::vector<std::array<double, 2>>> site;
  double attached_inert_mass = 0.0;      // kg: stages the phase plan never drops, in orbit with the payload
  std::string transcription;             // optim::transcription_name of the solve
};

// Reads the mission's `optimize:` section (defaults when absent); errors are
// ConfigError with the key path.
// The `optimize:` section of a parsed mission file, or of a file by its path.
OptimizeSettings load_optimize_settings(ConfigReader& file);
OptimizeSettings load_optimize_settings(const std::string& path);

// The `solver` block of an optimum's summary.json (problems::solver_json).
nlohmann::json optimum_solver_json(const OptimizeResult& result, const OptimizeSettings& settings);

// The first-mesh NLP of a mission seeded with its hand-tuned flight, for
// derivative checks and inspection. The NLP refers to the model it owns.
template <class Model>
struct AscentNlpOf {
  Model model;
  std::unique_ptr<optim::Collocation<Model>> nlp;
};
using AscentNlp = AscentNlpOf<AscentModel>;
std::unique_ptr<AscentNlp> build_ascent_nlp(const core::Mission& mission, const OptimizeSettings& settings);
// The same for a globe-model mission (models.earth: rotating).
std::unique_ptr<AscentNlpOf<AscentGlobeModel>> build_ascent_globe_nlp(const core::Mission& mission,
                                                                      const OptimizeSettings& settings);

// An earlier solution to start from (`optimize --warm DIR`): the NLP's
// phases as written to DIR/solution.json.
struct WarmStart {
  std::string source;                     // the file, for messages
  // The transcription that wrote it: the same one starts on its mesh
  // (intervals taken from the points' tau) instead of the settings' first.
  std::string transcription;
  // The NLP's last iterate and multipliers: on the same mesh Ipopt starts
  // from them, primal and dual (optim::PrimalDualStart).
  std::optional<optim::PrimalDualStart> point;
  bool mesh_reused = false;  // set by optimize_ascent when the solve starts on this solution's mesh
  std::vector<std::string> phase_names;
  std::vector<optim::PhaseTrajectory> phases;
  // A globe-model solution's latitude and heading per phase and point
  // (OptimizeResult::site); empty for a planar one.
  std::vector<std::vector<std::array<double, 2>>> site;
};
// The solution file of a result: phase names, durations, and the states and
// controls at the collocation points (or shooting nodes).
nlohmann::json solution_json(const OptimizeResult& result);
// Reads DIR/solution.json; a missing, unreadable or malformed file is a
// ConfigError naming the file and the JSON path.
WarmStart load_warm_start(const std::string& dir);
// The same from solution_json's document (a study's neighbour); source names it in messages.
WarmStart warm_start_from_json(const nlohmann::json& solution, const std::string& source);

// Builds the model from the mission, seeds it with the hand-tuned
// simulation (or the warm start, whose phases must be this mission's),
// solves with mesh refinement and re-simulates the optimum. With the
// circular terminal, a solve that fails or ends below the hand-tuned flight
// is solved again with the circularisation stage's finite burn
// (OptimizeResult::finite_burn_fallback).
OptimizeResult optimize_ascent(const core::Mission& mission, const OptimizeSettings& settings,
                               const WarmStart* warm = nullptr);

// The largest payload the mission's own guidance (the file's launch angle,
// cut-off and targets, unchanged) carries to the orbit, the liftoff mass
// following the payload: bisection to 0.01 kg between a payload that
// reaches the orbit and one that does not (0 when even no payload fails).
double simulated_payload_capability(const core::Mission& mission);

}  // namespace ascentopt::problems
