#pragma once
// `ascentopt optimize CONFIG [--out DIR] [--warm DIR] [--from-tuned]`: the
// optimum of any optimisable file, by its root `kind:` (parsed once): a
// thesis mission (no kind, or `launch`; problems/ascent/), `launch3d`
// (problems/launch3d/) or a registered benchmark (problems/benchmarks/).
#include <CLI/CLI.hpp>
#include <string>

#include "app/command.hpp"

namespace ascentopt::app {

struct OptimizeCommand final : Command {
  explicit OptimizeCommand(CLI::App& app);  // adds the subcommand and its options
  std::string config;
  std::string out_dir;
  bool report = false;  // --report: also DIR/report.html (needs --out)
  std::string warm_dir;     // a thesis mission only: an earlier solution.json
  bool from_tuned = false;  // a thesis mission only: seed with the tune: result
  // Exit 0 when the solver converged, 1 otherwise (the last point is still
  // written); bad input throws problems::ConfigError or
  // problems::UnsupportedMission (exit 2 in main).
  int run() const override;
};

}  // namespace ascentopt::app
