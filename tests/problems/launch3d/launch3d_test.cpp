// Betts' Delta III (Practical Methods for Optimal Control, 2nd ed., ex.
// 6.15) through the 3-D launch NLP: the
// published optimum from the tool's own cold start, exact derivatives
// against central differences, the energy ledger, and the config loader.
#include "problems/launch3d/launch3d_ocp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "tests/support/nlp_derivative_check.hpp"
#include "problems/common/config_reader.hpp"
#include "problems/launch3d/launch3d_config.hpp"
#include "tests/support/test_paths.hpp"

namespace {
using ascentopt::testing::read_text;
using namespace ascentopt;
using ascentopt::testing::run;
using ascentopt::testing::source_path;
namespace check = ascentopt::testing;

TEST(Launch3d, DeltaIIIReachesBettsOptimum) {
  // Betts: m(t_f) = 7529.712 kg (an Ipopt-based tool holds 7529.712287 to
  // 1e-8), t_f about 924.14 s. Bound 0.01 kg, the published digits, after
  // mesh refinement with the default options, cold start.
  const problems::LoadedLaunch3d cfg = problems::load_launch3d(source_path("configs/delta3_betts.yaml"));
  const problems::Launch3dResult r = problems::optimize_launch3d(cfg.problem, cfg.settings);
  ASSERT_TRUE(r.success) << r.solver.status;
  EXPECT_NEAR(r.final_mass, 7529.712, 0.01);
  EXPECT_NEAR(r.final_time, 924.14, 0.01);
  EXPECT_GE(r.mesh_iterations, 2);  // the refined mesh is what is reported
  EXPECT_LT(r.max_defect_error, cfg.settings.mesh_tolerance);
  EXPECT_TRUE(r.mesh_converged);
  // The five target elements are met (constraint tolerance 1e-10 in
  // canonical units: 0.6 mm on a, 1e-10 rad on the angles).
  const auto& el = r.final_elements;
  EXPECT_NEAR(el.semi_major_axis, 24361140.0, 1e-2);
  EXPECT_NEAR(el.eccentricity, 0.7308, 1e-9);
  EXPECT_NEAR(el.inclination * core::kRadToDeg, 28.5, 1e-7);
  EXPECT_NEAR(el.raan * core::kRadToDeg, 269.8, 1e-7);
  EXPECT_NEAR(el.argument_of_periapsis * core::kRadToDeg, 130.5, 1e-7);
  // The fixed phases keep their lengths; the trajectory stays above ground.
  ASSERT_EQ(r.phase_durations.size(), 4u);
  EXPECT_NEAR(r.phase_durations[0], 75.2, 1e-9);
  EXPECT_NEAR(r.phase_durations[2], 110.6, 1e-9);
  for (const auto& s : r.trajectory) EXPECT_GT(s.altitude, -1e-3);
  // The ledger on the collocated trajectory closes (fuel energy = lost work +
  // kinetic and potential gains) to its Simpson quadrature error, and the
  // fractions sum to one (thesis Fig 5.7): P from the trajectory's mass
  // jumps, UP from the stages' loads and burn times.
  const problems::Launch3dEnergy& e = r.energy;
  EXPECT_LT(e.closure_rel, 1e-5);
  const core::LambdaBreakdown& L = e.lambda;
  EXPECT_NEAR(L.P + L.UP + L.D + L.PL, 1.0, 1e-12);
  EXPECT_NEAR(L.P_KE + L.P_PE + L.P_LOSS, L.P, 1e-12);
  EXPECT_GT(L.P_LOSS, 0.0);
  EXPECT_NEAR(L.PL, 4164.0 / 301454.0, 1e-12);
  // Unused propellant: what stage 2 did not burn, (16820 - 24.0286 (t_f - 261)) / m0.
  EXPECT_NEAR(L.UP * 301454.0, 16820.0 - 16820.0 / 700.0 * (r.final_time - 261.0), 1e-6);
  // Earth rotation: 408.76 m/s at the site (omega R cos 28.5 deg).
  EXPECT_NEAR(e.rotation_speed, 7.29211585e-5 * 6378145.0 * std::cos(28.5 * core::kDegToRad), 1e-6);
  EXPECT_GT(e.rotation_share_of_lambda_P_KE, 0.0);
  EXPECT_LT(e.rotation_share_of_lambda_P_KE, 1.0);
}

TEST(Launch3d, ScalingRunUsesTheGivenMesh) {
  // A scaling run (bench): fixed intervals per phase, one solve.
  const problems::LoadedLaunch3d cfg = problems::load_launch3d(source_path("configs/delta3_betts.yaml"));
  problems::Launch3dSettings st = cfg.settings;
  st.intervals = {10, 10, 10, 20};
  st.mesh_iterations = 1;
  const problems::Launch3dResult r = problems::optimize_launch3d(cfg.problem, st);
  ASSERT_TRUE(r.success) << r.solver.status;
  EXPECT_EQ(r.intervals, (std::vector<int>{10, 10, 10, 20}));
  EXPECT_EQ(r.nodes, 21 + 21 + 21 + 41);
  EXPECT_EQ(r.mesh_iterations, 1);
  // Hermite-Simpson on this mesh is already within 0.05 kg of the optimum.
  EXPECT_NEAR(r.final_mass, 7529.712, 0.05);
}

TEST(Launch3d, JacobianAndHessianMatchCentralDifferences) {
  // Every defect, path, linkage and terminal row of the Delta III NLP on a
  // 1-interval-per-phase mesh (node, midpoint, node: every row type, 124
  // variables, quick under the sanitizers), at the cold-start guess perturbed by 1e-3
  // (scaled). Steps 1e-6 in scaled units, errors in the model's units; the
  // gradient within 1e-6 of its largest entry, each Jacobian and Hessian
  // entry (every column) within 1e-6 of the largest of one and the entries
  // of its row and column (the position entries reach 4e4), the Hessian's
  // plus 4 times the estimated round-off of its difference; above the
  // differences' error: measured 1e-7 of the entry (truncation of the step
  // on the gravity and drag terms; round-off ~1e-10). A difference above
  // 1e-8 of the same reference must be declared.
  // Compressed Hermite-Simpson has no midpoint states (7 fewer variables
  // a phase, four phases): its midpoint rates and its two path rows there
  // are chained to the nodes.
  const problems::LoadedLaunch3d cfg = problems::load_launch3d(source_path("configs/delta3_betts.yaml"));
  for (const auto& [tr, variables] : {std::pair{optim::Transcription::hermite_simpson, 124},
                                     std::pair{optim::Transcription::hermite_simpson_compressed, 96}}) {
    problems::Launch3dSettings st = cfg.settings;
    st.intervals_per_phase = 1;
    st.transcription = tr;
    const std::unique_ptr<problems::Launch3dNlp> built = problems::build_launch3d_nlp(cfg.problem, st);
    optim::Collocation<problems::Launch3dModel>& nlp = *built->nlp;
    const Eigen::VectorXd xs = nlp.variable_scaling();
    std::mt19937 rng(5);
    std::normal_distribution<double> noise(0.0, 1.0);
    Eigen::VectorXd x = nlp.initial_guess();
    for (int i = 0; i < nlp.num_variables(); ++i) x[i] += 1e-3 * noise(rng) / xs[i];
    check::DerivativeCheckOptions o = check::ocp_check_options(nlp, [&](int) { return noise(rng); });
    o.step_units = check::StepUnits::scaled;
    o.gradient.of = check::Tolerance::Of::largest_entry;
    EXPECT_EQ(check::expect_nlp_derivatives(nlp, x, o, optim::transcription_name(tr)).variables, variables);
  }
}

TEST(Launch3d, CircularTarget) {
  // A circular 300 km orbit at 30 deg converges from the cold start and
  // meets its terminal conditions.
  std::string text = read_text(source_path("configs/delta3_betts.yaml"));
  const std::size_t at = text.find("target:");
  ASSERT_NE(at, std::string::npos);
  const std::string circular = text.substr(0, at) + "target:\n  circular_altitude_m: 300000\n  inclination_deg: 30\n";
  const problems::LoadedLaunch3d c = problems::load_launch3d_from_string(circular, "circular.yaml");
  const problems::Launch3dResult rc = problems::optimize_launch3d(c.problem, c.settings);
  ASSERT_TRUE(rc.success) << rc.solver.status;
  EXPECT_NEAR(rc.final_elements.semi_major_axis, 6378145.0 + 300000.0, 1e-2);
  EXPECT_LT(rc.final_elements.eccentricity, 1e-9);
  EXPECT_NEAR(rc.final_elements.inclination * core::kRadToDeg, 30.0, 1e-7);
  // Less energy than Betts' transfer orbit: more mass arrives.
  EXPECT_GT(rc.final_mass, 7529.712 + 1000.0);
}

TEST(Launch3d, SevenRegionAtmosphere) {
  // The thesis seven-region atmosphere in place of Betts' exponential.
  const std::string text = read_text(source_path("configs/delta3_betts.yaml"));
  std::string seven = text;
  const std::string expo = "  model: exponential              # rho = 1.225 exp(-h / 7200), h = |r| - R_e\n"
                           "  surface_density_kg_m3: 1.225\n  scale_height_m: 7200\n";
  const std::size_t e = seven.find(expo);
  ASSERT_NE(e, std::string::npos);
  seven.replace(e, expo.size(), "  model: seven_region\n");
  const problems::LoadedLaunch3d s = problems::load_launch3d_from_string(seven, "seven.yaml");
  const problems::Launch3dResult rs = problems::optimize_launch3d(s.problem, s.settings);
  ASSERT_TRUE(rs.success) << rs.solver.status;
  EXPECT_NEAR(rs.final_elements.semi_major_axis, 24361140.0, 1e-2);
  // The thesis atmosphere is denser aloft than exp(-h/7200): more drag, less mass.
  EXPECT_LT(rs.final_mass, 7529.712);
  EXPECT_GT(rs.final_mass, 7529.712 - 200.0);
}

TEST(Launch3d, CommandWritesSummaryAndTrajectory) {
  const std::string dir = ascentopt::testing::scratch_path("launch3d_cli").string();
  std::filesystem::remove_all(dir);
  const auto r = run("optimize " + source_path("configs/delta3_betts.yaml") + " --out " + dir);
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(read_text(dir + "/summary.json"));
  EXPECT_NEAR(j["final_mass_kg"].get<double>(), 7529.712, 0.01);
  EXPECT_EQ(j["objective"].get<double>(), j["final_mass_kg"].get<double>());
  for (const char* k : {"status", "iterations", "wall_s", "eval_s", "max_violation", "mesh_iterations", "nodes"})
    EXPECT_TRUE(j["solver"].contains(k)) << k;
  for (const char* k : {"P", "P_KE", "P_PE", "P_LOSS", "UP", "D", "PL"}) EXPECT_TRUE(j["lambda"].contains(k)) << k;
  EXPECT_TRUE(j["earth_rotation"].contains("share_of_lambda_P_KE"));
  const std::string csv = read_text(dir + "/trajectory.csv");
  EXPECT_EQ(csv.rfind("time_s,phase,x_m", 0), 0u);
  EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 100);
  EXPECT_FALSE(std::filesystem::exists(dir + "/summary.json.tmp"));
  std::filesystem::remove_all(dir);
}

TEST(Launch3d, BadConfigExitsTwoWithTheKeyPath) {
  std::string text = read_text(source_path("configs/delta3_betts.yaml"));
  const std::string bad_path = ascentopt::testing::scratch_path("launch3d_bad.yaml").string();
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const std::size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) t.replace(at, from.size(), to);
    std::ofstream(bad_path) << t;
  };
  // A negative thrust on the second stage entry: its key path and line.
  with("      thrust_n: 1083100", "      thrust_n: -5");
  auto r = run("optimize " + bad_path);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("vehicle.stages[2].thrust_n"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(":54:"), std::string::npos) << r.output;  // the line
  // An unknown key, and a phase naming no stage.
  with("  eccentricity: 0.7308", "  eccentricty: 0.7308");
  r = run("optimize " + bad_path);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("target.eccentricty"), std::string::npos) << r.output;
  with("burn: [stage1]\n      drop: [stage1]", "burn: [stage_1]\n      drop: [stage1]");
  r = run("optimize " + bad_path);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("vehicle.phases[2].burn"), std::string::npos) << r.output;
  // The statement's Isp must agree with thrust over the burn-time flow.
  with("      isp_s: 467.21", "      isp_s: 450");
  r = run("optimize " + bad_path);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("vehicle.stages[3].isp_s"), std::string::npos) << r.output;
  // A fixed burn longer than the propellant lasts (cross-field check).
  with("      duration_s: 110.6", "      duration_s: 200");
  r = run("optimize " + bad_path);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("vehicle"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("propellant"), std::string::npos) << r.output;
  std::filesystem::remove(bad_path);
}

// atmosphere.density_scale (as models.density_scale of a launch mission):
// density times the factor at every altitude for both models (rel 1e-15:
// one multiplication, placed differently); (0, 10], not for model: none.
TEST(Launch3d, AtmosphereDensityScale) {
  const std::string text = read_text(source_path("configs/delta3_betts.yaml"));
  const std::string expo = "  model: exponential              # rho = 1.225 exp(-h / 7200), h = |r| - R_e\n"
                           "  surface_density_kg_m3: 1.225\n  scale_height_m: 7200\n";
  const std::size_t at = text.find(expo);
  ASSERT_NE(at, std::string::npos);
  auto with = [&](const std::string& block) {
    std::string t = text;
    t.replace(at, expo.size(), block);
    return t;
  };
  auto load = [&](const std::string& block) { return problems::load_launch3d_from_string(with(block), "scale.yaml").problem; };
  for (const std::string model : {"exponential", "seven_region"}) {
    SCOPED_TRACE(model);
    const auto base = load("  model: " + model + "\n");
    const auto scaled = load("  model: " + model + "\n  density_scale: 1.2\n");
    for (double h : {0.0, 5000.0, 30000.0, 80000.0, 104000.0}) {
      const double want = 1.2 * base.body.atmosphere.density(h);
      EXPECT_LE(std::abs(scaled.body.atmosphere.density(h) - want), 1e-15 * want) << h;
    }
  }
  for (const std::string bad : {"0", "-1", "11", "thick"}) {
    SCOPED_TRACE(bad);
    try {
      load("  model: seven_region\n  density_scale: " + bad + "\n");
      ADD_FAILURE() << "expected a ConfigError";
    } catch (const problems::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("atmosphere.density_scale"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(load("  model: none\n  density_scale: 1.2\n"), problems::ConfigError);
}

TEST(Launch3d, FileKind) {
  problems::ConfigReader launch3d(source_path("configs/delta3_betts.yaml"));
  EXPECT_EQ(problems::file_kind(launch3d), "launch3d");
  problems::ConfigReader thesis(source_path("configs/delta2.yaml"));
  EXPECT_EQ(problems::file_kind(thesis), "launch");
  EXPECT_THROW(problems::ConfigReader(source_path("configs/does_not_exist.yaml")), problems::ConfigError);
  problems::ConfigReader not_a_name(problems::ConfigReader::FromText{}, "kind: [a, b]\n", "list.yaml");
  EXPECT_THROW(problems::file_kind(not_a_name), problems::ConfigError);
}

}  // namespace
