#include "app/file_kinds.hpp"

#include <algorithm>
#include <exception>
#include <optional>

#include "problems/ascent/ascent_ocp.hpp"
#include "problems/benchmarks/benchmark.hpp"
#include "problems/tuning/tune.hpp"

namespace ascentopt::app {

std::string commands_for_kind(const std::string& kind) {
  if (kind == "launch") return "ascentopt simulate, optimize, tune or compare";
  if (kind == "launch3d" || problems::find_benchmark(kind)) return "ascentopt optimize";
  if (kind == "power_limited") return "ascentopt powerlimited";
  return "";
}

std::string require_kind(problems::ConfigReader& file, const std::string& command,
                         const std::vector<std::string>& accepted) {
  std::string kind = problems::file_kind(file);
  if (std::find(accepted.begin(), accepted.end(), kind) != accepted.end()) return kind;
  const std::string others = commands_for_kind(kind);
  std::string message;
  if (others.empty()) {
    std::string known;
    for (const std::string& k : accepted) known += (known.empty() ? "" : ", ") + k;
    message = "unknown kind " + problems::quoted_value(kind) + "; `ascentopt " + command + "` reads " + known;
  } else {
    const std::string what = problems::find_benchmark(kind) ? "a benchmark of kind " : "kind ";
    message = "this file is " + what + kind + ", which `ascentopt " + command + "` does not read; run it with " + others;
  }
  file.add("kind", file.root().node()["kind"], message);
  file.throw_if_errors();
  return kind;
}

problems::LoadedMission load_whole_mission(problems::ConfigReader& file) {
  // Each section's reader records its problems on the one ConfigReader and
  // throws at its end; the next still runs, and the last check throws them
  // all. An error not recorded there (none expected) is kept and rethrown.
  std::optional<problems::LoadedMission> mission;
  std::exception_ptr unrecorded;
  auto read = [&](auto&& section) {
    try {
      section();
    } catch (const problems::ConfigError&) {
      if (!file.has_errors() && !unrecorded) unrecorded = std::current_exception();
    }
  };
  read([&] { mission = problems::load_mission(file); });
  read([&] { (void)problems::load_optimize_settings(file); });
  const YAML::Node root = file.root().node();
  if (root.IsMap() && root["tune"]) read([&] { (void)problems::read_tune_settings(file); });
  file.throw_if_errors();
  if (unrecorded) std::rethrow_exception(unrecorded);
  return *mission;
}

}  // namespace ascentopt::app
