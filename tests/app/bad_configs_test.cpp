// Bad mission files, table-driven: mutations of the shipped
// configs/delta2.yaml and configs/rabcc.yaml plus hand-written malformed
// files. Each must fail with a ConfigError whose issue list holds the
// expected key path (with a line where the file has one) and message text;
// none may crash or throw anything else. The distinct messages are counted
// and printed. Also: every shipped launch config loads, and every input the
// fuzzer ever crashed on (fuzz/regressions) is now read without a crash.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "problems/ascent/mission_config.hpp"
#include "tests/support/test_paths.hpp"

namespace {
using ascentopt::testing::read_text;
using namespace ascentopt;
using ascentopt::testing::source_path;

struct Edit {
  std::string from, to;  // first occurrence of `from` in the base text; "" appends `to`
};

struct BadCase {
  std::string name;
  std::string base;  // "delta2", "rabcc", or "" for a hand-written file in `text`
  std::vector<Edit> edits;
  std::string text;
  std::string key_path;   // an issue with exactly this key path ("" = the whole document; "a*" = a prefix) ...
  std::string fragment;   // ... whose message holds this text
  bool located = true;    // ... and a line number
};

BadCase mutate(std::string name, std::string base, std::vector<Edit> edits, std::string key_path, std::string fragment) {
  return {std::move(name), std::move(base), std::move(edits), {}, std::move(key_path), std::move(fragment), true};
}
BadCase D(std::string name, std::string from, std::string to, std::string key_path, std::string fragment) {
  return mutate(std::move(name), "delta2", {{std::move(from), std::move(to)}}, std::move(key_path), std::move(fragment));
}
BadCase R(std::string name, std::string from, std::string to, std::string key_path, std::string fragment) {
  return mutate(std::move(name), "rabcc", {{std::move(from), std::move(to)}}, std::move(key_path), std::move(fragment));
}
BadCase H(std::string name, std::string text, std::string key_path, std::string fragment, bool located = true) {
  return {std::move(name), "", {}, std::move(text), std::move(key_path), std::move(fragment), located};
}

// Seventeen rocket stages burning in one phase: one more than core/simulate.cpp holds.
BadCase too_many_burning() {
  std::string stages = "  stages:\n", names;
  for (int i = 0; i < 17; ++i) {
    stages += "    - name: s" + std::to_string(i) +
              "\n      fueled_mass_kg: 100\n      empty_mass_kg: 10\n      engine: {type: rocket, isp_s: 300, thrust_n: 1000}\n";
    names += (i ? ", s" : "s") + std::to_string(i);
  }
  return mutate("seventeen_burning", "delta2",
                {{"  stages:\n", stages}, {"      burn: [stage2]", "      burn: [" + names + "]"},
                 {"  liftoff_mass_kg: 230746.1", ""}},
                "vehicle.phases[3].burn", "at most 16");
}

std::string nested_maps(int depth) {
  std::string s;
  for (int i = 0; i < depth; ++i) s += std::string(static_cast<std::size_t>(2 * i), ' ') + "a:\n";
  return s;
}

std::string nested_lists(int depth) {
  std::string s;
  for (int i = 0; i < depth; ++i) s += "- ";
  return s + "x\n";
}

std::vector<BadCase> cases() {
  const std::string tvc = "guidance.thrust_vector_control";
  std::vector<BadCase> c = {
      // Not YAML text at all.
      H("empty_file", "", "", "the file is empty"),
      H("comments_only", "# nothing here\n\n   \n", "", "the file is empty"),
      H("null_document", "~\n", "", "the file is empty"),
      H("top_level_scalar", "just a sentence\n", "", "at the top level"),
      H("top_level_list", "- name: x\n- name: y\n", "", "at the top level"),
      H("self_alias_list", "&a [*a]\n", "", "at the top level"),
      H("elf_binary", std::string("\x7f" "ELF\x02\x01\x01\0\0\0\0", 12), "", "binary", false),
      H("utf16_bom", std::string("\xFF\xFEn\0a\0m\0e\0", 10), "", "UTF-16"),
      H("latin1_byte", "name: caf\xE9\n", "", "not UTF-8"),
      H("overlong_utf8", "name: \xC0\xAF\n", "", "not UTF-8"),
      H("utf8_surrogate", "name: \xED\xA0\x80\n", "", "not UTF-8"),
      H("truncated_utf8", "name: \xE2\x82", "", "not UTF-8"),
      H("control_character", "name: a\x01" "b\n", "", "control character 0x01"),
      H("escape_character", "name: x\x1b[31m\n", "", "control character 0x1B"),
      H("oversized", "name: x\ndescription: '" + std::string(std::size_t{1} << 21, 'y') + "'\n", "", "larger than", false),
      // YAML syntax.
      H("unclosed_flow", "name: x\nvehicle: [unclosed\n", "vehicle", "YAML syntax error"),
      H("unknown_escape", "name: \"bad \\q escape\"\n", "name", "YAML syntax error: unknown escape character"),
      H("map_in_scalar", "name: a: b\n", "", "YAML syntax error: illegal map value"),
      H("bad_indent", "target:\n    orbital_altitude_m: 1\n  burnout_altitude_m: 1\n", "", "end of map not found"),
      H("escape_at_end_of_file", "name: \"abc \\", "name", "unknown escape character: \\x04"),  // fuzzer
      H("unknown_anchor", "name: *nowhere\n", "name", "YAML syntax error"),
      H("invalid_unicode_escape", "name: \"\\uD800\"\n", "name", "YAML syntax error"),
      H("tab_indent", "target:\n\torbital_altitude_m: 1\n", "target", "tab in the indentation"),
      H("tab_after_spaces", "vehicle:\n  payload_kg: 1\n  \tstages: []\n", "vehicle.payload_kg", "tab in the indentation"),
      H("nested_too_deep_flow", "description: " + std::string(200, '[') + std::string(200, ']') + "\n", "description[0][0][0]*",
        "nested more than 64"),
      H("nested_too_deep_maps", nested_maps(100), "a.a.a.a*", "nested more than 64"),
      H("nested_too_deep_lists", nested_lists(500), "[0][0][0]*", "nested more than 64"),
      H("stray_flow_entry", ", 1]\n", "", "unexpected ',' outside a list or map"),  // hung yaml-cpp 0.7 (fuzzer)
      H("stray_flow_entry_after_comment", "# note\n, 11.5, 7.6]\nname: x\n", "", "unexpected ','"),
      H("two_documents", "name: a\n---\nname: b\n", "", "second YAML document"),
      H("complex_key", "? [a, b]\n: 1\nname: x\n", "?", "a key must be a name"),
      H("minimal_missing_sections", "name: x\n", "target", "missing required section"),
      H("kind_power_limited", "kind: power_limited\nname: x\n", "kind", "expected one of: launch"),
      // Duplicate keys (yaml-cpp keeps both; a lookup sees one).
      mutate("duplicate_top_key", "delta2", {{"", "name: again\n"}}, "name", "duplicate key 'name'"),
      mutate("duplicate_section", "delta2", {{"", "target:\n  orbital_altitude_m: 1\n"}}, "target", "duplicate key 'target'"),
      D("duplicate_nested_key", "  payload_kg: 2032.1", "  payload_kg: 2032.1\n  payload_kg: 2000", "vehicle.payload_kg",
        "duplicate key 'payload_kg' (first given at line 53)"),
      D("duplicate_flow_key", "{type: rocket, isp_s: 319.2, thrust_n: 43580}",
        "{type: rocket, isp_s: 319.2, isp_s: 320, thrust_n: 43580}", "vehicle.stages[3].engine.isp_s", "duplicate key"),
      R("duplicate_in_block_engine", "        cp_j_kg_k: 1005.0", "        cp_j_kg_k: 1005.0\n        cp_j_kg_k: 1000.0",
        "vehicle.stages[1].engine.cp_j_kg_k", "duplicate key"),
      // Unknown keys and choices.
      D("unknown_key_engine", "thrust_n: 43580", "thrust_kn: 43.58", "vehicle.stages[3].engine.thrust_kn", "unknown key"),
      D("unknown_key_tvc", "max_angle_deg: 30", "max_angle: 30", tvc + ".max_angle", "unknown key"),
      D("merge_key", "  body_drag_coefficient: 0.34", "  <<: {x: 1}", "aerodynamics.'<<'", "unknown key"),
      D("engine_type", "type: rocket, isp_s: 319.2", "type: ion, isp_s: 319.2", "vehicle.stages[3].engine.type",
        "expected one of: rocket, air_breather"),
      R("wing_law", "law: track", "law: spin", "vehicle.phases[1].wing.law", "expected one of"),
      D("earth_choice", "earth: round", "earth: oblate", "models.earth", "expected one of: round, flat"),
      // Wrong types.
      D("number_is_list", "payload_kg: 2032.1", "payload_kg: [1, 2]", "vehicle.payload_kg", "expected a number"),
      D("number_with_unit", "payload_kg: 2032.1", "payload_kg: 2032 kg", "vehicle.payload_kg", "got '2032 kg'"),
      D("number_with_comma", "payload_kg: 2032.1", "payload_kg: 2,032.1", "vehicle.payload_kg", "expected a number"),
      D("number_hex", "payload_kg: 2032.1", "payload_kg: 0x7f0", "vehicle.payload_kg", "expected a number"),
      D("section_is_scalar", "target:\n  orbital_altitude_m: 189000.0\n  burnout_altitude_m: 189000.0",
        "target: 189000", "target", "expected a map"),
      D("stages_is_map", "  stages:\n", "  stages: {a: 1}\n  old_stages:\n", "vehicle.stages", "expected a non-empty list"),
      D("stages_empty", "  stages:\n", "  stages: []\n  old_stages:\n", "vehicle.stages", "expected a non-empty list"),
      D("phase_is_scalar", "    - name: AJ10-118K\n      burn: [stage2]\n      drop: [stage2]", "    - AJ10-118K",
        "vehicle.phases[3]", "expected a map"),
      D("count_fraction", "count: 6", "count: 2.5", "vehicle.stages[0].count", "expected an integer between 1 and 1000"),
      D("count_zero", "count: 6", "count: 0", "vehicle.stages[0].count", "expected an integer"),
      D("count_huge", "count: 6", "count: 99999999999999999999", "vehicle.stages[0].count", "expected an integer"),
      D("bool_word", "  atmosphere: seven_region", "  smooth_atmosphere: maybe", "models.smooth_atmosphere",
        "expected true or false"),
      R("bool_number", "end: {depletion: true, altitude_m: 20000}", "end: {depletion: 3, altitude_m: 20000}",
        "vehicle.phases[0].end.depletion", "expected true or false"),
      D("name_is_list", "name: Delta II (thesis Table 5.6, Appendix D deck)", "name: [Delta, II]", "name",
        "expected a string"),
      D("stage_ref_is_map", "circularisation_stage: star48b", "circularisation_stage: {x: 1}",
        "vehicle.circularisation_stage", "expected a string"),
      D("burn_nested_list", "burn: [stage2]", "burn: [[stage2]]", "vehicle.phases[3].burn[0]", "expected a name"),
      D("name_control_escape", "name: Delta II (thesis Table 5.6, Appendix D deck)", "name: \"Delta\\aII\"", "name",
        "control character"),
      D("name_too_long", "name: Delta II (thesis Table 5.6, Appendix D deck)", "name: " + std::string(300, 'x'), "name",
        "at most 200"),
      D("stage_name_empty", "    - name: stage2 ", "    - name: \"\" ", "vehicle.stages[3].name", "must not be empty"),
      D("required_null", "launch_angle_deg: 89.983", "launch_angle_deg: ~", "guidance.launch_angle_deg",
        "missing required key"),
      // Numbers: NaN, infinities, overflow, ranges with units.
      D("overflow", "payload_kg: 2032.1", "payload_kg: 1e999", "vehicle.payload_kg", "beyond the range of a double"),
      D("negative_overflow", "payload_kg: 2032.1", "payload_kg: -1e999", "vehicle.payload_kg", "beyond the range"),
      D("nan_capital", "launch_angle_deg: 89.983", "launch_angle_deg: .NaN", "guidance.launch_angle_deg", "finite"),
      D("minus_inf", "isp_s: 273.8", "isp_s: -.inf", "vehicle.stages[0].engine.isp_s", "finite"),
      D("nan_word", "thrust_n: 43580", "thrust_n: nan", "vehicle.stages[3].engine.thrust_n", "finite"),
      D("payload_negative", "payload_kg: 2032.1", "payload_kg: -5", "vehicle.payload_kg", "between 0 and 1e+10 kg"),
      D("payload_unit_slip", "payload_kg: 2032.1", "payload_kg: 2.0321e12", "vehicle.payload_kg", "out of range"),
      D("tolerance_tiny", "relative_tolerance: 1.0e-10", "relative_tolerance: 1.0e-20", "simulation.relative_tolerance",
        "out of range"),
      D("rae_above_one", "isp_s: 319.2, thrust_n: 43580", "isp_s: 319.2, thrust_n: 43580, accelerator_efficiency: 1.5",
        "vehicle.stages[3].engine.accelerator_efficiency", "> 0 and <= 1"),
      D("rae_zero", "isp_s: 319.2, thrust_n: 43580", "isp_s: 319.2, thrust_n: 43580, accelerator_efficiency: 0",
        "vehicle.stages[3].engine.accelerator_efficiency", "out of range"),
      D("accelerator_energy_word", "isp_s: 319.2, thrust_n: 43580",
        "isp_s: 319.2, thrust_n: 43580, accelerator_energy: thesis", "vehicle.stages[3].engine.accelerator_energy",
        "expected one of: second_law, thesis_code"),
      D("isp_zero", "isp_s: 319.2", "isp_s: 0", "vehicle.stages[3].engine.isp_s", "> 0 and <= 1e+06 s"),
      mutate("gamma_two", "delta2", {{"", "constants:\n  gamma: 2.0\n"}}, "constants.gamma", "out of range"),
      mutate("g0_zero", "delta2", {{"", "constants:\n  g0_m_s2: 0\n"}}, "constants.g0_m_s2", "m/s^2"),
      D("max_wing_above_45", "max_wing_angle_deg: 30.0", "max_wing_angle_deg: 50", "guidance.max_wing_angle_deg",
        "out of range"),
      D("min_horizon_below_minus_90", "min_horizon_angle_deg: 0.0", "min_horizon_angle_deg: -100",
        "guidance.min_horizon_angle_deg", "between -90 and 90 deg"),
      D("launch_speed_zero", "speed_m_s: 1.0", "speed_m_s: 0", "launch.speed_m_s", "out of range"),
      D("launch_altitude_negative", "  altitude_m: 0.0", "  altitude_m: -5", "launch.altitude_m", "out of range"),
      D("max_time_zero", "max_time_s: 10000.0", "max_time_s: 0", "simulation.max_time_s", "out of range"),
      D("output_interval_zero", "output_interval_s: 1.0", "output_interval_s: 0", "simulation.output_interval_s",
        "out of range"),
      D("wing_area_negative", "wing_area_m2: 92.64", "wing_area_m2: -1", "aerodynamics.wing_area_m2", "m^2"),
      D("body_drag_huge", "body_drag_coefficient: 0.34", "body_drag_coefficient: 50", "aerodynamics.body_drag_coefficient",
        "out of range"),
      R("body_factor_zero", "airbreather_body_factor: 0.25", "airbreather_body_factor: 0",
        "aerodynamics.airbreather_body_factor", "out of range"),
      R("burner_temperature_negative", "burner_exit_temperature_k: 5000.0", "burner_exit_temperature_k: -1",
        "vehicle.stages[1].engine.burner_exit_temperature_k", "K"),
      R("heating_value_missing", "        heating_value_j_kg: 1.32e8         # deck default\n", "",
        "vehicle.stages[1].engine.heating_value_j_kg", "missing required key"),
      R("track_angle_60", "angle_deg: 1.0", "angle_deg: 60", "vehicle.phases[1].wing.angle_deg", "out of range"),
      R("mach_40", "mach: 10.0", "mach: 40", "vehicle.phases[1].end.mach", "between 0 and 30"),
      R("min_altitude_negative", "min_altitude_m: 20000", "min_altitude_m: -1", "vehicle.phases[1].min_altitude_m",
        "out of range"),
      R("transition_rate_zero", "rate_deg_s: 0.8", "rate_deg_s: 0", "vehicle.phases[2].wing.rate_deg_s", "deg/s"),
      // Exactly-one-of groups.
      R("capture_both", "capture_to_cross_section: 10.0", "capture_to_cross_section: 10.0\n        capture_area_m2: 20",
        "vehicle.stages[1].engine", "exactly one of capture_area_m2"),
      D("exhaust_and_isp", "{type: rocket, isp_s: 292.2, thrust_n: 66367}",
        "{type: rocket, isp_s: 292.2, exhaust_speed_m_s: 2900, thrust_n: 66367}", "vehicle.stages[4].engine",
        "exactly one of isp_s or exhaust_speed_m_s"),
      D("thrust_and_flow", "thrust_n: 66367", "thrust_n: 66367, mass_flow_kg_s: 20", "vehicle.stages[4].engine",
        "exactly one of thrust_n, mass_flow_kg_s or burn_time_s"),
      // Cross-field consistency (thesis Appendix A's input checks).
      R("empty_above_fueled", "empty_mass_kg: 125811", "empty_mass_kg: 200000", "vehicle.stages[1].empty_mass_kg",
        "exceeds the fueled mass"),
      D("engine_without_propellant", "fueled_mass_kg: 2141\n      empty_mass_kg: 132",
        "fueled_mass_kg: 2141\n      empty_mass_kg: 2141", "vehicle.stages[4].fueled_mass_kg", "needs propellant"),
      D("stage_mass_vs_liftoff", "fueled_mass_kg: 101900", "fueled_mass_kg: 101000", "vehicle.liftoff_mass_kg",
        "add up to"),
      R("liftoff_vs_stages", "liftoff_mass_kg: 332192", "liftoff_mass_kg: 332000", "vehicle.liftoff_mass_kg",
        "add up to 332192.000 kg, not 332000.000 kg"),
      R("burnout_below_launch", "  altitude_m: 0.0", "  altitude_m: 190000", "target.burnout_altitude_m",
        "above the launch altitude"),
      D("burnout_above_orbit", "burnout_altitude_m: 189000.0", "burnout_altitude_m: 200000.0", "target.burnout_altitude_m",
        "must not exceed the orbital altitude"),
      R("transition_decreasing", "altitude_m: 80000}", "altitude_m: 15000}", "vehicle.phases[1].end.altitude_m",
        "must not decrease"),
      R("transition_above_burnout", "altitude_m: 80000}", "altitude_m: 190000}", "vehicle.phases[1].end.altitude_m",
        "below the burnout altitude"),
      R("transition_below_launch", "  altitude_m: 0.0", "  altitude_m: 25000", "vehicle.phases[0].end.altitude_m",
        "above the launch altitude"),
      R("launch_above_max_horizon", "launch_angle_deg: 45.0", "launch_angle_deg: 50", "guidance.launch_angle_deg",
        "must lie between"),
      R("horizon_limits_equal", "min_horizon_angle_deg: 0.0", "min_horizon_angle_deg: 45", "guidance.max_horizon_angle_deg",
        "must exceed min_horizon_angle_deg"),
      R("max_wing_below_initial", "max_wing_angle_deg: 30.0", "max_wing_angle_deg: 3", "guidance.max_wing_angle_deg",
        "must exceed the initial wing angle"),
      R("phase_wing_above_max", "peak_deg: 16.5", "peak_deg: 35", "guidance.max_wing_angle_deg",
        "is not below the max wing angle"),
      R("hold_above_peak", "hold_deg: 6.0", "hold_deg: 20", "vehicle.phases[2].wing.hold_deg", "must not exceed peak_deg"),
      D("tvc_start_above_burnout", "start_altitude_m: 60000", "start_altitude_m: 190000", tvc + ".start_altitude_m",
        "below the burnout altitude"),
      D("tvc_start_below_launch", "  altitude_m: 0.0", "  altitude_m: 70000", tvc + ".start_altitude_m",
        "above the launch altitude"),
      D("tvc_target_below_start", "target_altitude_m: 195000", "target_altitude_m: 50000", tvc + ".target_altitude_m",
        "must not be below the start altitude"),
      mutate("fixed_step_above_max_time", "delta2",
             {{"method: adaptive", "method: fixed_step\n  fixed_step_s: 8"}, {"max_time_s: 10000.0", "max_time_s: 5"}},
             "simulation.fixed_step_s", "smaller than max_time_s"),
      D("burn_listed_twice", "burn: [stage2]", "burn: [stage2, stage2]", "vehicle.phases[3].burn", "listed twice"),
      D("burn_nothing", "burn: [stage2]", "burn: []", "vehicle.phases[3].burn", "at least one stage"),
      D("burn_unknown_stage", "burn: [stage2]", "burn: [stage7]", "vehicle.phases[3].burn", "no stage named 'stage7'"),
      D("drop_unknown_stage", "drop: [stage2]", "drop: [stage9]", "vehicle.phases[3].drop", "no stage named 'stage9'"),
      // Slips get the nearest allowed name; an unknown stage, the defined ones.
      D("stage_slip", "burn: [stage2]", "burn: [stgae2]", "vehicle.phases[3].burn",
        "no stage named 'stgae2' (did you mean 'stage2'?); the stages are gem_ground, gem_air, stage1, stage2, star48b"),
      D("key_slip", "  payload_kg: 2032.1", "  paylod_kg: 2032.1", "vehicle.paylod_kg", "unknown key (did you mean 'payload_kg'?)"),
      D("choice_slip", "earth: round", "earth: rund", "models.earth", "got 'rund' (did you mean 'round'?)"),
      D("drop_twice", "      drop: [stage2]", "      drop: [stage1]", "vehicle.phases[3].drop", "dropped twice"),
      D("burn_after_drop", "      burn: [stage2]", "      burn: [gem_air]", "vehicle.phases[3].burn",
        "dropped in an earlier phase"),
      D("circularisation_dropped", "circularisation_stage: star48b", "circularisation_stage: stage2",
        "vehicle.circularisation_stage", "dropped before orbit"),
      R("circularisation_air_breather", "circularisation_stage: final_rocket", "circularisation_stage: airbreather",
        "vehicle.circularisation_stage", "needs a rocket engine"),
      D("duplicate_stage_name", "    - name: gem_air ", "    - name: gem_ground ", "vehicle.stages[1].name",
        "duplicate stage name"),
      R("no_end_condition", "end: {depletion: true, altitude_m: 20000}", "end: {depletion: false}", "vehicle.phases[0].end",
        "at least one end condition"),
      mutate("no_dry_mass", "rabcc",
             {{"payload_kg: 2032", "payload_kg: 0"}, {"empty_mass_kg: 4311", "empty_mass_kg: 0"},
              {"empty_mass_kg: 125811", "empty_mass_kg: 0"}, {"empty_mass_kg: 2764", "empty_mass_kg: 0"},
              {"  liftoff_mass_kg: 332192", ""}},
             "vehicle.payload_kg", "no dry mass"),
      too_many_burning(),
  };
  return c;
}

std::string build_text(const BadCase& c, const std::string& delta2, const std::string& rabcc) {
  if (c.base.empty()) return c.text;
  std::string text = c.base == "delta2" ? delta2 : rabcc;
  for (const Edit& e : c.edits) {
    if (e.from.empty()) {
      text += e.to;
      continue;
    }
    const auto pos = text.find(e.from);
    EXPECT_NE(pos, std::string::npos) << c.name << ": fixture text not found: " << e.from;
    if (pos != std::string::npos) text.replace(pos, e.from.size(), e.to);
  }
  return text;
}

// A message with its values taken out: numbers, quoted values and line
// numbers become placeholders, so "value 5 is out of range" and "value 7 is
// out of range" count as one kind of message.
std::string message_kind(const std::string& message) {
  static const std::regex quoted("'[^']*'"), number("[-+]?[0-9]+(\\.[0-9]+)?(e[-+]?[0-9]+)?");
  return std::regex_replace(std::regex_replace(message, quoted, "'…'"), number, "#");
}

TEST(BadConfigs, EveryCaseNamesItsKeyPath) {
  const std::string delta2 = read_text(source_path("configs/delta2.yaml"));
  const std::string rabcc = read_text(source_path("configs/rabcc.yaml"));
  const auto all = cases();
  ASSERT_GE(all.size(), 60u);
  std::set<std::string> names, messages, kinds;
  std::size_t issues = 0;
  for (const BadCase& c : all) {
    SCOPED_TRACE(c.name);
    EXPECT_TRUE(names.insert(c.name).second) << "duplicate case name";
    const std::string text = build_text(c, delta2, rabcc);
    try {
      problems::load_mission_from_string(text, c.name + ".yaml");
      ADD_FAILURE() << "expected a ConfigError";
    } catch (const problems::ConfigError& e) {
      const bool prefix = !c.key_path.empty() && c.key_path.back() == '*';
      const std::string want = prefix ? c.key_path.substr(0, c.key_path.size() - 1) : c.key_path;
      bool found = false;
      for (const auto& i : e.issues()) {
        messages.insert(i.message);
        kinds.insert(message_kind(i.message));
        const bool path_matches = prefix ? i.key_path.rfind(want, 0) == 0 : i.key_path == want;
        if (path_matches && i.message.find(c.fragment) != std::string::npos)
          found |= !c.located || (i.line > 0 && i.column > 0);
      }
      issues += e.issues().size();
      EXPECT_TRUE(found) << "no issue at '" << c.key_path << "' with '" << c.fragment << "'"
                         << (c.located ? " and a line" : "") << " in:\n" << e.what();
      // The message names the file, and every issue is one printable line.
      const std::string what = e.what();
      EXPECT_NE(what.find(c.name + ".yaml"), std::string::npos);
      for (const auto& i : e.issues()) {
        for (char ch : i.message + i.key_path) ASSERT_FALSE(static_cast<unsigned char>(ch) < 0x20) << what;
        ASSERT_LE(i.message.size(), 400u) << what;
      }
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not a ConfigError: " << e.what();
    }
  }
  std::cout << "bad configs tried: " << all.size() << ", issues reported: " << issues
            << ", distinct messages: " << messages.size() << ", distinct kinds of message: " << kinds.size() << "\n";
  RecordProperty("bad_configs", static_cast<int>(all.size()));
  RecordProperty("distinct_messages", static_cast<int>(messages.size()));
  RecordProperty("distinct_message_kinds", static_cast<int>(kinds.size()));
}

// All the errors of a file come at once, in file order.
TEST(BadConfigs, ManyErrorsAtOnceInFileOrder) {
  std::string text = read_text(source_path("configs/rabcc.yaml"));
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"launch_angle_deg: 45.0", "launch_angle_deg: 95"},
           {"wing_area_m2: 300.0", "wing_area_m2: -3"},
           {"payload_kg: 2032", "payload_kg: lots\n  payload_kg: 3"},
           {"mach: 10.0", "mach: .nan"},
           {"method: adaptive", "method: euler"}}) {
    text.replace(text.find(from), from.size(), to);
  }
  try {
    problems::load_mission_from_string(text, "many.yaml");
    FAIL();
  } catch (const problems::ConfigError& e) {
    EXPECT_GE(e.issues().size(), 6u) << e.what();
    for (std::size_t i = 1; i < e.issues().size(); ++i) {
      if (e.issues()[i].line > 0) {
        EXPECT_LE(e.issues()[i - 1].line, e.issues()[i].line) << e.what();
      }
    }
  }
}

// A file with thousands of mistakes reports a bounded list and says how many more.
TEST(BadConfigs, IssueListIsBounded) {
  std::string text = "name: x\n";
  for (int i = 0; i < 5000; ++i) text.append("k").append(std::to_string(i)).append(": 1\n");
  try {
    problems::load_mission_from_string(text, "many_keys.yaml");
    FAIL();
  } catch (const problems::ConfigError& e) {
    EXPECT_LE(e.issues().size(), problems::kMaxConfigIssues + 1);
    EXPECT_NE(std::string(e.what()).find("more errors"), std::string::npos);
  }
}

// Valid YAML that yaml-cpp reads fine must stay accepted: tabs in flow
// context and inside values, anchors and aliases, a byte-order mark, CRLF.
TEST(BadConfigs, UnusualButValidYamlLoads) {
  const std::string delta2 = read_text(source_path("configs/delta2.yaml"));
  std::string text = "\xEF\xBB\xBF" + delta2;
  const auto edit = [&](const std::string& from, const std::string& to) { text.replace(text.find(from), from.size(), to); };
  const std::string gem = "engine: {type: rocket, isp_s: 273.8, thrust_n: 499100}";
  edit("burn: [stage2]", "burn: [\tstage2]");
  edit(gem, "engine: &gem {type: rocket, isp_s: 273.8, thrust_n: 499100}");
  edit(gem, "engine: *gem");
  EXPECT_NO_THROW(problems::load_mission_from_string(text, "unusual.yaml"));
  std::string crlf;
  for (char c : delta2) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  EXPECT_NO_THROW(problems::load_mission_from_string(crlf, "crlf.yaml"));
  EXPECT_NO_THROW(problems::load_mission_from_string("kind: launch\n" + delta2, "kind.yaml"));
  // The optimiser's sections are someone else's to read: accepted whatever they hold.
  std::string with_sections = delta2;
  if (delta2.find("\noptimize:") == std::string::npos) with_sections += "optimize:\n  anything: [1, 2]\n";
  if (delta2.find("\ntune:") == std::string::npos) with_sections += "tune: {x: 1}\n";
  EXPECT_NO_THROW(problems::load_mission_from_string(with_sections, "opt.yaml"));
}

TEST(BadConfigs, FileAndStringEntryPointsAgree) {
  const std::string path = ascentopt::testing::scratch_path("dup.yaml").string();
  const std::string text = "name: a\nname: b\n";
  std::ofstream(path) << text;
  std::string from_file, from_string;
  try {
    problems::load_mission(path);
  } catch (const problems::ConfigError& e) {
    ASSERT_FALSE(e.issues().empty());
    from_file = e.issues()[0].message;
  }
  try {
    problems::load_mission_from_string(text, path);
  } catch (const problems::ConfigError& e) {
    from_string = e.issues()[0].message;
  }
  EXPECT_FALSE(from_file.empty());
  EXPECT_EQ(from_file, from_string);
  std::filesystem::remove(path);
}

bool is_launch_mission(const std::filesystem::path& path) {
  // Other developers' files carry `kind: power_limited` and another loader.
  const YAML::Node kind = YAML::LoadFile(path.string())["kind"];
  return !kind.IsDefined() || kind.IsNull() || (kind.IsScalar() && kind.Scalar() == "launch");
}

TEST(ShippedConfigs, EveryLaunchConfigLoads) {
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(source_path("configs"))) {
    if (entry.path().extension() != ".yaml" || !is_launch_mission(entry.path())) continue;
    SCOPED_TRACE(entry.path().string());
    try {
      problems::load_mission(entry.path().string());
      ++loaded;
    } catch (const problems::ConfigError& e) {
      ADD_FAILURE() << e.what();
    }
  }
  EXPECT_GE(loaded, 4);
}

// Every input that once crashed the fuzzer (fuzz/regressions) and every seed
// (fuzz/corpus): read to a ConfigError or a mission, never a crash.
TEST(FuzzRegressions, ReplayWithoutCrash) {
  int replayed = 0;
  for (const char* dir : {"fuzz/regressions", "fuzz/corpus"}) {
    const std::filesystem::path root = source_path(dir);
    ASSERT_TRUE(std::filesystem::is_directory(root)) << root;
    const int before = replayed;
    for (const auto& entry : std::filesystem::directory_iterator(root)) {
      if (!entry.is_regular_file() || entry.path().filename().string().front() == '.') continue;
      SCOPED_TRACE(entry.path().string());
      try {
        problems::load_mission(entry.path().string());
      } catch (const problems::ConfigError& e) {
        EXPECT_FALSE(e.issues().empty());
        // The fuzzer's other contract: each issue is one printable line.
        for (const auto& i : e.issues())
          for (char ch : i.message + i.key_path) EXPECT_FALSE(static_cast<unsigned char>(ch) < 0x20) << e.what();
      }
      ++replayed;
    }
    EXPECT_GE(replayed - before, 1) << "no input replayed from " << root;  // a replay of nothing proves nothing
  }
  std::cout << "fuzz inputs replayed: " << replayed << "\n";
}

}  // namespace
