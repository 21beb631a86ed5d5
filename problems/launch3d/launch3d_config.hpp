#pragma once
// `kind: launch3d` mission files (docs/launch3d.md): a 3-D launch over a
// rotating Earth to a target orbit, read into a Launch3dProblem and its
// optimiser settings. Errors are one ConfigError naming every bad key with
// its path and line (exit 2 in the CLI).
#include <string>
#include <vector>

#include "problems/common/config_reader.hpp"
#include "problems/launch3d/launch3d_ocp.hpp"

namespace ascentopt::problems {

struct LoadedLaunch3d {
  Launch3dProblem problem;
  Launch3dSettings settings;
  std::vector<std::string> warnings;
};

// From a file the command has parsed (ConfigReader), by its path, or text.
LoadedLaunch3d load_launch3d(ConfigReader& file);
LoadedLaunch3d load_launch3d(const std::string& path);
LoadedLaunch3d load_launch3d_from_string(const std::string& text, const std::string& name = "<string>");

}  // namespace ascentopt::problems
