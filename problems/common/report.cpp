#include "problems/common/report.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/energy.hpp"
#include "problems/common/outputs.hpp"

namespace ascentopt::problems {

std::vector<std::string> run_gnuplot(const std::string& dir, const std::string& script_name, const std::string& script,
                                     const std::vector<std::string>& outputs) {
  write_file_atomically(dir + "/" + script_name, script);
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) return {};
  const std::string cmd = fmt::format("cd '{}' && gnuplot '{}' >/dev/null 2>&1", dir, script_name);
  if (std::system(cmd.c_str()) != 0) return {};
  std::vector<std::string> made;
  for (const auto& p : outputs)
    if (std::filesystem::exists(dir + "/" + p)) made.push_back(dir + "/" + p);
  return made;
}

nlohmann::json read_json_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ReportInputError(path + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  try {
    return nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::exception& e) {
    throw ReportInputError(path + ": not valid JSON (" + e.what() + ")");
  }
}

Scale si_scale(double largest, const std::string& unit) {
  static constexpr std::array<const char*, 5> prefixes{"", "k", "M", "G", "T"};
  std::size_t k = 0;
  double factor = 1.0;
  while (k + 1 < prefixes.size() && std::isfinite(largest) && std::abs(largest) >= 1000.0 * factor) {
    factor *= 1000.0;
    ++k;
  }
  return {factor, std::string(prefixes[k]) + unit};
}

namespace {

constexpr std::array<const char*, 8> kColours{"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                                              "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};

// Settings every line plot starts from; data files are CSV with a header.
constexpr const char* kLinePreamble =
    "set datafile separator ','\nset grid\nset key outside right top\nset xlabel 'time (s)'\n";  // a key outside never hides a curve

// Column number N as gnuplot's using-expression operand.
std::string col(const CsvTable& t, const std::string& name) { return fmt::format("${}", t.number(name)); }

std::string line(const std::string& file, const std::string& x, const std::string& y, const std::string& title,
                 int colour = 0, const std::string& style = "") {
  return fmt::format("'{}' every ::1 using ({}):({}) with lines lw 2 lc rgb '{}'{} {}", file, x, y,
                     kColours[static_cast<std::size_t>(colour) % kColours.size()], style,
                     title.empty() ? std::string("notitle") : "title '" + title + "'");
}

std::string plot_lines(const std::vector<std::string>& series) {
  std::string cmd = "plot ";
  for (std::size_t i = 0; i < series.size(); ++i) cmd += (i ? ", \\\n     " : "") + series[i];
  return cmd + "\n";
}

// Several columns of F against time in one SI-prefixed unit sized to the
// largest of them: the y label and the plot command.
struct Series {
  const char* column;
  const char* title;
};
std::string scaled_lines(const std::string& f, const CsvTable& t, const std::string& label, const std::string& unit,
                         const std::vector<Series>& series) {
  double largest = 0.0;
  for (const Series& c : series) largest = std::max(largest, t.max_abs(c.column));
  const Scale scale = si_scale(largest, unit);
  std::vector<std::string> lines;
  for (std::size_t i = 0; i < series.size(); ++i)
    lines.push_back(line(f, col(t, "time_s"), fmt::format("{}/{:g}", col(t, series[i].column), scale.factor),
                         series[i].title, static_cast<int>(i)));
  return fmt::format("set ylabel '{} ({})'\n", label, scale.unit) + plot_lines(lines);
}

double number_at(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : 0.0;
}

}  // namespace

ValueText decimals(int digits) {
  return [digits](double v) { return fmt::format("{:.{}f}", v, digits); };
}

ValueText prefixed_value(const std::string& unit) {
  return [unit](double v) {
    const Scale s = si_scale(std::abs(v), unit);
    return fmt::format("{:.4g} {}", v / s.factor, s.unit);
  };
}

std::string pie_commands(const std::string& title, const std::vector<PieSlice>& slices, const ValueText& value_text) {
  double total = 0.0;
  for (const auto& s : slices)
    if (s.value > 0) total += s.value;
  // The key sits right of the pie; the x range grows with its longest entry
  // (about 0.055 radii per character at the report's font) so it never
  // covers the pie.
  std::size_t longest = 0;
  for (const auto& s : slices) {
    std::size_t chars = 0;
    for (std::size_t i = 0; i < s.label.size(); ++i)
      if (s.label[i] != '_' && s.label[i] != '{' && s.label[i] != '}' && (static_cast<unsigned char>(s.label[i]) & 0xC0) != 0x80)
        ++chars;
    longest = std::max(longest, chars + 22);  // value and percentage
  }
  std::string cmd = fmt::format(
      "unset border\nunset tics\nunset grid\nunset xlabel\nunset ylabel\nset size ratio -1\n"
      "set xrange [-1.05:{:.2f}]\nset yrange [-1.1:1.1]\nset title '{}'\n"
      "set key at first 1.2, graph 0.95 left top Left reverse samplen 1.2 spacing 1.5\n",
      1.3 + 0.055 * static_cast<double>(longest), title);
  double start = 90.0;  // clockwise from the top, like a spreadsheet pie
  std::string keys;
  int object = 1;
  for (std::size_t i = 0; i < slices.size(); ++i) {
    const PieSlice& s = slices[i];
    const char* colour = kColours[i % kColours.size()];
    const double share = total > 0 && s.value > 0 ? s.value / total : 0.0;
    if (share > 0) {
      const double end = start - 360.0 * share;
      cmd += fmt::format("set object {} circle at 0,0 size 1 arc [{:.6f}:{:.6f}] fc rgb '{}' fs solid 1.0 border lc rgb 'white'\n",
                         object++, end, start, colour);
      start = end;
    }
    const std::string value = value_text(s.value);
    keys += fmt::format("{}NaN with boxes fs solid 1.0 lc rgb '{}' title '{}   {} ({:.1f} %)'", keys.empty() ? "" : ", ",
                        colour, s.label, value, 100.0 * share);
  }
  if (total <= 0) cmd += "set label 1 'nothing to show (no positive share)' at 0,0 center\n";
  return cmd + "plot " + keys + "\n";
}

std::vector<Plot> mission_plots(const nlohmann::json& summary, const CsvTable& t) {
  const std::string f = "trajectory.csv";
  const std::string time = col(t, "time_s");
  std::vector<Plot> plots;
  const auto add = [&](std::string name, std::string caption, std::string commands) {
    plots.push_back({std::move(name), std::move(caption), kLinePreamble + commands});
  };
  add("altitude", "Altitude against time", "set ylabel 'altitude (km)'\n" +
                                               plot_lines({line(f, time, col(t, "altitude_m") + "/1000", "")}));
  add("speed", "Speed against time",
      "set ylabel 'speed (m/s)'\n" + plot_lines({line(f, time, col(t, "speed_m_s"), "")}));
  add("mass", "Vehicle mass against time (steps at the stage drops)",
      "set ylabel 'mass (t)'\n" + plot_lines({line(f, time, col(t, "mass_kg") + "/1000", "")}));
  add("mach", "Mach number against time", "set ylabel 'Mach number'\n" + plot_lines({line(f, time, col(t, "mach"), "")}));
  add("dynamic_pressure", "Dynamic pressure against time",
      "set ylabel 'dynamic pressure (kPa)'\n" + plot_lines({line(f, time, col(t, "dynamic_pressure_pa") + "/1000", "")}));
  add("acceleration", "Axial (sensed) acceleration against time",
      "set ylabel 'axial acceleration (g)'\n" + plot_lines({line(f, time, col(t, "axial_accel_g"), "")}));
  add("angles", "Flight-path, body, attack and thrust angles against time",
      "set ylabel 'angle (deg)'\n" +
          plot_lines({line(f, time, col(t, "flight_path_angle_deg"), "flight-path angle", 0),
                      line(f, time, col(t, "body_angle_deg"), "body angle", 1),
                      line(f, time, col(t, "angle_of_attack_deg"), "angle of attack", 2),
                      line(f, time, col(t, "thrust_angle_deg"), "thrust angle", 3)}));
  add("forces", "Thrust, lift and drag against time",
      scaled_lines(f, t, "force", "N", {{"thrust_n", "thrust"}, {"lift_n", "lift"}, {"drag_n", "drag"}}));
  add("altitude_downrange", "Altitude against downrange distance",
      "set xlabel 'downrange (km)'\nset ylabel 'altitude (km)'\n" +
          plot_lines({line(f, col(t, "downrange_m") + "/1000", col(t, "altitude_m") + "/1000", "")}));

  add("energy_cumulative",
      "On-board energy usage, accumulated: fuel energy = kinetic + potential + lost work + dropped masses (eq 14, Fig 5.5)",
      scaled_lines(f, t, "energy", "J",
                   {{"fuel_energy_j", "fuel"}, {"kinetic_energy_j", "kinetic"}, {"potential_energy_j", "potential"},
                    {"lost_work_j", "lost work"}, {"dropped_energy_j", "dropped masses"}}));
  add("energy_incremental", "On-board energy usage, incremental: the change over each output step (Fig 5.5)",
      scaled_lines(f, t, "energy per output step", "J",
                   {{"d_fuel_energy_j", "fuel"}, {"d_kinetic_energy_j", "kinetic"},
                    {"d_potential_energy_j", "potential"}, {"d_lost_work_j", "lost work"}}));

  const nlohmann::json& e = summary.at("energy");
  plots.push_back({"energy_pie", "Where the fuel energy went (eq 14, Fig 5.6)",
                   pie_commands("On-board energy usage (Fig 5.6)",
                                {{"kinetic energy", number_at(e, "kinetic_J")},
                                 {"potential energy", number_at(e, "potential_J")},
                                 {"lost work", number_at(e, "lost_work_J")},
                                 {"dropped masses", number_at(e, "dropped_mass_J")}},
                                prefixed_value("J"))});
  const auto lambda_pie = [](const nlohmann::json& l, const std::string& title) {
    return pie_commands(title,
                        {{"λ_{P,KE}  kinetic energy", number_at(l, "P_KE")},
                         {"λ_{P,PE}  potential energy", number_at(l, "P_PE")},
                         {"λ_{P,LOSS}  losses", number_at(l, "P_LOSS")},
                         {"λ_{UP}  unused propellant", number_at(l, "UP")},
                         {"λ_{D}  structure", number_at(l, "D")},
                         {"λ_{PL}  payload", number_at(l, "PL")}},
                        decimals(4));
  };
  plots.push_back({"lambda_pie", "Vehicle mass fractions of the liftoff mass, second-law analysis (eqs 31-34, Fig 5.7)",
                   lambda_pie(summary.at("lambda"), "Vehicle mass fractions (Fig 5.7)")});
  if (summary.contains("lambda_velocity_change"))
    plots.push_back({"lambda_velocity_change_pie",
                     "Vehicle mass fractions, velocity-change analysis (Fig 5.8)",
                     lambda_pie(summary.at("lambda_velocity_change"), "Vehicle mass fractions, velocity-change analysis (Fig 5.8)")});

  add("lost_work_rate", "Rate of lost work by mechanism against time",
      scaled_lines(f, t, "lost-work rate", "W",
                   {{"exhaust_loss_w", "exhaust"}, {"drag_loss_w", "drag"}, {"steering_loss_w", "steering"},
                    {"airbreather_cycle_loss_w", "air-breather cycle"}, {"accelerator_loss_w", "other"}}));
  const nlohmann::json& losses = summary.at("losses_J");
  plots.push_back({"lost_work_pie", "Lost work by mechanism over the whole flight",
                   pie_commands("Lost work by mechanism",
                                {{"exhaust", number_at(losses, "exhaust")},
                                 {"drag", number_at(losses, "drag")},
                                 {"steering", number_at(losses, "steering")},
                                 {"air-breather cycle", number_at(losses, "airbreather_cycle")},
                                 {"other", number_at(losses, "other")}},
                                prefixed_value("J"))});
  add("power", "Fuel power and the rate of lost work against time",
      scaled_lines(f, t, "power", "W", {{"fuel_power_w", "fuel power"}, {"lost_work_rate_w", "lost-work rate"}}));
  add("effectiveness", "Effectiveness (useful share of the fuel power) against time, where the engines burn",
      "set ylabel 'effectiveness'\n" + plot_lines({line(f, time, col(t, "effectiveness"), "")}));
  return plots;
}

std::vector<Plot> comparison_plots(const std::vector<OverlayRun>& runs, const CsvTable& t) {
  const std::string time = col(t, "time_s");
  std::vector<Plot> plots;
  const auto overlay = [&](std::string name, std::string caption, const std::string& settings, const std::string& x,
                           const std::string& y) {
    std::vector<std::string> series;
    for (std::size_t i = 0; i < runs.size(); ++i) series.push_back(line(runs[i].file, x, y, runs[i].title, static_cast<int>(i)));
    plots.push_back({std::move(name), std::move(caption), kLinePreamble + settings + plot_lines(series)});
  };
  overlay("compare_altitude", "Altitude against time", "set ylabel 'altitude (km)'\n", time, col(t, "altitude_m") + "/1000");
  overlay("compare_speed", "Speed against time", "set ylabel 'speed (m/s)'\n", time, col(t, "speed_m_s"));
  overlay("compare_mass", "Mass against time", "set ylabel 'mass (t)'\n", time, col(t, "mass_kg") + "/1000");
  overlay("compare_dynamic_pressure", "Dynamic pressure against time", "set ylabel 'dynamic pressure (kPa)'\n", time,
          col(t, "dynamic_pressure_pa") + "/1000");
  overlay("compare_altitude_downrange", "Altitude against downrange",
          "set xlabel 'downrange (km)'\nset ylabel 'altitude (km)'\n", col(t, "downrange_m") + "/1000",
          col(t, "altitude_m") + "/1000");
  double largest = 0;
  for (const auto& r : runs) largest = std::max(largest, r.largest_fuel_energy);
  const Scale energy = si_scale(largest, "J");
  const std::string es = fmt::format("/{:g}", energy.factor);
  std::vector<std::string> series;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const int c = static_cast<int>(i);
    series.push_back(line(runs[i].file, time, col(t, "fuel_energy_j") + es, "fuel energy, " + runs[i].title, c));
    series.push_back(line(runs[i].file, time, col(t, "lost_work_j") + es, "lost work, " + runs[i].title, c, " dt 2"));
  }
  plots.push_back({"compare_energy", "Fuel energy used (solid) and lost work (dashed) against time (eq 14)",
                   kLinePreamble + fmt::format("set ylabel 'energy ({})'\n", energy.unit) + plot_lines(series)});
  return plots;
}

std::vector<Plot> column_plots(const CsvTable& table, const std::string& file) {
  std::vector<Plot> plots;
  if (table.header.empty()) return plots;
  const std::string& x = table.header.front();
  for (std::size_t i = 1; i < table.header.size(); ++i) {
    const std::string& name = table.header[i];
    std::string safe;  // a column name as a gnuplot string and a file stem
    for (char c : name) safe += std::isalnum(static_cast<unsigned char>(c)) || c == '_' ? c : '-';
    plots.push_back({"column_" + safe, name + " against " + x,
                     fmt::format("set datafile separator ','\nset grid\nset format y '%.4s%c'\nset xlabel '{}' noenhanced\nset ylabel '{}' noenhanced\n"
                                 "plot '{}' every ::1 using 1:{} with lines lw 2 lc rgb '{}' notitle\n",
                                 x, safe, file, i + 1, kColours[0]),
                     700, 420});
  }
  return plots;
}

std::vector<std::string> render_plots(const std::string& dir, const std::string& script_name,
                                      const std::vector<Plot>& plots, PlotFormat format) {
  const char* ext = format == PlotFormat::png ? "png" : "svg";
  std::string script;
  std::vector<std::string> outputs;
  for (const Plot& p : plots) {
    script += format == PlotFormat::png
                  ? fmt::format("reset\nset terminal pngcairo size {},{} font ',10'\n", p.width, p.height)
                  : fmt::format("reset\nset terminal svg size {},{} font 'Helvetica,14' background rgb 'white'\n",
                                p.width * 4 / 5, p.height * 4 / 5);
    script += fmt::format("set output '{}.{}'\n{}unset output\n", p.name, ext, p.commands);
    outputs.push_back(p.name + "." + ext);
  }
  return run_gnuplot(dir, script_name, script, outputs);
}

std::vector<std::string> plot_mission_report(const std::string& dir) {
  const nlohmann::json summary = read_json_file(dir + "/summary.json");
  const CsvTable t = read_csv(dir + "/trajectory.csv");
  std::vector<Plot> all = mission_plots(summary, t);
  const auto find = [&](const std::string& name) -> const Plot& {
    for (const Plot& p : all)
      if (p.name == name) return p;
    throw ReportInputError("no plot " + name);
  };
  // The folder's three pictures: a 2x2 trajectory sheet, the accumulated
  // energy usage and the two mass-fraction pies.
  std::string sheet = "set multiplot layout 2,2 title 'Trajectory'\n";
  for (const char* name : {"altitude", "speed", "altitude_downrange", "dynamic_pressure"})
    sheet += find(name).commands + "set xlabel 'time (s)'\n";
  sheet += "unset multiplot\n";
  std::string pies = "set multiplot layout 2,1\n" + find("lambda_pie").commands;
  if (summary.contains("lambda_velocity_change")) pies += "reset\n" + find("lambda_velocity_change_pie").commands;
  pies += "unset multiplot\n";
  const std::vector<Plot> pictures{{"trajectory", "", sheet, 1100, 800},
                                   {"energy", "", find("energy_cumulative").commands, 1000, 600},
                                   {"lambda", "", pies, 1000, 900}};
  return render_plots(dir, "report.gp", pictures, PlotFormat::png);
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
  const std::string commands = fmt::format(R"(set datafile separator ','
set title 'Propellant mass fraction breakdown (thesis eqs 28-30, Figs 3.3/3.4); minimum {:.4f}'
set xlabel 'overall propellant mass fraction λ_P'
set ylabel 'mass fraction'
set grid
set key top left
plot 'lambda_breakdown.csv' every ::1 using 1:2 with lines lw 2 title 'λ_{{P,KE}}', \
     '' every ::1 using 1:3 with lines lw 2 title 'λ_{{P,PE}}', \
     '' every ::1 using 1:4 with lines lw 2 title 'λ_{{P,LOSS}}'
)",
                                           minimum_propellant_fraction);
  return render_plots(dir, "report.gp", {{"limits", "", commands, 900, 600}}, PlotFormat::png);
}

}  // namespace ascentopt::problems
