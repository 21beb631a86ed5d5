#pragma once
// Result files: summary.json (numbers a script can read) and trajectory.csv
// (one row per output time). Files are written to a temporary name and
// renamed, so a reader never sees a half-written file.
#include <nlohmann/json.hpp>
#include <string>

#include "core/mission.hpp"
#include "core/simulate.hpp"

namespace ascentopt::problems {

nlohmann::json summary_json(const core::Mission& mission, const core::SimulationResult& result);
std::string trajectory_csv(const core::SimulationResult& result);
void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace ascentopt::problems
