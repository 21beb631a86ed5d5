// `ascentopt powerlimited CONFIG [--out DIR]`: loads a `kind: power_limited`
// mission, maximises its net fraction at the configured alpha_W and trip
// time, finds alpha_W,max, runs the Fig. 2 sweep, prints a summary and
// writes DIR/summary.json, DIR/sweep.csv and (with gnuplot) DIR/sweep.png.
// Exit 0, or 1 when the optimum carries no net mass (infeasible or mu_L <= 0);
// bad input throws problems::ConfigError (exit 2 in main).
#include "app/powerlimited_command.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "app/file_kinds.hpp"
#include "problems/common/outputs.hpp"
#include "problems/power_limited/power_limited.hpp"
#include "problems/common/report.hpp"

namespace ascentopt::app {

namespace {

constexpr double kDay = 86400.0;

// Writes DIR/sweep.gp and renders DIR/sweep.png (mu_L or m_L/m_W against
// alpha_W, one curve per trip time, as the note's Fig. 2). Returns the PNG,
// or empty when gnuplot is missing or fails; the CSV is written regardless.
std::string plot_sweep(const std::string& dir, const problems::PowerLimitedMission& m,
                       const problems::PowerLimitedSweep& s) {
  const bool eq5 = m.mode == problems::PowerLimitedMode::eq5;
  std::string script = fmt::format(
      "set datafile separator ','\n"
      "set terminal pngcairo size 900,650 font ',10'\n"
      "set output 'sweep.png'\n"
      "set title \"{} ({}): optimum {} against powerplant specific mass\"\n"
      "set xlabel 'alpha_W (kg/kW)'\n"
      "set ylabel '{}'\n"
      "set grid\nset key top right\nset yrange [0:*]\n"
      "plot ",
      m.name, problems::mode_name(m.mode), eq5 ? "m_L/m_W" : "mu_L", eq5 ? "m_L / m_W" : "net mass fraction mu_L");
  for (std::size_t i = 0; i < s.trip_times.size(); ++i) {
    const double days = s.trip_times[i] / kDay;
    // Column 1: trip time (days), 2: alpha_W (kg/W), 3: the objective.
    script += fmt::format(
        "{}'sweep.csv' every ::1 using ($1 > {:.9g} && $1 < {:.9g} ? $2*1000 : 1/0):3 "
        "with linespoints title 'T = {:g} days'",
        i == 0 ? "" : ", \\\n     ", days - 1e-6, days + 1e-6, days);
  }
  script += "\n";
  const std::vector<std::string> made = problems::run_gnuplot(dir, "sweep.gp", script, {"sweep.png"});
  return made.empty() ? std::string{} : made.front();
}

std::string or_dash(double x, const char* format_spec) {
  return std::isfinite(x) ? fmt::format(fmt::runtime(format_spec), x) : "-";
}

void print_summary(const problems::PowerLimitedMission& m, const problems::PowerLimitedOptimum& o,
                   const std::optional<double>& alpha_max, const problems::PowerLimitedSweep& s) {
  const problems::PowerLimitedPoint& p = o.point;
  const bool eq5 = m.mode == problems::PowerLimitedMode::eq5;
  fmt::print("power-limited mission: {} (mode {})\n", m.name, problems::mode_name(m.mode));
  fmt::print("  alpha_W {:.6g} kg/W ({:.4g} kg/kW), trip time {:g} days\n", m.powerplant.specific_mass,
             1000 * m.powerplant.specific_mass, m.trajectory.trip_time / kDay);
  if (!p.feasible) fmt::print("  NO FEASIBLE POINT: best violation {:.3g}\n", p.violation);
  if (eq5) {
    fmt::print("  optimum m_L/m_W = {:.6f}: m_0 {:.1f} kg, m_L {:.1f} kg, mu_L {:.6f}\n", p.objective, p.initial_mass,
               p.net_mass, p.net_fraction);
  } else {
    fmt::print("  optimum mu_L = {:.6f} at mu_W = {:.6f} (mu_WH {:.6f})\n", p.net_fraction, p.powerplant_fraction,
               p.heliocentric_powerplant_fraction);
  }
  fmt::print("  phases: departure {:.2f} d, heliocentric {:.2f} d, capture {:.2f} d; V_inf {:.1f} m/s\n",
             p.departure_time / kDay, p.heliocentric_time / kDay, p.capture_time / kDay, p.v_inf);
  fmt::print("  J: departure {:.4g}, heliocentric {:.4g}, capture {:.4g} m^2/s^3; eta {:.4f}, C {} m/s\n",
             p.j_departure, p.j_heliocentric, p.j_capture, p.eta, or_dash(p.exhaust_speed, "{:.0f}"));
  if (m.mode == problems::PowerLimitedMode::eq2 || eq5)
    fmt::print("  high thrust: dV {:.1f} m/s, mu_Delta {:.6f}\n", p.delta_v, p.high_thrust_fraction);
  for (std::size_t i = 0; i < o.names.size(); ++i) {
    if (o.at_lower[i] || o.at_upper[i])
      fmt::print("  note: {} is at its {} bound\n", o.names[i], o.at_lower[i] ? "lower" : "upper");
  }
  fmt::print("  search: {} ({}), {} evaluations\n", o.algorithm, o.status, o.evaluations);
  if (alpha_max)
    fmt::print("  alpha_W,max {:.6g} kg/W ({:.4g} kg/kW): the net fraction falls to zero\n", *alpha_max,
               1000 * *alpha_max);
  else
    fmt::print("  alpha_W,max: none found (no alpha_W gives a positive net fraction)\n");
  const nlohmann::json closed = problems::closed_form_json(m, m.powerplant.specific_mass, m.trajectory.trip_time);
  if (!closed.is_null())
    fmt::print("  closed form: mu_W* {:.6f}, mu_L* {:.6f}, alpha_W,max {:.6g} kg/W\n",
               closed["powerplant_fraction"].get<double>(), closed["net_fraction"].get<double>(),
               closed["alpha_w_max_kg_per_w"].get<double>());
  fmt::print("  sweep: {} trip times x {} alpha_W points\n", s.trip_times.size(), m.sweep.points);
}

}  // namespace

PowerLimitedCommand::PowerLimitedCommand(CLI::App& app) {
  subcommand = app.add_subcommand("powerlimited", "Power-limited mission analysis (the note \"Mission Analysis Models for Power-Limited Systems\", eqs 1-6)");
  subcommand->add_option("config", config, "Power-limited mission YAML")->required();
  subcommand->add_option("--out", out_dir, "Output directory");
}

int PowerLimitedCommand::run() const {
  prepare_output_dir(out_dir);
  problems::ConfigReader file(config);
  require_kind(file, "powerlimited", {"power_limited"});
  const problems::LoadedPowerLimited loaded = problems::load_power_limited(file);
  for (const auto& w : loaded.warnings) fmt::print(stderr, "warning: {}\n", w);
  const problems::PowerLimitedMission& m = loaded.mission;
  const problems::PowerLimitedOptimum optimum =
      problems::optimize(m, m.powerplant.specific_mass, m.trajectory.trip_time);
  const std::optional<double> alpha_max = problems::alpha_w_max(m, m.trajectory.trip_time);
  const problems::PowerLimitedSweep s = problems::sweep(m);
  print_summary(m, optimum, alpha_max, s);
  if (!out_dir.empty()) {
    std::filesystem::create_directories(out_dir);
    problems::write_file_atomically(out_dir + "/sweep.csv", problems::sweep_csv(s));
    problems::write_file_atomically(out_dir + "/summary.json",
                                    problems::power_limited_summary_json(m, optimum, alpha_max, s).dump(2) + "\n");
    fmt::print("wrote {}/summary.json and {}/sweep.csv\n", out_dir, out_dir);
    const std::string png = plot_sweep(out_dir, m, s);
    if (!png.empty()) fmt::print("plot: {}\n", png);
  }
  // 1 (the project's "mission failure") when no design carries any net mass.
  return optimum.point.feasible && optimum.point.objective > 0.0 ? 0 : 1;
}

}  // namespace ascentopt::app
