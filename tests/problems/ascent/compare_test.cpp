// problems/ascent/compare.hpp and `ascentopt compare`: hand-tuned <= NLopt-tuned <=
// Ipopt-optimal on the final mass in orbit, comparison.json, the overlay
// plots, and `optimize --from-tuned`.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "problems/ascent/compare.hpp"
#include "tests/support/test_paths.hpp"

namespace {
using ascentopt::testing::read_text;

using namespace ascentopt;
using ascentopt::testing::run;
using ascentopt::testing::source_path;

// The config with a smaller evaluation budget and one Ipopt mesh (no
// refinement), to keep the test quick (CI runs it under ASan too, about 10x
// slower): the claims checked are the ordering and the files, not the
// converged optimum.
std::string reduced_config(const std::string& config, int evaluations, const std::string& tag) {
  std::string text = read_text(source_path(config));
  const std::size_t at = text.find("max_evaluations:", text.find("\ntune:"));
  const std::size_t eol = text.find('\n', at);
  text.replace(at, eol - at, "max_evaluations: " + std::to_string(evaluations));
  const std::size_t mesh = text.find("  mesh_iterations: 3");
  if (mesh != std::string::npos) text.replace(mesh, 20, "  mesh_iterations: 1");
  const auto path = ascentopt::testing::scratch_path(tag + ".yaml");
  std::ofstream(path) << text;
  return path.string();
}

// The NLP's final mass carries the collocation error of its mesh; the
// re-simulation of the optimum differs from it by about 1 kg on these
// missions (ascent_ocp_test), so "optimal >= tuned" is checked to 2 kg.
constexpr double kNlpMassTolerance = 2.0;

TEST(Compare, DeltaIIEndToEndThroughTheCli) {
  const std::string cfg = reduced_config("configs/delta2.yaml", 60, "delta2");
  const auto out = ascentopt::testing::scratch_path("delta2_out");
  std::filesystem::remove_all(out);
  const auto r = run("compare " + cfg + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* row : {"hand-tuned", "NLopt-tuned", "Ipopt-optimal", "mass in orbit", "lambda_P,LOSS",
                          "lost work: drag", "delta-v loss: gravity", "time to orbit", "max dynamic pressure",
                          "max axial acceleration", "payload capability", "margin over the payload",
                          "unused propellant in orbit"})
    EXPECT_NE(r.output.find(row), std::string::npos) << row;
  const nlohmann::json j = nlohmann::json::parse(read_text((out / "comparison.json").string()));
  for (const char* k : {"hand_tuned", "tuned", "optimal"}) {
    ASSERT_TRUE(j.contains(k)) << k;
    EXPECT_TRUE(j[k]["final_mass_kg"].is_number()) << k;
    EXPECT_EQ(j[k]["mass_in_orbit_kg"], j[k]["final_mass_kg"]) << k;
    ASSERT_TRUE(j[k]["payload_capability_kg"].is_number()) << k;
    EXPECT_NEAR(j[k]["payload_capability_margin_kg"].get<double>(),
                j[k]["payload_capability_kg"].get<double>() - 2032.1, 1e-9) << k;
    EXPECT_TRUE(j[k]["lambda"]["P"].is_number()) << k;
    EXPECT_TRUE(j[k]["reached_orbit"].get<bool>()) << k;
    EXPECT_TRUE(std::filesystem::exists(out / (std::string(k) + ".csv"))) << k;
  }
  const double hand = j["hand_tuned"]["final_mass_kg"], tuned = j["tuned"]["final_mass_kg"],
               optimal = j["optimal"]["final_mass_kg"];
  EXPECT_GE(tuned, hand);
  EXPECT_GE(optimal, tuned - kNlpMassTolerance);
  // The payload objective's optimum carries at least what either guidance
  // carries (the largest payload their flights still take to the orbit).
  const double optimal_capability = j["optimal"]["payload_capability_kg"];
  EXPECT_GE(optimal_capability, j["hand_tuned"]["payload_capability_kg"].get<double>() - kNlpMassTolerance);
  EXPECT_GE(optimal_capability, j["tuned"]["payload_capability_kg"].get<double>() - kNlpMassTolerance);
  // The hand-tuned column is the file as written: simulate gives the same final mass.
  const auto sim_out = ascentopt::testing::scratch_path("delta2_sim");
  ASSERT_EQ(run("simulate " + source_path("configs/delta2.yaml") + " --out " + sim_out.string()).code, 0);
  const nlohmann::json s = nlohmann::json::parse(read_text((sim_out / "summary.json").string()));
  EXPECT_DOUBLE_EQ(s["final_mass_kg"].get<double>(), hand);
  EXPECT_DOUBLE_EQ(s["mass_in_orbit_kg"].get<double>(), hand);
  EXPECT_DOUBLE_EQ(s["payload_capability_kg"].get<double>(), j["hand_tuned"]["payload_capability_kg"].get<double>());
  EXPECT_TRUE(std::filesystem::exists(out / "tuned.yaml"));
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    for (const char* png : {"compare_altitude.png", "compare_speed.png", "compare_energy.png"})
      EXPECT_TRUE(std::filesystem::exists(out / png)) << png;
  }
}

TEST(Compare, Apollo11OptimalIsAtLeastTuned) {
  const problems::TuneInput input = problems::read_tune_input(reduced_config("configs/apollo11.yaml", 20, "apollo11"));
  // A coarse single mesh keeps the Saturn V NLP to about a second.
  problems::OptimizeSettings st = problems::load_optimize_settings(source_path("configs/apollo11.yaml"));
  st.mesh_iterations = 1;
  st.intervals_per_phase = 12;
  const problems::Comparison c = problems::compare_mission(input, st);
  ASSERT_TRUE(c.hand_tuned.reached_orbit);
  ASSERT_TRUE(c.tuned.reached_orbit);
  ASSERT_TRUE(c.optimal.reached_orbit) << c.optimum.solver.status;
  EXPECT_GE(c.tuned.final_mass, c.hand_tuned.final_mass);
  EXPECT_GE(c.optimal.final_mass, c.tuned.final_mass - kNlpMassTolerance);
  const nlohmann::json j = problems::comparison_json(c);
  EXPECT_DOUBLE_EQ(j["optimal"]["final_mass_kg"].get<double>(), c.optimum.final_mass);
}

TEST(Compare, RabccOptimalIsAtLeastTunedOnANonDegenerateObjective) {
  // The Delta II and Apollo 11 optima sit at payload plus an untouched last
  // stage, so "optimal >= tuned" holds there whatever the NLP does; the
  // RABCC's optimum uses every stage. One coarse mesh (the claim is the
  // ordering, not the converged figure).
  const problems::TuneInput input = problems::read_tune_input(reduced_config("configs/rabcc.yaml", 20, "rabcc_order"));
  problems::OptimizeSettings st = problems::load_optimize_settings(source_path("configs/rabcc.yaml"));
  st.mesh_iterations = 1;
  const problems::Comparison c = problems::compare_mission(input, st);
  ASSERT_TRUE(c.hand_tuned.reached_orbit);
  ASSERT_TRUE(c.tuned.reached_orbit);
  ASSERT_TRUE(c.optimal.reached_orbit) << c.optimum.solver.status;
  std::printf("rabcc: hand-tuned %.2f kg, tuned %.2f kg, optimal %.2f kg\n", c.hand_tuned.final_mass, c.tuned.final_mass,
              c.optimal.final_mass);
  EXPECT_GE(c.tuned.final_mass, c.hand_tuned.final_mass);
  EXPECT_GE(c.optimal.final_mass, c.tuned.final_mass - kNlpMassTolerance);
}

TEST(Compare, OptimizeFromTunedSeedsIpoptWithTheTunedFlight) {
  const std::string cfg = reduced_config("configs/delta2.yaml", 30, "from_tuned");
  const auto r = run("optimize " + cfg + " --from-tuned");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("tune: sbplx"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("mass in orbit: optimal"), std::string::npos);
  EXPECT_NE(r.output.find("tuned seed"), std::string::npos) << r.output;
  // One definition (issue 16): the seed's figure is the tuned flight's as
  // tune reports it ("tuned X kg" then "tuned seed X kg").
  auto figure_after = [&](const std::string& label) {
    const std::size_t at = r.output.find(label);
    return at == std::string::npos ? -1.0 : std::stod(r.output.substr(at + label.size()));
  };
  const double tuned = figure_after(", tuned "), seed = figure_after("tuned seed ");
  EXPECT_GT(tuned, 0.0) << r.output;
  EXPECT_EQ(tuned, seed) << r.output;
}

TEST(Compare, WithoutAnOptimumTheOptimalColumnIsMarkedAndJsonSaysWhy) {
  // RABCC with a vertical rise longer than its first phase can last: the
  // optimiser refuses it; the comparison still gives the hand-tuned and
  // tuned columns.
  const problems::TuneInput input = problems::read_tune_input(reduced_config("configs/rabcc.yaml", 30, "rabcc"));
  problems::OptimizeSettings refused;
  refused.vertical_rise = 1e4;
  const problems::Comparison c = problems::compare_mission(input, refused);
  EXPECT_TRUE(c.tuned.reached_orbit);
  EXPECT_GE(c.tuned.final_mass, c.hand_tuned.final_mass);
  ASSERT_FALSE(c.optimum_error.empty());
  EXPECT_NE(c.optimum_error.find("vertical_rise_s"), std::string::npos) << c.optimum_error;
  EXPECT_FALSE(c.optimal.reached_orbit);
  const nlohmann::json j = problems::comparison_json(c);
  EXPECT_TRUE(j["optimal"]["final_mass_kg"].is_null());
  EXPECT_EQ(j["optimal"]["error"].get<std::string>(), c.optimum_error);
  EXPECT_NE(problems::comparison_table(c).find("Ipopt-optimal"), std::string::npos);
}

TEST(Compare, CompareWithoutATuneSectionIsExitTwo) {
  const auto r = run("compare " + source_path("configs/rabcc_constant_altitude.yaml"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("tune"), std::string::npos);
}

}  // namespace
