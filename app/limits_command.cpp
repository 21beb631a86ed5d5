#include "app/limits_command.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "problems/common/outputs.hpp"
#include "problems/common/report.hpp"

namespace ascentopt::app {

LimitsCommand::LimitsCommand(CLI::App& app) {
  subcommand = app.add_subcommand("limits", "Second-law SSTO limit: smallest propellant fraction (eqs 28-30)");
  subcommand->add_option("--h-prop", h_prop, "Propellant heating value, J/kg")->required()->check(positive_number());
  subcommand->add_option("--altitude", altitude, "Final altitude, m")->required()->check(non_negative_number());
  subcommand->add_option("--speed", speed, "Final speed, m/s")->required()->check(non_negative_number());
  subcommand->add_option("--g0", g0, "Gravity, m/s^2 (thesis 9.81)")->check(positive_number());
  subcommand->add_option("--out", out_dir, "Directory for lambda_breakdown.csv and limits.png");
}

int LimitsCommand::run() const {
  prepare_output_dir(out_dir);
  const problems::LimitsTable t = problems::ssto_limits_table(h_prop, altitude, speed, g0, 200);
  fmt::print("smallest thermodynamically possible propellant fraction (eqs 28-30, lambda_P,LOSS = 0): {:.4f}\n",
             t.minimum_propellant_fraction);
  fmt::print("  H_prop {:.4g} J/kg, altitude {:.0f} m, speed {:.1f} m/s, g {:.4g} m/s^2\n", h_prop, altitude, speed, g0);
  if (t.minimum_propellant_fraction >= 1.0) fmt::print("  no propellant fraction below 1 can reach this state\n");
  if (!out_dir.empty()) {
    std::filesystem::create_directories(out_dir);
    problems::write_file_atomically(out_dir + "/lambda_breakdown.csv", t.csv);
    fmt::print("wrote {}/lambda_breakdown.csv\n", out_dir);
    for (const auto& png : problems::plot_limits(out_dir, t.minimum_propellant_fraction)) fmt::print("plot: {}\n", png);
  }
  return 0;
}

}  // namespace ascentopt::app
