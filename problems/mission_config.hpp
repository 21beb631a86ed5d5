#pragma once
// Mission YAML -> validated core::Mission. Every key carries its unit in its
// name when the unit is not SI base (launch_angle_deg, isp_s); docs/config.md
// lists them all. Problems are reported together as a ConfigError.
#include <string>
#include <vector>

#include "core/mission.hpp"
#include "problems/config_reader.hpp"

namespace ascentopt::problems {

struct LoadedMission {
  core::Mission mission;
  std::vector<std::string> warnings;  // e.g. the thesis's "orbital altitude lies within the atmosphere"
};

LoadedMission load_mission(const std::string& path);

}  // namespace ascentopt::problems
