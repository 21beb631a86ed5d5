#pragma once
// Three-dimensional launch over a rotating spherical Earth (Betts' Delta III,
// Practical Methods for Optimal Control 2nd ed. ex. 6.15, and any vehicle of
// the same form): a multi-phase collocation NLP on core/dynamics3d.hpp with
// terminal conditions in orbital elements (core/orbital_elements.hpp),
// maximising the final mass; the energy ledger and lambda breakdown of the
// optimum on the inertial velocity. docs/launch3d.md describes the model.
//
// Control: the thrust direction as a unit vector u (three controls) with the
// path constraint |u|^2 = 1, not two angles. The angles (pitch/yaw, or
// azimuth/elevation) are singular where the direction passes the pole of
// their frame (an inertial frame's pole can be crossed by a real ascent; a
// local frame's vertical is the lift-off direction) and wrap at 2 pi, both of
// which give an NLP with zero or discontinuous derivatives; the unit vector
// is smooth everywhere, its rates are linear in u, and the one extra equality
// per point costs a 3x3 block (Betts' and GPOPS' formulation of this problem).
#include <memory>
#include <optional>
#include <string>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/dynamics3d.hpp"
#include "core/energy.hpp"
#include "core/orbital_elements.hpp"
#include "optim/collocation.hpp"
#include "optim/ipopt_solver.hpp"
#include "optim/mesh_refinement.hpp"

namespace ascentopt::problems {

// A group of identical units (boosters) or one stage; masses per unit.
struct Launch3dStage {
  std::string name;
  int count = 1;
  double total_mass = 0.0;   // kg, loaded
  double propellant = 0.0;   // kg
  double thrust = 0.0;       // N, vacuum = sea level (Betts)
  double mass_flow = 0.0;    // kg/s
  double exhaust_speed() const { return thrust / mass_flow; }  // C = Isp g0
};

struct Launch3dPhase {
  std::string name;
  std::vector<std::size_t> burn;   // stage groups whose engines run
  std::vector<std::size_t> drop;   // stage groups dropped at the end (with what propellant is left)
  std::optional<double> duration;  // s: fixed length; else free in [min_duration, max_duration]
  double min_duration = 0.0, max_duration = 0.0;
};

// Terminal conditions: any subset of the five elements, or a circular orbit.
struct Launch3dTarget {
  enum class Kind { elements, circular } kind = Kind::elements;
  std::optional<double> semi_major_axis, eccentricity, inclination, raan, argument_of_periapsis;  // m, -, rad
  double circular_altitude = 0.0;                                                       // m (circular)
  // circular: inclination (required there) and optionally raan above.
};

struct Launch3dProblem {
  std::string name = "launch3d";
  core::PointMass3d body;          // SI: earth, atmosphere, C_D S
  double latitude = 0.0, longitude = 0.0, altitude = 0.0;  // rad, rad, m (geocentric, at t = 0)
  double payload = 0.0;            // kg
  std::vector<Launch3dStage> stages;
  std::vector<Launch3dPhase> phases;
  Launch3dTarget target;

  double liftoff_mass() const;
  void validate() const;  // std::invalid_argument on an inconsistent problem
};

// The shared solve settings with the 3-D launch's defaults: 8 intervals per
// phase, three solves, a scaled local error of 1e-8 (canonical units), each
// phase grown by what its error order asks, warm solves started with a tiny
// barrier parameter and bound push (the guess is nearly optimal), the
// Hermite-Simpson solution carried over by its quadratics. (A scaling run
// sets `intervals` per phase and mesh_iterations = 1.)
struct Launch3dSettings : optim::OcpSolveSettings {
  Launch3dSettings() {
    intervals_per_phase = 8;
    mesh_tolerance = 1e-8;
    refinement = optim::RefinementPolicy::error_order;
    ipopt = default_ipopt();
    warm_options = {{"mu_init", 1e-7}, {"bound_push", 1e-9}, {"bound_frac", 1e-9}};
    quadratic_restart = true;
  }
  static optim::IpoptOptions default_ipopt() {
    optim::IpoptOptions o;
    o.tolerance = 1e-10;
    o.constraint_tolerance = 1e-10;  // canonical units: 0.6 mm, 0.8 um/s, 3e-5 kg
    // MUMPS with the approximate minimum degree ordering: the KKT matrix of a
    // collocation NLP is a long chain of small blocks, where AMD keeps the
    // fill linear in the nodes (half the factorisation time of the automatic
    // choice at 160 intervals per phase, the same at the default mesh).
    o.integer_options["mumps_pivot_order"] = 0;
    // Workspace 100 % above MUMPS' estimate rather than Ipopt's 1000 %: the
    // estimate holds for these matrices, and the larger allocation costs
    // page faults at every factorisation (a fifth of the solve at 160).
    o.integer_options["mumps_mem_percent"] = 100;
    return o;
  }
};

// One output sample (SI, ECI).
struct Launch3dSample {
  int phase = 0;
  double time = 0.0;
  core::Vec3T<double> position{}, velocity{}, thrust_direction{};
  double mass = 0.0, altitude = 0.0, speed = 0.0, air_speed = 0.0, dynamic_pressure = 0.0;
  double latitude = 0.0, longitude = 0.0;  // geocentric, Earth-fixed (rad)
  double fuel_energy = 0.0, lost_work = 0.0, drag_loss = 0.0, steering_loss = 0.0, exhaust_loss = 0.0;  // J, cumulative
  double dm_kinetic = 0.0, dm_potential = 0.0;                                                         // kg, cumulative
};

struct Launch3dEnergy {
  double fuel = 0, lost_work = 0, exhaust = 0, steering = 0, drag = 0, accelerator = 0;  // J
  double initial_kinetic = 0, final_kinetic = 0;  // J, inertial
  double closure_rel = 0;  // |fuel - (lost work + kinetic and potential gains)| / fuel
  core::LambdaBreakdown lambda;
  // Earth rotation: the launch site's speed omega R cos(latitude) is inertial
  // kinetic energy the vehicle gets for free.
  double rotation_speed = 0;              // m/s
  double rotation_share_of_final_ke = 0;  // (V0^2/2) / (Vf^2/2), per kilogram
  // The propellant fraction the ledger would book (dm_KE integrated from rest
  // to V0 at the lift-off mass and heating value, ln(1 + V0^2/(2H)))...
  double rotation_lambda_P_KE = 0;
  // ... and its share of the kinetic allocation with it: rot / (rot + lambda_P,KE).
  double rotation_share_of_lambda_P_KE = 0;
};

struct Launch3dResult {
  optim::SolveResult solver;       // the last solve
  bool success = false;
  double objective = 0.0;          // the final mass, kg
  double final_mass = 0.0;         // kg
  double final_time = 0.0;         // s
  int mesh_iterations = 0;
  int total_iterations = 0;        // Ipopt iterations over all solves
  std::vector<int> iterations_per_mesh;
  std::vector<int> intervals;      // final mesh, per phase
  int nodes = 0;                   // collocation points of the final mesh
  int variables = 0, constraints = 0;
  double max_defect_error = 0.0;   // scaled local error of the final mesh
  bool mesh_converged = false;     // max_defect_error within the mesh tolerance
  double total_seconds = 0.0;      // wall, building and all solves
  double eval_seconds = 0.0;       // in function evaluations, all solves
  core::OrbitalElements<double> final_elements;  // SI, rad
  std::vector<std::string> phase_names;
  std::vector<double> phase_durations;  // s
  std::vector<Launch3dSample> trajectory;
  Launch3dEnergy energy;
  std::vector<optim::PhaseTrajectory> solution;  // the NLP's points, canonical units: a neighbour's warm start
};

// Collocation model in canonical units (length R_e, speed sqrt(mu/R_e),
// time R_e / that speed, mass the lift-off mass): x = (r, v, m), u = thrust
// direction, c = (|u|^2, |r|^2), psi = the five element (or circular) errors.
struct Launch3dModel {
  static constexpr int NX = 7, NQ = 0, NU = 3, NC = 2, NT = 5;
  core::PointMass3d body;                      // canonical units
  std::vector<core::Propulsion3d> propulsion;  // per phase
  Launch3dTarget target;                       // SI target, converted below
  double length_unit = 1.0;
  std::array<bool, 5> active{};                // rows constrained
  std::array<double, 5> goal{};                // targets in canonical units / rad

  template <class T>
  void rates(int phase, const T* x, const T* u, T* dx, T*) const {
    const core::Vec3T<T> r{x[0], x[1], x[2]}, v{x[3], x[4], x[5]}, d{u[0], u[1], u[2]};
    const core::PointMass3dRates<T> k = body.rhs(r, v, x[6], d, propulsion[static_cast<std::size_t>(phase)]);
    for (int j = 0; j < 3; ++j) {
      dx[j] = k.position_rate[j];
      dx[3 + j] = k.velocity_rate[j];
    }
    dx[6] = k.mass_rate;
  }
  template <class T>
  void path(int, const T* x, const T* u, T* c) const {
    c[0] = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
    c[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
  }
  template <class T>
  void terminal(const T* z, T* psi) const {
    using std::sqrt;
    const core::Vec3T<T> r{z[0], z[1], z[2]}, v{z[3], z[4], z[5]};
    for (int l = 0; l < NT; ++l) psi[l] = T(0.0);
    if (target.kind == Launch3dTarget::Kind::circular) {
      const T rn = sqrt(core::dot3(r, r)), v2 = core::dot3(v, v);
      const core::Vec3T<T> h = core::cross3(r, v);
      psi[0] = rn - goal[0];
      psi[1] = core::dot3(r, v) / (rn * sqrt(v2));       // sin(flight-path angle)
      psi[2] = v2 * rn - 1.0;                           // V^2 / V_circ^2 - 1 (mu = 1)
      psi[3] = h[2] / sqrt(core::dot3(h, h)) - goal[3];  // cos i - cos i*
      if (active[4]) psi[4] = core::angle_difference(core::smooth_atan2(h[0], -h[1]), goal[4]);
      return;
    }
    const core::OrbitalElements<T> el = core::cartesian_to_elements(r, v, 1.0);
    if (active[0]) psi[0] = el.semi_major_axis - goal[0];
    if (active[1]) psi[1] = el.eccentricity - goal[1];
    if (active[2]) psi[2] = core::angle_difference(el.inclination, goal[2]);
    if (active[3]) psi[3] = core::angle_difference(el.raan, goal[3]);
    if (active[4]) psi[4] = core::angle_difference(el.argument_of_periapsis, goal[4]);
  }
  template <class T>
  T objective(const T* z) const {
    return z[6];
  }
};

// The first-mesh NLP with its cold-start guess (for derivative checks).
struct Launch3dNlp {
  Launch3dModel model;
  std::unique_ptr<optim::Collocation<Launch3dModel>> nlp;
};
std::unique_ptr<Launch3dNlp> build_launch3d_nlp(const Launch3dProblem& problem, const Launch3dSettings& settings);

// Cold start, solve, refine the mesh, and the ledger of the optimum.
// warm: a converged solution of a neighbouring problem (Launch3dResult::solution,
// the same phases), the first guess instead of the cold start.
Launch3dResult optimize_launch3d(const Launch3dProblem& problem, const Launch3dSettings& settings,
                                 const std::vector<optim::PhaseTrajectory>* warm = nullptr);
// The solution as JSON and back (a study's continuation); the reader
// returns nothing for a document that is not one.
nlohmann::json launch3d_solution_json(const Launch3dResult& result);
std::optional<std::vector<optim::PhaseTrajectory>> launch3d_solution_from_json(const nlohmann::json& j);

// The console report, output files.
std::string launch3d_report(const Launch3dProblem& problem, const Launch3dResult& result);
std::string launch3d_trajectory_csv(const Launch3dResult& result);
std::string launch3d_summary_json(const Launch3dProblem& problem, const Launch3dSettings& settings,
                                  const Launch3dResult& result);

}  // namespace ascentopt::problems
