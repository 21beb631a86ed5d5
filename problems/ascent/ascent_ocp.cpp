#include "problems/ascent/ascent_ocp.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "optim/shooting.hpp"
#include "problems/common/config_reader.hpp"
#include "problems/common/outputs.hpp"
#include "problems/common/optimize_section.hpp"
#include "problems/common/staging.hpp"

namespace ascentopt::problems {

namespace {

constexpr double kInf = 1e20;  // Ipopt's "no bound"
// The liftoff-mass objective's scale of every stage's loaded mass.
constexpr double kMinLiftoffScale = 0.2, kMaxLiftoffScale = 5.0;
using Model = AscentModel;
using Nlp = optim::Collocation<Model>;
constexpr int NZ = Model::NX + Model::NQ;

// A mass or duration that the design variables move: c + a . p, p the
// stages' propellant loads (optimize.design); a is empty-sized zero when
// there is no design.
struct Affine {
  double c = 0.0;
  Eigen::VectorXd a;
  Affine() = default;
  Affine(double value, int np) : c(value), a(Eigen::VectorXd::Zero(np)) {}
  bool constant() const { return a.size() == 0 || a.isZero(0.0); }
  double at(const Eigen::VectorXd& p) const { return p.size() ? c + a.dot(p) : c; }
  Affine& operator+=(const Affine& o) { c += o.c; a += o.a; return *this; }
  Affine& operator-=(const Affine& o) { c -= o.c; a -= o.a; return *this; }
  friend Affine operator+(Affine x, const Affine& y) { return x += y; }
  friend Affine operator-(Affine x, const Affine& y) { return x -= y; }
  friend Affine operator*(double k, Affine x) { x.c *= k; x.a *= k; return x; }
  // (x * k and x / k round the constant part as the plain arithmetic did.)
  friend Affine operator*(Affine x, double k) { x.c *= k; x.a *= k; return x; }
  friend Affine operator/(Affine x, double k) { x.c /= k; x.a /= k; return x; }
};

struct Built {
  Model model;
  optim::OcpSpec spec;
  std::vector<double> hand_start, hand_end;  // hand-tuned phase windows for the guess
  bool rise_phase = false;                   // NLP phase 0 is the vertical rise of vehicle phase 0
  // The variable-flow states at each NLP phase's start in the hand-tuned
  // flight, for the guess.
  std::vector<std::array<double, Model::kVariableFlowSlots>> slot_at_start;
  std::vector<std::size_t> kept;  // stages the plan drops after the last burn, kept into orbit
  std::vector<Affine> used_fixed;  // per stage, kg burned in fixed-length phases
  // optimize.design (or the liftoff-mass objective's one scale of every
  // stage): per stage its parameter (-1: none) and the kg of propellant and
  // of inert mass per unit of it (inert 0: stays as configured).
  std::vector<int> design_index;
  std::vector<double> propellant_per_unit, inert_per_unit;
  Eigen::VectorXd solved_parameters;  // the last solve's design variables
  bool circ_burn_fixed = true;     // the circularisation stage burned only in fixed-length phases
  bool finite_circularisation = false;  // terminal finite_burn: a coast and the circularisation stage's burn close the ascent
  double stage_mass = 0.0;        // kg, the liftoff mass less the payload
  // The stages' propellant, fixed-flow burns and drops, for the propellant
  // dropped stages carry off unburned (a variable-flow stage: its state at
  // the drop); one entry per vehicle stage.
  StageLedger stages;
  double attached_inert = 0.0;  // kg, the stages still attached at the orbit
};

constexpr int kSlots = Model::kVariableFlowSlots;
constexpr int kSlot0 = Model::kFirstSlotState;


// Phase windows of the hand-tuned run, from its "<phase> start/end" events.
void hand_tuned_windows(const core::Mission& m, const core::SimulationResult& sim, Built& b) {
  const std::size_t np = m.vehicle.phases.size();
  double t = 0.0;
  for (std::size_t p = 0; p < np; ++p) {
    const std::string& name = m.vehicle.phases[p].name;
    double start = t, end = -1.0;
    for (const auto& e : sim.events) {
      if (e.name == name + " start") start = e.time;
      if (e.name == name + " end") end = e.time;
    }
    if (end < 0.0) {  // reached orbit (or failed) during this phase
      end = sim.events.empty() ? start + b.spec.phases[p].duration_guess : sim.events.back().time;
    }
    b.hand_start.push_back(start);
    b.hand_end.push_back(std::max(end, start));
    t = b.hand_end.back();
  }
  const double orbit_time = sim.events.empty() ? t : sim.events.back().time;
  if (b.finite_circularisation) {
    // The hand-tuned flight circularises with an impulse at the orbital
    // altitude: the guess coasts there and starts a short burn.
    b.hand_start.push_back(t);
    b.hand_end.push_back(std::max(orbit_time, t + 1.0));
    t = b.hand_end.back();
    b.hand_start.push_back(t);
    b.hand_end.push_back(t + 5.0);
    t = b.hand_end.back();
  }
  b.hand_start.push_back(t);
  b.hand_end.push_back(std::max(orbit_time, t + 1.0));
  if (b.rise_phase) {
    const double rise = b.spec.phases.front().duration_lo;
    b.hand_start.insert(b.hand_start.begin() + 1, rise);
    b.hand_end.insert(b.hand_end.begin(), rise);
  }
}

void hand_tuned_slot_starts(Built& b, const core::SimulationResult& sim);

Built build(const core::Mission& mission, const OptimizeSettings& st, const core::SimulationResult& hand) {
  Built b;
  Model& model = b.model;
  model.models = mission.models;
  model.models.atmosphere.smooth = true;  // C1 inside the NLP
  model.models.aero.regime_blend = st.mach_blend;
  model.vehicle = mission.vehicle;
  // A wing held at zero incidence gives no lift and (eq 59's zero-incidence
  // rule) no drag: leave it out rather than carry its round-off.
  if (st.min_wing_angle == 0.0 && st.max_wing_angle == 0.0) model.vehicle.geometry.wing_area = 0.0;
  model.earth_radius = mission.models.constants.earth_radius;
  model.mu = mission.models.constants.mu();
  model.orbit_radius = model.earth_radius + mission.target.orbital_altitude;
  model.terminal_condition = st.terminal;
  const core::Vehicle& v = mission.vehicle;
  const core::Stage& circ = v.stages[v.circularisation_stage];
  model.circularisation_exhaust_speed = circ.engine->rocket.exhaust_speed;
  model.propellant_tiebreak = 1e-4 / circ.engine->rocket.heating_value() * 1e9;

  const std::size_t np = v.phases.size();
  // The circularisation stage's propellant that no burn of the NLP may use:
  // the re-flight of the optimal controls ends a few hundred metres and
  // tenths of m/s off the orbit and closes it with a residual impulse.
  // By default only where the objective burns it dry (payload, liftoff mass):
  // a mass-in-orbit optimum keeps what it does not need anyway.
  const double circularisation_reserve =
      st.circularisation_reserve >= 0.0                  ? st.circularisation_reserve
      : st.objective == AscentObjective::final_mass ? 0.0
                                                    : 1e-3 * circ.total_propellant();
  std::vector<int> free_phase(v.stages.size(), -1);
  std::vector<bool> burned(v.stages.size(), false);
  // The design variables: per listed stage its propellant load; for the
  // liftoff-mass objective one scale of every rocket stage's loaded mass.
  const bool liftoff_objective = st.objective == AscentObjective::liftoff_mass;
  const int npar = liftoff_objective ? 1 : static_cast<int>(st.design.stages.size());
  std::vector<int>& design_index = b.design_index;
  design_index.assign(v.stages.size(), -1);
  b.propellant_per_unit.assign(v.stages.size(), 0.0);
  b.inert_per_unit.assign(v.stages.size(), 0.0);
  Eigen::VectorXd p_nominal(npar), p_lo(npar), p_hi(npar);
  if (liftoff_objective) {
    if (!st.design.stages.empty())
      throw UnsupportedMission("optimize.design", "optimize: objective liftoff_mass scales every stage; design: is for a split");
    p_nominal[0] = 1.0;
    p_lo[0] = kMinLiftoffScale;
    p_hi[0] = kMaxLiftoffScale;
    for (std::size_t s = 0; s < v.stages.size(); ++s) {
      const core::Stage& stage = v.stages[s];
      if (!(stage.total_propellant() > 0.0)) continue;  // interstages and fairings keep their mass
      if (!stage.engine || stage.engine->kind != core::EngineKind::rocket || stage.engine->rocket.throttleable())
        throw UnsupportedMission(fmt::format("vehicle.stages[{}]", s), "optimize: objective liftoff_mass scales fixed-thrust "
                                 "rocket stages; '" + stage.name + "' is not one (a variable-flow stage's load bounds a state)");
      design_index[s] = 0;
      b.propellant_per_unit[s] = stage.total_propellant();
      b.inert_per_unit[s] = stage.total_inert();
    }
  }
  for (int j = 0; j < (liftoff_objective ? 0 : npar); ++j) {
    const DesignStage& ds = st.design.stages[static_cast<std::size_t>(j)];
    std::size_t s = 0;
    while (s < v.stages.size() && v.stages[s].name != ds.name) ++s;
    if (s == v.stages.size())
      throw UnsupportedMission(fmt::format("optimize.design.stages[{}].stage", j), "optimize: no stage named '" + ds.name + "'");
    const core::Stage& stage = v.stages[s];
    if (!stage.engine || stage.engine->kind != core::EngineKind::rocket || stage.engine->rocket.throttleable() ||
        !(stage.total_propellant() > 0.0))
      throw UnsupportedMission(fmt::format("optimize.design.stages[{}].stage", j),
                               "optimize.design: stage '" + ds.name + "' must be a fixed-thrust rocket stage with propellant "
                               "(a variable-flow stage's load bounds a state)");
    design_index[s] = j;
    b.propellant_per_unit[s] = 1.0;
    b.inert_per_unit[s] = st.design.inert_fraction ? stage.total_inert() / stage.total_propellant() : 0.0;
    p_nominal[j] = stage.total_propellant();
    p_lo[j] = ds.min_propellant;
    p_hi[j] = ds.max_propellant;
  }
  auto constant = [npar](double value) { return Affine(value, npar); };
  auto propellant = [&](std::size_t s) {
    Affine x = constant(design_index[s] >= 0 ? 0.0 : v.stages[s].total_propellant());
    if (design_index[s] >= 0) x.a[design_index[s]] = b.propellant_per_unit[s];
    return x;
  };
  auto inert = [&](std::size_t s) {
    const int j = design_index[s];
    const bool scaled = j >= 0 && b.inert_per_unit[s] > 0.0;
    Affine x = constant(scaled ? 0.0 : v.stages[s].total_inert());
    if (scaled) x.a[j] = b.inert_per_unit[s];
    return x;
  };
  std::vector<Affine> used_fixed(v.stages.size(), constant(0.0));
  Affine liftoff = constant(v.payload_mass);
  for (std::size_t s = 0; s < v.stages.size(); ++s) liftoff += propellant(s) + inert(s);
  double liftoff_hi = liftoff.c;
  for (int j = 0; j < npar; ++j) liftoff_hi += std::max(liftoff.a[j] * p_lo[j], liftoff.a[j] * p_hi[j]);
  // Linear rows on durations: (NLP phase, duration coefficient, the affine
  // bound, upper-only); built once the NLP phase indices are known.
  struct DurationRow {
    std::size_t nlp_phase;
    Affine value;
    bool upper_only;
  };
  std::vector<DurationRow> duration_rows;
  const double m0 = v.liftoff_mass();
  b.stage_mass = m0 - v.payload_mass;
  const bool payload_objective = st.objective == AscentObjective::payload;
  model.first_point_objective = st.objective != AscentObjective::final_mass;
  // The payload objective frees the liftoff mass: stages fixed, payload in
  // [0, max_payload].
  const double mass_hi =
      payload_objective ? b.stage_mass + (st.max_payload > 0.0 ? st.max_payload : m0) : std::max(m0, liftoff_hi);
  // Variable-flow stages (an air-breather, whose fuel flow follows the air,
  // and throttleable rockets) book their propellant on a state each, so
  // the phases they burn in need not have a fixed length.
  std::vector<int> slot(v.stages.size(), -1);
  std::array<double, kSlots> slot_propellant{};
  int slots = 0;
  {
    std::string first;
    for (std::size_t s = 0; s < v.stages.size(); ++s) {
      const auto& engine = v.stages[s].engine;
      const bool burns = std::any_of(v.phases.begin(), v.phases.end(), [s](const core::Phase& ph) {
        return std::find(ph.burning.begin(), ph.burning.end(), s) != ph.burning.end();
      });
      if (!engine || !burns) continue;
      if (engine->kind == core::EngineKind::rocket && !engine->rocket.throttleable()) continue;
      if (slots == kSlots)
        throw UnsupportedMission(fmt::format("vehicle.stages[{}]", s), fmt::format(
            "optimize: at most {} burning stage may have a variable flow (an air-breather or a rocket with "
            "min_throttle < 1); '{}' and '{}' both do",
            kSlots, first, v.stages[s].name));
      if (first.empty()) first = v.stages[s].name;
      slot_propellant[static_cast<std::size_t>(slots)] = v.stages[s].total_propellant();
      slot[s] = slots++;
    }
  }
  for (std::size_t s = 0; s < v.stages.size(); ++s) b.stages.add_stage(v.stages[s].total_propellant(), slot[s]);

  // k: the mission phase (np: the closing coast), for its first mesh.
  auto base_phase = [&](std::size_t k) {
    optim::PhaseSpec p;
    p.intervals = st.first_intervals(k);
    p.z_lo = Eigen::VectorXd::Constant(NZ, -kInf);
    p.z_hi = Eigen::VectorXd::Constant(NZ, kInf);
    p.z_lo.head(4) << std::min(0.0, mission.launch.altitude), 0.5, -core::kPi / 2, 1.0;
    p.z_hi.head(4) << st.max_altitude, 2.0e4, core::kPi / 2, mass_hi;
    p.z_scale = Eigen::VectorXd(NZ);
    const double energy_ref = std::max(1e-3, m0 * 4.0e6 * 1e-9);  // GJ
    p.z_scale.head(kSlot0) << 1e-5, 1e-3, 1.0, 1.0 / m0, 10.0, 1.0 / energy_ref, 1.0 / energy_ref, 1.0 / m0, 1.0 / m0;
    // An unused slot is no collocation variable at all (a passenger, in
    // build() below); multiple shooting keeps it as a state, and there it
    // stays at zero through its defects alone: bounds fixing
    // it would leave those rows without a free variable, a rank-deficient
    // Jacobian that slowed RABCC's solves threefold. Nor has it a lower
    // bound: a state that is constant at a bound sits where the barrier
    // holds each point its own distance inside it (about mu in scaled
    // units, 1e-5 kg on the Saturn V's 1/m0 scale), so its defects stayed
    // above Ipopt's absolute 1e-6: apollo11 took three times its
    // iterations on 5 of 16 round-off variants of its mission, and stalled
    // on another (docs/bench.md).
    for (int k = 0; k < kSlots; ++k) {
      p.z_lo[kSlot0 + k] = k < slots ? 0.0 : -kInf;
      p.z_hi[kSlot0 + k] = k < slots ? slot_propellant[static_cast<std::size_t>(k)] : kInf;
      p.z_scale[kSlot0 + k] = 1.0 / m0;
    }
    // The throttle is held at full thrust unless a throttleable rocket burns.
    p.u_lo = Eigen::Vector3d(-st.max_thrust_angle, st.min_wing_angle, 1.0);
    p.u_hi = Eigen::Vector3d(st.max_thrust_angle, st.max_wing_angle, 1.0);
    p.u_scale = Eigen::Vector3d(1.0, 1.0, 1.0);
    p.c_lo = Eigen::Vector4d(-kInf, -kInf, -kInf, -st.max_q_alpha);
    p.c_hi = Eigen::Vector4d(st.max_dynamic_pressure, st.max_axial_accel_g, kInf, st.max_q_alpha);
    p.c_scale = Eigen::Vector4d(1e-4, 0.1, 1.0, 1e-4);
    p.jump_per_previous_state = Eigen::MatrixXd::Zero(NZ, NZ);
    p.jump = Eigen::VectorXd::Zero(NZ);
    p.jump_per_previous_duration = Eigen::VectorXd::Zero(NZ);
    p.duration_scale = 1e-2;
    p.control_smoothing = Eigen::Vector3d::Constant(st.control_smoothing);
    p.u_rate_max = Eigen::Vector3d(st.max_thrust_angle_rate, st.max_wing_rate, std::numeric_limits<double>::infinity());
    return p;
  };

  PendingDrop pending("optimize");    // mass jump into the next phase
  Eigen::VectorXd pending_per_parameter = Eigen::VectorXd::Zero(npar);  // its design-variable part
  std::vector<int> pending_slot_drops;  // variable-flow stages dropped: their burned propellant stays
  auto apply_pending = [&](optim::PhaseSpec& spec) {
    spec.jump[3] = -pending.mass();
    spec.jump_per_previous_duration[3] = pending.per_second();
    if (npar > 0) {
      spec.jump_per_parameter = Eigen::MatrixXd::Zero(NZ, npar);
      spec.jump_per_parameter.row(3) = -pending_per_parameter.transpose();
      pending_per_parameter.setZero();
    }
    for (int k : pending_slot_drops) {  // its state restarts from zero
      spec.jump_per_previous_state(3, kSlot0 + k) = 1.0;
      spec.jump_per_previous_state(kSlot0 + k, kSlot0 + k) = -1.0;
    }
    pending.clear();
    pending_slot_drops.clear();
  };
  for (std::size_t p = 0; p < np; ++p) {
    const core::Phase& ph = v.phases[p];
    AscentPhase ap;
    ap.name = ph.name;
    double depletion = kInf;            // the fixed-thrust rockets' propellant at their rated flow
    // Each fixed-thrust rocket's depletion time, affine in the design; the
    // one that runs dry first at the configured loads ends a depletion-ended
    // phase, the others bound it.
    std::vector<Affine> depletions;
    std::vector<std::size_t> depletion_stage;
    Affine binding = constant(kInf);
    double throttled_endurance = kInf;  // the throttleable rockets' at their lowest throttle
    double min_throttle = 0.0;          // one throttle for the phase: within every throttled engine's range
    bool fixed_thrust = false, throttled = false;
    for (std::size_t s : ph.burning) {
      const core::Stage& stage = v.stages[s];
      burned[s] = true;
      if (stage.engine->kind == core::EngineKind::air_breather) {
        // Its fuel flow follows the air: the phase is free in length and
        // the propellant bound is on its variable-flow state.
        ap.airbreathers.push_back({stage.count, stage.engine->air_breather, slot[s]});
        ap.body_factor = v.airbreather_body_factor;
        continue;
      }
      const core::RocketEngine& rocket = stage.engine->rocket;
      const double mdot = stage.count * rocket.mass_flow;
      if (ap.rockets.size() == 8)
        throw UnsupportedMission(fmt::format("vehicle.phases[{}].burn", p), "optimize: at most 8 stages may burn together");
      ap.rockets.push_back({mdot, rocket.exhaust_speed, rocket.accelerator_efficiency, slot[s], rocket.accelerator_energy});
      if (slot[s] >= 0) {
        throttled = true;
        min_throttle = std::max(min_throttle, rocket.min_throttle);
        throttled_endurance = std::min(throttled_endurance, stage.total_propellant() / (rocket.min_throttle * mdot));
        continue;
      }
      refuse_burn_after_free_phase("optimize", p, stage.name, free_phase[s]);
      fixed_thrust = true;
      const Affine left = (propellant(s) - used_fixed[s]) / mdot;
      depletions.push_back(left);
      depletion_stage.push_back(s);
      if (left.at(p_nominal) < binding.at(p_nominal)) binding = left;
    }
    // Solid boosters and timed legs keep the hand-tuned length; the last burn
    // (the upper stage) may shut down early; other legs ended by a state
    // condition (altitude, Mach, angle, speed), and depletion-ended legs of
    // throttleable rockets alone, are free within the propellant.
    const bool last = p + 1 == np;
    const bool state_ended = ph.end.altitude_above || ph.end.mach_above || ph.end.horizon_angle_below ||
                             ph.end.horizon_angle_above || ph.end.speed_above;
    const bool air_breathing = !ap.airbreathers.empty();
    const bool free_length = last || air_breathing || (state_ended && !ph.end.duration) ||
                             (throttled && !fixed_thrust && !ph.end.duration);
    // A free burn of the circularisation stage keeps its reserve.
    if (free_length)
      for (std::size_t k = 0; k < depletions.size(); ++k)
        if (depletion_stage[k] == v.circularisation_stage)
          depletions[k].c -= circularisation_reserve / (v.stages[depletion_stage[k]].count *
                                                        v.stages[depletion_stage[k]].engine->rocket.mass_flow);
    // Depletion times that the design does not move bound the duration directly.
    for (const Affine& d : depletions)
      if (d.constant()) depletion = std::min(depletion, d.c);
    // A fixed length: the set duration when it comes first, else the first
    // depletion (affine in the design).
    const bool timed = ph.end.duration && *ph.end.duration < binding.at(p_nominal);
    const Affine fixed_length = timed ? constant(*ph.end.duration) : binding;
    double fixed = fixed_length.c;
    optim::PhaseSpec spec = base_phase(p);
    // A phase's min_altitude is the thesis's "dropped below the transition
    // altitude" failure, a falling crossing the re-simulation checks; it is
    // not a bound (the hand-tuned RABCC starts its air-breathing leg below).
    if (air_breathing) {
      spec.u_lo[0] = spec.u_hi[0] = 0.0;  // air-breathers do not gimbal
      spec.c_hi[2] = st.max_inlet_temperature_ratio;  // inlet Tt0 <= burner Tt4
    }
    if (throttled) spec.u_lo[2] = min_throttle;
    if (free_length) {
      spec.duration_lo = 0.0;
      spec.duration_hi = std::min({depletion, throttled_endurance, mission.simulation.max_time});
      for (std::size_t s : ph.burning)
        if (slot[s] < 0) free_phase[s] = static_cast<int>(p);
    } else {
      if (!(fixed < kInf))
        throw UnsupportedMission(fmt::format("vehicle.phases[{}].end", p), "optimize: phase '" + ph.name + "' has no fixed length");
      if (fixed_length.constant()) {
        spec.duration_lo = spec.duration_hi = fixed;
      } else {  // the design moves it: a linear row, bounds only for sense
        spec.duration_lo = 0.0;
        spec.duration_hi = mission.simulation.max_time;
      }
      for (std::size_t s : ph.burning)
        if (slot[s] < 0) used_fixed[s] += fixed_length * v.stages[s].count * v.stages[s].engine->rocket.mass_flow;
    }
    // The NLP phase's length against the design: its own (fixed) length, and
    // every depletion the design moves as an upper bound.
    std::vector<DurationRow> rows_here;
    if (!free_length && !fixed_length.constant()) rows_here.push_back({0, fixed_length, false});
    for (const Affine& d : depletions)
      if (!d.constant()) rows_here.push_back({0, d, true});
    apply_pending(spec);
    // After the last burn the orbit is reached: a stage the plan drops there
    // is kept with what is left in it (it is in orbit, and in the mass in
    // orbit), unless its propellant would then have to be booked against the
    // impulsive circularisation's floor with a length the floor cannot see.
    std::vector<std::size_t> drops = ph.drop_at_end;
    if (last) {
      const std::size_t cs = v.circularisation_stage;
      const bool circular_terminal = st.terminal != TerminalCondition::impulsive;
      const bool circ_burn_fixed = slot[cs] < 0 && free_phase[cs] < 0;
      std::vector<std::size_t> still_dropped;
      for (std::size_t s : drops) {
        const bool inert_only = !v.stages[s].engine || v.stages[s].total_propellant() == 0.0;
        if (circular_terminal || circ_burn_fixed || s == cs || inert_only)
          b.kept.push_back(s);
        else
          still_dropped.push_back(s);
      }
      drops = still_dropped;
    }
    for (std::size_t s : drops) {
      const core::Stage& stage = v.stages[s];
      const bool fixed_flow = slot[s] < 0 && stage.engine && stage.engine->kind == core::EngineKind::rocket;
      const Affine left = inert(s) + propellant(s) - used_fixed[s];
      pending.add(p, stage.name, left.c, fixed_flow ? free_phase[s] : -1,
                  fixed_flow ? stage.count * stage.engine->rocket.mass_flow : 0.0);
      if (npar > 0) pending_per_parameter += left.a;
      if (slot[s] >= 0) pending_slot_drops.push_back(slot[s]);
    }
    spec.duration_guess = std::clamp(spec.duration_hi < kInf ? spec.duration_hi : 100.0, spec.duration_lo, spec.duration_hi);
    if (p == 0 && st.vertical_rise > 0.0) {
      if (!(spec.duration_hi > st.vertical_rise))
        throw UnsupportedMission("optimize.vertical_rise_s", fmt::format(
            "optimize: vertical_rise_s ({} s) must be shorter than the first phase (at most {} s); set "
            "optimize.vertical_rise_s: 0 to start from the launch state with a free launch angle",
            st.vertical_rise, spec.duration_hi));
      optim::PhaseSpec rise = spec;
      rise.duration_lo = rise.duration_hi = rise.duration_guess = st.vertical_rise;
      rise.z_lo[2] = rise.z_hi[2] = core::kPi / 2;
      rise.u_lo[0] = rise.u_hi[0] = 0.0;
      rise.u_lo[1] = rise.u_hi[1] = 0.0;
      // Full thrust off the pad: a throttle-down there only adds gravity
      // loss, and a free throttle against the rise's pinned flight-path
      // angle leaves Ipopt taking 1e4-sized steps it cannot use.
      rise.u_lo[2] = rise.u_hi[2] = 1.0;
      rise.intervals = std::max(2, st.first_intervals(0) / 4);
      spec.duration_lo = std::max(0.0, spec.duration_lo - st.vertical_rise);  // a free first phase lasts at least the rise
      spec.duration_hi -= st.vertical_rise;
      // A free first phase's stages, dropped at its end, burned through the
      // rise too: the drop's per-second part counts only the rest of the phase.
      pending.burned_for(st.vertical_rise);
      spec.duration_guess = spec.duration_lo;
      AscentPhase rise_phase = ap;
      rise_phase.name = ph.name + " (vertical rise)";
      b.spec.phases.push_back(rise);
      model.phases.push_back(rise_phase);
      b.rise_phase = true;
    }
    b.spec.phases.push_back(spec);
    model.phases.push_back(ap);
    const std::size_t nlp_phase = model.phases.size() - 1;
    for (DurationRow r : rows_here) {
      r.nlp_phase = nlp_phase;
      if (p == 0 && b.rise_phase) r.value.c -= st.vertical_rise;  // the rise is the phase's first part
      duration_rows.push_back(std::move(r));
    }
    for (std::size_t s : ph.burning) {
      if (slot[s] >= 0) continue;
      const double flow = v.stages[s].count * v.stages[s].engine->rocket.mass_flow;
      b.stages.burn(s, nlp_phase, flow);
      if (p == 0 && b.rise_phase) b.stages.burn(s, nlp_phase - 1, flow);
    }
    for (std::size_t s : drops) b.stages.drop(s, nlp_phase);
    if (last) {
      b.used_fixed = used_fixed;  // (affine)
      b.circ_burn_fixed = slot[v.circularisation_stage] < 0 && free_phase[v.circularisation_stage] < 0;
    }
  }
  if (st.terminal == TerminalCondition::finite_burn) {
    // The circularisation stage flies its own burn: a coast from the last
    // burn (to the apoapsis, if the optimum wants one), then the stage at
    // its rated thrust, the length and the steering free; the orbit is
    // reached at its end (the closing coast may be empty).
    const std::size_t cs = v.circularisation_stage;
    const core::Stage& stage = v.stages[cs];
    const std::string key = "vehicle.circularisation_stage";
    if (burned[cs] || b.stages.dropped(cs))
      throw UnsupportedMission(key, "optimize: terminal finite_burn flies the circularisation stage '" + stage.name +
                                        "' after the last phase; it must not burn in a phase nor be dropped");
    if (!stage.engine || stage.engine->kind != core::EngineKind::rocket || stage.engine->rocket.throttleable())
      throw UnsupportedMission(key, "optimize: terminal finite_burn needs a fixed-thrust rocket as the circularisation stage");
    b.finite_circularisation = true;
    optim::PhaseSpec coast_to = base_phase(np);
    coast_to.duration_lo = 0.0;
    coast_to.duration_hi = st.max_coast;
    coast_to.u_lo[0] = coast_to.u_hi[0] = 0.0;
    apply_pending(coast_to);
    AscentPhase coast_phase;
    coast_phase.name = "coast to the circularisation burn";
    b.spec.phases.push_back(coast_to);
    model.phases.push_back(coast_phase);
    const core::RocketEngine& rocket = stage.engine->rocket;
    const double mdot = stage.count * rocket.mass_flow;
    optim::PhaseSpec burn = base_phase(np);
    AscentPhase burn_phase;
    burn_phase.name = "circularisation burn (" + stage.name + ")";
    burn_phase.rockets.push_back({mdot, rocket.exhaust_speed, rocket.accelerator_efficiency, -1, rocket.accelerator_energy});
    const Affine left = (1.0 / mdot) * (propellant(cs) - used_fixed[cs] - constant(circularisation_reserve));
    burn.duration_lo = 0.0;
    burn.duration_hi = left.constant() ? left.c : mission.simulation.max_time;
    if (!left.constant()) duration_rows.push_back({b.spec.phases.size(), left, true});
    b.spec.phases.push_back(burn);
    model.phases.push_back(burn_phase);
    b.stages.burn(cs, b.spec.phases.size() - 1, mdot);
    burned[cs] = true;
  }
  Affine attached_inert = constant(0.0);
  for (std::size_t s = 0; s < v.stages.size(); ++s)
    if (!b.stages.dropped(s)) attached_inert += inert(s);
  b.attached_inert = attached_inert.c;
  // Coast to the orbit after the last burn.
  {
    optim::PhaseSpec spec = base_phase(np);
    spec.duration_lo = 0.0;
    spec.duration_hi = st.max_coast;
    spec.u_lo[0] = spec.u_hi[0] = 0.0;
    AscentPhase coast;
    coast.name = "coast";
    apply_pending(spec);
    b.spec.phases.push_back(spec);
    model.phases.push_back(coast);
  }
  // What must remain after the circularisation burn: the payload, the inert
  // mass still attached, and propellant no phase can burn.
  const bool kept_with_propellant = std::any_of(b.kept.begin(), b.kept.end(), [&](std::size_t s) {
    return s != v.circularisation_stage && v.stages[s].engine && v.stages[s].total_propellant() > 0.0;
  });
  // (A circular terminal burns nothing after the last burn: its floor never binds.)
  const bool floor_on_final_mass =
      st.terminal == TerminalCondition::impulsive && kept_with_propellant && b.circ_burn_fixed;
  const bool payload_term = payload_objective && !floor_on_final_mass;
  Affine floor = constant(0.0);  // psi[3] = mass in orbit - floor_per_final_mass z[3] - floor
  if (floor_on_final_mass) {
    // A kept stage's unburned propellant depends on the last burn's length;
    // the circularisation stage's own is fixed: the floor is the final mass
    // less what the circularisation stage has left to burn.
    const std::size_t cs = v.circularisation_stage;
    model.floor_per_final_mass = 1.0;
    if (!b.stages.dropped(cs)) floor = constant(0.0) - (propellant(cs) - b.used_fixed[cs] - constant(circularisation_reserve));
  } else {
    floor = constant(payload_term ? -b.stage_mass : v.payload_mass);
    for (std::size_t s = 0; s < v.stages.size(); ++s) {
      if (b.stages.dropped(s)) continue;
      floor += inert(s);
      if (s == v.circularisation_stage) floor += constant(circularisation_reserve);
      if (s != v.circularisation_stage && !burned[s]) floor += propellant(s);
    }
  }
  model.mass_floor = floor.c;

  optim::OcpSpec& spec = b.spec;
  spec.transcription = st.transcription;
  // The ledger's lost work and propellant fractions are read by nothing in
  // the NLP: integrated after the solve, not carried as variables (the
  // fuel energy stays, in the propellant tie-breaker).
  if (st.ledger_after_solve) spec.passengers = {AscentModel::kLostWork, AscentModel::kDmKinetic, AscentModel::kDmPotential};
  // A slot no variable-flow stage uses is zero throughout, unbounded and
  // read by nothing: not an NLP variable either.
  for (int k = slots; k < kSlots; ++k) spec.passengers.push_back(kSlot0 + k);
  spec.initial_lo = Eigen::VectorXd::Zero(NZ);
  spec.initial_hi = Eigen::VectorXd::Zero(NZ);
  spec.initial_lo.head(4) << mission.launch.altitude, mission.launch.speed, core::kPi / 2, m0;
  spec.initial_hi.head(4) << mission.launch.altitude, mission.launch.speed, core::kPi / 2, m0;
  if (npar > 0) {
    if (payload_objective)
      throw UnsupportedMission("optimize.design", "optimize.design with objective: payload is not supported");
    spec.parameter_lo = p_lo;
    spec.parameter_hi = p_hi;
    spec.parameter_guess = p_nominal;
    spec.parameter_scale = Eigen::VectorXd::Constant(npar, 1.0 / m0);
    if (!floor.constant()) {
      spec.terminal_per_parameter = Eigen::MatrixXd::Zero(Model::NT, npar);
      spec.terminal_per_parameter.row(3) = -floor.a.transpose();
    }
    // The liftoff mass is the stages' and the payload's: fixed, the loads
    // trade against each other; free, it follows them.
    if (!st.design.liftoff_fixed || liftoff_objective) {
      spec.initial_lo[3] = 1.0;
      spec.initial_hi[3] = mass_hi;
    }
    optim::LinearRow liftoff_row;
    liftoff_row.terms.push_back({optim::LinearTerm::Of::initial_state, 3, 1.0});
    for (int j = 0; j < npar; ++j)
      if (liftoff.a[j] != 0.0) liftoff_row.terms.push_back({optim::LinearTerm::Of::parameter, j, -liftoff.a[j]});
    liftoff_row.lo = liftoff_row.hi = liftoff.c;
    liftoff_row.scale = 1.0 / m0;
    spec.linear_rows.push_back(liftoff_row);
    if (liftoff_objective) {  // the lightest vehicle: maximise -m0
      spec.objective_per_initial_state = Eigen::VectorXd::Zero(NZ);
      spec.objective_per_initial_state[3] = -1.0;
      spec.objective_scale = 1.0 / m0;
    }
    // Phase lengths: T - a . p = c (fixed) or <= c (a depletion bound).
    for (const DurationRow& r : duration_rows) {
      optim::LinearRow row;
      row.terms.push_back({optim::LinearTerm::Of::duration, static_cast<int>(r.nlp_phase), 1.0});
      for (int j = 0; j < npar; ++j)
        if (r.value.a[j] != 0.0) row.terms.push_back({optim::LinearTerm::Of::parameter, j, -r.value.a[j]});
      row.lo = r.upper_only ? -kInf : r.value.c;
      row.hi = r.value.c;
      row.scale = 1e-2;
      spec.linear_rows.push_back(row);
    }
  }
  if (!b.rise_phase) spec.initial_lo[2] = 0.0;  // without a vertical rise the launch angle is free
  if (payload_objective) {
    spec.initial_lo[3] = b.stage_mass;
    spec.initial_hi[3] = mass_hi;
    // Payload = z0[3] - stage mass: the constant does not move the optimum.
    spec.objective_per_initial_state = Eigen::VectorXd::Zero(NZ);
    spec.objective_per_initial_state[3] = 1.0;
    if (payload_term) {  // the floor carries the payload
      spec.terminal_per_initial_state = Eigen::MatrixXd::Zero(Model::NT, NZ);
      spec.terminal_per_initial_state(3, 3) = -1.0;
    }
  }
  const bool circular = st.terminal != TerminalCondition::impulsive;
  spec.terminal_lo = Eigen::Vector4d(0.0, circular ? 0.0 : -kInf, circular ? 0.0 : -kInf, 0.0);
  spec.terminal_hi = Eigen::Vector4d(0.0, circular ? 0.0 : kInf, circular ? 0.0 : kInf, kInf);
  spec.terminal_scale = Eigen::Vector4d(1e-5, 1e-3, 1.0, 1.0 / m0);
  spec.maximize = true;
  spec.objective_scale = 1.0 / std::max(1.0, hand.reached_orbit ? hand.final_mass : 0.02 * m0);
  hand_tuned_windows(mission, hand, b);
  hand_tuned_slot_starts(b, hand);
  // Guess durations: the hand-tuned windows, within the bounds.
  for (std::size_t p = 0; p < spec.phases.size(); ++p) {
    auto& ph = spec.phases[p];
    ph.duration_guess = std::clamp(b.hand_end[p] - b.hand_start[p], ph.duration_lo, ph.duration_hi);
  }
  return b;
}

// Propellant a variable-flow slot burned in NLP phase p of the hand-tuned
// flight up to time t: its rockets at full throttle, and for an
// air-breather the mass the phase lost beyond the rockets' flow.
double hand_tuned_slot_burn(const Built& b, const core::SimulationResult& sim, std::size_t p, int k, double t) {
  const AscentPhase& ph = b.model.phases[p];
  const double dt = std::clamp(t, b.hand_start[p], b.hand_end[p]) - b.hand_start[p];
  double burned = 0.0, rocket_flow = 0.0;
  for (const auto& r : ph.rockets) {
    rocket_flow += r.mass_flow;
    if (r.slot == k) burned += r.mass_flow * dt;
  }
  for (const auto& a : ph.airbreathers) {
    if (a.slot != k) continue;
    // The mass just after the phase's start: a drop happens at the start.
    const double start_mass = core::trajectory_at(sim.trajectory, std::min(b.hand_start[p] + 1e-3, b.hand_start[p] + dt)).mass;
    burned += std::max(0.0, start_mass - core::trajectory_at(sim.trajectory, b.hand_start[p] + dt).mass - rocket_flow * dt);
  }
  return burned;
}

void hand_tuned_slot_starts(Built& b, const core::SimulationResult& sim) {
  std::array<double, kSlots> value{};
  b.slot_at_start.clear();
  for (std::size_t p = 0; p < b.model.phases.size(); ++p) {
    for (int k = 0; k < kSlots; ++k)
      if (b.spec.phases[p].jump_per_previous_state(kSlot0 + k, kSlot0 + k) == -1.0) value[static_cast<std::size_t>(k)] = 0.0;
    b.slot_at_start.push_back(value);
    for (int k = 0; k < kSlots; ++k) value[static_cast<std::size_t>(k)] += hand_tuned_slot_burn(b, sim, p, k, b.hand_end[p]);
  }
}

optim::GuessFunction guess_from_simulation(const Built& b, const core::SimulationResult& sim, double re) {
  return [&b, &sim, re](int p, double tau, double* z, double* u) {
    const std::size_t pi = static_cast<std::size_t>(p);
    const double t = b.hand_start[pi] + tau * (b.hand_end[pi] - b.hand_start[pi]);
    const core::TrajectoryRow r = core::trajectory_at(sim.trajectory, t);
    z[0] = std::max(r.altitude, 0.0);
    z[1] = std::max(r.speed, 1.0);
    z[2] = r.flight_path_angle;
    z[3] = r.mass;
    z[4] = r.downrange / re;
    z[5] = r.fuel_energy * 1e-9;
    z[6] = r.lost_work * 1e-9;
    z[7] = 0.0;
    z[8] = 0.0;
    const auto& spec = b.spec.phases[pi];
    for (int k = 0; k < kSlots; ++k)
      z[kSlot0 + k] = std::clamp(b.slot_at_start[pi][static_cast<std::size_t>(k)] + hand_tuned_slot_burn(b, sim, pi, k, t),
                                 0.0, spec.z_hi[kSlot0 + k]);
    u[0] = std::clamp(r.thrust_angle, spec.u_lo[0], spec.u_hi[0]);
    u[1] = std::clamp(r.angle_of_attack, spec.u_lo[1], spec.u_hi[1]);
    u[2] = spec.u_hi[2];  // the hand-tuned flight is at full thrust
  };
}

template <class NlpT, class M>
NlpT make_nlp(const M& model, const optim::OcpSpec& spec, const OptimizeSettings& st) {
  if constexpr (std::is_same_v<NlpT, optim::MultipleShooting<M>>) {
    optim::ShootingOptions o;
    o.integrator.relative_tolerance = st.shooting_tolerance;
    return NlpT(model, spec, o);
  } else {
    return NlpT(model, spec);
  }
}

// Solve on the mesh, refine where the local error is large, re-solve warm;
// the first mesh from the warm start's phases (in the model's layout) or
// from the hand-tuned flight's guess.
template <class NlpT, class M>
std::vector<optim::PhaseTrajectory> solve_on_meshes(const M& model, optim::OcpSpec& problem,
                                                    const OptimizeSettings& settings,
                                                    const optim::GuessFunction& hand_guess,
                                                    const std::vector<optim::PhaseTrajectory>* warm_phases,
                                                    const WarmStart* warm, OptimizeResult& out,
                                                    Eigen::VectorXd& parameters) {
  auto first_guess = [&](NlpT& nlp) {
    std::vector<double> durations;
    if (warm_phases) {
      for (std::size_t p = 0; p < problem.phases.size(); ++p)
        durations.push_back(std::clamp((*warm_phases)[p].duration, problem.phases[p].duration_lo, problem.phases[p].duration_hi));
      nlp.set_guess(durations, optim::guess_from_trajectory(*warm_phases, false));
    } else {
      for (const auto& p : problem.phases) durations.push_back(p.duration_guess);
      nlp.set_guess(durations, hand_guess);
    }
  };
  auto make = [&](const optim::OcpSpec& spec) { return make_nlp<NlpT>(model, spec, settings); };
  // The neighbour's own NLP point fits only on its mesh (reuse_warm_mesh).
  const optim::PrimalDualStart* point = warm && warm->point && warm->mesh_reused ? &*warm->point : nullptr;
  optim::MeshSolveResult r = optim::solve_on_meshes<NlpT>(problem, settings, make, first_guess, warm != nullptr, point);
  out.solver = std::move(r.solver);
  out.mesh_iterations = r.mesh_iterations;
  out.iterations_per_mesh = std::move(r.iterations_per_mesh);
  out.intervals = std::move(r.intervals);
  out.points = r.points;
  out.max_defect_error = r.max_defect_error;
  parameters = r.parameters;
  return std::move(r.trajectory);
}

}  // namespace

nlohmann::json optimum_solver_json(const OptimizeResult& r, const OptimizeSettings& settings) {
  int iterations = 0;
  for (int k : r.iterations_per_mesh) iterations += k;
  return solver_json({.solver = r.solver,
                      .iterations = iterations,
                      .iterations_per_mesh = r.iterations_per_mesh,
                      .wall_seconds = r.solver.wall_seconds,
                      .eval_seconds = r.solver.eval_seconds,
                      .mesh_iterations = r.mesh_iterations,
                      .intervals = r.intervals,
                      .points = r.points,
                      .variables = 0,
                      .constraints = 0,
                      .max_defect_error = r.max_defect_error,
                      .mesh_converged = r.solver.success && r.max_defect_error <= settings.mesh_tolerance,
                      .settings = settings});
}

namespace {
OptimizeSettings read_optimize_settings(ConfigReader& reader) {
  ConfigMap root = reader.root();
  OptimizeSettings st;
  auto o = root.map("optimize", false);
  if (!o) return st;
  std::vector<std::string> keys = solve_setting_keys();
  for (const char* k : {"max_thrust_angle_deg", "min_wing_angle_deg", "max_wing_angle_deg", "max_dynamic_pressure_pa",
                        "max_axial_accel_g", "max_q_alpha_pa_deg", "max_thrust_angle_rate_deg_s", "max_wing_rate_deg_s",
                        "max_coast_s", "vertical_rise_s", "max_altitude_m", "max_inlet_temperature_ratio",
                        "control_smoothing_kg", "mach_blend", "terminal", "objective", "max_payload_kg", "design", "circularisation_reserve_kg",
                        "ledger_after_solve"})
    keys.push_back(k);
  o->only_keys(keys);
  // A per-phase `intervals` list: one count per mission phase and one for
  // the closing coast.
  const YAML::Node vehicle = root.node()["vehicle"];
  // (A missing key of a const node is an invalid node: test IsDefined() first.)
  const YAML::Node phases = vehicle.IsMap() && vehicle["phases"].IsDefined() ? vehicle["phases"] : YAML::Node();
  read_solve_settings(*o, st, (phases.IsSequence() ? phases.size() : 0) + 1);
  st.max_thrust_angle = o->number("max_thrust_angle_deg", Range::closed(0.0, 90.0, "deg"), 30.0) * core::kDegToRad;
  st.min_wing_angle = o->number("min_wing_angle_deg", Range::closed(-45.0, 45.0, "deg"), 0.0) * core::kDegToRad;
  st.max_wing_angle = o->number("max_wing_angle_deg", Range::closed(-45.0, 45.0, "deg"), 0.0) * core::kDegToRad;
  if (st.max_wing_angle < st.min_wing_angle) o->error("max_wing_angle_deg", "must not be below min_wing_angle_deg");
  st.max_dynamic_pressure = o->number("max_dynamic_pressure_pa", Range::positive("Pa"), kInf);
  st.max_axial_accel_g = o->number("max_axial_accel_g", Range::positive("g"), kInf);
  if (const double qa = o->number("max_q_alpha_pa_deg", Range::positive("Pa deg"), kInf); qa < kInf)
    st.max_q_alpha = qa * core::kDegToRad;
  for (auto [key, rate] : {std::pair{"max_thrust_angle_rate_deg_s", &st.max_thrust_angle_rate},
                           std::pair{"max_wing_rate_deg_s", &st.max_wing_rate}}) {
    if (!o->has(key)) continue;
    *rate = o->number(key, Range::positive("deg/s"), 0.0) * core::kDegToRad;
  }
  st.max_coast = o->number("max_coast_s", Range::non_negative("s"), st.max_coast);
  st.vertical_rise = o->number("vertical_rise_s", Range::non_negative("s"), st.vertical_rise);
  st.max_altitude = o->number("max_altitude_m", Range::positive("m"), st.max_altitude);
  st.max_inlet_temperature_ratio = o->number("max_inlet_temperature_ratio", Range::positive_up_to(1.0), st.max_inlet_temperature_ratio);
  st.control_smoothing = o->number("control_smoothing_kg", Range::non_negative("kg"), st.control_smoothing);
  st.mach_blend = o->number("mach_blend", {1e-3, 0.1, false, false, ""}, st.mach_blend);
  st.ledger_after_solve = o->boolean("ledger_after_solve", st.ledger_after_solve);
  {
    const std::string terminal = o->choice("terminal", {"impulsive", "circular", "finite_burn"}, "impulsive");
    st.terminal = terminal == "circular"      ? TerminalCondition::circular
                  : terminal == "finite_burn" ? TerminalCondition::finite_burn
                                              : TerminalCondition::impulsive;
  }
  {
    const std::string objective = o->choice("objective", {"final_mass", "payload", "liftoff_mass"}, "final_mass");
    st.objective = objective == "payload"        ? AscentObjective::payload
                   : objective == "liftoff_mass" ? AscentObjective::liftoff_mass
                                                 : AscentObjective::final_mass;
  }
  st.max_payload = o->number("max_payload_kg", Range::positive("kg"), 0.0);
  if (o->has("circularisation_reserve_kg"))
    st.circularisation_reserve = o->number("circularisation_reserve_kg", Range::non_negative("kg"), 0.0);
  if (auto d = o->map("design", false)) {
    d->only_keys({"stages", "inert", "liftoff_mass"});
    st.design.inert_fraction = d->choice("inert", {"fraction", "fixed"}, "fraction") == "fraction";
    st.design.liftoff_fixed = d->choice("liftoff_mass", {"fixed", "free"}, "fixed") == "fixed";
    // The stage names and loads as the vehicle section gives them.
    std::vector<std::string> names;
    std::vector<double> loads;
    const YAML::Node stages = vehicle.IsMap() && vehicle["stages"].IsDefined() ? vehicle["stages"] : YAML::Node();
    if (stages.IsSequence()) {
      auto scalar = [](const YAML::Node& map, const char* key) {
        return map.IsMap() && map[key].IsDefined() && map[key].IsScalar();
      };
      for (const YAML::Node& sn : stages) {
        names.push_back(scalar(sn, "name") ? sn["name"].Scalar() : "");
        double load = 0.0;
        try {
          const double count = scalar(sn, "count") ? sn["count"].as<double>() : 1.0;
          if (scalar(sn, "fueled_mass_kg") && scalar(sn, "empty_mass_kg"))
            load = count * (sn["fueled_mass_kg"].as<double>() - sn["empty_mass_kg"].as<double>());
        } catch (const YAML::Exception&) {  // not numbers: the vehicle section reports them
        }
        loads.push_back(load);
      }
    }
    std::vector<ConfigMap> entries = d->list_of_maps("stages", true);
    for (std::size_t i = 0; i < entries.size(); ++i) {
      ConfigMap& e = entries[i];
      e.only_keys({"stage", "min_propellant_kg", "max_propellant_kg"});
      DesignStage ds;
      ds.name = e.string("stage");
      const auto it = std::find(names.begin(), names.end(), ds.name);
      if (!e.valid("stage")) continue;
      if (it == names.end()) {
        e.error("stage", "no stage named " + quoted_value(ds.name) + " in vehicle.stages" + did_you_mean_suffix(ds.name, names));
        continue;
      }
      for (const DesignStage& other : st.design.stages)
        if (other.name == ds.name) e.error("stage", "stage " + quoted_value(ds.name) + " is listed twice");
      const double load = loads[static_cast<std::size_t>(it - names.begin())];
      ds.min_propellant = e.number("min_propellant_kg", Range::positive_up_to(sanity::kMaxMass, "kg"), 0.5 * load);
      ds.max_propellant = e.number("max_propellant_kg", Range::positive_up_to(sanity::kMaxMass, "kg"), 1.5 * load);
      if (!(ds.min_propellant > 0.0)) e.error("min_propellant_kg", "must be > 0 kg");
      if (e.valid("max_propellant_kg") && !(ds.max_propellant > ds.min_propellant))
        e.error("max_propellant_kg", "must be above min_propellant_kg");
      else if (load > 0.0 && (load < ds.min_propellant || load > ds.max_propellant))
        e.error("stage", fmt::format("the configured load, {} kg, lies outside [min_propellant_kg, max_propellant_kg] "
                                     "= [{}, {}]: the configured vehicle is the first guess", load, ds.min_propellant,
                                     ds.max_propellant));
      st.design.stages.push_back(ds);
    }
    if (st.objective != AscentObjective::final_mass)
      d->error("", "optimize.design goes with objective: final_mass (payload keeps the stages as configured; "
                   "liftoff_mass scales them all)");
  }
  reader.throw_if_errors();
  return st;
}
}  // namespace

OptimizeSettings load_optimize_settings(ConfigReader& file) { return read_guarded(file, read_optimize_settings); }

OptimizeSettings load_optimize_settings(const std::string& path) { return read_file_guarded(path, read_optimize_settings); }

std::unique_ptr<AscentNlp> build_ascent_nlp(const core::Mission& mission, const OptimizeSettings& settings) {
  if (mission.models.globe) throw UnsupportedMission("models.earth", "build_ascent_nlp: a globe-model mission (build_ascent_globe_nlp)");
  const core::SimulationResult hand = core::simulate(mission);
  const Built b = build(mission, settings, hand);
  auto out = std::make_unique<AscentNlp>();
  out->model = b.model;
  out->nlp = std::make_unique<Nlp>(out->model, b.spec);
  std::vector<double> durations;
  for (const auto& p : b.spec.phases) durations.push_back(p.duration_guess);
  out->nlp->set_guess(durations, guess_from_simulation(b, hand, b.model.earth_radius));
  return out;
}

namespace {
// A warm start from a converged solution of the same transcription starts
// on that solution's mesh: interpolated onto the coarse first mesh it would
// be refined again, solve after solve, back to where it was.
bool reuse_warm_mesh(const WarmStart& warm, const OptimizeSettings& settings, optim::OcpSpec& spec) {
  if (warm.transcription != optim::transcription_name(settings.transcription) ||
      settings.transcription == optim::Transcription::multiple_shooting || warm.phases.size() != spec.phases.size())
    return false;
  const std::size_t step = optim::is_hermite_simpson(settings.transcription) ? 2 : 1;
  std::vector<std::vector<double>> meshes;
  for (const optim::PhaseTrajectory& ph : warm.phases) {
    const std::size_t n = ph.tau.size();
    if (n < step + 1 || (n - 1) % step != 0) return false;
    std::vector<double> mesh;
    for (std::size_t k = 0; k < n; k += step) mesh.push_back(ph.tau[k]);
    if (mesh.front() != 0.0 || mesh.back() != 1.0) return false;
    for (std::size_t k = 1; k < mesh.size(); ++k)
      if (!(mesh[k] > mesh[k - 1])) return false;
    if (static_cast<int>(mesh.size()) - 1 > settings.max_intervals) return false;
    meshes.push_back(std::move(mesh));
  }
  for (std::size_t p = 0; p < spec.phases.size(); ++p) {
    spec.phases[p].intervals = static_cast<int>(meshes[p].size()) - 1;
    spec.phases[p].mesh = std::move(meshes[p]);
  }
  return true;
}
}  // namespace

namespace {
// The globe model's NLP (AscentGlobeModel) is the planar one with the
// latitude and heading inserted after the four point-mass states: the
// phases, drops, design rows and floors are built once, by build(), and
// the site states carried through every phase unchanged.
using GlobeModel = AscentGlobeModel;
constexpr int kSite = GlobeModel::NX - Model::NX;  // the latitude and heading, at z[4] and z[5]
static_assert(GlobeModel::kLatitude == Model::NX && GlobeModel::kHeading == Model::NX + 1);
static_assert(GlobeModel::NQ == Model::NQ && GlobeModel::NT == Model::NT + 1);

Eigen::VectorXd with_site(const Eigen::VectorXd& v, double latitude, double heading) {
  Eigen::VectorXd out(v.size() + kSite);
  out << v.head(Model::NX), latitude, heading, v.tail(v.size() - Model::NX);
  return out;
}
Eigen::VectorXd without_site(const Eigen::VectorXd& z) {
  Eigen::VectorXd out(z.size() - kSite);
  out << z.head(Model::NX), z.tail(z.size() - GlobeModel::NX);
  return out;
}
// Zero rows (or columns) for the site states.
Eigen::MatrixXd with_site_rows(const Eigen::MatrixXd& m) {
  if (m.size() == 0) return m;
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(m.rows() + kSite, m.cols());
  out.topRows(Model::NX) = m.topRows(Model::NX);
  out.bottomRows(m.rows() - Model::NX) = m.bottomRows(m.rows() - Model::NX);
  return out;
}
Eigen::MatrixXd with_site_columns(const Eigen::MatrixXd& m) {
  if (m.size() == 0) return m;
  return with_site_rows(m.transpose()).transpose();
}

// The launch plane's heading (from east) for an azimuth (from north).
double heading_of_azimuth(double azimuth) { return 0.5 * core::kPi - azimuth; }

struct GlobeProblem {
  GlobeModel model;
  optim::OcpSpec spec;
};

GlobeProblem globe_problem(const Built& b, const core::Mission& mission, const OptimizeSettings& st,
                           const core::SimulationResult& hand) {
  GlobeProblem g{GlobeModel(b.model), b.spec};
  g.model.earth_rotation_rate = mission.models.earth_rotation_rate;
  const bool to_inclination = mission.target.inclination.has_value();
  if (to_inclination) g.model.target_cos_inclination = std::cos(*mission.target.inclination);
  optim::OcpSpec& spec = g.spec;
  for (int& i : spec.passengers) i += AscentGlobeModel::NX - AscentModel::NX;  // after the site states
  // The simulator's coordinates are singular within 0.1 deg of a pole.
  constexpr double kMaxLatitude = 89.0 * core::kDegToRad;
  for (optim::PhaseSpec& p : spec.phases) {
    p.z_lo = with_site(p.z_lo, -kMaxLatitude, -2.0 * core::kPi);
    p.z_hi = with_site(p.z_hi, kMaxLatitude, 2.0 * core::kPi);
    p.z_scale = with_site(p.z_scale, 1.0, 1.0);
    p.jump = with_site(p.jump, 0.0, 0.0);  // the site carries through each phase boundary
    if (p.jump_per_previous_duration.size()) p.jump_per_previous_duration = with_site(p.jump_per_previous_duration, 0.0, 0.0);
    p.jump_per_previous_state = with_site_columns(with_site_rows(p.jump_per_previous_state));
    p.jump_per_parameter = with_site_rows(p.jump_per_parameter);
  }
  // The vertical rise holds the local vertical against the rotation's turn
  // of the flight path (its Coriolis and centrifugal terms, a few 1e-4 rad/s
  // at launch): the thrust angle is free there, and stays within a few
  // hundredths of a degree.
  if (b.rise_phase) {
    spec.phases.front().u_lo[0] = -st.max_thrust_angle;
    spec.phases.front().u_hi[0] = st.max_thrust_angle;
  }
  // The first heading is the launch azimuth: given, or free within 0.3 rad
  // of the hand-tuned flight's, for the terminal's inclination row. An
  // inclination is reached by two launch planes, northeast and southeast of
  // the site (a range's safety picks one); the free azimuth stays on the
  // hand-tuned flight's side of due east.
  const double heading = heading_of_azimuth(hand.launch_azimuth);
  if (!std::isfinite(heading))
    throw UnsupportedMission("launch", "optimize: the hand-tuned flight has no launch azimuth to start the globe NLP from");
  constexpr double kAzimuthFreedom = 0.3;  // rad
  double heading_lo = heading, heading_hi = heading;
  if (to_inclination) {
    heading_lo = heading > 0.0 ? std::max(0.0, heading - kAzimuthFreedom) : heading - kAzimuthFreedom;
    heading_hi = heading < 0.0 ? std::min(0.0, heading + kAzimuthFreedom) : heading + kAzimuthFreedom;
  }
  const double latitude = mission.launch.latitude;
  spec.initial_lo = with_site(spec.initial_lo, latitude, heading_lo);
  spec.initial_hi = with_site(spec.initial_hi, latitude, heading_hi);
  auto append = [](Eigen::VectorXd v, double x) {
    v.conservativeResize(v.size() + 1);
    v[v.size() - 1] = x;
    return v;
  };
  spec.terminal_lo = append(spec.terminal_lo, to_inclination ? 0.0 : -kInf);
  spec.terminal_hi = append(spec.terminal_hi, to_inclination ? 0.0 : kInf);
  spec.terminal_scale = append(spec.terminal_scale, 1.0);
  auto append_row = [](const Eigen::MatrixXd& m) {
    if (m.size() == 0) return m;
    Eigen::MatrixXd out = Eigen::MatrixXd::Zero(m.rows() + 1, m.cols());
    out.topRows(m.rows()) = m;
    return out;
  };
  spec.terminal_per_parameter = append_row(spec.terminal_per_parameter);
  spec.terminal_per_initial_state = with_site_columns(append_row(spec.terminal_per_initial_state));
  if (spec.objective_per_initial_state.size()) spec.objective_per_initial_state = with_site(spec.objective_per_initial_state, 0.0, 0.0);
  for (optim::LinearRow& row : spec.linear_rows)
    for (optim::LinearTerm& t : row.terms)
      if (t.of == optim::LinearTerm::Of::initial_state && t.index >= Model::NX) t.index += kSite;
  return g;
}

// The planar guess with the hand-tuned flight's latitude and heading.
optim::GuessFunction globe_guess_from_simulation(const Built& b, const core::SimulationResult& sim) {
  return [&b, &sim, planar = guess_from_simulation(b, sim, b.model.earth_radius)](int p, double tau, double* z, double* u) {
    std::array<double, NZ> zp{};
    planar(p, tau, zp.data(), u);
    const std::size_t pi = static_cast<std::size_t>(p);
    const double t = b.hand_start[pi] + tau * (b.hand_end[pi] - b.hand_start[pi]);
    const core::TrajectoryRow r = core::trajectory_at(sim.trajectory, t);
    std::copy_n(zp.begin(), Model::NX, z);
    z[GlobeModel::kLatitude] = r.latitude;
    z[GlobeModel::kHeading] = r.heading;
    std::copy(zp.begin() + Model::NX, zp.end(), z + GlobeModel::NX);
  };
}

// A warm start's phases in the globe layout, from its site rows.
std::vector<optim::PhaseTrajectory> globe_phases(const WarmStart& w) {
  std::vector<optim::PhaseTrajectory> out = w.phases;
  for (std::size_t p = 0; p < out.size(); ++p)
    for (std::size_t k = 0; k < out[p].z.size(); ++k) out[p].z[k] = with_site(out[p].z[k], w.site[p][k][0], w.site[p][k][1]);
  return out;
}
}  // namespace

std::unique_ptr<AscentNlpOf<AscentGlobeModel>> build_ascent_globe_nlp(const core::Mission& mission,
                                                                      const OptimizeSettings& settings) {
  if (!mission.models.globe) throw UnsupportedMission("models.earth", "build_ascent_globe_nlp: not a globe-model mission");
  const core::SimulationResult hand = core::simulate(mission);
  const Built b = build(mission, settings, hand);
  GlobeProblem g = globe_problem(b, mission, settings, hand);
  auto out = std::make_unique<AscentNlpOf<AscentGlobeModel>>();
  out->model = g.model;
  out->nlp = std::make_unique<optim::Collocation<AscentGlobeModel>>(out->model, g.spec);
  std::vector<double> durations;
  for (const auto& p : g.spec.phases) durations.push_back(p.duration_guess);
  out->nlp->set_guess(durations, globe_guess_from_simulation(b, hand));
  return out;
}

namespace {
OptimizeResult optimize_ascent_once(const core::Mission& mission, const OptimizeSettings& settings, const WarmStart* warm) {
  const auto start = std::chrono::steady_clock::now();
  OptimizeResult out;
  const core::SimulationResult hand = core::simulate(mission);
  out.hand_tuned_final_mass = hand.reached_orbit ? hand.final_mass : 0.0;
  Built b = build(mission, settings, hand);
  for (const auto& p : b.model.phases) out.phase_names.push_back(p.name);
  if (warm && warm->phase_names != out.phase_names) {
    std::string have, want;
    for (const auto& n : warm->phase_names) have += (have.empty() ? "" : ", ") + n;
    for (const auto& n : out.phase_names) want += (want.empty() ? "" : ", ") + n;
    throw ConfigError(warm->source, {{"phases", 0, 0,
                                      "the warm start's phases (" + have + ") are not this mission's (" + want +
                                          "); it must come from the same vehicle and optimize settings"}});
  }

  const bool globe = mission.models.globe;
  if (warm && warm->site.empty() == globe)
    throw ConfigError(warm->source, {{"phases", 0, 0, globe ? "the warm start is a planar solution; this mission flies the globe model"
                                                          : "the warm start is a globe-model solution; this mission flies the planar model"}});
  std::optional<WarmStart> warm_on_mesh;
  if (warm) {
    warm_on_mesh = *warm;
    warm_on_mesh->mesh_reused = reuse_warm_mesh(*warm, settings, b.spec);
    warm = &*warm_on_mesh;
  }
  out.attached_inert_mass = b.attached_inert;
  out.objective = settings.objective;
  out.payload = mission.vehicle.payload_mass;
  for (std::size_t s : b.kept) out.kept_stages.push_back(mission.vehicle.stages[s].name);
  out.transcription = optim::transcription_name(settings.transcription);
  const bool shooting = settings.transcription == optim::Transcription::multiple_shooting;
  std::vector<optim::PhaseTrajectory> previous;
  // The optimum's inertial speed and flight-path angle at the orbit.
  double final_speed_i = 0.0, final_path_i = 0.0;
  if (globe) {
    GlobeProblem g = globe_problem(b, mission, settings, hand);
    std::vector<optim::PhaseTrajectory> warm_phases;
    if (warm) warm_phases = globe_phases(*warm);
    const optim::GuessFunction guess = globe_guess_from_simulation(b, hand);
    previous = shooting ? solve_on_meshes<optim::MultipleShooting<GlobeModel>>(g.model, g.spec, settings, guess,
                                                                               warm ? &warm_phases : nullptr, warm, out,
                                                                               b.solved_parameters)
                        : solve_on_meshes<optim::Collocation<GlobeModel>>(g.model, g.spec, settings, guess,
                                                                          warm ? &warm_phases : nullptr, warm, out,
                                                                          b.solved_parameters);
    out.globe = true;
    out.hand_tuned_launch_azimuth = hand.launch_azimuth;
    if (!previous.empty()) {
      const Eigen::VectorXd zg = previous.back().z.back();
      out.final_mass = g.model.mass_in_orbit(zg.data());
      std::tie(final_speed_i, final_path_i) = g.model.inertial_speed_and_path(zg.data());
      out.launch_azimuth = 0.5 * core::kPi - previous.front().z.front()[GlobeModel::kHeading];
      out.inclination = std::acos(std::clamp(g.model.cos_inclination(zg.data()), -1.0, 1.0));
      // The rest reads the planar layout; the site states go beside it.
      for (optim::PhaseTrajectory& ph : previous) {
        std::vector<std::array<double, 2>> rows;
        for (Eigen::VectorXd& z : ph.z) {
          rows.push_back({z[GlobeModel::kLatitude], z[GlobeModel::kHeading]});
          z = without_site(z);
        }
        out.site.push_back(std::move(rows));
      }
    }
  } else {
    const optim::GuessFunction guess = guess_from_simulation(b, hand, b.model.earth_radius);
    const std::vector<optim::PhaseTrajectory>* warm_phases = warm ? &warm->phases : nullptr;
    previous = shooting ? solve_on_meshes<optim::MultipleShooting<Model>>(b.model, b.spec, settings, guess, warm_phases,
                                                                          warm, out, b.solved_parameters)
                        : solve_on_meshes<Nlp>(b.model, b.spec, settings, guess, warm_phases, warm, out, b.solved_parameters);
    if (!previous.empty()) {
      out.final_mass = b.model.mass_in_orbit(previous.back().z.back().data());
      final_speed_i = previous.back().z.back()[1];
      final_path_i = previous.back().z.back()[2];
    }
  }
  out.trajectory = previous;
  if (previous.empty()) {
    out.total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
  }

  // The optimum, and its lambda breakdown from the ledger states.
  const Eigen::VectorXd zf = previous.back().z.back();
  // The vehicle the optimum flies: the configured one, or the design's loads.
  core::Vehicle v = mission.vehicle;
  bool designed = false;
  for (std::size_t s = 0; s < v.stages.size(); ++s) {
    const int j = b.design_index[s];
    if (j < 0 || j >= b.solved_parameters.size()) continue;
    designed = true;
    core::Stage& stage = v.stages[s];
    const double p = b.solved_parameters[j];
    const double load = b.propellant_per_unit[s] * p;
    OptimizeResult::DesignedStage d{stage.name, load, stage.total_inert(), stage.total_propellant(), stage.total_inert()};
    stage.propellant_mass = load / stage.count;
    if (b.inert_per_unit[s] > 0.0) {
      stage.inert_mass = b.inert_per_unit[s] * p / stage.count;
      d.inert = stage.total_inert();
    }
    b.stages.set_propellant(s, load);
    out.design.push_back(d);
  }
  if (settings.objective == AscentObjective::liftoff_mass && b.solved_parameters.size() == 1)
    out.liftoff_scale = b.solved_parameters[0];
  const double m0 = previous.front().z.front()[3];  // the payload objective's liftoff mass follows its payload
  out.liftoff_mass = m0;
  if (settings.objective == AscentObjective::payload) out.payload = m0 - b.stage_mass;
  if (designed) {
    out.attached_inert_mass = 0.0;
    for (std::size_t s = 0; s < v.stages.size(); ++s)
      if (!b.stages.dropped(s)) out.attached_inert_mass += v.stages[s].total_inert();
  }
  double dropped = 0.0;  // the mass jumps between phases
  for (std::size_t p = 1; p < previous.size(); ++p) dropped += previous[p - 1].z.back()[3] - previous[p].z.front()[3];
  const core::ImpulseLedger imp =
      settings.terminal == TerminalCondition::impulsive
          ? core::impulse_ledger(zf[3], final_speed_i, final_path_i, b.model.circular_speed(zf[0]), b.model.circularisation_exhaust_speed,
                                 v.stages[v.circularisation_stage].engine->rocket.heating_value())
          : core::ImpulseLedger{};
  // From the stages' bookkeeping, not from the jumps.
  const double dropped_propellant = b.stages.dropped_propellant(
      [&](std::size_t p) { return previous[p].duration; },
      [&](int slot, std::size_t p) { return previous[p].z.back()[kSlot0 + slot]; });
  core::MassBudget budget;
  budget.liftoff = m0;
  budget.propellant_burned = m0 - out.final_mass - dropped;
  budget.propellant_to_kinetic = zf[7] + imp.propellant_to_kinetic;
  budget.propellant_to_potential = zf[8];
  out.dropped_propellant = dropped_propellant;
  budget.unused_propellant = out.final_mass - out.payload - out.attached_inert_mass + dropped_propellant;
  budget.structural = v.structural_mass();
  budget.payload = out.payload;
  out.lambda = core::lambda_breakdown(budget);

  // Fly the optimal controls with the exact thesis models, with the
  // optimum's payload and the stages it keeps.
  core::Mission resim = mission;
  resim.vehicle = v;
  resim.vehicle.payload_mass = out.payload;
  auto& last_drops = resim.vehicle.phases.back().drop_at_end;
  for (std::size_t s : b.kept) std::erase(last_drops, s);
  if (b.finite_circularisation) {  // the NLP's two closing phases, flown as the schedule says
    core::Phase coast;
    coast.name = b.model.phases[b.model.phases.size() - 3].name;
    coast.end.on_depletion = false;
    core::Phase burn;
    burn.name = b.model.phases[b.model.phases.size() - 2].name;
    burn.burning = {v.circularisation_stage};
    resim.vehicle.phases.push_back(coast);
    resim.vehicle.phases.push_back(burn);
  }
  core::ControlSchedule sc;
  const bool hs = optim::is_hermite_simpson(settings.transcription);
  auto add_sample = [&sc](double t, const double* u) {
    // A phase boundary may carry a control step: keep both sides.
    if (!sc.time.empty() && t <= sc.time.back()) t = sc.time.back() + 1e-6;
    sc.time.push_back(t);
    sc.thrust_angle.push_back(u[0]);
    sc.wing_angle.push_back(u[1]);
    sc.throttle.push_back(u[2]);
  };
  for (const auto& ph : previous) {
    // Sample the controls as the transcription interpolates them (quadratic
    // through node, midpoint, node for Hermite-Simpson; linear otherwise).
    const std::size_t step = hs ? 2 : 1;
    constexpr int kSamples = 8;
    for (std::size_t j0 = 0; j0 + step < ph.tau.size(); j0 += step) {
      const std::size_t j1 = j0 + step;
      for (int n = 0; n < kSamples; ++n) {
        const double sfrac = static_cast<double>(n) / kSamples;
        double u[Model::NU];
        for (int i = 0; i < Model::NU; ++i) {
          const double a = ph.u[j0][i], b = ph.u[j1][i];
          u[i] = hs ? a * (1 - sfrac) * (1 - 2 * sfrac) + 4 * ph.u[j0 + 1][i] * sfrac * (1 - sfrac) + b * sfrac * (2 * sfrac - 1)
                    : a + sfrac * (b - a);
        }
        const double tau = ph.tau[j0] + sfrac * (ph.tau[j1] - ph.tau[j0]);
        add_sample(ph.start_time + tau * ph.duration, u);
      }
    }
    add_sample(ph.start_time + ph.duration, ph.u.back().data());
  }
  for (std::size_t p = 0; p + 1 < previous.size(); ++p) sc.phase_durations.push_back(previous[p].duration);
  if (b.rise_phase) {  // the rise is part of the first vehicle phase
    sc.phase_durations[1] += sc.phase_durations[0];
    sc.phase_durations.erase(sc.phase_durations.begin());
  }
  sc.end_time = previous.back().start_time + previous.back().duration;
  sc.launch_angle = previous.front().z.front()[2];
  resim.schedule = sc;
  if (globe) {  // the optimum's launch plane, and its vertical rise held as the NLP holds it
    resim.launch.azimuth = out.launch_azimuth;
    resim.target.inclination.reset();
    if (b.rise_phase) resim.schedule->vertical_rise = previous.front().duration;
  }
  resim.simulation.max_time = sc.end_time + 10.0;
  out.resimulation = core::simulate(resim);
  for (const auto& e : out.resimulation.events) {
    if (e.name == "orbital altitude reached") {
      out.resim_altitude_error = e.altitude - zf[0];
      out.resim_speed_error = e.speed - zf[1];
    }
  }
  out.resim_mass_difference = out.resimulation.final_mass - out.final_mass;
  // The guarantee: the hand-tuned flight of the same file, on the same
  // definition, is a feasible point (the guess); an optimum below it by more
  // than the NLP's own model error (its re-simulation's mass difference, at
  // least 0.01 %) is a local point or a wrong transcription, not an optimum.
  if (out.solver.success) {
    const double model_error = out.resimulation.reached_orbit ? std::abs(out.resim_mass_difference) : 0.0;
    if (settings.objective == AscentObjective::liftoff_mass) {
      // The configured vehicle is a feasible point when its flight reaches the orbit.
      const double tol = std::max(model_error, 1e-4 * m0);
      out.below_hand_tuned = hand.reached_orbit && out.liftoff_mass > mission.vehicle.liftoff_mass() + tol;
    } else if (settings.objective == AscentObjective::payload) {
      out.hand_tuned_payload_capability = simulated_payload_capability(mission);
      const double tol = std::max(model_error, 1e-4 * std::max(1.0, out.hand_tuned_payload_capability));
      out.below_hand_tuned = out.payload < out.hand_tuned_payload_capability - tol;
    } else if (hand.reached_orbit) {
      const double tol = std::max(model_error, 1e-4 * hand.final_mass);
      out.below_hand_tuned = out.final_mass < hand.final_mass - tol;
    }
  }
  out.total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace

OptimizeResult optimize_ascent(const core::Mission& mission, const OptimizeSettings& settings, const WarmStart* warm) {
  OptimizeResult r = optimize_ascent_once(mission, settings, warm);
  if (settings.terminal != TerminalCondition::circular || (r.solver.success && !r.below_hand_tuned)) return r;
  // The circular terminal leaves the circularisation stage unfired; the
  // hand-tuned flight fires it (the thesis's impulse). Where that is the
  // difference between an orbit and none, or between the hand-tuned flight
  // and an optimum below it, the stage flies its own burn (terminal
  // finite_burn): an unused stage is then the optimum's choice.
  OptimizeSettings finite = settings;
  finite.terminal = TerminalCondition::finite_burn;
  try {
    OptimizeResult f = optimize_ascent_once(mission, finite, nullptr);
    if (f.solver.success && (!r.solver.success || f.final_mass > r.final_mass || r.below_hand_tuned)) {
      f.total_seconds += r.total_seconds;
      f.finite_burn_fallback = true;
      return f;
    }
  } catch (const UnsupportedMission&) {  // no stage to fly a burn with: the circular solve's answer stands
  }
  return r;
}

double simulated_payload_capability(const core::Mission& mission) {
  const core::SimulationOptions summary_only{core::TrajectoryRows::events_only};
  auto reaches = [&](double payload) {
    core::Mission m = mission;
    m.vehicle.payload_mass = payload;
    try {
      return core::simulate(m, summary_only).reached_orbit;
    } catch (const core::ModelDomainError&) {
      return false;
    }
  };
  double lo = mission.vehicle.payload_mass, hi = lo;
  const core::SimulationResult configured = core::simulate(mission, summary_only);
  if (configured.reached_orbit) {
    // Step up until a payload fails: the unused propellant is the first-order
    // margin, so a few steps of it bracket the limit.
    double step = std::max(1.0, configured.payload_margin);
    hi = lo + step;
    for (int k = 0; k < 40 && reaches(hi); ++k) {
      lo = hi;
      step *= 2.0;
      hi = lo + step;
    }
  } else {
    lo = 0.0;
    if (!reaches(lo)) return 0.0;
  }
  while (hi - lo > 0.01) {
    const double mid = 0.5 * (lo + hi);
    (reaches(mid) ? lo : hi) = mid;
  }
  return lo;
}

nlohmann::json solution_json(const OptimizeResult& r) {
  nlohmann::json phases = nlohmann::json::array();
  for (std::size_t p = 0; p < r.trajectory.size(); ++p) {
    const optim::PhaseTrajectory& ph = r.trajectory[p];
    nlohmann::json z = nlohmann::json::array(), u = nlohmann::json::array();
    for (const auto& v : ph.z) z.push_back(std::vector<double>(v.data(), v.data() + v.size()));
    for (const auto& v : ph.u) u.push_back(std::vector<double>(v.data(), v.data() + v.size()));
    phases.push_back({{"name", p < r.phase_names.size() ? r.phase_names[p] : ""},
                      {"start_time_s", ph.start_time},
                      {"duration_s", ph.duration},
                      {"tau", ph.tau},
                      {"states", std::move(z)},
                      {"controls", std::move(u)}});
    if (p < r.site.size()) phases.back()["site"] = r.site[p];
  }
  const auto vec = [](const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
  nlohmann::json nlp = nlohmann::json::object();
  if (r.solver.success && r.solver.x.size() > 0)
    nlp = {{"x", vec(r.solver.x)},
           {"multipliers", vec(r.solver.multipliers)},
           {"lower_bound_multipliers", vec(r.solver.lower_bound_multipliers)},
           {"upper_bound_multipliers", vec(r.solver.upper_bound_multipliers)}};
  nlohmann::json out = {{"format", "ascentopt solution 2"},
                        {"transcription", r.transcription},
                        {"nlp", std::move(nlp)},
                        {"states", {"altitude_m", "speed_m_s", "flight_path_angle_rad", "mass_kg", "range_angle_rad",
                                    "fuel_energy_GJ", "lost_work_GJ", "propellant_to_kinetic_kg",
                                    "propellant_to_potential_kg", "variable_flow_stage_burned_kg"}},
                        {"controls", {"thrust_angle_rad", "wing_angle_rad", "throttle"}},
                        {"phases", std::move(phases)}};
  // The globe model's latitude and heading, per phase beside the states
  // (speed and flight-path angle there are relative to the turning Earth).
  if (r.globe) out["site"] = {"latitude_rad", "heading_from_east_rad"};
  return out;
}

WarmStart load_warm_start(const std::string& dir) {
  const std::string source = dir + "/solution.json";
  std::ifstream in(source);
  if (!in)
    throw ConfigError(source, {{"", 0, 0, "cannot read the warm start (write one with `ascentopt optimize CONFIG --out DIR`)"}});
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(source, {{"", 0, 0, std::string("not valid JSON: ") + e.what()}});
  }
  return warm_start_from_json(j, source);
}

WarmStart warm_start_from_json(const nlohmann::json& j, const std::string& source) {
  WarmStart w;
  w.source = source;
  auto fail = [&](const std::string& path, const std::string& message) {
    throw ConfigError(w.source, {{path, 0, 0, message}});
  };
  // Format 1 (before throttling) had no throttle: it reads as full thrust.
  const std::string format = j.is_object() ? j.value("format", "") : "";
  if (format != "ascentopt solution 2" && format != "ascentopt solution 1")
    fail("format", "expected \"ascentopt solution 2\" (or 1)");
  const bool format1 = format == "ascentopt solution 1";
  if (j.contains("transcription") && j["transcription"].is_string()) w.transcription = j["transcription"].get<std::string>();
  // The NLP point is an accelerator, not the solution: one that is absent or
  // malformed leaves the start primal only.
  if (j.contains("nlp") && j["nlp"].is_object()) {
    const nlohmann::json& n = j["nlp"];
    auto vector = [&](const char* key, Eigen::VectorXd& v) {
      if (!n.contains(key) || !n[key].is_array()) return false;
      v.resize(static_cast<Eigen::Index>(n[key].size()));
      for (std::size_t i = 0; i < n[key].size(); ++i) {
        if (!n[key][i].is_number() || !std::isfinite(n[key][i].get<double>())) return false;
        v[static_cast<Eigen::Index>(i)] = n[key][i].get<double>();
      }
      return true;
    };
    optim::PrimalDualStart p;
    if (vector("x", p.x) && vector("multipliers", p.multipliers) && vector("lower_bound_multipliers", p.lower_bound_multipliers) &&
        vector("upper_bound_multipliers", p.upper_bound_multipliers))
      w.point = std::move(p);
  }
  if (!j.contains("phases") || !j["phases"].is_array() || j["phases"].empty()) fail("phases", "expected a non-empty list");
  for (std::size_t p = 0; p < j["phases"].size(); ++p) {
    const nlohmann::json& ph = j["phases"][p];
    const std::string at = "phases[" + std::to_string(p) + "]";
    auto number = [&](const char* key) {
      if (!ph.contains(key) || !ph[key].is_number() || !std::isfinite(ph[key].get<double>()))
        fail(at + "." + key, "expected a finite number");
      return ph[key].get<double>();
    };
    optim::PhaseTrajectory tr;
    if (!ph.contains("name") || !ph["name"].is_string()) fail(at + ".name", "expected a string");
    w.phase_names.push_back(ph["name"].get<std::string>());
    tr.start_time = number("start_time_s");
    tr.duration = number("duration_s");
    if (tr.duration < 0.0) fail(at + ".duration_s", "must not be negative");
    auto rows = [&](const char* key, std::size_t width) {
      std::vector<Eigen::VectorXd> out;
      if (!ph.contains(key) || !ph[key].is_array()) fail(at + "." + key, "expected a list");
      for (std::size_t k = 0; k < ph[key].size(); ++k) {
        const nlohmann::json& row = ph[key][k];
        const std::string rat = at + "." + key + "[" + std::to_string(k) + "]";
        if (!row.is_array() || row.size() != width) fail(rat, "expected " + std::to_string(width) + " numbers");
        Eigen::VectorXd v(static_cast<Eigen::Index>(width));
        for (std::size_t i = 0; i < width; ++i) {
          if (!row[i].is_number() || !std::isfinite(row[i].get<double>())) fail(rat, "expected finite numbers");
          v[static_cast<Eigen::Index>(i)] = row[i].get<double>();
        }
        out.push_back(std::move(v));
      }
      return out;
    };
    tr.z = rows("states", NZ);
    tr.u = rows("controls", format1 ? Model::NU - 1 : Model::NU);
    if (format1) {
      for (auto& u : tr.u) {
        u.conservativeResize(Model::NU);
        u[Model::NU - 1] = 1.0;
      }
    }
    if (!ph.contains("tau") || !ph["tau"].is_array()) fail(at + ".tau", "expected a list");
    for (const auto& t : ph["tau"]) {
      if (!t.is_number() || !(t.get<double>() >= 0.0 && t.get<double>() <= 1.0)) fail(at + ".tau", "expected numbers in [0, 1]");
      if (!tr.tau.empty() && t.get<double>() < tr.tau.back()) fail(at + ".tau", "must not decrease");
      tr.tau.push_back(t.get<double>());
    }
    if (tr.tau.size() < 2 || tr.z.size() != tr.tau.size() || tr.u.size() != tr.tau.size())
      fail(at, "tau, states and controls need the same length, at least 2");
    if (j.contains("site")) {  // a globe-model solution
      std::vector<std::array<double, 2>> site;
      for (const Eigen::VectorXd& v : rows("site", 2)) site.push_back({v[0], v[1]});
      if (site.size() != tr.tau.size()) fail(at + ".site", "needs one row per point, as tau");
      w.site.push_back(std::move(site));
    }
    w.phases.push_back(std::move(tr));
  }
  return w;
}

}  // namespace ascentopt::problems

