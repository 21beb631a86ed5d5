// Whole-mission checks of the forward simulator against the thesis
// (section 5, Tables 5.1-5.7) and against identities that must hold exactly.
#include "core/simulate.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include "problems/ascent/mission_config.hpp"
#include "tests/support/test_paths.hpp"

namespace {
using namespace ascentopt;
using ascentopt::testing::test_data_path;
using ascentopt::testing::source_path;

core::Mission load(const std::string& name) { return problems::load_mission(source_path("configs/" + name)).mission; }

const core::MissionEvent* find_event(const core::SimulationResult& r, const std::string& name) {
  for (const auto& e : r.events)
    if (e.name == name) return &e;
  return nullptr;
}

// Mass bookkeeping: what reaches orbit is the payload, the inert mass still
// attached and the propellant left unused; nothing else (exact identity).
void expect_mass_closure(const core::Mission& m, const core::SimulationResult& r) {
  EXPECT_NEAR(r.final_mass, m.vehicle.payload_mass + r.attached_inert_mass + r.unused_propellant, 1e-6 * r.final_mass);
}

TEST(DeltaII, ReachesThe189kmOrbitWithThePayload) {
  // Thesis 5.2.3: "Both vehicle configurations were able to deliver the 2032 kg
  // payload successfully to a circular orbit of 189000 m".
  const core::Mission m = load("delta2.yaml");
  const core::SimulationResult r = core::simulate(m);
  ASSERT_TRUE(r.reached_orbit) << r.failure_message;
  EXPECT_GE(r.final_mass - r.attached_inert_mass, 2032.0);
  EXPECT_GE(r.payload_margin, 0.0);
  expect_mass_closure(m, r);
  std::printf("Delta II: final mass %.1f kg, margin %.1f kg, %ld RHS evaluations\n", r.final_mass, r.payload_margin,
              r.stats.rhs_evaluations);
}

TEST(DeltaII, MassFractionsAsReported) {
  // Thesis 5.2.3 / Fig 5.16: structural fraction 8.2 %, propellant "nearly 91 %"
  // (thesis_data.yaml delta_ii_reported). Tolerance: the thesis rounds to
  // three and two digits.
  const YAML::Node ref = YAML::LoadFile(test_data_path("thesis_data.yaml"))["delta_ii_reported"];
  const core::Vehicle& v = load("delta2.yaml").vehicle;
  EXPECT_NEAR(v.structural_mass() / v.liftoff_mass(), ref["structural_fraction"].as<double>(), 5e-4);
  EXPECT_NEAR(v.propellant_mass() / v.liftoff_mass(), ref["propellant_fraction"].as<double>(), 5e-3);
}

TEST(DeltaII, PhaseEndsAtTheClosedFormBurnTimes) {
  // eq 53: constant mass flow, so a GEM burns m_p / (T / (Isp g0)) seconds;
  // the event is located to the integrator's event tolerance (1e-6 s here).
  const core::Mission m = load("delta2.yaml");
  const core::SimulationResult r = core::simulate(m);
  const core::Stage& gem = m.vehicle.stages[0];
  const double burn = gem.propellant_mass / gem.engine->rocket.mass_flow;
  const core::MissionEvent* first = find_event(r, "ground-lit GEMs + RS-27A end");
  const core::MissionEvent* second = find_event(r, "air-lit GEMs + RS-27A end");
  ASSERT_NE(first, nullptr);
  ASSERT_NE(second, nullptr);
  EXPECT_NEAR(first->time, burn, 1e-6);
  EXPECT_NEAR(second->time, 2 * burn, 1e-6);
  EXPECT_NEAR(burn, 63.32, 0.01);  // Table 5.6 data; thesis: "approximately 60 seconds"
}

TEST(Rabcc, ReachesOrbitWithTheThesisStructuralFraction) {
  // Thesis 5.2.3 / Fig 5.17: 40 % of the RABCC's mass is structural, nearly
  // 60 % propellant (two digits reported).
  const YAML::Node ref = YAML::LoadFile(test_data_path("thesis_data.yaml"))["rabcc_reported"];
  const core::Mission m = load("rabcc.yaml");
  const core::SimulationResult r = core::simulate(m);
  ASSERT_TRUE(r.reached_orbit) << r.failure_message;
  EXPECT_GE(r.final_mass - r.attached_inert_mass, 2032.0);
  expect_mass_closure(m, r);
  EXPECT_NEAR(m.vehicle.structural_mass() / m.vehicle.liftoff_mass(), ref["structural_fraction"].as<double>(), 5e-3);
  EXPECT_NEAR(m.vehicle.propellant_mass() / m.vehicle.liftoff_mass(), ref["propellant_fraction"].as<double>(), 1e-2);
  std::printf("RABCC: final mass %.1f kg, max q %.0f Pa\n", r.final_mass, r.max_dynamic_pressure);
}

TEST(Apollo11, FollowsTheFlightEventsOfTable52) {
  // Table 5.2 (press kit) altitude and range at each event time, compared with
  // the simulated trajectory at the same times. Achieved: altitude within
  // 7.9 km (S-IC centre cut-off), range within 47 km (insertion), the
  // orbital altitude reached 25 s before the press kit's insertion. Bounds at
  // about twice those: 16 km, 95 km, 50 s. (The planar non-rotating model
  // cannot carry the 409 m/s of Earth rotation the real ascent had; the
  // velocity column, inertial, is not compared.)
  const core::Mission m = load("apollo11.yaml");
  const core::SimulationResult r = core::simulate(m);
  ASSERT_TRUE(r.reached_orbit) << r.failure_message;
  const YAML::Node events = YAML::LoadFile(test_data_path("thesis_data.yaml"))["apollo11_events"];
  ASSERT_EQ(events.size(), 14u);
  double worst_h = 0.0, worst_range = 0.0;
  for (const auto& e : events) {
    const double t = e["t"].as<double>();
    if (t <= 0.0) continue;
    const core::TrajectoryRow row = core::trajectory_at(r.trajectory, t);
    const double dh = row.altitude - e["h"].as<double>();
    const double dr = row.downrange - e["range"].as<double>();
    std::printf("  %-30s t %6.1f s  h %8.0f m (%+7.0f)  range %9.0f m (%+8.0f)\n", e["event"].as<std::string>().c_str(), t,
                row.altitude, dh, row.downrange, dr);
    EXPECT_LT(std::abs(dh), 16000.0) << e["event"].as<std::string>();
    EXPECT_LT(std::abs(dr), 95000.0) << e["event"].as<std::string>();
    worst_h = std::max(worst_h, std::abs(dh));
    worst_range = std::max(worst_range, std::abs(dr));
  }
  std::printf("Apollo 11: worst altitude error %.0f m, worst range error %.0f m\n", worst_h, worst_range);
  // Parking orbit insertion at 710.1 s (Table 5.2).
  EXPECT_NEAR(find_event(r, "orbital altitude reached")->time, 710.1, 50.0);
}

// Issue 19 item 5: Table 5.5 (the thesis's own simulation of apollo11.yaml's
// vehicle, planar, no rotation) beside ours, per stage. Its stage 1, the
// S-IC, compares directly: measured dm +0.08 %, lost work +3.8 %, but Vf
// 2471 against 2895 m/s (-14.6 %) and hf 76.6 against 98.2 km (-22 %):
// the thesis's pitch program, a gravity turn from 89.99 deg with the
// thrust-vector law above 105 km, is lost with its deck (Appendix D has
// Delta II and the RABCC only), and an exact gravity turn of the Saturn V
// is unstable (configs/apollo11.yaml), so ours flies the climb-rate law
// from liftoff. Bounds at about twice these. Its stages 2 and 3 are not the
// vehicle's: stage 2 burns 459.5 t from an S-II of 444.2 t, stage 3 starts
// at stage 2's end mass (no S-II inert dropped) and is the impulsive
// circularisation of eqs 77-79 (its 65.6 t give 2708 m/s, which joins its
// Vi and Vf only from a 19.3 deg climb), so they are printed, not bounded.
TEST(Apollo11, StageOneOfTableFiveFive) {
  const core::SimulationResult r = core::simulate(load("apollo11.yaml"));
  ASSERT_TRUE(r.reached_orbit) << r.failure_message;
  const YAML::Node table = YAML::LoadFile(test_data_path("thesis_data.yaml"))["apollo11_simulated_thesis"];
  ASSERT_EQ(table.size(), 3u);
  ASSERT_GE(r.energy.stages.size(), 4u);
  // Ours as Table 5.5 groups them: the S-IC; the S-II's two phases; the rest
  // (the S-IVB's burn and the circularisation).
  struct Group {
    double dm = 0, lost_work = 0, vf = 0, hf = 0;
  };
  std::vector<Group> ours(3);
  for (const auto& st : r.energy.stages) {
    const std::size_t g = st.name == "S-IC" ? 0 : st.name.rfind("S-II", 0) == 0 ? 1 : 2;  // "S-IVB" is not "S-II..."
    ours[g].dm += st.propellant_used;
    ours[g].lost_work += st.lost_work_integrated;
    ours[g].vf = st.final_speed;
    ours[g].hf = st.final_altitude;
  }
  std::printf("  stage | Table 5.5: Vf m/s, dm kg, hf m, LW J          | ours\n");
  for (std::size_t i = 0; i < 3; ++i) {
    const YAML::Node t = table[i];
    std::printf("  %5zu | %8.1f %10.0f %8.0f %.3e | %8.1f %10.0f %8.0f %.3e\n", i + 1, t["Vf"].as<double>(),
                t["dm"].as<double>(), t["hf"].as<double>(), t["LW"].as<double>(), ours[i].vf, ours[i].dm, ours[i].hf,
                ours[i].lost_work);
  }
  const YAML::Node s1 = table[0];
  EXPECT_NEAR(ours[0].dm / s1["dm"].as<double>(), 1.0, 2e-3);
  EXPECT_NEAR(ours[0].lost_work / s1["LW"].as<double>(), 1.0, 0.08);
  EXPECT_NEAR(ours[0].vf / s1["Vf"].as<double>(), 1.0, 0.30);
  EXPECT_NEAR(ours[0].hf / s1["hf"].as<double>(), 1.0, 0.45);
}

struct ModeComparison {
  double adaptive_mass, fixed_mass;
  long adaptive_rhs, fixed_rhs;
};

ModeComparison compare_modes(const std::string& config) {
  core::Mission m = load(config);
  m.simulation.integrator.method = core::IntegrationMethod::adaptive;
  const core::SimulationResult a = core::simulate(m);
  m.simulation.integrator.method = core::IntegrationMethod::fixed_step;
  m.simulation.integrator.fixed_step = 0.01;  // the thesis's dt
  const core::SimulationResult f = core::simulate(m);
  EXPECT_TRUE(a.reached_orbit) << a.failure_message;
  EXPECT_TRUE(f.reached_orbit) << f.failure_message;
  return {a.final_mass, f.final_mass, a.stats.rhs_evaluations, f.stats.rhs_evaluations};
}

TEST(Integration, AdaptiveAndFixedStepAgree) {
  // Final masses within 7e-7 relative: measured 1.8e-8 (delta2), 1.2e-7
  // (rabcc) and 3.4e-7 (apollo11, the RK4's truncation at dt = 0.01 s over
  // 700 s), bound at about twice the largest. A failure means an event or a
  // mode switch is handled differently, or one integrator lost accuracy.
  for (const std::string cfg : {"delta2.yaml", "rabcc.yaml", "apollo11.yaml"}) {
    const ModeComparison c = compare_modes(cfg);
    std::printf("%s: adaptive %.6f kg (%ld RHS), fixed dt=0.01 s %.6f kg (%ld RHS), relative difference %.2e\n", cfg.c_str(),
                c.adaptive_mass, c.adaptive_rhs, c.fixed_mass, c.fixed_rhs,
                std::abs(c.adaptive_mass - c.fixed_mass) / c.fixed_mass);
    EXPECT_NEAR(c.adaptive_mass, c.fixed_mass, 7e-7 * c.fixed_mass) << cfg;
    EXPECT_LT(c.adaptive_rhs, c.fixed_rhs) << cfg;
  }
}

// A flight that records only its event rows (tune's trials, a study's
// cases) has the same summary as the one with every output-interval row,
// to the last bit: the rows only sample the flight, and the maxima sample
// the same points either way.
TEST(Simulate, EventRowsOnlyGiveTheSameSummary) {
  for (const std::string cfg : {"delta2.yaml", "apollo11.yaml", "rabcc.yaml"}) {
    const core::Mission m = load(cfg);
    const core::SimulationResult full = core::simulate(m);
    const core::SimulationResult summary = core::simulate(m, {core::TrajectoryRows::events_only});
    EXPECT_EQ(summary.reached_orbit, full.reached_orbit) << cfg;
    EXPECT_EQ(summary.final_mass, full.final_mass) << cfg;
    EXPECT_EQ(summary.max_dynamic_pressure, full.max_dynamic_pressure) << cfg;
    EXPECT_EQ(summary.max_axial_accel_g, full.max_axial_accel_g) << cfg;
    EXPECT_EQ(summary.burnout_time, full.burnout_time) << cfg;
    EXPECT_EQ(summary.energy.lost_work, full.energy.lost_work) << cfg;
    EXPECT_EQ(summary.energy.lambda.P_LOSS, full.energy.lambda.P_LOSS) << cfg;
    EXPECT_EQ(summary.stats.rhs_evaluations, full.stats.rhs_evaluations) << cfg;
    ASSERT_EQ(summary.events.size(), full.events.size()) << cfg;
    for (std::size_t i = 0; i < full.events.size(); ++i) EXPECT_EQ(summary.events[i].time, full.events[i].time) << cfg;
    // One row at liftoff and one at each stop of the integration: far
    // fewer than one a second, and the last row is the same.
    EXPECT_LT(summary.trajectory.size(), full.trajectory.size() / 10) << cfg;
    ASSERT_FALSE(summary.trajectory.empty());
    EXPECT_EQ(summary.trajectory.back().time, full.trajectory.back().time) << cfg;
    EXPECT_EQ(summary.trajectory.back().mass, full.trajectory.back().mass) << cfg;
  }
  // Failed flights end on the same last row in both modes (tune's penalty
  // of a failed trial reads it): stopped by the time limit, and launched at
  // 45 degrees into the ground.
  core::Mission limited = load("delta2.yaml");
  limited.simulation.max_time = 200.0;
  core::Mission dive = load("delta2.yaml");
  dive.guidance.launch_angle = 45.0 * M_PI / 180.0;
  for (const core::Mission& m : {limited, dive}) {
    const core::SimulationResult full = core::simulate(m);
    const core::SimulationResult summary = core::simulate(m, {core::TrajectoryRows::events_only});
    ASSERT_FALSE(full.reached_orbit);
    EXPECT_EQ(summary.failure, full.failure);
    EXPECT_EQ(summary.failure_message, full.failure_message);
    EXPECT_EQ(summary.trajectory.back().time, full.trajectory.back().time);
    EXPECT_EQ(summary.trajectory.back().altitude, full.trajectory.back().altitude);
    EXPECT_EQ(summary.trajectory.back().speed, full.trajectory.back().speed);
    EXPECT_EQ(summary.max_dynamic_pressure, full.max_dynamic_pressure);
  }
  EXPECT_EQ(core::simulate(limited).failure, core::FailureReason::time_limit);
  EXPECT_EQ(core::simulate(limited).trajectory.back().time, 200.0);
}

TEST(Integration, TheErrorFallsWithTheToleranceDownTo1e12) {
  // The absolute tolerances scale with relative_tolerance (core/simulate.cpp),
  // so tightening it keeps paying down to 1e-12; with fixed ones the final
  // mass stopped moving below 1e-10. Reference: the same flight at 1e-14 (a
  // fixed-step reference this accurate would take minutes). Measured on
  // these two missions: relative final-mass error 120-700 times the
  // tolerance for 1e-12 ... 1e-8; bound at about twice that, 1500 times.
  for (const std::string cfg : {"delta2.yaml", "apollo11.yaml"}) {
    core::Mission m = load(cfg);
    m.simulation.integrator.relative_tolerance = 1e-14;
    const core::SimulationResult reference = core::simulate(m);
    ASSERT_TRUE(reference.reached_orbit) << cfg;
    double previous = std::numeric_limits<double>::infinity();
    for (double rtol : {1e-8, 1e-9, 1e-10, 1e-11, 1e-12}) {
      m.simulation.integrator.relative_tolerance = rtol;
      const core::SimulationResult r = core::simulate(m);
      ASSERT_TRUE(r.reached_orbit) << cfg << " rtol " << rtol;
      const double error = std::abs(r.final_mass - reference.final_mass) / reference.final_mass;
      std::printf("%s rtol %.0e: final-mass error %.2e (%.0f x rtol), %ld RHS\n", cfg.c_str(), rtol, error, error / rtol,
                  r.stats.rhs_evaluations);
      EXPECT_LT(error, 1500.0 * rtol) << cfg << " rtol " << rtol;
      EXPECT_LT(error, previous) << cfg << " rtol " << rtol;
      previous = error;
    }
  }
}

// Finds the largest altitude excursion over one revolution of a coasting
// point mass started horizontally at radius re + h with speed v, in the
// simulator's own gravity (eq 46 as the mission's GravityModel computes it;
// the orbit is above the 105 km atmosphere top): RK4 in polar coordinates,
// 0.5 s steps (truncation far below a millimetre).
double altitude_excursion(const core::GravityModel& g, double h, double v) {
  const double re = g.earth_radius;
  std::array<double, 3> y{re + h, 0.0, v / (re + h)};  // r, dr/dt, dtheta/dt
  const auto f = [&](const std::array<double, 3>& s) {
    return std::array<double, 3>{s[1], s[0] * s[2] * s[2] - g.at(s[0] - re), -2.0 * s[1] * s[2] / s[0]};
  };
  const double period = 2 * M_PI * (re + h) / v, dt = 0.5;
  double excursion = 0;
  for (double t = 0; t < period; t += dt) {
    const auto k1 = f(y);
    std::array<double, 3> a{}, b{}, c{};
    for (int i = 0; i < 3; ++i) a[i] = y[i] + 0.5 * dt * k1[i];
    const auto k2 = f(a);
    for (int i = 0; i < 3; ++i) b[i] = y[i] + 0.5 * dt * k2[i];
    const auto k3 = f(b);
    for (int i = 0; i < 3; ++i) c[i] = y[i] + dt * k3[i];
    const auto k4 = f(c);
    for (int i = 0; i < 3; ++i) y[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    excursion = std::max(excursion, std::abs(y[0] - re - h));
  }
  return excursion;
}

TEST(Orbit, TheCircularisedOrbitIsCircularInTheSimulatorsGravity) {
  // One gravitational parameter (core/constants.hpp) for the dynamics and the
  // circularisation: the orbit the flight ends in stays at its altitude to
  // 1 m over a revolution. The thesis code's pair (g0 Re^2 in the dynamics,
  // G M = 3.982e14 for the circular speed) leaves an ellipse whose perigee is
  // tens of kilometres low; the same check sees it.
  for (const std::string cfg : {"delta2.yaml", "apollo11.yaml"}) {
    const core::Mission m = load(cfg);
    const core::SimulationResult r = core::simulate(m);
    ASSERT_TRUE(r.reached_orbit) << cfg;
    const double h = m.target.orbital_altitude;
    EXPECT_NEAR(r.perigee_altitude, h, 1e-3) << cfg;
    EXPECT_NEAR(r.apogee_altitude, h, 1e-3) << cfg;
    EXPECT_LT(altitude_excursion(m.models.gravity, h, r.circular_speed), 1.0) << cfg;
    const double thesis_code_speed = std::sqrt(6.67e-11 * 5.97e24 / (m.models.constants.earth_radius + h));
    EXPECT_GT(altitude_excursion(m.models.gravity, h, thesis_code_speed), 10000.0) << cfg;
  }
  // A configured mu moves the dynamics with it (eq 46's sea-level gravity mu / Re^2).
  core::Mission m = problems::load_mission_from_string(
                        ascentopt::testing::read_text(source_path("configs/delta2.yaml")) +
                        "constants:\n  gravitational_parameter_m3_s2: 3.986004418e14\n")
                        .mission;
  EXPECT_NEAR(m.models.gravity.g0, 3.986004418e14 / (6378137.0 * 6378137.0), 1e-12);
  const core::SimulationResult r = core::simulate(m);
  ASSERT_TRUE(r.reached_orbit);
  EXPECT_NEAR(r.circular_speed, std::sqrt(3.986004418e14 / (6378137.0 + m.target.orbital_altitude)), 1e-9);
  EXPECT_LT(altitude_excursion(m.models.gravity, m.target.orbital_altitude, r.circular_speed), 1.0);
}

TEST(Failures, SteepTipOverDropsBelowNinetyPercent) {
  // Appendix A: "DROPPED BELOW 90% OF HIGHEST ATTAINED ALTITUDE" with its advice.
  core::Mission m = load("delta2.yaml");
  m.guidance.thrust_vector.reset();
  m.guidance.launch_angle = 89.0 * core::kDegToRad;
  const core::SimulationResult r = core::simulate(m);
  EXPECT_FALSE(r.reached_orbit);
  EXPECT_EQ(r.failure, core::FailureReason::below_90_percent_of_max_altitude);
  EXPECT_NE(core::failure_advice(r.failure).find("launch angle may be too small"), std::string::npos);
}

TEST(Failures, StagesAloneCannotCircularise) {
  // A pure gravity turn reaching 189 km at 5.3 km/s leaves a circularisation
  // the Star-48B cannot pay for (eq 79).
  core::Mission m = load("delta2.yaml");
  m.guidance.thrust_vector.reset();
  m.guidance.launch_angle = 89.988 * core::kDegToRad;
  const core::SimulationResult r = core::simulate(m);
  EXPECT_EQ(r.failure, core::FailureReason::circularisation_propellant);
  EXPECT_GT(r.circularisation_propellant, m.vehicle.stages[m.vehicle.circularisation_stage].total_propellant());
}

TEST(Failures, BoostersOnlyRunOutOfFuel) {
  // Appendix A "OUT OF FUEL!": the GEM phases alone cannot reach orbit.
  core::Mission m = load("delta2.yaml");
  m.vehicle.phases.resize(2);
  const core::SimulationResult r = core::simulate(m);
  EXPECT_FALSE(r.reached_orbit);
  EXPECT_TRUE(r.failure == core::FailureReason::out_of_fuel ||
              r.failure == core::FailureReason::below_90_percent_of_max_altitude)
      << core::to_string(r.failure);
  EXPECT_NE(find_event(r, "propellant exhausted"), nullptr);
}

TEST(Failures, NoWingAngleBalancesTheWeightAtLiftoff) {
  // Appendix A: "WING ANGLE TOO LARGE! CONSIDER INCREASING AREA OF WING!" when
  // the weight-balancing law demands more than the maximum wing angle: at
  // liftoff speed the dynamic pressure is nearly zero, so no angle suffices.
  core::Mission m = load("delta2.yaml");
  m.vehicle.phases[0].wing.law = core::WingLaw::balance_weight;
  m.vehicle.phases[0].wing.rate = 20.0 * core::kDegToRad;
  const core::SimulationResult r = core::simulate(m);
  EXPECT_EQ(r.failure, core::FailureReason::wing_angle_too_large);
  EXPECT_NE(core::failure_advice(r.failure).find("increasing the area of the wing"), std::string::npos);
  // The run stops when the angle reaches the limit (30 deg at 20 deg/s).
  EXPECT_LT(r.events.back().time, 3.0);
}

TEST(Failures, CoolBurnerOverheatsBeforeTransitionMach) {
  // eq 54 burner balance: with Tt4 = 2500 K the inlet total temperature
  // reaches Tt4 near Mach 7, before the Mach-10 transition.
  core::Mission m = load("rabcc.yaml");
  m.vehicle.stages[1].engine->air_breather.burner_exit_temperature = 2500.0;
  const core::SimulationResult r = core::simulate(m);
  EXPECT_EQ(r.failure, core::FailureReason::burner_overheated);
  const core::TrajectoryRow last = r.trajectory.back();
  EXPECT_LT(last.mach, 10.0);
}

TEST(Failures, ShallowLaunchDropsBelowNinetyPercentBeforeTheGround) {
  // Under the hand-tuned guidance the thesis's 90 % rule (altitude below 0.9
  // of the highest so far) fires before the ground (1 m below it): from a
  // sea-level launch the highest altitude is at least 0, so 0.9 of it is
  // crossed first.
  core::Mission m = load("delta2.yaml");
  m.guidance.thrust_vector.reset();
  m.guidance.launch_angle = 5.0 * core::kDegToRad;
  m.guidance.min_horizon_angle = -10.0 * core::kDegToRad;
  m.vehicle.geometry.wing_area = 0.0;
  const core::SimulationResult r = core::simulate(m);
  EXPECT_FALSE(r.reached_orbit);
  EXPECT_EQ(r.failure, core::FailureReason::below_90_percent_of_max_altitude) << core::to_string(r.failure);
}

TEST(Failures, ThrustTowardTheGroundHitsIt) {
  // A replayed schedule (the optimiser's controls) has no 90 % rule: a
  // vehicle launched from a 2 km plateau 10 deg above the horizon with its
  // thrust 45 deg below the velocity dives into the ground. The impact is a
  // located event: the last row is at the ground event's altitude (-1 m)
  // within the event tolerance, after the seconds a 2 km dive takes.
  core::Mission m = load("delta2.yaml");
  m.launch.altitude = 2000.0;
  core::ControlSchedule sc;
  sc.phase_durations = {60.0, 60.0, 60.0, 60.0};
  sc.end_time = 300.0;
  sc.launch_angle = 10.0 * core::kDegToRad;
  sc.time = {0.0, sc.end_time};
  sc.thrust_angle = {-45.0 * core::kDegToRad, -45.0 * core::kDegToRad};
  sc.wing_angle = {0.0, 0.0};
  m.schedule = sc;
  m.simulation.max_time = 400.0;
  const core::SimulationResult r = core::simulate(m);
  EXPECT_FALSE(r.reached_orbit);
  ASSERT_EQ(r.failure, core::FailureReason::ground_impact) << core::to_string(r.failure) << ": " << r.failure_message;
  ASSERT_FALSE(r.trajectory.empty());
  EXPECT_NEAR(r.trajectory.back().altitude, -1.0, 1e-3);
  EXPECT_GT(r.trajectory.back().time, 5.0);
  EXPECT_LT(r.trajectory.back().time, 60.0);
  EXPECT_LT(r.trajectory.back().flight_path_angle, 0.0);
  EXPECT_LT(r.energy.closure_rel, 1e-8);  // the ledger is whole up to the impact
}

class EnergyLedger : public ::testing::TestWithParam<std::string> {};

TEST_P(EnergyLedger, Eq14ClosesAndTheBreakdownsAreConsistent) {
  // Eq 14 is a check, not a definition: fuel energy = kinetic + potential +
  // lost work + energy carried off by dropped masses, each integrated on its
  // own. With the default tolerance (rtol 1e-10) closure must be below 1e-8.
  const core::Mission m = load(GetParam());
  const core::SimulationResult r = core::simulate(m);
  ASSERT_TRUE(r.reached_orbit) << r.failure_message;
  const core::EnergyReport& e = r.energy;
  EXPECT_LT(e.closure_rel, 1e-8);
  // The mechanisms are named physical terms that add up to the lost work.
  EXPECT_NEAR(e.exhaust + e.drag + e.steering + e.airbreather_cycle + e.accelerator, e.lost_work, 1e-9 * e.fuel);
  // The fractions of Fig 5.7 sum to one: every kilogram of propellant
  // loaded was burned, is left in an attached stage or was dropped unburned
  // (the stage states, read with the convention that a dropped stage's state
  // says "all used"). The mass state, integrated on its own, is checked below.
  const core::LambdaBreakdown& l = e.lambda;
  EXPECT_NEAR(l.P + l.UP + l.D + l.PL, 1.0, 1e-12);
  EXPECT_NEAR(l.P_KE + l.P_PE + l.P_LOSS, l.P, 1e-12);
  EXPECT_GT(l.P_KE, 0.0);
  EXPECT_GT(l.P_PE, 0.0);
  EXPECT_GT(l.P_LOSS, 0.0);
  // lambda_P from the ledger equals the propellant actually burned (mass balance).
  const double dropped_inert = m.vehicle.structural_mass() - r.attached_inert_mass;
  const double burned = m.vehicle.liftoff_mass() - r.final_mass - dropped_inert - r.dropped_propellant;
  EXPECT_NEAR(l.P * m.vehicle.liftoff_mass(), burned, 1e-6 * burned);
  // Delta-v budget identity: ideal = achieved + gravity + drag + steering.
  EXPECT_NEAR(e.dv_ideal, e.dv_achieved + e.dv_gravity + e.dv_drag + e.dv_steering, 1e-6);
  EXPECT_GT(e.dv_gravity, 0.0);
  EXPECT_GT(e.dv_drag, 0.0);
  // Eq 20 and eq 18.
  EXPECT_NEAR(e.vehicle_exergy, e.fuel - e.lost_work, 1e-6 * e.fuel);
  EXPECT_NEAR(e.eta_mission, 1.0 - e.lost_work / e.fuel, 1e-15);
  // Eq 81 from each stage's end states against the integrated lost work: the
  // thesis found them close (Table 5.5 vs 5.3); eq 81's potential term
  // assumes constant mass flow and g, so 10 % on stages that lose > 1 % of the total.
  for (const auto& st : e.stages) {
    std::printf("  %-42s H %.4e dm %10.1f kg  LW integrated %.4e J  eq 81 %.4e J\n", st.name.c_str(), st.heating_value,
                st.propellant_used, st.lost_work_integrated, st.lost_work_eq81);
    if (st.lost_work_integrated > 0.01 * e.lost_work) {
      EXPECT_NEAR(st.lost_work_eq81, st.lost_work_integrated, 0.1 * st.lost_work_integrated) << st.name;
    }
  }
  std::printf("%s: closure %.2e, lambda P %.4f = KE %.4f + PE %.4f + LOSS %.4f; eta %.3f\n", GetParam().c_str(),
              e.closure_rel, l.P, l.P_KE, l.P_PE, l.P_LOSS, e.eta_mission);
}

INSTANTIATE_TEST_SUITE_P(ShippedMissions, EnergyLedger,
                         ::testing::Values("delta2.yaml", "apollo11.yaml", "rabcc.yaml", "rabcc_constant_altitude.yaml"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string n = info.param.substr(0, info.param.find('.'));
                           return n;
                         });

// Every rocket at an accelerator efficiency of 0.9: the flight is the same
// (thrust is mdot C), the fuel energy is H = C^2 / (2 rae), 1/0.9 of the
// rae = 1 flight's, the accelerator loss the extra (1/0.9 - 1) of it, and the
// lost-work rate never negative on any output row. With the thesis code's
// booking the fuel energy is 0.9 of it and the accelerator loss negative
// (its Appendix A books less energy than the jet carries). Eq 14 closes in
// all three. Tolerances: the ledger states take part in the step control,
// so the three flights differ at the integrator's level (1e-7 relative).
TEST(EnergyLedger, AcceleratorEfficiencyUnderBothBookings) {
  const core::Mission base = load("delta2.yaml");
  const auto with = [&](double rae, core::AcceleratorEnergy booking) {
    core::Mission m = base;
    for (auto& st : m.vehicle.stages) {
      st.engine->rocket.accelerator_efficiency = rae;
      st.engine->rocket.accelerator_energy = booking;
    }
    return core::simulate(m);
  };
  const core::SimulationResult one = with(1.0, core::AcceleratorEnergy::second_law);
  const core::SimulationResult second = with(0.9, core::AcceleratorEnergy::second_law);
  const core::SimulationResult thesis = with(0.9, core::AcceleratorEnergy::thesis_code);
  for (const auto* r : {&one, &second, &thesis}) {
    ASSERT_TRUE(r->reached_orbit) << r->failure_message;
    EXPECT_LT(r->energy.closure_rel, 1e-8);
    EXPECT_NEAR(r->final_mass, one.final_mass, 1e-7 * one.final_mass);
  }
  EXPECT_EQ(one.energy.accelerator, 0.0);
  EXPECT_NEAR(second.energy.fuel, one.energy.fuel / 0.9, 1e-7 * one.energy.fuel);
  EXPECT_NEAR(second.energy.accelerator, one.energy.fuel * (1 / 0.9 - 1), 1e-6 * one.energy.fuel);
  EXPECT_NEAR(thesis.energy.fuel, one.energy.fuel * 0.9, 1e-7 * one.energy.fuel);
  EXPECT_NEAR(thesis.energy.accelerator, -0.1 * one.energy.fuel, 1e-6 * one.energy.fuel);
  int negative_thesis_rows = 0;
  for (const auto& row : second.trajectory) {
    EXPECT_GE(row.lost_work_rate, 0.0) << "t = " << row.time;
    EXPECT_GE(row.accelerator_loss_rate, 0.0) << "t = " << row.time;
  }
  for (const auto& row : thesis.trajectory) negative_thesis_rows += row.lost_work_rate < 0.0;
  EXPECT_GT(negative_thesis_rows, 0);
}

// Each burn segment's lost work is non-negative except for the air-breather
// cycle term (core/simulate.hpp StageEnergy): exhaust (C - V)^2/2, drag D V,
// steering T V (1 - cos eps) and the accelerator (1 - rae) H are each >= 0.
// rabcc_constant_altitude's constant-altitude leg books about -1.48e10 J, all
// of it the cycle term of eq 54's 0 K expansion. 1e-6 relative: the segment
// sums are differences of integrated ledger states.
TEST(EnergyLedger, EverySegmentsLostWorkIsNonNegativeApartFromTheAirBreatherCycle) {
  for (const std::string cfg : {"delta2.yaml", "apollo11.yaml", "rabcc.yaml", "rabcc_constant_altitude.yaml"}) {
    const core::SimulationResult r = core::simulate(load(cfg));
    ASSERT_TRUE(r.reached_orbit) << cfg;
    double cycle = 0.0;
    for (const auto& st : r.energy.stages) {
      EXPECT_GE(st.lost_work_integrated - st.airbreather_cycle, -1e-6 * r.energy.lost_work) << cfg << ": " << st.name;
      cycle += st.airbreather_cycle;
    }
    EXPECT_NEAR(cycle, r.energy.airbreather_cycle, 1e-6 * r.energy.lost_work) << cfg;
  }
  const core::SimulationResult r = core::simulate(load("rabcc_constant_altitude.yaml"));
  bool negative_segment = false;
  for (const auto& st : r.energy.stages)
    if (st.lost_work_integrated < 0.0) {
      negative_segment = true;
      EXPECT_LT(st.airbreather_cycle, st.lost_work_integrated) << st.name;  // the cycle term carries it below zero
    }
  EXPECT_TRUE(negative_segment);  // the finding, still there: a model artefact, now named
}

// Eqs 24-26 as written beside the Appendix A allocation: each energy
// integral over H m_i (H the mean heating value). With the dropped stages'
// kinetic energy (the term eq 22 has no place for) they add up to lambda_P,
// to eq 14's closure; the potential integral counts every mass while it flew
// (potential + the dropped masses' share). The two splits differ (the
// allocation divides by H + V^2/2 at each instant) but share P, UP, D, PL.
TEST(EnergyLedger, Eqs24To26AsWrittenAddUpWithTheDroppedKineticEnergy) {
  for (const std::string cfg : {"delta2.yaml", "apollo11.yaml", "rabcc.yaml"}) {
    const core::SimulationResult r = core::simulate(load(cfg));
    ASSERT_TRUE(r.reached_orbit) << cfg;
    const core::EnergyReport& e = r.energy;
    const core::LambdaBreakdown& w = e.lambda_energy_integrals;
    EXPECT_NEAR(w.P_KE + w.P_PE + w.P_LOSS + e.dropped_kinetic_share, w.P, 1e-8 * w.P) << cfg;
    EXPECT_GT(e.dropped_kinetic_share, 0.0) << cfg;  // every one drops stages at speed
    std::printf("%s: Appendix A KE %.4f PE %.4f LOSS %.4f; eqs 24-26 KE %.4f PE %.4f LOSS %.4f dropped KE %.4f\n",
                cfg.c_str(), e.lambda.P_KE, e.lambda.P_PE, e.lambda.P_LOSS, w.P_KE, w.P_PE, w.P_LOSS, e.dropped_kinetic_share);
  }
}

TEST(EnergyLedger, ClosureFallsWithTheTolerance) {
  // The closure error is integration error of m V^2/2 (a quadratic function
  // of the states), so it must shrink as the tolerance tightens.
  core::Mission m = load("delta2.yaml");
  double previous = 1.0;
  for (double rtol : {1e-6, 1e-8, 1e-10}) {
    m.simulation.integrator.relative_tolerance = rtol;
    const core::SimulationResult r = core::simulate(m);
    ASSERT_TRUE(r.reached_orbit);
    std::printf("rtol %.0e: closure %.2e, %ld RHS\n", rtol, r.energy.closure_rel, r.stats.rhs_evaluations);
    EXPECT_LT(r.energy.closure_rel, previous);
    previous = r.energy.closure_rel;
  }
  EXPECT_LT(previous, 1e-8);
}

// A throttled schedule (the optimiser's replay): a throttleable rocket burns
// throttle * its rated flow (thrust with it, eq 53 at a fixed C), held within
// its range; fixed-thrust engines ignore the throttle. Against the same
// schedule at full thrust the RS-27A (made throttleable, 50 %) must be
// lighter by exactly (1 - throttle) * mdot * its burn time when it is
// dropped; the GEMs' part is the same in both runs.
TEST(Schedule, ThrottleScalesOnlyTheThrottleableRocketsFlow) {
  core::Mission base = load("delta2.yaml");
  const core::SimulationResult hand = core::simulate(base);
  ASSERT_TRUE(hand.reached_orbit);
  base.vehicle.stages[2].engine->rocket.min_throttle = 0.5;
  core::ControlSchedule sc;
  for (const char* name : {"ground-lit GEMs + RS-27A", "air-lit GEMs + RS-27A", "RS-27A", "AJ10-118K"}) {
    const core::MissionEvent* start = find_event(hand, std::string(name) + " start");
    const core::MissionEvent* end = find_event(hand, std::string(name) + " end");
    ASSERT_NE(end, nullptr) << name;
    sc.phase_durations.push_back(end->time - (start ? start->time : 0.0));
  }
  const double burn = sc.phase_durations[0] + sc.phase_durations[1] + sc.phase_durations[2];  // the RS-27A's
  sc.end_time = burn + sc.phase_durations[3] + 1.0;
  sc.launch_angle = core::kPi / 2;  // straight up: a lower thrust must not fall over
  sc.time = {0.0, sc.end_time};
  sc.thrust_angle = {0.0, 0.0};
  sc.wing_angle = {0.0, 0.0};
  auto fly = [&](double throttle) {
    core::Mission m = base;
    core::ControlSchedule s = sc;
    if (throttle < 1.0) s.throttle = {throttle, throttle};
    m.schedule = s;
    m.simulation.max_time = sc.end_time + 10.0;
    return core::simulate(m);
  };
  const double mdot = base.vehicle.stages[2].engine->rocket.mass_flow;
  const core::SimulationResult full = fly(1.0);
  const core::MissionEvent* full_end = find_event(full, "RS-27A end");
  ASSERT_NE(full_end, nullptr);
  for (auto [commanded, flown] : {std::pair{0.7, 0.7}, std::pair{0.3, 0.5}}) {  // 0.3 is below the range
    const core::SimulationResult r = fly(commanded);
    const core::MissionEvent* end = find_event(r, "RS-27A end");
    ASSERT_NE(end, nullptr) << commanded << ": " << r.failure_message;
    // 1e-9 relative: the event times are located to ~1e-10 s.
    EXPECT_NEAR(end->mass - full_end->mass, (1.0 - flown) * mdot * burn, 1e-9 * full_end->mass) << commanded;
    EXPECT_NEAR(r.dropped_propellant - full.dropped_propellant, (1.0 - flown) * mdot * burn, 1e-6) << commanded;
    // Eq 14 closes with the throttled flows as it does at full thrust.
    EXPECT_LT(r.energy.closure_rel, 1e-8) << commanded;
  }
  // The AJ10-118K is fixed-thrust: its phase burns the same mass in both.
  const core::SimulationResult throttled = fly(0.7);
  const core::MissionEvent* a = find_event(throttled, "AJ10-118K start");
  const core::MissionEvent* b = find_event(throttled, "AJ10-118K end");
  const core::MissionEvent* fa = find_event(full, "AJ10-118K start");
  const core::MissionEvent* fb = find_event(full, "AJ10-118K end");
  ASSERT_TRUE(a && b && fa && fb);
  EXPECT_NEAR(a->mass - b->mass, fa->mass - fb->mass, 1e-6);
}

// The mass fractions of a flight computed by hand: Delta II flown straight
// up on a schedule whose phases all end before their stages run dry (40, 40,
// 100 and 50 s), each stage dropped with what it did not burn; the Star-48B
// cannot circularise from there, so it keeps all its propellant. At constant
// flows (eq 53) the burned propellant is sum mdot t, the unused propellant
// the rest, whatever the trajectory.
TEST(Schedule, MassFractionsOfStagesDroppedUnburnedAreTheHandComputedOnes) {
  core::Mission m = load("delta2.yaml");
  core::ControlSchedule sc;
  sc.phase_durations = {40.0, 40.0, 100.0, 50.0};
  sc.end_time = 231.0;
  sc.launch_angle = core::kPi / 2;
  sc.time = {0.0, sc.end_time};
  sc.thrust_angle = {0.0, 0.0};
  sc.wing_angle = {0.0, 0.0};
  m.schedule = sc;
  m.simulation.max_time = 300.0;
  const core::SimulationResult r = core::simulate(m);
  ASSERT_EQ(r.failure, core::FailureReason::circularisation_propellant) << r.failure_message;
  const auto& st = m.vehicle.stages;  // gem_ground, gem_air, stage1, stage2, star48b
  auto flow = [&](std::size_t s) { return st[s].count * st[s].engine->rocket.mass_flow; };
  const double burned = flow(0) * 40.0 + flow(1) * 40.0 + flow(2) * 180.0 + flow(3) * 50.0;
  double loaded = 0.0;
  for (const auto& stage : st) loaded += stage.total_propellant();
  const double unused = loaded - burned;
  ASSERT_GT(st[0].total_propellant() - flow(0) * 40.0, 0.0);  // each stage is dropped with propellant left
  ASSERT_GT(st[2].total_propellant() - flow(2) * 180.0, 0.0);
  ASSERT_GT(st[3].total_propellant() - flow(3) * 50.0, 0.0);
  const double m0 = m.vehicle.liftoff_mass();
  const core::LambdaBreakdown& l = r.energy.lambda;
  // 1e-7 kg: the phase ends are located to ~1e-10 s at ~1000 kg/s.
  EXPECT_NEAR(l.P * m0, burned, 1e-7);
  EXPECT_NEAR(l.UP * m0, unused, 1e-7);
  EXPECT_NEAR(r.dropped_propellant, unused - st[4].total_propellant(), 1e-7);
  EXPECT_EQ(l.D, m.vehicle.structural_mass() / m0);
  EXPECT_EQ(l.PL, m.vehicle.payload_mass / m0);
  EXPECT_NEAR(l.P + l.UP + l.D + l.PL, 1.0, 1e-12);
  // The mass state, integrated apart from the stage states, agrees: what is
  // left is the Star-48B, loaded, and the payload.
  EXPECT_NEAR(r.trajectory.back().mass, m.vehicle.payload_mass + st[4].total_inert() + st[4].total_propellant(), 1e-6);
}

TEST(Failures, ModelDomainErrorEndsTheRunKeepingThePartialTrajectory) {
  // A model evaluated outside its domain raises a typed error with
  // the time; the run ends as a failure (exit 1 in the CLI) and keeps what
  // it flew. Here an air-breather body factor outside eq 65's [0, 1], set
  // past the loader, trips the aerodynamics when the air-breather lights.
  core::Mission m = load("rabcc.yaml");
  m.vehicle.airbreather_body_factor = 2.0;
  const core::SimulationResult r = core::simulate(m);
  EXPECT_FALSE(r.reached_orbit);
  EXPECT_EQ(r.failure, core::FailureReason::model_domain);
  EXPECT_NE(r.failure_message.find("F_ab"), std::string::npos) << r.failure_message;
  EXPECT_NE(r.failure_message.find("at t = "), std::string::npos) << r.failure_message;
  ASSERT_GT(r.trajectory.size(), 50u);  // the rocket leg up to the air-breather is kept
  EXPECT_GT(r.trajectory.back().altitude, 5000.0);
}

// models.density_scale (an air-density dispersion): written out as 1.0 it
// flies the default Delta II bit for bit; 1.2 loses strictly more to drag
// than 0.8 (lost work D V and the drag delta-v). On the 1.2 flight every
// row's Mach number is the unscaled atmosphere's (temperature unchanged)
// and its dynamic pressure 1.2 times the unscaled density's (rel 1e-12).
core::Mission delta2_with_density_scale(const std::string& scale) {
  // configs/delta2.yaml writes the key out (its Monte Carlo study disperses
  // it); an empty scale removes the line, leaving the loader's default.
  std::string text = ascentopt::testing::read_text(source_path("configs/delta2.yaml"));
  const std::string key = "  density_scale: 1.0";
  const auto pos = text.find(key);
  EXPECT_NE(pos, std::string::npos);
  if (pos != std::string::npos) {
    const auto end = text.find('\n', pos);
    text.replace(pos, end - pos + 1, scale.empty() ? "" : "  density_scale: " + scale + "\n");
  }
  return problems::load_mission_from_string(text, "delta2_density_" + scale + ".yaml").mission;
}

TEST(DensityScale, OneIsTheDefaultAndMoreAirMeansMoreDragLoss) {
  const core::Mission base = delta2_with_density_scale("");  // the key left out: the default
  const core::Mission one = delta2_with_density_scale("1.0");
  ASSERT_EQ(one.models.atmosphere.density_scale, 1.0);
  const core::SimulationResult a = core::simulate(base);
  const core::SimulationResult b = core::simulate(one);
  ASSERT_TRUE(a.reached_orbit) << a.failure_message;
  EXPECT_EQ(b.reached_orbit, a.reached_orbit);
  EXPECT_EQ(b.final_mass, a.final_mass);
  EXPECT_EQ(b.energy.drag, a.energy.drag);
  EXPECT_EQ(b.energy.dv_drag, a.energy.dv_drag);
  EXPECT_EQ(b.energy.lost_work, a.energy.lost_work);
  EXPECT_EQ(b.max_dynamic_pressure, a.max_dynamic_pressure);
  EXPECT_EQ(b.stats.rhs_evaluations, a.stats.rhs_evaluations);
  ASSERT_EQ(b.trajectory.size(), a.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    const core::TrajectoryRow &x = a.trajectory[i], &y = b.trajectory[i];
    ASSERT_EQ(y.time, x.time) << i;
    ASSERT_EQ(y.altitude, x.altitude) << i;
    ASSERT_EQ(y.speed, x.speed) << i;
    ASSERT_EQ(y.mass, x.mass) << i;
    ASSERT_EQ(y.drag, x.drag) << i;
    ASSERT_EQ(y.dynamic_pressure, x.dynamic_pressure) << i;
  }

  const core::SimulationResult thin = core::simulate(delta2_with_density_scale("0.8"));
  const core::SimulationResult thick = core::simulate(delta2_with_density_scale("1.2"));
  EXPECT_TRUE(thin.reached_orbit) << thin.failure_message;
  EXPECT_TRUE(thick.reached_orbit) << thick.failure_message;
  EXPECT_GT(thick.energy.drag, thin.energy.drag);
  EXPECT_GT(thick.energy.dv_drag, thin.energy.dv_drag);
  EXPECT_GT(thick.energy.drag, a.energy.drag);
  EXPECT_GT(a.energy.drag, thin.energy.drag);
  std::printf("Delta II drag loss: scale 0.8 %.4e J (dv %.2f m/s), 1.0 %.4e J (dv %.2f m/s), 1.2 %.4e J (dv %.2f m/s)\n",
              thin.energy.drag, thin.energy.dv_drag, a.energy.drag, a.energy.dv_drag, thick.energy.drag,
              thick.energy.dv_drag);

  core::AtmosphereModel unscaled = base.models.atmosphere;
  ASSERT_EQ(unscaled.density_scale, 1.0);
  const double gamma = base.models.aero.gamma;
  for (const core::TrajectoryRow& row : thick.trajectory) {
    const auto atm = unscaled.at(row.altitude);
    const double a0 = unscaled.speed_of_sound(atm.temperature, gamma);
    EXPECT_LT(std::abs(row.mach - row.speed / a0), 1e-12 * row.mach) << row.time;
    const double q = 0.5 * 1.2 * atm.density * row.speed * row.speed;
    EXPECT_LE(std::abs(row.dynamic_pressure - q), 1e-12 * q) << row.time;
  }
}

TEST(Trajectory, RowsAreTimeOrderedAndPhysical) {
  const core::SimulationResult r = core::simulate(load("delta2.yaml"));
  ASSERT_GT(r.trajectory.size(), 100u);
  for (std::size_t i = 1; i < r.trajectory.size(); ++i) {
    EXPECT_GE(r.trajectory[i].time, r.trajectory[i - 1].time);
    EXPECT_LE(r.trajectory[i].mass, r.trajectory[i - 1].mass + 1e-9);
    EXPECT_GE(r.trajectory[i].altitude, -1.0);
  }
  EXPECT_GT(r.max_dynamic_pressure, 1e4);
  EXPECT_GT(r.max_axial_accel_g, 1.0);
}

// ---- The globe model (models.earth: rotating; core/dynamics.hpp globe_rates)

const core::MissionEvent& r_last(const core::SimulationResult& r) { return r.events.back(); }

core::Mission on_globe(core::Mission m, double rate, double latitude_deg, double azimuth_deg) {
  m.models.globe = true;
  m.models.earth_rotation_rate = rate;
  m.launch.latitude = latitude_deg * core::kDegToRad;
  m.launch.longitude = -80.6 * core::kDegToRad;
  m.launch.azimuth = azimuth_deg * core::kDegToRad;
  return m;
}

// Issue 19: a 3-D run with zero latitude, azimuth 90 deg and the rotation
// off equals the planar model to 1e-8. The in-plane equations are the same
// products; what differs is the inertial speed rebuilt from its components
// (one rounding, 1e-16) that the ledger and the speed cut-off read. Final
// mass, burnout state, lambdas and every event time within 1e-8 relative;
// the longitude is the planar range angle.
TEST(GlobeModel, WithoutRotationEastboundOnTheEquatorIsThePlanarFlight) {
  for (const std::string cfg : {"delta2.yaml", "apollo11.yaml", "rabcc.yaml", "smallsat_tutorial.yaml"}) {
    SCOPED_TRACE(cfg);
    const core::Mission planar = load(cfg);
    core::Mission globe = on_globe(planar, 0.0, 0.0, 90.0);
    globe.launch.longitude = 0.0;
    const core::SimulationResult a = core::simulate(planar), b = core::simulate(globe);
    ASSERT_TRUE(a.reached_orbit) << a.failure_message;
    ASSERT_TRUE(b.reached_orbit) << b.failure_message;
    const double dm = std::abs(a.final_mass - b.final_mass) / a.final_mass;
    std::printf("%s: planar %.9f kg, globe without rotation %.9f kg, relative difference %.1e\n", cfg.c_str(), a.final_mass,
                b.final_mass, dm);
    EXPECT_LE(dm, 1e-8);
    EXPECT_NEAR(b.burnout_speed, a.burnout_speed, 1e-8 * a.burnout_speed);
    EXPECT_NEAR(b.burnout_altitude, a.burnout_altitude, 1e-8 * a.burnout_altitude);
    EXPECT_NEAR(b.energy.lambda.P_KE, a.energy.lambda.P_KE, 1e-8);
    EXPECT_NEAR(b.energy.lambda.P_LOSS, a.energy.lambda.P_LOSS, 1e-8);
    EXPECT_NEAR(b.energy.lost_work, a.energy.lost_work, 1e-8 * a.energy.lost_work);
    EXPECT_EQ(b.energy.rotating_air_work, 0.0);
    ASSERT_EQ(a.events.size(), b.events.size());
    for (std::size_t i = 0; i < a.events.size(); ++i) {
      EXPECT_EQ(a.events[i].name, b.events[i].name);
      EXPECT_NEAR(a.events[i].time, b.events[i].time, 1e-8 * (1.0 + a.events[i].time));
      EXPECT_EQ(b.events[i].latitude, 0.0);
      EXPECT_NEAR(b.events[i].longitude * planar.models.constants.earth_radius, a.events[i].downrange,
                  1e-8 * (1.0 + a.events[i].downrange));
    }
    EXPECT_NEAR(b.inclination, 0.0, 1e-12);
  }
}

// Delta II from Cape Canaveral into 28.7 and 51.6 deg: the ledger closes
// with the rotating air's work (fuel + W_air = kinetic + potential + lost +
// dropped; 1.1e-11 measured, bound 1e-9, the planar flights' 5e-12 class),
// the delta-v budget closes, no row has a negative lost-work rate or
// mechanism (a rocket vehicle: the second law), the site's speed is
// omega Re cos(latitude), the orbit is circular in the simulator's gravity
// to 1 m, and the secant on the azimuth meets the inclination to 1e-7 rad
// (it stops at 1e-9). While the engines burn the track is the Earth-fixed
// great circle of the launch azimuth (the plane hold): spherical
// trigonometry gives the latitude from the distance flown.
TEST(GlobeModel, RotatingLedgerClosesKeepsTheSecondLawAndMeetsTheInclination) {
  const double omega = 7.292115e-5;
  for (const double inclination_deg : {28.7, 51.6}) {
    SCOPED_TRACE(inclination_deg);
    core::Mission m = on_globe(load("delta2.yaml"), omega, 28.5, 90.0);
    m.target.inclination = inclination_deg * core::kDegToRad;
    const core::SimulationResult r = core::simulate(m);
    ASSERT_TRUE(r.reached_orbit) << r.failure_message;
    const core::EnergyReport& e = r.energy;
    EXPECT_LT(e.closure_rel, 1e-9);
    EXPECT_NEAR(e.dv_ideal + e.dv_rotating_air, e.dv_achieved + e.dv_gravity + e.dv_drag + e.dv_steering, 1e-6 * e.dv_ideal);
    EXPECT_NEAR(e.earth_rotation_speed, omega * m.models.constants.earth_radius * std::cos(m.launch.latitude), 1e-9);
    EXPECT_NEAR(r.events.front().inertial_speed, e.earth_rotation_speed + m.launch.speed * std::cos(m.guidance.launch_angle),
                0.01);
    EXPECT_NEAR(r.inclination, *m.target.inclination, 1e-7);
    const double a = r.launch_azimuth, lat0 = m.launch.latitude, re = m.models.constants.earth_radius;
    int powered_rows = 0;
    for (const core::TrajectoryRow& row : r.trajectory) {
      if (row.phase >= static_cast<int>(m.vehicle.phases.size()) || row.time == 0.0) continue;
      const double sigma = row.downrange / re;
      const double sin_lat = std::sin(lat0) * std::cos(sigma) + std::cos(lat0) * std::sin(sigma) * std::cos(a);
      EXPECT_NEAR(row.latitude, std::asin(sin_lat), 1e-9) << "t = " << row.time;
      ++powered_rows;
    }
    EXPECT_GT(powered_rows, 100);
    EXPECT_NEAR(r.perigee_altitude, m.target.orbital_altitude, 1.0);
    EXPECT_NEAR(r.apogee_altitude, m.target.orbital_altitude, 1.0);
    EXPECT_NEAR(e.lambda.P_KE + e.lambda.P_PE + e.lambda.P_LOSS, e.lambda.P, 1e-9);
    for (const core::TrajectoryRow& row : r.trajectory) {
      EXPECT_GE(row.lost_work_rate, -1e-9 * std::max(1.0, row.fuel_power)) << "t = " << row.time;
      EXPECT_GE(row.exhaust_loss_rate, 0.0);
      EXPECT_GE(row.drag_loss_rate, 0.0);
      EXPECT_GE(row.steering_loss_rate, -1e-9 * std::max(1.0, row.fuel_power));
    }
  }
}

// The Earth's rotation is worth propellant: from the Cape, due east, Delta II
// puts more in orbit than over a non-rotating Earth (the site's 409 m/s),
// and a flight due west puts less or fails; and the track moves: the
// 51.6 deg flight ends north-east of the site.
TEST(GlobeModel, RotationHelpsEastboundAndHurtsWestboundFlights) {
  const core::Mission planar = load("delta2.yaml");
  const core::SimulationResult still = core::simulate(on_globe(planar, 0.0, 28.5, 90.0));
  const core::SimulationResult east = core::simulate(on_globe(planar, 7.292115e-5, 28.5, 90.0));
  const core::SimulationResult west = core::simulate(on_globe(planar, 7.292115e-5, 28.5, 270.0));
  ASSERT_TRUE(still.reached_orbit) << still.failure_message;
  ASSERT_TRUE(east.reached_orbit) << east.failure_message;
  std::printf("Delta II from 28.5 deg N: no rotation %.1f kg, eastbound %.1f kg, westbound %s %.1f kg\n", still.final_mass,
              east.final_mass, west.reached_orbit ? "reached" : "failed,", west.final_mass);
  EXPECT_GT(east.final_mass, still.final_mass + 500.0);
  EXPECT_TRUE(!west.reached_orbit || west.final_mass < still.final_mass - 500.0);
  // The planar flight's mass is the no-rotation globe's: the sphere is
  // symmetric, whatever the site and azimuth (1e-8 as above).
  EXPECT_NEAR(still.final_mass, core::simulate(planar).final_mass, 1e-8 * still.final_mass);
  // Due east is the northernmost point of its great circle: the track
  // bends south as it goes east.
  const core::MissionEvent& end = r_last(east);
  EXPECT_LT(end.latitude, 28.5 * core::kDegToRad - 0.01);
  EXPECT_GT(end.longitude, -80.6 * core::kDegToRad + 0.1);
}

// Table 5.2's altitude, range and inertial velocity against a flight at each
// event after liftoff, printed when asked, beside an optional second flight.
struct TableFiveTwoErrors {
  double worst_altitude = 0, worst_range = 0, worst_velocity = 0;
  double insertion_velocity = 0, insertion_range = 0;  // the last event, parking orbit insertion
};

TableFiveTwoErrors table_five_two_errors(const core::SimulationResult& r, bool print,
                                         const core::SimulationResult* beside = nullptr) {
  const YAML::Node events = YAML::LoadFile(test_data_path("thesis_data.yaml"))["apollo11_events"];
  TableFiveTwoErrors e;
  for (const auto& ev : events) {
    const double t = ev["t"].as<double>();
    if (t <= 0.0) continue;
    const double h = ev["h"].as<double>(), range = ev["range"].as<double>(), v = ev["v"].as<double>();
    const core::TrajectoryRow row = core::trajectory_at(r.trajectory, t);
    const double dh = row.altitude - h, dr = row.downrange - range, dv = row.inertial_speed - v;
    if (print) {
      std::printf("  %-30s %7.1f |", ev["event"].as<std::string>().c_str(), t);
      if (beside) {
        const core::TrajectoryRow b = core::trajectory_at(beside->trajectory, t);
        std::printf(" %+8.1f %+9.1f %+9.0f |", (b.altitude - h) / 1e3, (b.downrange - range) / 1e3, b.inertial_speed - v);
      }
      std::printf(" %+8.1f %+9.1f %+9.0f\n", dh / 1e3, dr / 1e3, dv);
    }
    e.worst_altitude = std::max(e.worst_altitude, std::abs(dh));
    e.worst_range = std::max(e.worst_range, std::abs(dr));
    e.worst_velocity = std::max(e.worst_velocity, std::abs(dv));
    e.insertion_velocity = dv;
    e.insertion_range = dr;
  }
  return e;
}

// Issue 19: Apollo 11 from LC-39A (configs/apollo11_cape.yaml: 28.608 deg
// N, azimuth 72 deg, the Saturn V of Table 5.1 with its 49.7 t spacecraft)
// against Table 5.2, with the Earth's rotation and without it (the same
// file at earth_rotation_rate 0): the altitude and range errors at each
// event, and the velocity column, which is inertial, against the flight's
// inertial speed. Without the rotation the vehicle starts 408 m/s short
// of the table's inertial velocity and stays about that short; with it the
// S-IVB ignites 17 m/s and reaches insertion 4 m/s from the table.
// Measured with rotation (worst over the 13 events): altitude 7.8 km, range
// 145.8 km (Table 5.1's single 170 s and 395 s burns: the S-IC is 40 km
// short at its cut-off, and the S-II, its thrust spread evenly over the
// burn, 550 m/s slow at Table 5.2's centre-engine cut-off; the next test
// flies Table 5.2's engine timeline), velocity 553 m/s (at S-II centre-engine
// cut-off); bounds at about twice these. The rotation's effect is bounded
// on its own: it closes the velocity gap at insertion to within 20 m/s
// where the planar flight is 300-500 m/s short.
TEST(GlobeModel, ApolloElevenFromTheCapeAgainstTableFiveTwo) {
  const core::Mission cape = load("apollo11_cape.yaml");
  core::Mission still = cape;
  still.models.earth_rotation_rate = 0.0;
  const core::SimulationResult a = core::simulate(still), b = core::simulate(cape);
  ASSERT_TRUE(a.reached_orbit) << a.failure_message;
  ASSERT_TRUE(b.reached_orbit) << b.failure_message;
  std::printf("  %-30s %7s | %30s | %30s\n", "Table 5.2 event", "t s", "no rotation: dh, drange km, dV", "rotating: dh, drange km, dV");
  const TableFiveTwoErrors still_errors = table_five_two_errors(a, false);
  const TableFiveTwoErrors e = table_five_two_errors(b, true, &a);
  std::printf("Apollo 11 from LC-39A, rotating: worst altitude %.0f m, range %.0f m, inertial velocity %.0f m/s\n",
              e.worst_altitude, e.worst_range, e.worst_velocity);
  EXPECT_LT(e.worst_altitude, 16000.0);
  EXPECT_LT(e.worst_range, 300000.0);
  EXPECT_LT(e.worst_velocity, 1100.0);
  EXPECT_LT(std::abs(e.insertion_velocity), 20.0);
  EXPECT_LT(still_errors.insertion_velocity, -300.0);
  // The liftoff's inertial speed is the site's: Table 5.2's 409 m/s at first motion.
  EXPECT_NEAR(b.events.front().inertial_speed, 409.0, 2.0);
  EXPECT_NEAR(a.events.front().inertial_speed, 1.0, 1e-9);
}

// Issue 19 item 5 and the 10 km range goal: configs/apollo11_flown.yaml flies
// the same vehicle on Table 5.2's engine timeline (centre-engine cut-offs
// of both stages, the J-2's 421 s). Measured: range within 12.4 km at every
// event (the goal is 10 km: the worst are the S-IC's centre-engine cut-off,
// 11.6 km short, where the thesis's climb-rate law holds the climb vertical
// until the speed passes 550 m/s and the real tilt began at 13 s, and the
// S-II's outboard cut-off, 12.4 km short), altitude within 14.9 km (S-IC
// centre-engine cut-off, high for the same reason), inertial velocity
// within 156 m/s (S-II centre-engine cut-off), and at insertion 1.7 km of
// range and 4 m/s; bounds at about twice these. Against the Table 5.1
// burns of apollo11_cape.yaml the worst range error falls from 146 km.
// Table 5.2's own S-IVB ignition range is 19 km behind its neighbours: it
// has the vehicle cover 963 m in the 3.1 s after separation, at 6.9 km/s,
// so a flight within 10 km at both separation and ignition must be between
// 9.0 and 10 km short at separation (ours: 12.1 km short).
TEST(GlobeModel, ApolloElevenOnTableFiveTwosEngineTimeline) {
  const core::Mission flown_mission = load("apollo11_flown.yaml");
  core::Mission flown_still = flown_mission;
  flown_still.models.earth_rotation_rate = 0.0;
  const core::SimulationResult flown = core::simulate(flown_mission), still = core::simulate(flown_still);
  ASSERT_TRUE(flown.reached_orbit) << flown.failure_message;
  std::printf("  %-30s %7s | %30s | %30s\n", "Table 5.2 event", "t s", "no rotation: dh, drange km, dV",
              "flown timeline: dh, drange km, dV");
  const TableFiveTwoErrors e = table_five_two_errors(flown, true, &still);
  // Without the rotation (printed beside) the same file is 385 m/s short at
  // insertion and 23.2 km short in range: the site's 409 m/s, as above.
  ASSERT_TRUE(still.reached_orbit) << still.failure_message;
  EXPECT_LT(table_five_two_errors(still, false).insertion_velocity, -300.0);
  std::printf("Apollo 11 on Table 5.2's timeline: worst altitude %.0f m, range %.0f m, inertial velocity %.0f m/s\n",
              e.worst_altitude, e.worst_range, e.worst_velocity);
  EXPECT_LT(e.worst_range, 25000.0);
  EXPECT_LT(e.worst_altitude, 30000.0);
  EXPECT_LT(e.worst_velocity, 320.0);
  EXPECT_LT(std::abs(e.insertion_range), 4000.0);
  EXPECT_LT(std::abs(e.insertion_velocity), 10.0);
  const TableFiveTwoErrors table_51_burns = table_five_two_errors(core::simulate(load("apollo11_cape.yaml")), false);
  EXPECT_GT(table_51_burns.worst_range, 5.0 * e.worst_range);
}

}  // namespace
