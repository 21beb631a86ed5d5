#pragma once
// Mission YAML -> validated core::Mission. Every key carries its unit in its
// name when the unit is not SI base (launch_angle_deg, isp_s); docs/config.md
// lists them all. Problems are reported together as a ConfigError; nothing
// else escapes for any input (fuzz/config_fuzzer.cpp checks that).
#include <string>
#include <vector>

#include "core/mission.hpp"
#include "problems/common/config_reader.hpp"

namespace ascentopt::problems {

struct LoadedMission {
  core::Mission mission;
  // "file:line:column: key.path: message", e.g. the thesis's "orbital
  // altitude lies within the atmosphere".
  std::vector<std::string> warnings;
};

// From a file the command has parsed (its other sections are read from the
// same ConfigReader), or by its path.
LoadedMission load_mission(ConfigReader& file);
LoadedMission load_mission(const std::string& path);
// The same for text in memory (tests, the fuzzer); `name` stands for the
// file in messages.
LoadedMission load_mission_from_string(const std::string& text, const std::string& name = "<string>");

}  // namespace ascentopt::problems
