#pragma once
// `kind: launch3d` mission files (docs/launch3d.md): a 3-D launch over a
// rotating Earth to a target orbit, read into a Launch3dProblem and its
// optimiser settings. Errors are one ConfigError naming every bad key with
// its path and line (exit 2 in the CLI).
#include <string>
#include <vector>

#include "problems/launch3d_ocp.hpp"

namespace ascentopt::problems {

struct LoadedLaunch3d {
  Launch3dProblem problem;
  Launch3dSettings settings;
  std::vector<std::string> warnings;
};

LoadedLaunch3d load_launch3d(const std::string& path);
LoadedLaunch3d load_launch3d_from_string(const std::string& text, const std::string& name = "<string>");

// The root `kind` of a mission file ("launch" when absent), so a command can
// pick the loader; ConfigError when the file cannot be read as YAML or the
// kind is not a name.
std::string peek_kind(const std::string& path);

}  // namespace ascentopt::problems
