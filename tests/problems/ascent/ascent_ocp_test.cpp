// The optimal ascent: exact derivatives of the ascent NLP, the
// optimum against the hand-tuned flight, and the optimal controls flown
// through the exact thesis models.
#include "problems/ascent/ascent_ocp.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <tuple>

#include "tests/support/nlp_derivative_check.hpp"
#include "problems/ascent/mission_config.hpp"
#include "tests/support/test_paths.hpp"

namespace {
using namespace ascentopt;
using ascentopt::testing::source_path;
namespace check = ascentopt::testing;

// Every defect, path, linkage and terminal row of a mission's NLP at the
// hand-tuned guess against central differences, every column of the
// Hessian of the Lagrangian included (all phases, every point type, the
// terminal rows; 3 intervals per phase keep n near 500, quick under the
// sanitizers). In the scaled problem, as Ipopt sees it, with steps of 1e-7
// in scaled units (the launch at 1 m/s makes the flight-path rates vary on
// that scale: a 1e-6 step's truncation error there is 1e-6 of the entry):
// - gradient and Jacobian from differences of the values: scaled error 1e-6
//   absolute (a wrong term shows at 1e-3 or more; the differences' own
//   error measured 2e-8 to 8e-8); a scaled entry above 1e-6 must be
//   declared;
// - the Hessian of f + lambda' g from differences of the exact gradient and
//   Jacobian, with multipliers of one size in the scaled problem (lambda_r
//   = s_r t_r, t from -1 to 1 over the rows, as Ipopt's are; unscaled ones
//   would weight the altitude defects 1e5 times the mass rows and bury the
//   latter): each entry within 1e-6 of the largest of one and the entries
//   of its row and column (entries span 1 to 3e5 here, the launch point's
//   largest, so one bound for all would pass any error below 0.3
//   elsewhere), plus 4 times the estimated round-off of its difference.
//   Measured: 1e-8 of the entry at the launch (truncation, (step / V)^2),
//   2e-7 at the impulsive terminal point (round-off of its large terminal
//   terms; it grows as the step shrinks), 8 times below the bound. An entry
//   above 1e-8 of the same reference must be declared.
// The constraints and objective at a line search's trial point come from a
// double evaluation of the models, the derivatives from their jets
// (optim/collocation.hpp): both must be the same function. At x the two
// values agree to round-off (measured below; bound 1e-12 of each scaled
// row, or of one), which a model branching on its scalar type would break.
template <class Model>
void expect_values_match_jets(optim::Collocation<Model>& nlp, const Eigen::VectorXd& x) {
  const int m = nlp.num_constraints();
  Eigen::VectorXd from_doubles(m), from_jets(m), jac(nlp.jacobian_pattern().size());
  nlp.constraints(x.data(), from_doubles.data());
  const double f_doubles = nlp.objective(x.data());
  nlp.jacobian_values(x.data(), jac.data());  // the jets at x
  nlp.constraints(x.data(), from_jets.data());
  const double f_jets = nlp.objective(x.data());
  const Eigen::VectorXd scale = nlp.constraint_scaling();
  double worst = 0.0;
  for (int r = 0; r < m; ++r)
    worst = std::max(worst, std::abs(from_doubles[r] - from_jets[r]) * scale[r] / std::max(1.0, std::abs(from_jets[r]) * scale[r]));
  std::printf("trial-point values against the jets': worst scaled row %.2e, objective %.2e\n", worst,
              std::abs(f_doubles - f_jets) / std::max(1.0, std::abs(f_jets)));
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(std::abs(f_doubles - f_jets), 1e-12 * std::max(1.0, std::abs(f_jets)));
}

template <class Model>
void check_derivatives(optim::Collocation<Model>& nlp, const Eigen::VectorXd* at = nullptr, double derivative_step = 1e-7) {
  expect_values_match_jets(nlp, at ? *at : nlp.initial_guess());
  check::DerivativeCheckOptions o;
  o.step_units = check::StepUnits::scaled;
  o.value_step = 1e-7;
  o.derivative_step = derivative_step;
  o.compare = check::CompareIn::scaled_problem;
  o.gradient = o.jacobian = {1e-6, check::Tolerance::Of::one};
  o.jacobian_sparsity = 1e-6;
  o.hessian = {1e-6, check::Tolerance::Of::largest_in_its_row_or_column_or_one};
  o.hessian_roundoff = 4.0;
  o.hessian_sparsity = 1e-8;
  o.sigma = 1.0;
  o.multipliers = Eigen::VectorXd::LinSpaced(nlp.num_constraints(), -1.0, 1.0).cwiseProduct(nlp.constraint_scaling());
  check::name_ocp_layout(nlp, o);
  const check::DerivativeCheckReport r = check::expect_nlp_derivatives(nlp, at ? *at : nlp.initial_guess(), o);
  std::printf("%s", check::describe(r, o).c_str());
}

void check_ascent_derivatives(const core::Mission& m, const problems::OptimizeSettings& st) {
  if (m.models.globe) check_derivatives(*problems::build_ascent_globe_nlp(m, st)->nlp);
  else check_derivatives(*problems::build_ascent_nlp(m, st)->nlp);
}

void check_ascent_derivatives(const std::string& config, const problems::OptimizeSettings& st) {
  check_ascent_derivatives(problems::load_mission(source_path("configs/" + config)).mission, st);
}

// Delta II with the AJ10-118K as the last stage, circularising itself
// (the Star-48B's mass counted with the payload, so the mass in orbit is
// the AJ10's propellant left: the objective does not saturate), and the
// RS-27A throttleable down to min_throttle.
core::Mission throttled_delta2(double min_throttle) {
  core::Mission m = problems::load_mission(source_path("configs/delta2.yaml")).mission;
  core::Vehicle& v = m.vehicle;
  EXPECT_EQ(v.stages.back().name, "star48b");
  v.payload_mass += v.stages.back().total_propellant() + v.stages.back().total_inert();
  v.stages.pop_back();
  v.circularisation_stage = 3;
  v.phases.back().drop_at_end.clear();
  v.stages[2].engine->rocket.min_throttle = min_throttle;
  return m;
}

TEST(AscentNlp, JacobianAndHessianMatchCentralDifferences) {
  problems::OptimizeSettings st;  // Delta II, 3 intervals per phase
  st.intervals_per_phase = 3;
  check_ascent_derivatives("delta2.yaml", st);
}

TEST(AscentNlp, CompressedHermiteSimpsonHasExactDerivatives) {
  // The midpoint states eliminated: every midpoint rate and path row (the
  // four ascent rows) chained to both nodes' states, controls and the
  // phase duration, and the quadrature states' Simpson rows; the throttled
  // vehicle adds the variable-flow slot and the free phase.
  problems::OptimizeSettings st;
  st.intervals_per_phase = 3;
  st.transcription = optim::Transcription::hermite_simpson_compressed;
  check_ascent_derivatives("delta2.yaml", st);
  st.terminal = problems::TerminalCondition::circular;
  check_ascent_derivatives(throttled_delta2(0.4), st);
}

TEST(AscentNlp, ThrottledPhasesHaveExactDerivativesToo) {
  // The throttle control in the rates and the axial-acceleration row, the
  // RS-27A's propellant state across three phases and its add-back at the
  // drop, the free RS-27A phase.
  problems::OptimizeSettings st;
  st.intervals_per_phase = 3;
  st.terminal = problems::TerminalCondition::circular;
  check_ascent_derivatives(throttled_delta2(0.4), st);
}

// The RABCC's derivative checks: 3 intervals, no vertical rise, the wing
// free, the circular terminal.
problems::OptimizeSettings rabcc_derivative_settings() {
  problems::OptimizeSettings st;
  st.intervals_per_phase = 3;
  st.vertical_rise = 0.0;
  st.min_wing_angle = -5.0 * core::kDegToRad;
  st.max_wing_angle = 20.0 * core::kDegToRad;
  st.terminal = problems::TerminalCondition::circular;
  return st;
}

TEST(AscentNlp, AirBreathingPhasesHaveExactDerivativesToo) {
  // The RABCC: eq 54's thrust and fuel flow in the rates, the fuel-burned
  // state and its reset at the drop, the Tt0/Tt4 path row, the wing free.
  check_ascent_derivatives("rabcc.yaml", rabcc_derivative_settings());
}

TEST(AscentNlp, PayloadObjectiveAndKeptStageFloorsHaveExactDerivatives) {
  // The payload a variable (the free first mass in the objective and, with
  // the circular terminal, in the floor row), and the impulsive terminal
  // with the AJ10-118K kept into orbit: the floor is the final mass less the
  // Star-48B's propellant (AscentModel::floor_per_final_mass).
  for (const auto terminal : {problems::TerminalCondition::circular, problems::TerminalCondition::impulsive}) {
    problems::OptimizeSettings st;
    st.intervals_per_phase = 3;
    st.terminal = terminal;
    st.objective = problems::AscentObjective::payload;
    check_ascent_derivatives("delta2.yaml", st);
    const auto built = problems::build_ascent_nlp(problems::load_mission(source_path("configs/delta2.yaml")).mission, st);
    EXPECT_EQ(built->model.floor_per_final_mass, terminal == problems::TerminalCondition::impulsive ? 1.0 : 0.0);
  }
}

// Delta II's RS-27A / AJ10-118K split as design variables (optimize.design):
// the loads within the bounds of tune's share [0.85, 0.97], inert fractions
// and liftoff mass fixed.
problems::DesignSettings delta2_split_design() {
  problems::DesignSettings d;
  d.stages = {{"stage1", 86986.0, 99266.0}, {"stage2", 2820.0, 14099.0}};
  return d;
}

TEST(AscentNlp, DesignVariablesHaveExactDerivatives) {
  // The loads in the RS-27A's depletion-ended phase length (a linear row),
  // its drop's mass jump, the AJ10's depletion bound on its free burn, the
  // liftoff row and the floor (the kept AJ10's case grows with its load).
  problems::OptimizeSettings st;
  st.intervals_per_phase = 3;
  st.terminal = problems::TerminalCondition::circular;
  st.design = delta2_split_design();
  check_ascent_derivatives("delta2.yaml", st);
}

struct Optimised {
  core::Mission mission;
  problems::OptimizeResult result;
};

Optimised optimise(const core::Mission& mission, const problems::OptimizeSettings& st, const std::string& label) {
  Optimised o;
  o.mission = mission;
  o.result = problems::optimize_ascent(o.mission, st);
  const auto& r = o.result;
  std::printf("%s: %s, %d iterations, mesh %d, optimal %.2f kg vs hand-tuned %.2f kg; re-simulation dh %.1f m dV %.3f m/s "
              "dm %.2f kg; lambda KE %.4f PE %.4f LOSS %.4f; %.2f s\n",
              label.c_str(), r.solver.status.c_str(), r.solver.iterations, r.mesh_iterations, r.final_mass,
              r.hand_tuned_final_mass, r.resim_altitude_error, r.resim_speed_error, r.resim_mass_difference, r.lambda.P_KE,
              r.lambda.P_PE, r.lambda.P_LOSS, r.total_seconds);
  return o;
}

Optimised optimise(const std::string& config, optim::Transcription tr = optim::Transcription::hermite_simpson) {
  problems::OptimizeSettings st = problems::load_optimize_settings(source_path("configs/" + config));
  st.transcription = tr;
  return optimise(problems::load_mission(source_path("configs/" + config)).mission, st, config);
}

// The shipped Delta II's optimum is degenerate: payload plus an untouched
// Star-48B (4173.10 kg whatever the transcription or limit), so tests of
// agreement, limits and restarts could not fail on it. This variant, the
// AJ10-118K circularising itself at fixed thrust, has an objective (the AJ10
// propellant left) that every change of the path moves.
core::Mission self_circularising_delta2() { return throttled_delta2(1.0); }

problems::OptimizeSettings delta2_settings(optim::Transcription tr = optim::Transcription::hermite_simpson) {
  problems::OptimizeSettings st = problems::load_optimize_settings(source_path("configs/delta2.yaml"));
  st.transcription = tr;
  return st;
}

TEST(OptimalAscent, DeltaIIBeatsHandTunedAndFliesTheExactModels) {
  const Optimised o = optimise("delta2.yaml");
  const auto& r = o.result;
  ASSERT_TRUE(r.solver.success) << r.solver.status;
  EXPECT_LT(r.solver.max_violation, 1e-6);
  EXPECT_GE(r.final_mass, r.hand_tuned_final_mass);
  // Bounds on re-simulating the optimal controls with the exact thesis
  // models (1 km and 5 m/s: what a guidance designer could fly) (7-region atmosphere with its jumps, the Mach-4 body-drag switch).
  EXPECT_LT(std::abs(r.resim_altitude_error), 1000.0);
  EXPECT_LT(std::abs(r.resim_speed_error), 5.0);
  ASSERT_TRUE(r.resimulation.reached_orbit) << r.resimulation.failure_message;
  // The lambda breakdown at the optimum is a partition of the liftoff mass:
  // P from the trajectory's mass jumps, UP from the stages' bookkeeping, so
  // the sum checks that the drops remove what the dropped stages weigh.
  EXPECT_NEAR(r.lambda.P + r.lambda.UP + r.lambda.D + r.lambda.PL, 1.0, 1e-12);
  EXPECT_GT(r.lambda.P_KE, 0.0);
  EXPECT_GT(r.lambda.P_LOSS, 0.0);
  // One definition of the mass in orbit (issue 16): the phase plan drops the
  // AJ10-118K after the last burn, the optimum keeps it with what is left in
  // it. By hand, from the burn's length alone: the mass in orbit is the
  // payload, the untouched Star-48B (2141 kg, the circular terminal burns
  // none of it), the AJ10's case (949 kg) and its 6004 kg load less what
  // its rated flow burned.
  ASSERT_EQ(r.kept_stages, std::vector<std::string>{"stage2"});
  EXPECT_EQ(r.dropped_propellant, 0.0);
  const core::Stage& aj10 = o.mission.vehicle.stages[3];
  double aj10_burn = -1.0;
  for (std::size_t p = 0; p < r.phase_names.size(); ++p)
    if (r.phase_names[p] == "AJ10-118K") aj10_burn = r.trajectory[p].duration;
  ASSERT_GT(aj10_burn, 0.0);
  const double aj10_left = 6953.0 - 949.0 - aj10.engine->rocket.mass_flow * aj10_burn;
  EXPECT_GE(aj10_left, 0.0);
  // Mass in orbit against the stack by hand: 1e-6 kg of the 5.8 t is the
  // NLP's constraint tolerance (8e-9 relative) on the mass defects.
  EXPECT_NEAR(r.final_mass, 2032.1 + 2141.0 + 949.0 + aj10_left, 1e-3);
  const double unused = 2141.0 - 132.0 + aj10_left;
  EXPECT_NEAR(r.lambda.UP * o.mission.vehicle.liftoff_mass(), unused, 1e-3);
  // The re-simulation keeps the stage too: its mass in orbit is the NLP's
  // within the model error (1 kg bound; 1.2 kg measured -> 2 kg).
  EXPECT_LT(std::abs(r.resim_mass_difference), 2.0);
  EXPECT_FALSE(r.below_hand_tuned);
}

TEST(OptimalAscent, RabccBeatsHandTunedWithAirBreathingLeg) {
  // Rocket / air-breather / rocket (thesis Table 5.7) with the wing free:
  // the air-breathing leg's fuel is a state, Tt0/Tt4 a path bound, the
  // subsonic wing (linear in |alpha|) regularised by control smoothing.
  const Optimised o = optimise("rabcc.yaml");
  const auto& r = o.result;
  ASSERT_TRUE(r.solver.success) << r.solver.status;
  // max_violation is unscaled: the largest rows are in pascals (q <= 400 kPa).
  EXPECT_LT(r.solver.max_violation, 1e-2);
  EXPECT_GE(r.final_mass, r.hand_tuned_final_mass);
  ASSERT_TRUE(r.resimulation.reached_orbit) << r.resimulation.failure_message;
  EXPECT_LT(std::abs(r.resim_speed_error), 5.0);
  // The replay needs a converged mesh: with intervals still above the
  // tolerance it read 0.8-10 km, and with the coast's old 300 s bound 3-17
  // km. Converged, it still depends on the round-off path to the optimum
  // (the solution is a near-flat family): 0.16-1.24 km across MUMPS
  // orderings and initial meshes (AMF, the default: 1.24 km, -3.1 m/s; AMD
  // 0.94 km; PORD 0.37 km). Hence 2 km here; the speed meets the 5 m/s bound.
  EXPECT_LT(r.max_defect_error, 1e-6);
  EXPECT_LT(std::abs(r.resim_altitude_error), 2000.0);
  // The initial rockets and the air-breather are dropped with propellant
  // left: the sum checks the jumps against the rated flow over the free
  // first leg and the air-breather's fuel state.
  EXPECT_NEAR(r.lambda.P + r.lambda.UP + r.lambda.D + r.lambda.PL, 1.0, 1e-12);
}

// The largest |q alpha| (Pa rad) over a solution's points, from the model's
// own path row.
double peak_q_alpha(const problems::AscentModel& model, const problems::OptimizeResult& r) {
  double peak = 0.0;
  for (std::size_t p = 0; p < r.trajectory.size(); ++p)
    for (std::size_t j = 0; j < r.trajectory[p].z.size(); ++j) {
      double c[problems::AscentModel::NC];
      model.path(static_cast<int>(p), r.trajectory[p].z[j].data(), r.trajectory[p].u[j].data(), c);
      peak = std::max(peak, std::abs(c[3]));
    }
  return peak;
}

TEST(OptimalAscent, QAlphaLimitHoldsAtEveryPoint) {
  const core::Mission mission = self_circularising_delta2();
  problems::OptimizeSettings st = problems::load_optimize_settings(source_path("configs/delta2.yaml"));
  const auto built = problems::build_ascent_nlp(mission, st);
  const problems::OptimizeResult free = problems::optimize_ascent(mission, st);
  ASSERT_TRUE(free.solver.success) << free.solver.status;
  const double free_peak = peak_q_alpha(built->model, free);
  ASSERT_GT(free_peak, 0.0);
  st.max_q_alpha = 0.5 * free_peak;  // halve the free optimum's load: the row must be active
  const problems::OptimizeResult held = problems::optimize_ascent(mission, st);
  ASSERT_TRUE(held.solver.success) << held.solver.status;
  std::printf("q alpha: free optimum %.0f Pa deg, %.2f kg; limited to %.0f Pa deg: %.2f kg\n", free_peak / core::kDegToRad,
              free.final_mass, st.max_q_alpha / core::kDegToRad, held.final_mass);
  // Met at every collocation point to Ipopt's tolerance (1e-6 scaled by 1e-4).
  EXPECT_LT(peak_q_alpha(built->model, held), st.max_q_alpha * (1.0 + 1e-6) + 1e-2);
  // A constraint on the optimum cannot raise the optimal mass; on this
  // non-degenerate objective the active limit costs mass (measured 2.3 kg).
  EXPECT_LE(held.final_mass, free.final_mass + 1e-3);
  EXPECT_LT(held.final_mass, free.final_mass - 0.1);
}

TEST(OptimalAscent, ThrustAngleRateBoundHoldsBetweenEveryPair) {
  const core::Mission mission = self_circularising_delta2();
  problems::OptimizeSettings st = problems::load_optimize_settings(source_path("configs/delta2.yaml"));
  const problems::OptimizeResult free = problems::optimize_ascent(mission, st);
  ASSERT_TRUE(free.solver.success) << free.solver.status;
  auto peak_rate = [](const problems::OptimizeResult& r) {
    double peak = 0.0;
    for (const auto& ph : r.trajectory)
      for (std::size_t j = 0; j + 1 < ph.tau.size(); ++j)
        peak = std::max(peak, std::abs(ph.u[j + 1][0] - ph.u[j][0]) / ((ph.tau[j + 1] - ph.tau[j]) * ph.duration));
    return peak;
  };
  const double free_rate = peak_rate(free);
  st.max_thrust_angle_rate = 0.5 * free_rate;
  const problems::OptimizeResult held = problems::optimize_ascent(mission, st);
  ASSERT_TRUE(held.solver.success) << held.solver.status;
  std::printf("thrust-angle rate: free optimum %.3f deg/s, %.2f kg; limited to %.3f deg/s: %.2f kg\n",
              free_rate / core::kDegToRad, free.final_mass, st.max_thrust_angle_rate / core::kDegToRad, held.final_mass);
  EXPECT_LT(peak_rate(held), st.max_thrust_angle_rate * (1.0 + 1e-6) + 1e-9);
  EXPECT_LE(held.final_mass, free.final_mass + 1e-3);
  EXPECT_LT(held.final_mass, free.final_mass - 0.01);  // active, on a non-degenerate objective (measured 0.14 kg)
}

// A 4 g axial limit the fixed-thrust vehicle cannot meet (the RS-27A alone
// at burn-out: thrust * cos(30 deg) over its mass is above 4 g, and the
// drag at 115 km is nil), met by throttling the RS-27A (range 40-100 %).
TEST(OptimalAscent, ThrottlingMeetsAnAxialLimitFixedThrustCannot) {
  constexpr double kLimit = 4.0;  // g
  const core::Mission fixed = throttled_delta2(1.0);
  const core::Mission throttled = throttled_delta2(0.4);
  const core::Vehicle& v = fixed.vehicle;
  const double burnout_mass = v.payload_mass + v.stages[3].total_propellant() + v.stages[3].total_inert() +
                              v.stages[2].total_inert();
  problems::OptimizeSettings st = problems::load_optimize_settings(source_path("configs/delta2.yaml"));
  ASSERT_GT(v.stages[2].engine->rocket.thrust() * std::cos(st.max_thrust_angle) / burnout_mass / fixed.models.constants.g0,
            kLimit + 0.5);

  const problems::OptimizeResult fixed_opt = problems::optimize_ascent(fixed, st);
  const problems::OptimizeResult free = problems::optimize_ascent(throttled, st);
  st.max_axial_accel_g = kLimit;
  const problems::OptimizeResult held = problems::optimize_ascent(throttled, st);
  for (const auto* r : {&fixed_opt, &free, &held}) ASSERT_TRUE(r->solver.success) << r->solver.status;
  std::printf("throttle: fixed thrust %.2f kg, throttled %.2f kg, throttled with %.0f g %.2f kg; re-simulation dh %.1f m dV "
              "%.3f m/s dm %.2f kg\n",
              fixed_opt.final_mass, free.final_mass, kLimit, held.final_mass, held.resim_altitude_error,
              held.resim_speed_error, held.resim_mass_difference);
  // Full throttle is feasible for the throttled vehicle, and a limit cannot
  // raise the optimum (1e-3 kg: Ipopt's tolerance on the objective).
  EXPECT_GE(free.final_mass, fixed_opt.final_mass - 1e-3);
  EXPECT_LE(held.final_mass, free.final_mass + 1e-3);

  // Met at every collocation point (1e-6 scaled by 0.1 g), by throttling.
  const auto built = problems::build_ascent_nlp(throttled, st);
  double peak_g = 0.0, lowest_throttle = 1.0;
  for (std::size_t p = 0; p < held.trajectory.size(); ++p)
    for (std::size_t j = 0; j < held.trajectory[p].z.size(); ++j) {
      double c[problems::AscentModel::NC];
      built->model.path(static_cast<int>(p), held.trajectory[p].z[j].data(), held.trajectory[p].u[j].data(), c);
      peak_g = std::max(peak_g, c[1]);
      lowest_throttle = std::min(lowest_throttle, held.trajectory[p].u[j][2]);
    }
  EXPECT_LT(peak_g, kLimit + 1e-5);
  EXPECT_LT(lowest_throttle, 0.9);
  EXPECT_GE(lowest_throttle, 0.4 - 1e-9);

  // The throttled controls flown with the exact models: the 1 km / 5 m/s bounds,
  // and the RS-27A's propellant booked right (a slip in the state or the
  // drop would show as hundreds of kilograms). The flown peak may exceed the
  // limit between points and through the exact models' differences: 1 %.
  ASSERT_TRUE(held.resimulation.reached_orbit) << held.resimulation.failure_message;
  EXPECT_LT(std::abs(held.resim_altitude_error), 1000.0);
  EXPECT_LT(std::abs(held.resim_speed_error), 5.0);
  EXPECT_LT(std::abs(held.resim_mass_difference), 5.0);
  double flown_peak = 0.0;
  for (const auto& row : held.resimulation.trajectory) flown_peak = std::max(flown_peak, row.axial_accel_g);
  std::printf("flown peak axial acceleration %.4f g\n", flown_peak);
  EXPECT_LT(flown_peak, kLimit * 1.01);
}

// A free first phase split by the vertical rise: the RABCC's initial
// rockets (altitude-ended, so free in length) burn through the rise and the
// rest of the phase, and are dropped at its end with what is left. The mass
// jump into the air-breathing leg must remove their inert mass and that
// leftover, loaded less mdot (rise + rest), for any length of the rest.
TEST(AscentNlp, DropAfterAFreeFirstPhaseCountsThePropellantBurnedInTheRise) {
  const core::Mission m = problems::load_mission(source_path("configs/rabcc.yaml")).mission;
  problems::OptimizeSettings st = problems::load_optimize_settings(source_path("configs/rabcc.yaml"));
  st.vertical_rise = 10.0;
  const auto built = problems::build_ascent_nlp(m, st);
  const auto& phases = built->model.phases;
  ASSERT_GE(phases.size(), 3u);
  ASSERT_EQ(phases[0].name, "initial rockets (vertical rise)");
  ASSERT_EQ(phases[1].name, "initial rockets");
  const core::Stage& rockets = m.vehicle.stages[0];
  const double mdot = rockets.count * rockets.engine->rocket.mass_flow;
  // The linkage into phase 2: m_start = m_end(previous) + jump + jump_per_previous_duration * duration.
  const optim::PhaseSpec& next = built->nlp->spec().phases[2];
  EXPECT_NEAR(next.jump_per_previous_duration[3], mdot, 1e-9 * mdot);
  for (double rest : {20.0, 60.0}) {
    const double jump = -next.jump[3] - next.jump_per_previous_duration[3] * rest;
    EXPECT_NEAR(jump, rockets.total_inert() + rockets.total_propellant() - mdot * (st.vertical_rise + rest), 1e-6) << rest;
  }
}

TEST(AscentNlp, TwoVariableFlowStagesAreRefusedByName) {
  // One propellant state serves an air-breather or a throttleable rocket:
  // RABCC with a throttleable final rocket has both.
  core::Mission m = problems::load_mission(source_path("configs/rabcc.yaml")).mission;
  m.vehicle.stages[2].engine->rocket.min_throttle = 0.5;
  problems::OptimizeSettings st;
  st.vertical_rise = 0.0;
  try {
    problems::build_ascent_nlp(m, st);
    FAIL() << "expected the second variable-flow stage to be refused";
  } catch (const problems::UnsupportedMission& e) {
    EXPECT_NE(std::string(e.what()).find("'airbreather' and 'final_rocket'"), std::string::npos) << e.what();
    EXPECT_EQ(e.key_path(), "vehicle.stages[2]");
  }
}

TEST(AscentNlp, AMissionTheOptimiserCannotTakeIsAnInputErrorNamingItsKey) {
  // The same two variable-flow stages through the CLI: a valid mission file
  // the optimiser cannot take is an input error (exit 2) naming its key.
  const std::string dir = ascentopt::testing::scratch_path("unsupported").string();
  std::filesystem::create_directories(dir);
  std::ifstream in(source_path("configs/rabcc.yaml"));
  std::string text((std::istreambuf_iterator<char>(in)), {});
  ASSERT_EQ(text.find("min_throttle"), std::string::npos) << "the shipped rabcc.yaml has a throttle already";
  const std::size_t final_engine = text.find("type: rocket", text.find("name: final_rocket"));
  ASSERT_NE(final_engine, std::string::npos);
  text.insert(final_engine + std::string("type: rocket").size(), ", min_throttle: 0.5");
  std::ofstream(dir + "/two_slots.yaml") << text;
  const auto r = ascentopt::testing::run("optimize " + dir + "/two_slots.yaml");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("vehicle.stages[2]"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("cannot take this mission"), std::string::npos) << r.output;
}

// Delta II perturbed as an analyst perturbs a mission: payload, every Isp
// (thrust kept: the mass flows follow), the orbit (burnout and the altitude
// target following it).
core::Mission perturbed_delta2(double payload_factor, double isp_factor, double orbit_m) {
  core::Mission m = problems::load_mission(source_path("configs/delta2.yaml")).mission;
  m.vehicle.payload_mass *= payload_factor;
  for (core::Stage& s : m.vehicle.stages) {
    s.engine->rocket.exhaust_speed *= isp_factor;
    s.engine->rocket.mass_flow /= isp_factor;
  }
  m.target.orbital_altitude = m.target.burnout_altitude = orbit_m;
  m.guidance.thrust_vector->target_altitude = orbit_m + 6000.0;
  return m;
}

TEST(OptimalAscent, PayloadCapabilityIsWhereTheMassInOrbitRunsOutOfPropellant) {
  // Two formulations, one answer. The payload objective's capability P on
  // Delta II (circular terminal: the AJ10-118K burns into the orbit and is
  // kept, the Star-48B rides along) burns the AJ10 dry; the mass-in-orbit
  // objective with the payload set to P then has nothing left to save
  // (mass in orbit = P + Star-48B + AJ10 case), and with 100 kg less it
  // saves propellant, a share of those 100 kg. Tolerances: the two NLPs'
  // masses agree to 0.5 kg (their meshes differ; each is 1e-6 of the
  // vehicle within its own mesh).
  const core::Mission m = problems::load_mission(source_path("configs/delta2.yaml")).mission;
  problems::OptimizeSettings st = problems::load_optimize_settings(source_path("configs/delta2.yaml"));
  st.objective = problems::AscentObjective::payload;
  const problems::OptimizeResult cap = problems::optimize_ascent(m, st);
  ASSERT_TRUE(cap.solver.success) << cap.solver.status;
  const double stack = 2141.0 + 949.0;  // Star-48B loaded, AJ10-118K empty
  std::printf("Delta II capability %.2f kg (hand-tuned guidance %.2f kg), mass in orbit %.2f kg, %d iterations, %.2f s\n",
              cap.payload, cap.hand_tuned_payload_capability, cap.final_mass, cap.solver.iterations, cap.total_seconds);
  EXPECT_NEAR(cap.final_mass, cap.payload + stack, 0.5);
  EXPECT_FALSE(cap.below_hand_tuned);
  EXPECT_GT(cap.payload, cap.hand_tuned_payload_capability);
  ASSERT_TRUE(cap.resimulation.reached_orbit) << cap.resimulation.failure_message;
  EXPECT_NEAR(cap.resimulation.final_mass, cap.final_mass, 2.0);

  problems::OptimizeSettings fm = problems::load_optimize_settings(source_path("configs/delta2.yaml"));
  core::Mission at_capability = m;
  at_capability.vehicle.payload_mass = cap.payload;
  const problems::OptimizeResult full = problems::optimize_ascent(at_capability, fm);
  ASSERT_TRUE(full.solver.success) << full.solver.status;
  EXPECT_NEAR(full.final_mass, cap.payload + stack, 0.5);
  core::Mission lighter = m;
  lighter.vehicle.payload_mass = cap.payload - 100.0;
  const problems::OptimizeResult spare = problems::optimize_ascent(lighter, fm);
  ASSERT_TRUE(spare.solver.success) << spare.solver.status;
  const double saved = spare.final_mass - (cap.payload - 100.0 + stack);
  EXPECT_GT(saved, 10.0);
  EXPECT_LT(saved, 100.0);
}

TEST(OptimalAscent, PerturbedDeltaIIMissionsAreNeverBelowTheirHandTunedFlights) {
  // The guarantee on missions the shipped file is not: wherever the
  // hand-tuned flight reaches the orbit, the optimum is at least as good on
  // the same definition (OptimizeResult::below_hand_tuned; its tolerance is
  // the NLP's own re-simulation error). One coarse mesh each: the guarantee
  // must hold on every mesh, the hand-tuned flight being the first guess.
  // (Isp -5 % at 150 km, and payload +20 % with Isp -5 %, were tried too:
  // their hand-tuned flights fail and the NLP, whose circular terminal
  // leaves the Star-48B unused, reports them infeasible; 20 s spent on
  // nothing the guarantee covers.)
  problems::OptimizeSettings st = problems::load_optimize_settings(source_path("configs/delta2.yaml"));
  st.mesh_iterations = 1;
  int flown = 0, reached = 0;
  for (const auto& [payload, isp, orbit] : {std::tuple{0.8, 1.0028, 164900.0}, std::tuple{1.2, 1.0, 189000.0},
                                            std::tuple{1.0, 1.05, 250000.0}, std::tuple{0.8, 1.05, 400000.0}}) {
    const core::Mission m = perturbed_delta2(payload, isp, orbit);
    const problems::OptimizeResult r = problems::optimize_ascent(m, st);
    ++flown;
    std::printf("payload x%.2f Isp x%.4f orbit %.0f m: %s, optimal %.2f kg, hand-tuned %.2f kg\n", payload, isp, orbit,
                r.solver.status.c_str(), r.final_mass, r.hand_tuned_final_mass);
    if (r.hand_tuned_final_mass <= 0.0) continue;
    ++reached;
    EXPECT_TRUE(r.solver.success) << r.solver.status;
    EXPECT_FALSE(r.below_hand_tuned) << r.final_mass << " < " << r.hand_tuned_final_mass;
    EXPECT_GE(r.final_mass, r.hand_tuned_final_mass - std::max(std::abs(r.resim_mass_difference), 1e-4 * r.hand_tuned_final_mass));
  }
  std::printf("%d perturbed missions, %d with a hand-tuned flight to the orbit\n", flown, reached);
  EXPECT_EQ(reached, 4);
}

TEST(OptimalAscent, DeltaIIStagingInOneSolveIsTheOptimumOfItsOwnSplit) {
  // The split solved in one NLP (the loads as variables) against the NLP of
  // the fixed vehicle at the split it found: the same mass in orbit (0.5 kg:
  // two solves from different guesses on their own meshes), and more than
  // the configured split's optimum, which the design could have kept.
  const core::Mission m = problems::load_mission(source_path("configs/delta2.yaml")).mission;
  problems::OptimizeSettings st = problems::load_optimize_settings(source_path("configs/delta2.yaml"));
  const problems::OptimizeResult fixed = problems::optimize_ascent(m, st);
  st.design = delta2_split_design();
  const problems::OptimizeResult designed = problems::optimize_ascent(m, st);
  ASSERT_TRUE(fixed.solver.success && designed.solver.success) << designed.solver.status;
  ASSERT_EQ(designed.design.size(), 2u);
  core::Mission at_split = m;
  double loaded = 0.0;
  for (const auto& d : designed.design) {
    for (core::Stage& stage : at_split.vehicle.stages) {
      if (stage.name != d.name) continue;
      stage.propellant_mass = d.propellant / stage.count;
      stage.inert_mass = d.inert / stage.count;
      // Inert fractions kept: inert / (inert + propellant) as configured.
      EXPECT_NEAR(d.inert / (d.inert + d.propellant), d.configured_inert / (d.configured_inert + d.configured_propellant), 1e-12);
    }
    loaded += d.propellant + d.inert;
  }
  EXPECT_NEAR(loaded, 101900.0 + 6953.0, 1e-6);  // the liftoff mass is fixed
  EXPECT_NEAR(designed.liftoff_mass, m.vehicle.liftoff_mass(), 1e-6);
  st.design = {};
  const problems::OptimizeResult check = problems::optimize_ascent(at_split, st);
  ASSERT_TRUE(check.solver.success) << check.solver.status;
  std::printf("Delta II split: configured %.2f kg, designed %.2f kg (stage1 %.1f kg, stage2 %.1f kg), at that split %.2f kg; "
              "%.2f s\n",
              fixed.final_mass, designed.final_mass, designed.design[0].propellant, designed.design[1].propellant,
              check.final_mass, designed.total_seconds);
  EXPECT_NEAR(designed.final_mass, check.final_mass, 0.5);
  EXPECT_GT(designed.final_mass, fixed.final_mass + 10.0);
  ASSERT_TRUE(designed.resimulation.reached_orbit) << designed.resimulation.failure_message;
  EXPECT_LT(std::abs(designed.resim_mass_difference), 2.0);
}

TEST(OptimalAscent, TheLightestDeltaIIRunsItsUpperStageDry) {
  // objective: liftoff_mass scales every rocket stage by one factor k
  // (inert fractions kept). At the lightest vehicle nothing is left to
  // save: the mass in orbit is the payload, the (scaled, untouched)
  // Star-48B and the AJ10-118K's case, and the mass-in-orbit objective on
  // the vehicle scaled by k agrees; 3 % heavier, it has propellant to
  // spare. One coarse mesh (10 intervals) for all three solves: they are
  // compared with each other, 0.5 kg being their solve-to-solve spread.
  const core::Mission m = problems::load_mission(source_path("configs/delta2.yaml")).mission;
  problems::OptimizeSettings st = problems::load_optimize_settings(source_path("configs/delta2.yaml"));
  st.mesh_iterations = 1;
  st.intervals_per_phase = 10;
  problems::OptimizeSettings lightest = st;
  lightest.objective = problems::AscentObjective::liftoff_mass;
  const problems::OptimizeResult r = problems::optimize_ascent(m, lightest);
  ASSERT_TRUE(r.solver.success) << r.solver.status;
  const double k = r.liftoff_scale;
  std::printf("lightest Delta II: scale %.6f, liftoff %.2f kg, mass in orbit %.2f kg, %.2f s\n", k, r.liftoff_mass,
              r.final_mass, r.total_seconds);
  EXPECT_LT(k, 1.0);
  EXPECT_FALSE(r.below_hand_tuned);
  auto scaled = [&](double factor) {
    core::Mission x = m;
    for (core::Stage& stage : x.vehicle.stages) {
      if (!(stage.propellant_mass > 0.0)) continue;
      stage.propellant_mass *= factor;
      stage.inert_mass *= factor;
    }
    return x;
  };
  EXPECT_NEAR(r.liftoff_mass, scaled(k).vehicle.liftoff_mass(), 1e-6);
  const double dry = 2032.1 + k * 2141.0 + k * 949.0;
  EXPECT_NEAR(r.final_mass, dry, 0.5);
  ASSERT_TRUE(r.resimulation.reached_orbit) << r.resimulation.failure_message;
  const problems::OptimizeResult at_k = problems::optimize_ascent(scaled(k), st);
  ASSERT_TRUE(at_k.solver.success) << at_k.solver.status;
  EXPECT_NEAR(at_k.final_mass, dry, 0.5);
  const problems::OptimizeResult heavier = problems::optimize_ascent(scaled(1.03 * k), st);
  ASSERT_TRUE(heavier.solver.success) << heavier.solver.status;
  EXPECT_GT(heavier.final_mass - (2032.1 + 1.03 * k * (2141.0 + 949.0)), 10.0);
}

TEST(OptimalAscent, AnUnfiredCircularisationStageIsTheOptimumsChoice) {
  // The tutorial's launcher to 400 km: the hand-tuned flight gets there with
  // its kick motor's impulse; the circular terminal, which leaves the kick
  // motor unfired, has no orbit at all (Ipopt: infeasible). optimize then
  // flies the kick motor's own burn (a coast, a free-length burn) and is
  // above the hand-tuned flight. Fed the finite burn directly, the same.
  core::Mission m = problems::load_mission(source_path("configs/smallsat_tutorial.yaml")).mission;
  m.target.orbital_altitude = m.target.burnout_altitude = 400000.0;
  m.guidance.thrust_vector->target_altitude = 405000.0;
  problems::OptimizeSettings st = problems::load_optimize_settings(source_path("configs/smallsat_tutorial.yaml"));
  ASSERT_EQ(st.terminal, problems::TerminalCondition::circular);
  const problems::OptimizeResult r = problems::optimize_ascent(m, st);
  ASSERT_GT(r.hand_tuned_final_mass, 0.0);
  ASSERT_TRUE(r.solver.success) << r.solver.status;
  EXPECT_TRUE(r.finite_burn_fallback);
  EXPECT_FALSE(r.below_hand_tuned);
  EXPECT_GT(r.final_mass, r.hand_tuned_final_mass);
  ASSERT_GE(r.phase_names.size(), 3u);
  EXPECT_EQ(r.phase_names[r.phase_names.size() - 2], "circularisation burn (kick)");
  st.terminal = problems::TerminalCondition::finite_burn;
  const problems::OptimizeResult direct = problems::optimize_ascent(m, st);
  ASSERT_TRUE(direct.solver.success) << direct.solver.status;
  EXPECT_FALSE(direct.finite_burn_fallback);
  EXPECT_NEAR(direct.final_mass, r.final_mass, 1e-6 * r.final_mass);
  ASSERT_TRUE(r.resimulation.reached_orbit) << r.resimulation.failure_message;
  EXPECT_LT(std::abs(r.resim_mass_difference), 2.0);
}

TEST(OptimalAscent, TrapezoidalAgreesWithHermiteSimpson) {
  // Two transcriptions of the same problem, the non-degenerate Delta II:
  // final masses within 0.1 % (each carries its own discretisation error,
  // about 1 kg on this mesh).
  const Optimised hs = optimise(self_circularising_delta2(), delta2_settings(), "delta2, AJ10 circularising");
  const Optimised tr = optimise(self_circularising_delta2(), delta2_settings(optim::Transcription::trapezoidal),
                                "delta2, AJ10 circularising, trapezoidal");
  ASSERT_TRUE(hs.result.solver.success);
  ASSERT_TRUE(tr.result.solver.success) << tr.result.solver.status;
  EXPECT_NEAR(tr.result.final_mass, hs.result.final_mass, 1e-3 * hs.result.final_mass);
}

TEST(OptimalAscent, MultipleShootingAgreesWithCollocation) {
  // Collocation and multiple shooting within 0.1 % of the final mass on
  // the non-degenerate Delta II. Shooting flies each segment with the
  // adaptive integrator, so its re-simulation differs only by the exact models.
  const Optimised hs = optimise(self_circularising_delta2(), delta2_settings(), "delta2, AJ10 circularising");
  const Optimised ms = optimise(self_circularising_delta2(), delta2_settings(optim::Transcription::multiple_shooting),
                                "delta2, AJ10 circularising, multiple shooting");
  ASSERT_TRUE(hs.result.solver.success);
  ASSERT_TRUE(ms.result.solver.success) << ms.result.solver.status;
  EXPECT_NEAR(ms.result.final_mass, hs.result.final_mass, 1e-3 * hs.result.final_mass);
  EXPECT_LT(ms.result.solver.max_violation, 1e-6);
  EXPECT_LT(std::abs(ms.result.resim_altitude_error), 1000.0);
  EXPECT_LT(std::abs(ms.result.resim_speed_error), 5.0);
}

TEST(OptimalAscent, Apollo11BeatsHandTuned) {
  const problems::OptimizeSettings st = problems::load_optimize_settings(source_path("configs/apollo11.yaml"));
  const Optimised o = optimise("apollo11.yaml", st.transcription);
  ASSERT_TRUE(o.result.solver.success) << o.result.solver.status;
  EXPECT_GE(o.result.final_mass, o.result.hand_tuned_final_mass);
  EXPECT_LT(o.result.solver.max_violation, 1e-6);
  EXPECT_LT(std::abs(o.result.resim_altitude_error), 1000.0);
  EXPECT_LT(std::abs(o.result.resim_speed_error), 5.0);
  ASSERT_TRUE(o.result.resimulation.reached_orbit) << o.result.resimulation.failure_message;
}

// The Saturn V has no variable-flow stage, so its slot state is constant at
// zero in every phase. With a lower bound of zero on it, the barrier held
// each shooting node its own distance inside the bound (about mu, 1e-12 in
// scaled units, 1e-5 kg), the slot's defects stayed above Ipopt's absolute
// 1e-6 and the solve ended "solved to acceptable level" after 83
// iterations with 1.6e-5 kg of violation on this air density, 1.2e-11 off
// nominal (a round-off variant: 5 of 16 such variants took 56-83
// iterations where the others take about 19). Without the bound every
// variant converges in 10-19. Bounds: success, the 1e-6 the solver is
// asked for, and half the iterations that the stalled solve took.
TEST(OptimalAscent, AConstantStateIsNotHeldAgainstABound) {
  problems::OptimizeSettings st = problems::load_optimize_settings(source_path("configs/apollo11.yaml"));
  st.mesh_iterations = 1;
  st.ipopt.max_iterations = 300;
  core::Mission m = problems::load_mission(source_path("configs/apollo11.yaml")).mission;
  m.models.atmosphere.density_scale = 1.000000000012;
  const Optimised o = optimise(m, st, "apollo11.yaml, density x (1 + 1.2e-11)");
  EXPECT_EQ(o.result.solver.status, "success");
  EXPECT_LT(o.result.solver.max_violation, 1e-6);
  EXPECT_LT(o.result.solver.iterations, 42);
}

TEST(WarmStart, ASolutionRoundTripsAndRestartsAtTheOptimum) {
  // On the non-degenerate Delta II, where a restart that lost the optimum
  // would show in the objective.
  const Optimised cold = optimise(self_circularising_delta2(), delta2_settings(), "delta2, AJ10 circularising");
  ASSERT_TRUE(cold.result.solver.success);
  const std::string dir = ascentopt::testing::scratch_path("warm").string();
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/solution.json") << problems::solution_json(cold.result).dump();
  const problems::WarmStart warm = problems::load_warm_start(dir);
  ASSERT_EQ(warm.phases.size(), cold.result.trajectory.size());
  EXPECT_EQ(warm.phase_names, cold.result.phase_names);
  EXPECT_DOUBLE_EQ(warm.phases.back().z.back()[3], cold.result.trajectory.back().z.back()[3]);
  const problems::OptimizeResult again = problems::optimize_ascent(cold.mission, delta2_settings(), &warm);
  ASSERT_TRUE(again.solver.success) << again.solver.status;
  // The same optimum (to Ipopt's tolerance on the scaled objective).
  EXPECT_NEAR(again.final_mass, cold.result.final_mass, 1e-3);

  // A format-1 file (written before throttling: two controls) reads as
  // full thrust.
  nlohmann::json old = problems::solution_json(cold.result);
  old["format"] = "ascentopt solution 1";
  for (auto& ph : old["phases"])
    for (auto& u : ph["controls"]) u.erase(u.size() - 1);
  std::ofstream(dir + "/solution.json") << old.dump();
  const problems::WarmStart legacy = problems::load_warm_start(dir);
  ASSERT_EQ(legacy.phases.size(), warm.phases.size());
  for (std::size_t p = 0; p < legacy.phases.size(); ++p)
    for (std::size_t j = 0; j < legacy.phases[p].u.size(); ++j) {
      EXPECT_EQ(legacy.phases[p].u[j][2], 1.0);
      EXPECT_EQ(legacy.phases[p].u[j][0], warm.phases[p].u[j][0]);
      EXPECT_EQ(legacy.phases[p].z[j], warm.phases[p].z[j]);
    }
}

TEST(WarmStart, AnotherMissionsOrAMalformedSolutionIsAConfigError) {
  const std::string dir = ascentopt::testing::scratch_path("warm_bad").string();
  std::filesystem::create_directories(dir);
  EXPECT_THROW(problems::load_warm_start(dir + "/missing"), problems::ConfigError);
  std::ofstream(dir + "/solution.json") << "{\"format\": \"ascentopt solution 1\", \"phases\": [{\"name\": \"a\"}]}";
  try {
    problems::load_warm_start(dir);
    FAIL() << "a phase without a duration was accepted";
  } catch (const problems::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("phases[0].start_time_s"), std::string::npos) << e.what();
  }
  problems::WarmStart other;
  other.source = "other.json";
  other.phase_names = {"not a delta II phase"};
  other.phases.resize(1);
  const core::Mission m = problems::load_mission(source_path("configs/delta2.yaml")).mission;
  EXPECT_THROW(problems::optimize_ascent(m, problems::load_optimize_settings(source_path("configs/delta2.yaml")), &other),
               problems::ConfigError);
}

TEST(OptimizeSettings, TheDesignDefaultsToHalfToOneAndAHalfTimesEachLoad) {
  const std::string path = ascentopt::testing::scratch_path("design_defaults.yaml").string();
  std::ofstream(path) << "vehicle:\n  stages:\n    - {name: a, fueled_mass_kg: 1000, empty_mass_kg: 100}\n"
                         "    - {name: b, count: 3, fueled_mass_kg: 500, empty_mass_kg: 50}\n"
                         "optimize:\n  design:\n    stages: [{stage: b}, {stage: a, max_propellant_kg: 2000}]\n"
                         "    liftoff_mass: free\n    inert: fixed\n";
  const problems::OptimizeSettings st = problems::load_optimize_settings(path);
  ASSERT_EQ(st.design.stages.size(), 2u);
  EXPECT_EQ(st.design.stages[0].name, "b");
  EXPECT_DOUBLE_EQ(st.design.stages[0].min_propellant, 0.5 * 3 * 450.0);
  EXPECT_DOUBLE_EQ(st.design.stages[0].max_propellant, 1.5 * 3 * 450.0);
  EXPECT_DOUBLE_EQ(st.design.stages[1].min_propellant, 450.0);
  EXPECT_DOUBLE_EQ(st.design.stages[1].max_propellant, 2000.0);
  EXPECT_FALSE(st.design.liftoff_fixed);
  EXPECT_FALSE(st.design.inert_fraction);
}

TEST(OptimizeSettings, NewKeysAreRangeCheckedWithTheirKeyPath) {
  const std::string dir = ascentopt::testing::scratch_path("optimize_keys").string();
  std::filesystem::create_directories(dir);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"max_thrust_angle_rate_deg_s: -1", "optimize.max_thrust_angle_rate_deg_s"},
      {"max_q_alpha_pa_deg: 0", "optimize.max_q_alpha_pa_deg"},
      {"max_inlet_temperature_ratio: 1.5", "optimize.max_inlet_temperature_ratio"},
      {"control_smoothing_kg: -3", "optimize.control_smoothing_kg"},
      {"mach_blend: 0.5", "optimize.mach_blend"},
      {"mesh_refinement: halve", "optimize.mesh_refinement"},
      {"objective: payloads", "optimize.objective"},
      {"max_payload_kg: -5", "optimize.max_payload_kg"},
      {"circularisation_reserve_kg: -1", "optimize.circularisation_reserve_kg"},
      {"terminal: finite", "optimize.terminal"},
      {"design: {stages: [{stage: stage_1}]}", "optimize.design.stages[0].stage"},
      {"design: {stages: [{stage: stage1, min_propellant_kg: 96986, max_propellant_kg: 99266}]}",
       "optimize.design.stages[0].stage"},  // the configured 95800 kg lies outside
      {"design: {stages: [{stage: stage1, min_propellant_kg: 9e4, max_propellant_kg: 8e4}]}",
       "optimize.design.stages[0].max_propellant_kg"},
      {"design: {stages: [{stage: stage1}, {stage: stage1}]}", "optimize.design.stages[1].stage"},
      {"design: {stages: [{stage: stage1}], inert: free}", "optimize.design.inert"},
      {"objective: payload\n  design: {stages: [{stage: stage1}]}", "optimize.design"},
  };
  // A vehicle section for the design's stage names and loads.
  const std::string vehicle =
      "vehicle:\n  stages:\n    - {name: stage1, fueled_mass_kg: 101900, empty_mass_kg: 6100}\n"
      "    - {name: stage2, count: 2, fueled_mass_kg: 6953, empty_mass_kg: 949}\n";
  for (const auto& [body, key] : cases) {
    const std::string path = dir + "/bad.yaml";
    std::ofstream(path) << vehicle << "optimize:\n  " << body << "\n";
    try {
      problems::load_optimize_settings(path);
      ADD_FAILURE() << body << " was accepted";
    } catch (const problems::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

// ---- The globe model: the optimal ascent over the rotating Earth ----

TEST(AscentNlp, GlobeModelHasExactDerivatives) {
  // Delta II from the Cape into 28.7 deg: the latitude and heading states,
  // the side force holding the plane, the rotation's terms in dV/dt and
  // dgamma/dt, the inertial ledger, the inertial terminal with the
  // inclination row and the free launch heading, under the impulsive
  // terminal (the circular one's rows are the same functions without eq
  // 79's impulse; one check keeps the sanitizer run within its budget).
  // The hand-tuned flight reaches the orbital altitude in its last burn, so
  // the closing coast's guess is the circularised state, where eq 78's
  // impulse is sqrt(0 + 1e-6): there the differences of the impulsive
  // terminal measure the smoothing's kink, not the derivatives. That point
  // is checked 20 m/s slower. Its heading-heading Hessian entry carries the
  // round-off of the inertial velocity's components through eq 79's
  // exponential: at the planar step of 1e-7 its difference is 1.3 times the
  // bound, at 1e-6 within it, at 1e-8 22 times above (round-off: it grows as
  // the step shrinks); the Hessian's differences step 3e-7 here.
  const core::Mission m = problems::load_mission(source_path("configs/delta2_cape.yaml")).mission;
  {
    problems::OptimizeSettings st;
    st.intervals_per_phase = 3;
    st.terminal = problems::TerminalCondition::impulsive;
    const auto built = problems::build_ascent_globe_nlp(m, st);
    auto& nlp = *built->nlp;
    Eigen::VectorXd x = nlp.initial_guess();
    const std::size_t last = nlp.spec().phases.size() - 1;
    x[nlp.var(last, nlp.points(last) - 1, 1)] -= 20.0;
    EXPECT_GT(built->model.circularisation_delta_v(x.data() + nlp.var(last, nlp.points(last) - 1, 0)), 10.0);
    check_derivatives(nlp, &x, 3e-7);
  }
}

// A shipped planar mission as its file flies it, on the globe: the site, the
// launch azimuth and the rotation given.
core::Mission on_the_globe(const std::string& config, double latitude_deg, double azimuth_deg, double rotation) {
  core::Mission m = problems::load_mission(source_path("configs/" + config)).mission;
  m.models.globe = true;
  m.models.earth_rotation_rate = rotation;
  m.launch.latitude = latitude_deg * core::kDegToRad;
  m.launch.longitude = 0.0;
  m.launch.azimuth = azimuth_deg * core::kDegToRad;
  return m;
}

TEST(AscentNlp, GlobeAirBreathingPhasesHaveExactDerivativesToo) {
  // The RABCC from 28.45 N due east over the rotating Earth: eq 54's thrust
  // and fuel flow on the airspeed, the plane held by an air-breather's
  // thrust, the inertial ledger of its cycle, the wing free.
  check_ascent_derivatives(on_the_globe("rabcc.yaml", 28.45, 90.0, 7.292115e-5), rabcc_derivative_settings());
}

core::Mission delta2_on_the_globe(double latitude_deg, double azimuth_deg, double rotation) {
  return on_the_globe("delta2.yaml", latitude_deg, azimuth_deg, rotation);
}

TEST(GlobeAscent, OnTheEquatorWithoutRotationItIsThePlanarOptimum) {
  // Zero latitude, due east, the rotation off: the latitude and heading stay
  // zero and the other states' rates do not see them, so the globe NLP's
  // optimum is the planar one (the issue asks 1e-8): the mass in orbit and
  // the powered phases' lengths to 1e-8 relative, under both Hermite-Simpson
  // forms. The closing coast (0.03 s) is priced only by the 1e-3 kg/rad range
  // tie-breaker, 1.2e-6 kg/s: its length is where Ipopt's last barrier
  // parameter leaves it (the earliest insertion at the barrier's distance
  // from zero), not a property of the problem, and it moves with any change
  // of the solve's path (measured: 1.1e-6 s apart, then 8.6e-5 s apart with
  // the ledger integrated after the solve, and 0.032 against 0.060 s
  // compressed before that). So the coasts are held to what the tie-breaker
  // asks, short: under 0.1 s each (an unpriced coast could sit anywhere up
  // to max_coast_s, 1000 s).
  const problems::OptimizeSettings configured = problems::load_optimize_settings(source_path("configs/delta2.yaml"));
  for (const auto tr : {optim::Transcription::hermite_simpson, optim::Transcription::hermite_simpson_compressed}) {
    SCOPED_TRACE(optim::transcription_name(tr));
    problems::OptimizeSettings st = configured;
    st.transcription = tr;
    const problems::OptimizeResult planar =
        problems::optimize_ascent(problems::load_mission(source_path("configs/delta2.yaml")).mission, st);
    const problems::OptimizeResult globe = problems::optimize_ascent(delta2_on_the_globe(0.0, 90.0, 0.0), st);
    ASSERT_TRUE(planar.solver.success && globe.solver.success);
    EXPECT_TRUE(globe.globe);
    EXPECT_NEAR(globe.final_mass, planar.final_mass, 1e-8 * planar.final_mass);
    ASSERT_EQ(globe.trajectory.size(), planar.trajectory.size());
    for (std::size_t p = 0; p + 1 < planar.trajectory.size(); ++p)
      EXPECT_NEAR(globe.trajectory[p].duration, planar.trajectory[p].duration, 1e-8 * planar.trajectory[p].duration) << p;
    EXPECT_LT(globe.trajectory.back().duration, 0.1);
    EXPECT_LT(planar.trajectory.back().duration, 0.1);
    std::printf("%s: final mass %.9f against %.9f (%.2e), coast %.6f against %.6f s\n", optim::transcription_name(tr),
                globe.final_mass, planar.final_mass, globe.final_mass / planar.final_mass - 1.0,
                globe.trajectory.back().duration, planar.trajectory.back().duration);
    EXPECT_NEAR(globe.inclination, 0.0, 1e-9);
    for (const auto& phase : globe.site)
      for (const auto& point : phase) {
        EXPECT_EQ(point[0], 0.0);
        EXPECT_EQ(point[1], 0.0);
      }
  }
}

TEST(GlobeAscent, DeltaIIFromTheCapeReachesItsInclinationAlongTheGreatCircle) {
  // configs/delta2_cape.yaml: SLC-17 (28.45 N) into 28.7 deg.
  const std::string cfg = source_path("configs/delta2_cape.yaml");
  const core::Mission m = problems::load_mission(cfg).mission;
  const problems::OptimizeSettings st = problems::load_optimize_settings(cfg);
  const problems::OptimizeResult r = problems::optimize_ascent(m, st);
  ASSERT_TRUE(r.solver.success) << r.solver.status;
  EXPECT_FALSE(r.below_hand_tuned);
  EXPECT_GT(r.final_mass, r.hand_tuned_final_mass);
  // The terminal's inclination row, to Ipopt's constraint tolerance.
  EXPECT_NEAR(r.inclination, 28.7 * core::kDegToRad, 1e-8);
  // The launch azimuth is the NLP's: near the closed form's, not equal.
  EXPECT_GT(std::abs(r.launch_azimuth - r.hand_tuned_launch_azimuth), 1e-4);
  EXPECT_LT(std::abs(r.launch_azimuth - r.hand_tuned_launch_azimuth), 0.05);
  // While the engines burn the side force holds the Earth-fixed great
  // circle of the launch azimuth A: sin(lat) = sin(lat0) cos(d) + cos(lat0)
  // sin(d) cos(A), d the range angle flown (z[4]). An identity of the
  // continuous dynamics, met by the collocated states to their defects.
  // Measured 2e-9 rad worst; bound 1e-8 (a launch heading off by 1e-6 rad
  // alone would leave it by more at the end of the AJ10's burn).
  const double lat0 = m.launch.latitude, az = r.launch_azimuth;
  int checked = 0;
  for (std::size_t p = 0; p + 1 < r.trajectory.size(); ++p) {  // the last is the unpowered coast
    for (std::size_t k = 0; k < r.trajectory[p].z.size(); ++k) {
      const double d = r.trajectory[p].z[k][4];
      const double expected = std::asin(std::sin(lat0) * std::cos(d) + std::cos(lat0) * std::sin(d) * std::cos(az));
      EXPECT_NEAR(r.site[p][k][0], expected, 1e-8) << r.phase_names[p] << " point " << k;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
  // The re-flight with the exact models, in the optimum's plane: it reaches
  // the orbit in the target plane (measured 3.7e-7 rad off; bound 1e-5) and
  // within the planar re-flight's distance of the optimum (-273 m, +0.50
  // m/s, +0.6 kg measured; the planar delta2's -262 m, +0.51 m/s).
  ASSERT_TRUE(r.resimulation.reached_orbit) << r.resimulation.failure_message;
  EXPECT_NEAR(r.resimulation.launch_azimuth, r.launch_azimuth, 1e-15);
  EXPECT_NEAR(r.resimulation.inclination, 28.7 * core::kDegToRad, 1e-5);
  EXPECT_LT(std::abs(r.resim_altitude_error), 550.0);
  EXPECT_LT(std::abs(r.resim_speed_error), 1.0);
  EXPECT_LT(std::abs(r.resim_mass_difference), 2.0);
}

TEST(GlobeAscent, TheRotationIsWorthItsSpeedEastbound) {
  // The same Delta II at 28.45 N due east with and without the rotation.
  // Without it the site is any point of a sphere: the planar optimum
  // (5834.20 kg), to the solver's tolerance. With it the site's 409 m/s
  // eastward: measured 6841.4 kg against 5834.2 (+17.3 %); the AJ10's
  // rocket equation alone, exp(409 m/s / 3120 m/s) on the planar mass in
  // orbit, gives +14 %: the gain must lie between 10 and 25 %.
  const problems::OptimizeSettings st = problems::load_optimize_settings(source_path("configs/delta2.yaml"));
  const problems::OptimizeResult planar = problems::optimize_ascent(problems::load_mission(source_path("configs/delta2.yaml")).mission, st);
  const problems::OptimizeResult still = problems::optimize_ascent(delta2_on_the_globe(28.45, 90.0, 0.0), st);
  const problems::OptimizeResult turning = problems::optimize_ascent(delta2_on_the_globe(28.45, 90.0, 7.292115e-5), st);
  ASSERT_TRUE(planar.solver.success && still.solver.success && turning.solver.success);
  EXPECT_NEAR(still.final_mass, planar.final_mass, 1e-6 * planar.final_mass);
  // Due east from 28.45 N the orbit's inclination is the site's latitude.
  EXPECT_NEAR(still.inclination, 28.45 * core::kDegToRad, 1e-7);  // measured 4.2e-8 rad (the states' collocation error)
  const double gain = turning.final_mass / still.final_mass - 1.0;
  EXPECT_GT(gain, 0.10);
  EXPECT_LT(gain, 0.25);
  EXPECT_TRUE(turning.resimulation.reached_orbit);
}

TEST(GlobeAscent, AHigherInclinationGivesUpPartOfTheRotation) {
  // From 28.45 N into 28.7 deg the launch plane is 5 deg off east and takes
  // omega R cos(lat) sin(A) = 407 m/s from the site; into 51.6 deg (A = 44
  // deg) 285 m/s. The AJ10's rocket equation on that difference,
  // exp(122 / 3130) = 1.040, is a first-order estimate of the mass-in-orbit
  // ratio; measured 6841.4 against 6508.5 kg (1.051): it must lie between
  // 1.02 and 1.08. (configs/studies/delta2_cape_payload_vs_inclination.yaml
  // draws the whole curve.)
  const std::string cfg = source_path("configs/delta2_cape.yaml");
  const problems::OptimizeSettings st = problems::load_optimize_settings(cfg);
  core::Mission low = problems::load_mission(cfg).mission;
  core::Mission high = low;
  high.target.inclination = 51.6 * core::kDegToRad;
  const problems::OptimizeResult a = problems::optimize_ascent(low, st), b = problems::optimize_ascent(high, st);
  ASSERT_TRUE(a.solver.success && b.solver.success);
  EXPECT_NEAR(b.inclination, 51.6 * core::kDegToRad, 1e-8);
  const double speed = 7.292115e-5 * 6378137.0 * std::cos(low.launch.latitude);
  const double estimate = std::exp(speed * (std::sin(a.launch_azimuth) - std::sin(b.launch_azimuth)) / 3130.0);
  EXPECT_NEAR(estimate, 1.040, 0.002);
  EXPECT_GT(a.final_mass / b.final_mass, 1.02);
  EXPECT_LT(a.final_mass / b.final_mass, 1.08);
}

TEST(GlobeAscent, ASolutionRestartsAtItsOptimum) {
  // solution.json carries the site states beside the planar ones; on the
  // same mesh Ipopt restarts from the point and its multipliers.
  const std::string cfg = source_path("configs/delta2_cape.yaml");
  const core::Mission m = problems::load_mission(cfg).mission;
  const problems::OptimizeSettings st = problems::load_optimize_settings(cfg);
  const problems::OptimizeResult first = problems::optimize_ascent(m, st);
  ASSERT_TRUE(first.solver.success);
  const problems::WarmStart warm = problems::warm_start_from_json(problems::solution_json(first), "first");
  ASSERT_EQ(warm.site.size(), first.trajectory.size());
  const problems::OptimizeResult again = problems::optimize_ascent(m, st, &warm);
  ASSERT_TRUE(again.solver.success);
  EXPECT_NEAR(again.final_mass, first.final_mass, 1e-6 * first.final_mass);
  int iterations = 0, first_iterations = 0;
  for (int k : again.iterations_per_mesh) iterations += k;
  for (int k : first.iterations_per_mesh) first_iterations += k;
  EXPECT_LT(iterations, first_iterations);
  // A planar mission refuses it, and a globe mission a planar solution.
  problems::WarmStart planar = warm;
  planar.site.clear();
  EXPECT_THROW(problems::optimize_ascent(m, st, &planar), problems::ConfigError);
  const core::Mission flat_mission = problems::load_mission(source_path("configs/delta2.yaml")).mission;
  EXPECT_THROW(problems::optimize_ascent(flat_mission, st, &warm), problems::ConfigError);
}

TEST(GlobeAscent, Apollo11FromLC39AReFliesItsOptimum) {
  // configs/apollo11_cape.yaml, multiple shooting at azimuth 72 deg. Its
  // vertical rise holds the local vertical against the rotation with the
  // thrust angle, and the re-flight holds it the same way
  // (ControlSchedule::vertical_rise): sampled instead, the climb's
  // instability at liftoff speed left the re-flight 523 m off at insertion.
  // Measured -3.3 m, +0.012 m/s, -0.4 kg (the planar apollo11's +5.3 m).
  const std::string cfg = source_path("configs/apollo11_cape.yaml");
  const problems::OptimizeResult r =
      problems::optimize_ascent(problems::load_mission(cfg).mission, problems::load_optimize_settings(cfg));
  ASSERT_TRUE(r.solver.success) << r.solver.status;
  EXPECT_GT(r.final_mass, r.hand_tuned_final_mass);
  EXPECT_NEAR(r.launch_azimuth, 72.0 * core::kDegToRad, 1e-12);
  ASSERT_TRUE(r.resimulation.reached_orbit) << r.resimulation.failure_message;
  EXPECT_LT(std::abs(r.resim_altitude_error), 20.0);
  EXPECT_LT(std::abs(r.resim_speed_error), 0.1);
  EXPECT_LT(std::abs(r.resim_mass_difference), 3.0);
  EXPECT_NEAR(r.resimulation.inclination, r.inclination, 1e-5);
}

}  // namespace
