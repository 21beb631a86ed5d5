#include "problems/common/report.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>

#include "core/energy.hpp"
#include "problems/common/outputs.hpp"

namespace ascentopt::problems {

std::vector<std::string> run_gnuplot(const std::string& dir, const std::string& script_name, const std::string& script,
                                     const std::vector<std::string>& pngs) {
  write_file_atomically(dir + "/" + script_name, script);
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) return {};
  const std::string cmd = fmt::format("cd '{}' && gnuplot '{}' >/dev/null 2>&1", dir, script_name);
  if (std::system(cmd.c_str()) != 0) return {};
  std::vector<std::string> made;
  for (const auto& p : pngs)
    if (std::filesystem::exists(dir + "/" + p)) made.push_back(dir + "/" + p);
  return made;
}

namespace {
std::vector<std::string> render(const std::string& dir, const std::string& script, const std::vector<std::string>& pngs) {
  return run_gnuplot(dir, "report.gp", script, pngs);
}
}  // namespace

std::vector<std::string> plot_mission_report(const std::string& dir, const core::SimulationResult& r) {
  const core::LambdaBreakdown& l = r.energy.lambda;
  std::string lambda_data = "label value\n";
  lambda_data += fmt::format("P_KE {}\nP_PE {}\nP_LOSS {}\nUP {}\nD {}\nPL {}\n", l.P_KE, l.P_PE, l.P_LOSS, l.UP, l.D, l.PL);
  write_file_atomically(dir + "/lambda.dat", lambda_data);
  // Column numbers follow problems/common/outputs.cpp trajectory_csv().
  const std::string script = R"(set datafile separator ','
set terminal pngcairo size 1100,800 font ',10'
set key top left
set grid
set output 'trajectory.png'
set multiplot layout 2,2 title 'Trajectory'
set xlabel 'time (s)'
set ylabel 'altitude (km)'
plot 'trajectory.csv' every ::1 using 1:($3/1000) with lines notitle
set ylabel 'speed (m/s)'
plot 'trajectory.csv' every ::1 using 1:4 with lines notitle
set xlabel 'downrange (km)'
set ylabel 'altitude (km)'
plot 'trajectory.csv' every ::1 using ($2/1000):($3/1000) with lines notitle
set xlabel 'time (s)'
set ylabel 'dynamic pressure (kPa)'
plot 'trajectory.csv' every ::1 using 1:($10/1000) with lines notitle
unset multiplot
set output 'energy.png'
set title 'On-board energy usage (thesis eq 14, Fig 5.5)'
set ylabel 'energy (J)'
set xlabel 'time (s)'
plot 'trajectory.csv' every ::1 using 1:17 with lines title 'fuel', \
     '' every ::1 using 1:18 with lines title 'kinetic', \
     '' every ::1 using 1:19 with lines title 'potential', \
     '' every ::1 using 1:20 with lines title 'lost work', \
     '' every ::1 using 1:21 with lines title 'dropped masses'
set output 'lambda.png'
set datafile separator whitespace
set title 'Vehicle mass fractions (Fig 5.7)'
set style data histograms
set style fill solid 0.7
set ylabel 'fraction of liftoff mass'
unset xlabel
set yrange [0:*]
plot 'lambda.dat' using 2:xtic(1) notitle
)";
  return render(dir, script, {"trajectory.png", "energy.png", "lambda.png"});
}

LimitsTable ssto_limits_table(double heating_value, double altitude, double speed, double g0, int points) {
  LimitsTable t;
  t.minimum_propellant_fraction = core::ssto_minimum_propellant_fraction(heating_value, altitude, speed, g0);
  t.csv = "lambda_P,lambda_P_KE,lambda_P_PE,lambda_P_LOSS\n";
  for (int i = 0; i <= points; ++i) {
    const double lp = t.minimum_propellant_fraction + (1.0 - t.minimum_propellant_fraction) * i / points;
    const core::SstoBreakdown b = core::ssto_breakdown(lp, heating_value, altitude, speed, g0);
    t.csv += fmt::format("{:.6f},{:.6f},{:.6f},{:.6f}\n", b.P, b.P_KE, b.P_PE, b.P_LOSS);
  }
  return t;
}

std::vector<std::string> plot_limits(const std::string& dir, double minimum_propellant_fraction) {
  const std::string script = fmt::format(R"(set datafile separator ','
set terminal pngcairo size 900,600 font ',10'
set output 'limits.png'
set title 'Propellant mass fraction breakdown (thesis eqs 28-30, Figs 3.3/3.4); minimum {:.4f}'
set xlabel 'overall propellant mass fraction lambda_P'
set ylabel 'mass fraction'
set grid
set key top left
plot 'lambda_breakdown.csv' every ::1 using 1:2 with lines title 'lambda_P,KE', \
     '' every ::1 using 1:3 with lines title 'lambda_P,PE', \
     '' every ::1 using 1:4 with lines title 'lambda_P,LOSS'
)",
                                         minimum_propellant_fraction);
  return render(dir, script, {"limits.png"});
}

}  // namespace ascentopt::problems
