// problems/tuning/tune.hpp: NLopt outer tuning of a mission file's scalars.
// Claims checked: the tuned final mass is never below the file's (the search
// starts from it) and beats it on the three thesis missions; tuned values
// stay inside their bounds; the written tuned YAML reproduces the tuned
// flight; a seed fixes the stochastic searches; failures are finite
// penalties with a reason; the propellant split keeps the liftoff mass and
// each stage's inert fraction and engine mass flow; bad tune sections are
// exit 2 with the key path and line.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/simulate.hpp"
#include "problems/ascent/mission_config.hpp"
#include "problems/tuning/tune.hpp"
#include "tests/support/test_paths.hpp"

namespace {
using ascentopt::testing::read_text;

using namespace ascentopt;
using ascentopt::testing::run;
using ascentopt::testing::source_path;

// The file with its tune: section replaced (tune: is the last section of the configs).
std::string with_tune(const std::string& config, const std::string& tune_section) {
  std::string text = read_text(source_path(config));
  const std::size_t at = text.find("\ntune:");
  if (at != std::string::npos) text.resize(at + 1);
  return text + tune_section;
}

std::string write_temp(const std::string& tag, const std::string& text) {
  const auto path = ascentopt::testing::scratch_path(tag + ".yaml");
  std::ofstream(path) << text;
  return path.string();
}

// The config's own tune: section with a smaller budget (CI runs this under
// ASan too, about 10x slower).
std::string with_budget(const std::string& config, int evaluations) {
  std::string text = read_text(source_path(config));
  const std::size_t at = text.find("max_evaluations:", text.find("\ntune:"));
  text.replace(at, text.find('\n', at) - at, "max_evaluations: " + std::to_string(evaluations));
  return text;
}

void expect_tuned_beats_hand_tuned(const std::string& config, int evaluations) {
  const std::string text = with_budget(config, evaluations);
  const problems::TuneResult r = problems::tune_mission(text, config, problems::read_tune_settings(text, config));
  ASSERT_TRUE(r.initial.feasible) << config << ": " << r.initial.reason;
  ASSERT_TRUE(r.best.feasible);
  // Never worse by construction (the file's point is the first evaluation);
  // the thesis's hand-tuned constants are not the optimum of their own
  // guidance, so a search of 100 flights gains at least 1 kg (measured with
  // the full budgets: +309 kg Delta II, +231 kg Apollo 11, +298 kg RABCC).
  EXPECT_GE(r.best.final_mass, r.initial.final_mass + 1.0) << config;
  EXPECT_LE(static_cast<int>(r.history.size()), r.settings.max_evaluations);
  for (std::size_t i = 0; i < r.settings.parameters.size(); ++i) {
    const auto& p = r.settings.parameters[i];
    EXPECT_GE(r.best.x[i], p.lo) << p.key_path;
    EXPECT_LE(r.best.x[i], p.hi) << p.key_path;
  }
  for (const auto& e : r.history) EXPECT_TRUE(std::isfinite(e.objective)) << config << " evaluation " << e.index;
  // The tuned YAML flies the tuned flight: same text in, same simulation out.
  const problems::LoadedMission tuned = problems::load_mission_from_string(r.tuned_text, config);
  const core::SimulationResult s = core::simulate(tuned.mission);
  ASSERT_TRUE(s.reached_orbit);
  // One definition of the mass in orbit (issue 16): the simulation's final
  // mass, stages the plan would drop included.
  EXPECT_DOUBLE_EQ(s.final_mass, r.best.final_mass);
  EXPECT_DOUBLE_EQ(r.hand_tuned.final_mass, r.initial.final_mass);
}

TEST(Tune, DeltaIITunedBeatsHandTuned) { expect_tuned_beats_hand_tuned("configs/delta2.yaml", 100); }
TEST(Tune, Apollo11TunedBeatsHandTuned) { expect_tuned_beats_hand_tuned("configs/apollo11.yaml", 100); }
TEST(Tune, RabccTunedBeatsHandTuned) { expect_tuned_beats_hand_tuned("configs/rabcc.yaml", 100); }

TEST(Tune, ConfigFileIsReadWithItsTuneSection) {
  const problems::TuneInput in = problems::read_tune_input(source_path("configs/delta2.yaml"));
  EXPECT_EQ(in.settings.algorithm, problems::TuneAlgorithm::sbplx);
  EXPECT_EQ(in.settings.max_evaluations, 300);
  ASSERT_EQ(in.settings.parameters.size(), 4u);
  EXPECT_EQ(in.settings.parameters[0].key_path, "guidance.launch_angle_deg");
  EXPECT_DOUBLE_EQ(in.settings.parameters[0].initial, 89.983);
}

TEST(Tune, TunedYamlChangesOnlyTheTunedScalars) {
  const std::string text = read_text(source_path("configs/delta2.yaml"));
  const problems::TuneSettings st = problems::read_tune_settings(text, "delta2");
  std::vector<double> x;
  for (const auto& p : st.parameters) x.push_back(0.5 * (p.lo + p.hi));
  const std::string tuned = problems::apply_tuned_values(text, st, x);
  // Same lines, comments kept: only the scalar texts differ.
  std::istringstream a(text), b(tuned);
  std::string la, lb;
  int changed = 0;
  while (std::getline(a, la) && std::getline(b, lb)) {
    if (la != lb) {
      ++changed;
      EXPECT_EQ(la.substr(la.find('#') == std::string::npos ? la.size() : la.find('#')),
                lb.substr(lb.find('#') == std::string::npos ? lb.size() : lb.find('#')));
    }
  }
  EXPECT_FALSE(std::getline(a, la) || std::getline(b, lb));
  EXPECT_EQ(changed, static_cast<int>(st.parameters.size()));
  const problems::TuneSettings again = problems::read_tune_settings(tuned, "delta2-tuned");
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_DOUBLE_EQ(again.parameters[i].initial, x[i]);
}

TEST(Tune, SameSeedSameResultForStochasticSearch) {
  const std::string section = R"(tune:
  algorithm: crs2
  max_evaluations: 25
  seed: 7
  parameters:
    - {key: guidance.launch_angle_deg, lo: 89.95, hi: 90.0}
    - {key: target.burnout_altitude_m, lo: 150000, hi: 189000}
)";
  const std::string text = with_tune("configs/delta2.yaml", section);
  const problems::TuneSettings st = problems::read_tune_settings(text, "delta2");
  const problems::TuneResult a = problems::tune_mission(text, "delta2", st);
  const problems::TuneResult b = problems::tune_mission(text, "delta2", st);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t i = 0; i < a.history.size(); ++i) EXPECT_EQ(a.history[i].x, b.history[i].x) << i;
  EXPECT_EQ(a.best.x, b.best.x);
  EXPECT_EQ(a.best.objective, b.best.objective);
  // The seed matters: another draws other points.
  problems::TuneSettings other = st;
  other.seed = 8;
  const problems::TuneResult c = problems::tune_mission(text, "delta2", other);
  bool differs = c.history.size() != a.history.size();
  for (std::size_t i = 0; !differs && i < a.history.size(); ++i) differs = a.history[i].x != c.history[i].x;
  EXPECT_TRUE(differs);
}

TEST(Tune, EveryAlgorithmRunsAndKeepsTheStart) {
  for (const char* alg : {"bobyqa", "cobyla", "sbplx", "direct_l", "crs2", "isres"}) {
    const std::string text = with_tune("configs/delta2.yaml", std::string("tune:\n  algorithm: ") + alg + R"(
  max_evaluations: 15
  parameters:
    - {key: guidance.launch_angle_deg, lo: 89.95, hi: 90.0}
    - {key: guidance.thrust_vector_control.altitude_time_constant_s, lo: 50, hi: 400}
)");
    const problems::TuneSettings st = problems::read_tune_settings(text, alg);
    const problems::TuneResult r = problems::tune_mission(text, alg, st);
    EXPECT_LE(static_cast<int>(r.history.size()), 15) << alg;
    EXPECT_GE(r.history.size(), 2u) << alg;
    EXPECT_GE(r.best.objective, r.initial.objective) << alg;
  }
}

TEST(Tune, FailingEvaluationsAreFinitePenaltiesWithAReason) {
  const std::string text = read_text(source_path("configs/delta2.yaml"));
  const problems::TuneSettings st = problems::read_tune_settings(text, "delta2");
  // Launch angle 89 deg: the deck's gravity turn goes horizontal low and
  // the flight fails; its score is -(1 + shortfall) with
  // a shortfall between 0 and the circular speed (about 7.8 km/s).
  std::vector<double> x;
  for (const auto& p : st.parameters) x.push_back(p.initial);
  x[0] = 89.0;
  const problems::TuneEvaluation e = problems::evaluate_tune_point(text, "delta2", st, x);
  EXPECT_FALSE(e.feasible);
  EXPECT_TRUE(std::isfinite(e.objective));
  EXPECT_FALSE(e.reason.empty());
  EXPECT_GT(e.shortfall, 0.0);
  EXPECT_LT(e.shortfall, 7800.0);
  EXPECT_DOUBLE_EQ(e.objective, -(1.0 + e.shortfall));

  // A trial the loader rejects (the AB-R transition above the burnout
  // altitude) scores as if it never left the pad: shortfall = V_circ.
  const std::string rabcc = read_text(source_path("configs/rabcc.yaml"));
  const problems::TuneSettings rs = problems::read_tune_settings(rabcc, "rabcc");
  std::vector<double> y;
  std::size_t burnout = rs.parameters.size();
  for (std::size_t i = 0; i < rs.parameters.size(); ++i) {
    y.push_back(rs.parameters[i].initial);
    if (rs.parameters[i].key_path == "target.burnout_altitude_m") burnout = i;
  }
  ASSERT_LT(burnout, y.size());
  y[burnout] = 50000.0;  // below the 80 km AB-R transition altitude
  const problems::TuneEvaluation r = problems::evaluate_tune_point(rabcc, "rabcc", rs, y);
  EXPECT_FALSE(r.feasible);
  EXPECT_NE(r.reason.find("rejected by the loader"), std::string::npos) << r.reason;
  const double vc = std::sqrt(3.986004418e14 / (6378137.0 + 189000.0));
  EXPECT_NEAR(r.shortfall, vc, 5.0);  // mu of the constants block vs the WGS value: within 5 m/s
  EXPECT_TRUE(std::isfinite(r.objective));
}

// MissionTemplate (the text parsed once, each trial's values set in the
// parsed document) reads exactly what the edited text reads: the same
// mission (its hand-tuned flight to the last bit), the same text, for plain
// keys and a split, at several points in a row (each copy overwrites the
// last); a value the loader refuses is the same ConfigError at its key.
TEST(Tune, MissionTemplateReadsWhatTheEditedTextReads) {
  const std::string text = with_tune("configs/apollo11.yaml", R"(tune:
  parameters:
    - {key: guidance.launch_angle_deg, lo: 85, hi: 90}
    - {key: target.burnout_altitude_m, lo: 150000, hi: 200000}
    - {split: [s_ii, s_ivb], lo: 0.6, hi: 0.9}
)");
  const problems::TuneSettings st = problems::read_tune_settings(text, "apollo11");
  problems::MissionTemplate tmpl(text, "apollo11", st.parameters);
  for (const std::vector<double>& x : {std::vector<double>{89.5, 180000.0, 0.7}, std::vector<double>{88.0, 160000.0, 0.85},
                                       std::vector<double>{89.9, 185000.0, 0.62}}) {
    const std::string edited = problems::apply_tuned_values(text, st, x);
    problems::ConfigReader reader = tmpl.reader(x, "trial");
    EXPECT_EQ(reader.text(), edited);
    const core::Mission from_template = problems::load_mission(reader).mission;
    const core::Mission from_text = problems::load_mission_from_string(edited, "trial").mission;
    EXPECT_EQ(from_template.guidance.launch_angle, from_text.guidance.launch_angle);
    EXPECT_EQ(from_template.target.burnout_altitude, from_text.target.burnout_altitude);
    EXPECT_EQ(from_template.vehicle.liftoff_mass(), from_text.vehicle.liftoff_mass());
    const core::SimulationOptions summary{core::TrajectoryRows::events_only};
    EXPECT_EQ(core::simulate(from_template, summary).final_mass, core::simulate(from_text, summary).final_mass);
  }
  // Refused by the loader either way, at the same key.
  const std::vector<double> bad{89.5, -5.0, 0.7};
  problems::ConfigReader reader = tmpl.reader(bad, "trial");
  std::string from_template, from_text;
  try {
    (void)problems::load_mission(reader);
  } catch (const problems::ConfigError& e) {
    from_template = e.issues().at(0).key_path + ": " + e.issues().at(0).message;
  }
  try {
    (void)problems::load_mission_from_string(problems::apply_tuned_values(text, st, bad), "trial");
  } catch (const problems::ConfigError& e) {
    from_text = e.issues().at(0).key_path + ": " + e.issues().at(0).message;
  }
  EXPECT_FALSE(from_text.empty());
  EXPECT_EQ(from_template, from_text);
}

// The split moves fueled mass between two stages at a fixed sum: liftoff
// mass, inert fractions and mass flows are unchanged; burn times scale.
TEST(Tune, PropellantSplitKeepsLiftoffMassInertFractionsAndMassFlows) {
  const std::string text = with_tune("configs/apollo11.yaml", R"(tune:
  parameters:
    - {split: [s_ii, s_ivb], lo: 0.6, hi: 0.9}
)");
  const problems::TuneSettings st = problems::read_tune_settings(text, "apollo11");
  ASSERT_EQ(st.parameters.size(), 1u);
  EXPECT_NEAR(st.parameters[0].initial, 480432.0 / (480432.0 + 118171.0), 1e-12);
  const core::Mission a = problems::load_mission_from_string(text, "a").mission;
  const core::Mission b = problems::load_mission_from_string(problems::apply_tuned_values(text, st, {0.7}), "b").mission;
  EXPECT_NEAR(a.vehicle.liftoff_mass(), b.vehicle.liftoff_mass(), 1e-9 * a.vehicle.liftoff_mass());
  for (std::size_t s = 0; s < a.vehicle.stages.size(); ++s) {
    const core::Stage& sa = a.vehicle.stages[s];
    const core::Stage& sb = b.vehicle.stages[s];
    const double fa = sa.inert_mass / (sa.inert_mass + sa.propellant_mass);
    const double fb = sb.inert_mass / (sb.inert_mass + sb.propellant_mass);
    EXPECT_NEAR(fa, fb, 1e-12) << sa.name;
    if (sa.engine) {
      EXPECT_NEAR(sa.engine->rocket.mass_flow, sb.engine->rocket.mass_flow, 1e-9 * sa.engine->rocket.mass_flow) << sa.name;
    }
  }
  const core::Stage& s_ii = b.vehicle.stages[2];
  EXPECT_NEAR(s_ii.propellant_mass + s_ii.inert_mass, 0.7 * (480432.0 + 118171.0), 1e-6);
}

// Staging (outer, NLopt): moving propellant from the S-II to the S-IVB at
// the same liftoff mass puts more mass into the parking orbit under the
// hand-tuned guidance (measured: about +13 t; see docs/tune.md).
TEST(Tune, Apollo11SplitSearchGainsPayload) {
  const std::string text = with_tune("configs/apollo11.yaml", R"(tune:
  algorithm: bobyqa
  max_evaluations: 40
  parameters:
    - {split: [s_ii, s_ivb], lo: 0.6, hi: 0.9}
)");
  const problems::TuneSettings st = problems::read_tune_settings(text, "apollo11");
  const problems::TuneResult r = problems::tune_mission(text, "apollo11", st);
  ASSERT_TRUE(r.best.feasible);
  EXPECT_GT(r.best.final_mass, r.initial.final_mass + 1000.0);
  EXPECT_NEAR(r.tuned_mission.vehicle.liftoff_mass(), 2887051.0, 1e-3);
}

struct BadCase {
  const char* tag;
  const char* section;
  const char* key_path;  // expected in the message
  int line_offset;       // line of the offending entry within the section (1-based)
};

TEST(Tune, BadTuneSectionsAreExitTwoWithKeyPathAndLine) {
  const std::string base = read_text(source_path("configs/delta2.yaml"));
  const std::size_t at = base.find("\ntune:");
  ASSERT_NE(at, std::string::npos);
  const std::string head = base.substr(0, at + 1);
  int head_lines = 0;
  for (char ch : head) head_lines += ch == '\n';
  const BadCase cases[] = {
      {"unknown_key", "tune:\n  parameters:\n    - {key: guidance.no_such_constant_deg, lo: 0, hi: 1}\n",
       "tune.parameters[0].key", 3},
      {"lo_above_hi", "tune:\n  parameters:\n    - {key: guidance.launch_angle_deg, lo: 90, hi: 89}\n",
       "tune.parameters[0].hi", 3},
      {"not_numeric", "tune:\n  parameters:\n    - {key: models.atmosphere, lo: 0, hi: 1}\n", "tune.parameters[0].key",
       3},
      {"unknown_algorithm", "tune:\n  algorithm: simplex9\n  parameters:\n    - {key: guidance.launch_angle_deg, lo: 89, hi: 90}\n",
       "tune.algorithm", 2},
      {"outside_bounds", "tune:\n  parameters:\n    - {key: guidance.launch_angle_deg, lo: 80, hi: 85}\n",
       "tune.parameters[0].key", 3},
      {"split_unknown_stage", "tune:\n  parameters:\n    - {split: [stage1, stage9], lo: 0.5, hi: 0.99}\n",
       "tune.parameters[0].split", 3},
  };
  for (const BadCase& c : cases) {
    const std::string path = write_temp(c.tag, head + c.section);
    const auto r = run("tune " + path);
    EXPECT_EQ(r.code, 2) << c.tag << "\n" << r.output;
    EXPECT_NE(r.output.find(c.key_path), std::string::npos) << c.tag << "\n" << r.output;
    std::string where = ":";
    where += std::to_string(head_lines + c.line_offset);
    where += ':';
    EXPECT_NE(r.output.find(where), std::string::npos) << c.tag << " expected line " << where << "\n" << r.output;
  }
  // A file without a tune: section cannot be tuned.
  const auto none = run("tune " + write_temp("none", head));
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.output.find("tune"), std::string::npos);
}

TEST(Tune, CliWritesTunedYamlSummaryAndHistory) {
  const std::string text = with_tune("configs/delta2.yaml", R"(tune:
  max_evaluations: 30
  parameters:
    - {key: guidance.launch_angle_deg, lo: 89.95, hi: 90.0}
    - {key: target.burnout_altitude_m, lo: 150000, hi: 189000}
)");
  const std::string cfg = write_temp("cli", text);
  const auto out = ascentopt::testing::scratch_path("tune_cli_out");
  std::filesystem::remove_all(out);
  const auto r = run("tune " + cfg + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  // Not a terminal: plain progress lines, no carriage returns.
  EXPECT_EQ(r.output.find('\r'), std::string::npos);
  EXPECT_NE(r.output.find("eval "), std::string::npos);
  const std::string summary = read_text((out / "summary.json").string());
  for (const char* k : {"\"tuned\"", "\"evaluations\"", "\"final_mass_kg\"", "guidance.launch_angle_deg"})
    EXPECT_NE(summary.find(k), std::string::npos) << k;
  const std::string history = read_text((out / "tune_history.csv").string());
  EXPECT_EQ(history.rfind("evaluation,time_s,objective_kg", 0), 0u);
  const problems::LoadedMission tuned = problems::load_mission((out / "tuned.yaml").string());
  EXPECT_TRUE(core::simulate(tuned.mission).reached_orbit);
}

}  // namespace
