#include "app/file_kinds.hpp"

#include <algorithm>

#include "problems/benchmarks/benchmark.hpp"

namespace ascentopt::app {

std::string commands_for_kind(const std::string& kind) {
  if (kind == "launch") return "ascentopt simulate, optimize, tune or compare";
  if (kind == "launch3d" || problems::find_benchmark(kind)) return "ascentopt optimize";
  if (kind == "power_limited") return "ascentopt powerlimited";
  if (kind == "study") return "ascentopt study";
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

}  // namespace ascentopt::app
