// problems/study/study.hpp: reading a study file, its cases, one case's
// outcome, the results table and its statistics. Claims checked: a sweep is
// the Cartesian grid with the last key fastest and its cases' files carry
// the values (also the `also:` keys); continuation chains run outward from
// each grid line's middle; a Monte Carlo sample depends only on the seed and
// the case's index, and its draws have the distribution asked for
// (statistical bounds below); a case's row is the command's own result; the
// statistics match closed forms; bad studies name the study file's line.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "core/simulate.hpp"
#include "problems/ascent/mission_config.hpp"
#include "problems/common/config_reader.hpp"
#include "problems/common/csv_table.hpp"
#include "problems/study/study.hpp"
#include "problems/tuning/tune.hpp"
#include "tests/support/test_paths.hpp"

namespace {
using namespace ascentopt;
using ascentopt::testing::scratch_path;
using ascentopt::testing::source_path;

std::string write_study(const std::string& tag, const std::string& body) {
  const std::string path = scratch_path(tag + ".yaml").string();
  std::ofstream(path) << "kind: study\nmission: " << source_path("configs/delta2.yaml") << "\n" << body;
  return path;
}

// The study's error, as the app prints it.
std::string study_error(const std::string& path) {
  try {
    (void)problems::read_study(path);
  } catch (const problems::ConfigError& e) {
    return e.what();
  }
  return "";
}

int column(const std::vector<std::string>& cols, const std::string& name) {
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (cols[i] == name) return static_cast<int>(i);
  return -1;
}

TEST(Study, ASweepIsTheGridWithTheLastKeyFastest) {
  const auto spec = problems::read_study(write_study("grid",
                                                     "sweep:\n"
                                                     "  - {key: vehicle.stages.stage2.engine.isp_s, values: [319.2, 325]}\n"
                                                     "  - {key: guidance.launch_angle_deg, from: 89.97, to: 89.99, count: 3}\n"));
  const auto cases = problems::study_cases(spec);
  ASSERT_EQ(cases.size(), 6u);
  const double angles[3] = {89.97, 89.98, 89.99};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(cases[i].index, i);
    EXPECT_DOUBLE_EQ(cases[i].values[0], i < 3 ? 319.2 : 325.0);
    EXPECT_NEAR(cases[i].values[1], angles[i % 3], 1e-12);
    EXPECT_EQ(cases[i].predecessor, -1) << "a simulate sweep has no continuation";
  }
  // The case's file is the mission with those values.
  const auto m = problems::load_mission_from_string(problems::case_text(spec, cases[4]), "case").mission;
  EXPECT_NEAR(m.vehicle.stages[3].engine->rocket.exhaust_speed / m.models.constants.g0, 325.0, 1e-9);
  EXPECT_NEAR(m.guidance.launch_angle * core::kRadToDeg, 89.98, 1e-12);
}

TEST(Study, AlsoKeysFollowTheirKey) {
  const auto spec = problems::read_study(write_study(
      "also", "sweep:\n  - {key: target.orbital_altitude_m, also: [target.burnout_altitude_m], values: [170000, 180000]}\n"));
  const auto cases = problems::study_cases(spec);
  ASSERT_EQ(cases.size(), 2u);
  const auto m = problems::load_mission_from_string(problems::case_text(spec, cases[1]), "case").mission;
  EXPECT_DOUBLE_EQ(m.target.orbital_altitude, 180000.0);
  EXPECT_DOUBLE_EQ(m.target.burnout_altitude, 180000.0);
}

TEST(Study, ContinuationRunsOutwardFromEachLinesMiddle) {
  const auto spec = problems::read_study(write_study("chain",
                                                     "command: optimize\n"
                                                     "sweep:\n"
                                                     "  - {key: vehicle.stages.stage2.engine.isp_s, values: [319.2, 320]}\n"
                                                     "  - {key: guidance.launch_angle_deg, from: 89.96, to: 90.0, count: 5}\n"));
  const auto cases = problems::study_cases(spec);
  ASSERT_EQ(cases.size(), 10u);
  const int expected[10] = {1, 2, -1, 2, 3, 6, 7, -1, 7, 8};
  for (int i = 0; i < 10; ++i) EXPECT_EQ(cases[i].predecessor, expected[i]) << "case " << i;
  const auto cold = problems::read_study(write_study("chain_off",
                                                     "command: optimize\ncontinuation: false\n"
                                                     "sweep:\n  - {key: guidance.launch_angle_deg, from: 89.96, to: 90.0, count: 5}\n"));
  for (const auto& c : problems::study_cases(cold)) EXPECT_EQ(c.predecessor, -1);
}

TEST(Study, AMonteCarloSampleDependsOnlyOnTheSeedAndTheIndex) {
  const std::string body =
      "monte_carlo:\n  samples: 4000\n  seed: 7\n  dispersions:\n"
      "    - {key: vehicle.stages.stage1.engine.thrust_n, distribution: normal, sigma: 0.01}\n"
      "    - {key: aerodynamics.body_drag_coefficient, distribution: uniform, bounds: [-0.05, 0.05]}\n"
      "    - {key: launch.speed_m_s, distribution: normal, sigma: 0.5, relative: false}\n";
  const auto spec = problems::read_study(write_study("mc", body));
  const auto a = problems::study_cases(spec);
  const auto b = problems::study_cases(problems::read_study(write_study("mc2", body)));
  ASSERT_EQ(a.size(), 4000u);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].values, b[i].values);
  auto other = spec;
  other.seed = 8;
  EXPECT_NE(problems::study_cases(other)[0].values, a[0].values);

  // The draws: relative N(0, 0.01) on 889600 N, U(-5 %, +5 %) on 0.34,
  // absolute N(0, 0.5) on 1 m/s. Bounds: 5 standard errors of the mean
  // (sigma / sqrt(n)) and of the standard deviation (sigma / sqrt(2n)), a
  // one-in-a-million miss for a correct generator; the uniform's range exactly.
  const double n = static_cast<double>(a.size());
  double mean[3] = {0, 0, 0}, sq[3] = {0, 0, 0}, lo = 1e9, hi = -1e9;
  for (const auto& c : a) {
    const double d[3] = {c.values[0] / 889600.0 - 1.0, c.values[1] / 0.34 - 1.0, c.values[2] - 1.0};
    for (int k = 0; k < 3; ++k) {
      mean[k] += d[k] / n;
      sq[k] += d[k] * d[k] / n;
    }
    lo = std::min(lo, d[1]);
    hi = std::max(hi, d[1]);
  }
  const double sigma[3] = {0.01, 0.1 / std::sqrt(12.0), 0.5};
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(mean[k], 0.0, 5 * sigma[k] / std::sqrt(n)) << k;
    EXPECT_NEAR(std::sqrt(sq[k] - mean[k] * mean[k]), sigma[k], 5 * sigma[k] / std::sqrt(2 * n)) << k;
  }
  EXPECT_GE(lo, -0.05);
  EXPECT_LT(hi, 0.05);
  EXPECT_LT(lo, -0.049);
  EXPECT_GT(hi, 0.049);
}

TEST(Study, ACaseRowIsTheSimulatorsOwnResult) {
  const auto spec = problems::read_study(write_study("row", "sweep:\n  - {key: vehicle.payload_kg, values: [2032.1]}\n"));
  const auto cases = problems::study_cases(spec);
  const auto o = problems::run_study_case(spec, cases[0], nullptr);
  ASSERT_TRUE(o.ok) << o.reason;
  const auto m = problems::load_mission(source_path("configs/delta2.yaml")).mission;
  const auto s = core::simulate(m);
  const auto& cols = problems::study_output_columns();
  EXPECT_EQ(o.outputs[column(cols, "mass_in_orbit_kg")], s.final_mass);
  EXPECT_EQ(o.outputs[column(cols, "payload_capability_kg")], m.vehicle.payload_mass + s.payload_margin);
  EXPECT_EQ(o.outputs[column(cols, "lambda_P_LOSS")], s.energy.lambda.P_LOSS);
  EXPECT_EQ(o.outputs[column(cols, "lost_work_drag_J")], s.energy.drag);
  // The row reads back as it was written.
  const std::string text = problems::results_header(spec) + problems::results_row(spec, cases[0], o);
  const auto t = problems::parse_results(text, "results.csv");
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_TRUE(t.rows[0].ok);
  EXPECT_NEAR(t.rows[0].outputs[column(cols, "mass_in_orbit_kg")], s.final_mass, 1e-9 * s.final_mass);  // 12 digits
}

// An optimize case of a mission whose objective is the payload: its
// capability column is the optimum's payload (exact), not the first-order
// "propellant left in orbit".
TEST(Study, APayloadObjectiveCasesCapabilityIsTheOptimumsPayload) {
  std::string mission = ascentopt::testing::read_text(source_path("configs/delta2.yaml"));
  const std::size_t at = mission.find("\noptimize:\n");
  ASSERT_NE(at, std::string::npos);
  mission.insert(at + 10, "\n  objective: payload");
  const std::string mission_path = scratch_path("payload_mission.yaml").string();
  std::ofstream(mission_path) << mission;
  const std::string path = scratch_path("payload_study.yaml").string();
  std::ofstream(path) << "kind: study\nmission: " << mission_path
                      << "\ncommand: optimize\nsweep:\n  - {key: vehicle.payload_kg, values: [2032.1]}\n";
  const auto spec = problems::read_study(path);
  const auto cases = problems::study_cases(spec);
  const auto o = problems::run_study_case(spec, cases[0], nullptr);
  ASSERT_TRUE(o.ok) << o.reason;
  const auto m = problems::load_mission(mission_path).mission;
  const auto r = problems::optimize_ascent(m, problems::load_optimize_settings(mission_path));
  ASSERT_EQ(r.objective, problems::AscentObjective::payload);
  const auto& cols = problems::study_output_columns();
  EXPECT_NEAR(o.outputs[column(cols, "payload_capability_kg")], r.payload, 1e-9 * r.payload);
  EXPECT_NEAR(o.outputs[column(cols, "payload_margin_kg")], r.payload - 2032.1, 1e-9 * r.payload);
  EXPECT_NEAR(o.outputs[column(cols, "mass_in_orbit_kg")], r.final_mass, 1e-9 * r.final_mass);
  EXPECT_GT(r.payload, 2032.1 + 100.0);
}

// A tune case reads its own text: its tune: parameters are found by their
// offsets in that text, which a swept value of another length written
// before them shifts (target.orbital_altitude_m precedes every tuned key
// of delta2.yaml). Each case's row is tune's own result on the case's file.
TEST(Study, ATuneCaseWithValuesOfAnotherLengthIsTunesOwnResult) {
  const auto spec = problems::read_study(write_study("tune_len",
                                                     "command: tune\n"
                                                     "sweep:\n"
                                                     "  - {key: target.orbital_altitude_m, values: [189000.25, 195000]}\n"));
  const auto cases = problems::study_cases(spec);
  ASSERT_EQ(cases.size(), 2u);
  for (const auto& c : cases) {
    const auto o = problems::run_study_case(spec, c, nullptr);
    ASSERT_TRUE(o.ok) << o.reason;
    problems::ConfigReader file(problems::ConfigReader::FromText{}, problems::case_text(spec, c), "case");
    const problems::TuneResult r = problems::tune_mission(problems::read_tune_input(file));
    EXPECT_EQ(o.outputs[column(problems::study_output_columns(), "mass_in_orbit_kg")], r.tuned.final_mass) << c.index;
  }
}

TEST(Study, AFailedCaseIsARowWithItsReason) {
  // Launched at 45 degrees the Delta II turns over in the dense air and falls back.
  const auto spec = problems::read_study(write_study("fail", "sweep:\n  - {key: guidance.launch_angle_deg, values: [45]}\n"));
  const auto o = problems::run_study_case(spec, problems::study_cases(spec)[0], nullptr);
  EXPECT_FALSE(o.ok);
  EXPECT_FALSE(o.reason.empty());
  EXPECT_TRUE(std::isnan(o.outputs[0]));
}

TEST(Study, PercentilesAndStatisticsMatchClosedForms) {
  std::vector<double> v;
  for (int i = 1; i <= 101; ++i) v.push_back(i);
  EXPECT_DOUBLE_EQ(problems::percentile(v, 1), 2.0);
  EXPECT_DOUBLE_EQ(problems::percentile(v, 50), 51.0);
  EXPECT_DOUBLE_EQ(problems::percentile(v, 99), 100.0);
  EXPECT_DOUBLE_EQ(problems::percentile({1.0, 2.0}, 50), 1.5);

  const auto spec = problems::read_study(write_study("stats", "sweep:\n  - {key: vehicle.payload_kg, values: [2032.1]}\n"));
  std::string csv = problems::results_header(spec);
  // Outputs 1, 2, 3 kg in mass_in_orbit_kg and one failure: mean 2, sd 1.
  const std::size_t n_out = problems::study_output_columns().size();
  for (int i = 0; i < 4; ++i) {
    csv += std::to_string(i);
    csv += i < 3 ? ",2032.1,ok" : ",2032.1,failed";
    for (std::size_t k = 0; k < n_out; ++k) {
      csv += ',';
      if (k == 0 && i < 3) csv += std::to_string(i + 1);
    }
    csv += i < 3 ? ",\"\"\n" : ",\"out of fuel: at 12 s\"\n";
  }
  csv += "4,2032.1,ok,9";  // a line cut by a kill: not a row
  const auto t = problems::parse_results(csv, "results.csv");
  EXPECT_EQ(t.rows.size(), 4u);
  EXPECT_LT(t.complete_bytes, csv.size());
  const auto j = problems::study_summary(spec, t, 5);
  EXPECT_EQ(j["outputs"]["mass_in_orbit_kg"]["count"], 3);
  EXPECT_DOUBLE_EQ(j["outputs"]["mass_in_orbit_kg"]["mean"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j["outputs"]["mass_in_orbit_kg"]["std"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["failure_rate"].get<double>(), 0.25);
  EXPECT_EQ(j["failure_reasons"]["out of fuel"], 1);
  EXPECT_EQ(j["cases"], 5);
}

TEST(Study, BadStudiesNameTheStudyFilesLine) {
  // Line 3 is the first line after kind and mission.
  EXPECT_NE(study_error(write_study("k1", "sweep:\n  - {key: vehicle.payload, values: [1]}\n")).find(":4:"), std::string::npos);
  EXPECT_NE(study_error(write_study("k1", "sweep:\n  - {key: vehicle.payload, values: [1]}\n")).find("no key 'payload'"),
            std::string::npos);
  EXPECT_NE(study_error(write_study("k2", "sweep:\n  - {key: vehicle.payload_kg, from: 1}\n")).find("sweep[0].to"),
            std::string::npos);
  EXPECT_NE(study_error(write_study("k3", "sweep:\n  - {key: vehicle.payload_kg, values: [2000]}\nmonte_carlo: {samples: 1}\n"))
                .find("exactly one of"),
            std::string::npos);
  EXPECT_NE(study_error(write_study("k4", "comand: simulate\nsweep:\n  - {key: vehicle.payload_kg, values: [2000]}\n"))
                .find("comand"),
            std::string::npos);
  // A sweep value that the mission refuses: the sweep's line and the mission's message.
  const std::string neg = study_error(write_study("k5", "sweep:\n  - {key: guidance.launch_angle_deg, values: [89.98, 120]}\n"));
  EXPECT_NE(neg.find(":4:"), std::string::npos) << neg;
  EXPECT_NE(neg.find("guidance.launch_angle_deg"), std::string::npos) << neg;
  EXPECT_NE(study_error(write_study("k6", "monte_carlo:\n  samples: 10\n  dispersions:\n"
                                          "    - {key: vehicle.payload_kg, distribution: normal, bounds: [0, 1]}\n"))
                .find("sigma"),
            std::string::npos);
  EXPECT_NE(study_error(write_study("k7", "sweep:\n  - {key: vehicle.payload_kg, values: [2000]}\n"
                                          "  - {key: vehicle.payload_kg, values: [2001]}\n"))
                .find("already set"),
            std::string::npos);
  // The launch altitude is 0: relative dispersions of it would change nothing.
  EXPECT_NE(study_error(write_study("k8", "monte_carlo:\n  samples: 10\n  dispersions:\n"
                                          "    - {key: launch.altitude_m, distribution: normal, sigma: 0.1}\n"))
                .find("relative: false"),
            std::string::npos);
  // A launch3d mission is optimised only.
  const std::string l3 = scratch_path("l3.yaml").string();
  std::ofstream(l3) << "kind: study\nmission: " << source_path("configs/delta3_betts.yaml")
                    << "\ncommand: simulate\nsweep:\n  - {key: vehicle.payload_kg, values: [4164]}\n";
  EXPECT_NE(study_error(l3).find("only optimised"), std::string::npos);
  // Not a study file at all.
  const std::string no_kind = scratch_path("nokind.yaml").string();
  std::ofstream(no_kind) << "mission: x.yaml\n";
  EXPECT_NE(study_error(no_kind).find("kind: study"), std::string::npos);
}

}  // namespace
