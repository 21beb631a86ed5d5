// The mission loader: every shipped config loads, and bad input is reported
// with the key path and line (ConfigError), all problems of a file at once.
#include "problems/ascent/mission_config.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/support/test_paths.hpp"

namespace {
using ascentopt::testing::read_text;
using namespace ascentopt;
using ascentopt::testing::source_path;

std::string write_temp(const std::string& text, const std::string& tag) {
  const std::string path = ascentopt::testing::scratch_path("cfg_" + tag + ".yaml").string();
  std::ofstream(path) << text;
  return path;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "fixture text not found: " << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

// A top-level `kind:` other than "launch" marks a file for another loader
// (kind: power_limited is read by `ascentopt powerlimited`).
bool is_launch_mission(const std::filesystem::path& path) {
  const YAML::Node kind = YAML::LoadFile(path.string())["kind"];
  return !kind.IsDefined() || kind.IsNull() || (kind.IsScalar() && kind.Scalar() == "launch");
}

TEST(ShippedConfigs, AllLoad) {
  for (const auto& entry : std::filesystem::directory_iterator(source_path("configs"))) {
    if (entry.path().extension() != ".yaml" || !is_launch_mission(entry.path())) continue;
    EXPECT_NO_THROW(problems::load_mission(entry.path().string())) << entry.path();
  }
}

TEST(ShippedConfigs, DeltaIIUnitsConvertToSI) {
  const core::Mission m = problems::load_mission(source_path("configs/delta2.yaml")).mission;
  EXPECT_NEAR(m.guidance.launch_angle, 89.983 * core::kDegToRad, 1e-15);
  // Isp 301.7 s with the thesis g0 = 9.81 (Appendix A constants).
  EXPECT_NEAR(m.vehicle.stages[2].engine->rocket.exhaust_speed, 301.7 * 9.81, 1e-9);
  EXPECT_NEAR(m.vehicle.stages[2].engine->rocket.thrust(), 889600.0, 1e-6);
  EXPECT_NEAR(m.vehicle.liftoff_mass(), 230746.1, 1e-6);
  EXPECT_EQ(m.vehicle.phases.size(), 4u);
}

// models.density_scale: default 1, read into the atmosphere model, (0, 10].
TEST(ShippedConfigs, DensityScaleIsRead) {
  // configs/delta2.yaml writes it out as 1.0; left out, the default is 1.
  const std::string text = read_text(source_path("configs/delta2.yaml"));
  const std::string line = "  density_scale: 1.0";
  ASSERT_NE(text.find(line), std::string::npos);
  const std::string without = replaced(text, line, "");
  EXPECT_EQ(problems::load_mission_from_string(without).mission.models.atmosphere.density_scale, 1.0);
  for (double scale : {1.2, 0.8, 1e-3, 10.0}) {
    SCOPED_TRACE(scale);
    const std::string with = replaced(text, line, "  density_scale: " + std::to_string(scale));
    EXPECT_EQ(problems::load_mission_from_string(with).mission.models.atmosphere.density_scale, std::stod(std::to_string(scale)));
  }
}

struct BadCase {
  std::string name;
  std::string from;        // text in configs/delta2.yaml
  std::string to;          // its replacement
  std::string key_path;    // expected in the message
  std::string fragment;    // expected in the message
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class BadConfig : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadConfig, NamesTheKeyPathAndLine) {
  const BadCase& c = GetParam();
  const std::string text = replaced(read_text(source_path("configs/delta2.yaml")), c.from, c.to);
  const std::string path = write_temp(text, c.name);
  try {
    problems::load_mission(path);
    FAIL() << "expected a ConfigError for " << c.name;
  } catch (const problems::ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(c.key_path), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.fragment), std::string::npos) << msg;
    ASSERT_FALSE(e.issues().empty());
    bool located = false;
    for (const auto& issue : e.issues()) located |= issue.key_path.find(c.key_path) != std::string::npos && issue.line > 0;
    EXPECT_TRUE(located) << "no line number for " << c.key_path << ": " << msg;
  }
  std::filesystem::remove(path);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadConfig,
    ::testing::Values(
        BadCase{"unknown_top", "name: Delta II", "nmae: Delta II", "nmae", "unknown key"},
        BadCase{"unknown_nested", "  wing_area_m2: 92.64", "  wing_area_m3: 92.64", "aerodynamics.wing_area_m3", "unknown key"},
        BadCase{"negative_area", "cross_section_m2: 15.2053", "cross_section_m2: -1", "aerodynamics.cross_section_m2", "out of range"},
        BadCase{"string_number", "payload_kg: 2032.1", "payload_kg: heavy", "vehicle.payload_kg", "expected a number"},
        BadCase{"nan_number", "payload_kg: 2032.1", "payload_kg: .nan", "vehicle.payload_kg", "finite"},
        BadCase{"inf_number", "orbital_altitude_m: 189000.0", "orbital_altitude_m: .inf", "target.orbital_altitude_m", "finite"},
        BadCase{"launch_above_90", "launch_angle_deg: 89.983", "launch_angle_deg: 95", "guidance.launch_angle_deg", "out of range"},
        BadCase{"empty_exceeds_fueled", "      fueled_mass_kg: 6953\n      empty_mass_kg: 949",
                "      fueled_mass_kg: 6953\n      empty_mass_kg: 9490", "vehicle.stages[3].empty_mass_kg", "exceeds the fueled mass"},
        BadCase{"unknown_stage", "burn: [stage2]", "burn: [stage7]", "vehicle.phases[3].burn", "no stage named 'stage7'"},
        BadCase{"burnout_above_orbit", "burnout_altitude_m: 189000.0", "burnout_altitude_m: 200000.0", "target.burnout_altitude_m",
                "must not exceed the orbital altitude"},
        BadCase{"liftoff_mismatch", "liftoff_mass_kg: 230746.1", "liftoff_mass_kg: 230000", "vehicle.liftoff_mass_kg", "add up to"},
        BadCase{"bad_choice", "atmosphere: seven_region", "atmosphere: us1976", "models.atmosphere", "expected one of"},
        BadCase{"density_scale_zero", "atmosphere: seven_region", "atmosphere: seven_region\n  density_scale: 0",
                "models.density_scale", "out of range"},
        BadCase{"density_scale_negative", "atmosphere: seven_region", "atmosphere: seven_region\n  density_scale: -1",
                "models.density_scale", "out of range"},
        BadCase{"density_scale_above_ten", "atmosphere: seven_region", "atmosphere: seven_region\n  density_scale: 11",
                "models.density_scale", "out of range"},
        BadCase{"density_scale_string", "atmosphere: seven_region", "atmosphere: seven_region\n  density_scale: thick",
                "models.density_scale", "expected a number"},
        BadCase{"two_isp", "engine: {type: rocket, isp_s: 319.2, thrust_n: 43580}",
                "engine: {type: rocket, isp_s: 319.2, exhaust_speed_m_s: 3000, thrust_n: 43580}", "vehicle.stages[3].engine",
                "exactly one of isp_s or exhaust_speed_m_s"},
        BadCase{"no_thrust", "engine: {type: rocket, isp_s: 319.2, thrust_n: 43580}", "engine: {type: rocket, isp_s: 319.2}",
                "vehicle.stages[3].engine", "exactly one of thrust_n"},
        BadCase{"dropped_twice", "      drop: [stage2]", "      drop: [stage1]", "vehicle.phases[3].drop", "dropped twice"},
        BadCase{"burn_after_drop", "      burn: [stage2]", "      burn: [gem_air]", "vehicle.phases[3].burn", "dropped in an earlier phase"},
        BadCase{"circularisation_missing", "circularisation_stage: star48b", "circularisation_stage: kick", "vehicle.circularisation_stage",
                "no stage named 'kick'"},
        BadCase{"max_wing_below_initial", "initial_wing_angle_deg: 0.0", "initial_wing_angle_deg: 35.0", "guidance.max_wing_angle_deg",
                "must exceed the initial wing angle"},
        BadCase{"horizon_limits_swapped", "min_horizon_angle_deg: 0.0", "min_horizon_angle_deg: 90.0", "guidance.max_horizon_angle_deg",
                "must exceed"},
        BadCase{"tvc_target_below_start", "target_altitude_m: 195000", "target_altitude_m: 50000",
                "guidance.thrust_vector_control.target_altitude_m", "must not be below"},
        BadCase{"missing_target", "  orbital_altitude_m: 189000.0\n", "", "target.orbital_altitude_m", "missing required key"},
        BadCase{"duplicate_stage", "    - name: gem_air ", "    - name: gem_ground ", "vehicle.stages[1].name", "duplicate stage name"},
        BadCase{"method_typo", "method: adaptive", "method: rk45", "simulation.method", "expected one of"},
        BadCase{"throttle_zero", "engine: {type: rocket, isp_s: 319.2, thrust_n: 43580}",
                "engine: {type: rocket, isp_s: 319.2, thrust_n: 43580, min_throttle: 0}",
                "vehicle.stages[3].engine.min_throttle", "out of range"},
        BadCase{"throttle_above_one", "engine: {type: rocket, isp_s: 319.2, thrust_n: 43580}",
                "engine: {type: rocket, isp_s: 319.2, thrust_n: 43580, min_throttle: 1.2}",
                "vehicle.stages[3].engine.min_throttle", "out of range"},
        BadCase{"phase_not_list", "      drop: [gem_ground]", "      drop: {a: 1}", "vehicle.phases[0].drop", "expected a list"},
        // The globe model's keys (models.earth: rotating).
        BadCase{"site_without_globe", "  speed_m_s: 1.0 ", "  speed_m_s: 1.0\n  latitude_deg: 28.5\n ", "launch.latitude_deg",
                "needs models.earth: rotating"},
        BadCase{"inclination_without_globe", "  burnout_altitude_m: 189000.0", "  burnout_altitude_m: 189000.0\n  inclination_deg: 30",
                "target.inclination_deg", "needs models.earth: rotating"},
        BadCase{"rotation_rate_without_globe", "  earth: round ", "  earth: round\n  earth_rotation_rate_rad_s: 7e-5\n ",
                "models.earth_rotation_rate_rad_s", "needs models.earth: rotating"},
        BadCase{"rotation_rate_string", "  earth: round ", "  earth: rotating\n  earth_rotation_rate_rad_s: fast\n ",
                "models.earth_rotation_rate_rad_s", "expected a number"}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return info.param.name; });

TEST(BadConfigFile, ReportsAllErrorsAtOnce) {
  std::string text = read_text(source_path("configs/delta2.yaml"));
  text = replaced(text, "cross_section_m2: 15.2053", "cross_section_m2: -1");
  text = replaced(text, "payload_kg: 2032.1", "payload_kg: -5");
  text = replaced(text, "name: Delta II", "nmae: Delta II");
  const std::string path = write_temp(text, "many");
  try {
    problems::load_mission(path);
    FAIL();
  } catch (const problems::ConfigError& e) {
    EXPECT_GE(e.issues().size(), 3u) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(BadConfigFile, SyntaxErrorHasALine) {
  const std::string path = write_temp("name: x\nvehicle: [unclosed\n", "syntax");
  try {
    problems::load_mission(path);
    FAIL();
  } catch (const problems::ConfigError& e) {
    ASSERT_EQ(e.issues().size(), 1u);
    EXPECT_GT(e.issues()[0].line, 0);
    EXPECT_NE(std::string(e.what()).find("YAML syntax error"), std::string::npos);
  }
  std::filesystem::remove(path);
}

TEST(BadConfigFile, EmptyBinaryAndMissingFiles) {
  const std::string empty = write_temp("", "empty");
  EXPECT_THROW(problems::load_mission(empty), problems::ConfigError);
  const std::string binary = write_temp(std::string("\x7f" "ELF\0\0\x01\x02", 8), "binary");
  EXPECT_THROW(problems::load_mission(binary), problems::ConfigError);
  const std::string scalar = write_temp("just a string\n", "scalar");
  EXPECT_THROW(problems::load_mission(scalar), problems::ConfigError);
  EXPECT_THROW(problems::load_mission("/nonexistent/mission.yaml"), problems::ConfigError);
  for (const auto& p : {empty, binary, scalar}) std::filesystem::remove(p);
}

TEST(Warnings, OrbitInsideTheAtmosphere) {
  // Appendix A: "WARNING! ORBITAL ALTITUDE LIES WITHIN ATMOSPHERE!" is a
  // warning, not an error.
  std::string text = read_text(source_path("configs/delta2.yaml"));
  text = replaced(text, "orbital_altitude_m: 189000.0", "orbital_altitude_m: 100000.0");
  text = replaced(text, "burnout_altitude_m: 189000.0", "burnout_altitude_m: 100000.0");
  text = replaced(text, "target_altitude_m: 195000", "target_altitude_m: 105000");
  const std::string path = write_temp(text, "warn");
  const problems::LoadedMission loaded = problems::load_mission(path);
  ASSERT_EQ(loaded.warnings.size(), 1u);
  EXPECT_NE(loaded.warnings[0].find("within the atmosphere"), std::string::npos);
  std::filesystem::remove(path);
}

}  // namespace

namespace {
using namespace ascentopt;
using ascentopt::testing::source_path;

// A warning says where, like an error: file:line:column: key path.
TEST(Warnings, NameTheFileLineAndKeyPath) {
  std::string text = read_text(source_path("configs/delta2.yaml"));
  text = replaced(text, "orbital_altitude_m: 189000.0", "orbital_altitude_m: 100000.0");
  text = replaced(text, "burnout_altitude_m: 189000.0", "burnout_altitude_m: 100000.0");
  text = replaced(text, "target_altitude_m: 195000", "target_altitude_m: 105000");
  text = replaced(text, "min_horizon_angle_deg: 0.0", "min_horizon_angle_deg: -5.0");
  const problems::LoadedMission loaded = problems::load_mission_from_string(text, "warn.yaml");
  ASSERT_EQ(loaded.warnings.size(), 2u);
  const std::size_t pos = text.find("orbital_altitude_m");
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
  bool found = false;
  for (const auto& w : loaded.warnings)
    found |= w.rfind("warn.yaml:" + std::to_string(line) + ":", 0) == 0 && w.find("target.orbital_altitude_m") != std::string::npos;
  EXPECT_TRUE(found) << loaded.warnings[0] << "\n" << loaded.warnings[1];
}

TEST(LoadFromString, MatchesTheFile) {
  const auto from_file = problems::load_mission(source_path("configs/rabcc.yaml"));
  const auto from_text = problems::load_mission_from_string(read_text(source_path("configs/rabcc.yaml")), "rabcc.yaml");
  EXPECT_EQ(from_file.mission.name, from_text.mission.name);
  EXPECT_EQ(from_file.mission.vehicle.stages.size(), from_text.mission.vehicle.stages.size());
  EXPECT_EQ(from_file.mission.vehicle.liftoff_mass(), from_text.mission.vehicle.liftoff_mass());
  EXPECT_EQ(from_file.warnings.size(), from_text.warnings.size());
}

// `kind: launch` is this loader's; any other kind is refused by name.
TEST(Kind, LaunchIsAcceptedOthersAreNot) {
  const std::string text = read_text(source_path("configs/delta2.yaml"));
  EXPECT_NO_THROW(problems::load_mission_from_string("kind: launch\n" + text));
  try {
    problems::load_mission_from_string("kind: power_limited\n" + text, "pl.yaml");
    FAIL();
  } catch (const problems::ConfigError& e) {
    ASSERT_EQ(e.issues().size(), 1u) << e.what();
    EXPECT_EQ(e.issues()[0].key_path, "kind");
    EXPECT_EQ(e.issues()[0].line, 1);
  }
}

}  // namespace

// The globe model's site, plane and target: read in SI, the inclination
// giving no azimuth of its own, and the cross-key errors with their paths.
TEST(GlobeConfig, ReadsTheSiteAndPlaneAndRejectsWhatNoAscentReaches) {
  std::string text = read_text(source_path("configs/delta2.yaml"));
  text = replaced(text, "  earth: round ", "  earth: rotating\n ");
  const std::string site = replaced(text, "  speed_m_s: 1.0 ", "  speed_m_s: 1.0\n  latitude_deg: 28.5\n  longitude_deg: -80.6\n ");
  {
    const core::Mission m = problems::load_mission_from_string(replaced(site, "  burnout_altitude_m: 189000.0",
                                                                        "  burnout_altitude_m: 189000.0\n  inclination_deg: 51.6"))
                                .mission;
    EXPECT_TRUE(m.models.globe);
    EXPECT_DOUBLE_EQ(m.models.earth_rotation_rate, 7.292115e-5);
    EXPECT_DOUBLE_EQ(m.launch.latitude, 28.5 * core::kDegToRad);
    EXPECT_DOUBLE_EQ(m.launch.longitude, -80.6 * core::kDegToRad);
    ASSERT_TRUE(m.target.inclination.has_value());
    EXPECT_DOUBLE_EQ(*m.target.inclination, 51.6 * core::kDegToRad);
  }
  struct Bad {
    std::string from, to, key_path, fragment;
  };
  for (const Bad& b : {Bad{"  burnout_altitude_m: 189000.0", "  burnout_altitude_m: 189000.0\n  inclination_deg: 20",
                           "target.inclination_deg", "cannot be reached by a direct ascent from latitude 28.5"},
                       Bad{"  burnout_altitude_m: 189000.0", "  burnout_altitude_m: 189000.0\n  inclination_deg: 165",
                           "target.inclination_deg", "cannot be reached"},
                       Bad{"  latitude_deg: 28.5", "  latitude_deg: 90", "launch.latitude_deg", "out of range"},
                       Bad{"  latitude_deg: 28.5", "  latitude_deg: 28.5\n  azimuth_deg: 90\n  ", "target.inclination_deg",
                           "not both"}}) {
    SCOPED_TRACE(b.to);
    std::string bad = replaced(site, b.from, b.to);
    if (b.fragment == "not both")
      bad = replaced(bad, "  burnout_altitude_m: 189000.0", "  burnout_altitude_m: 189000.0\n  inclination_deg: 40");
    try {
      problems::load_mission_from_string(bad);
      FAIL() << "expected a ConfigError";
    } catch (const problems::ConfigError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(b.key_path), std::string::npos) << msg;
      EXPECT_NE(msg.find(b.fragment), std::string::npos) << msg;
    }
  }
}
