// The report's plots (problems/common/report.hpp): units sized to the data,
// pies whose arcs are the shares, and the flight's figures drawn by gnuplot.
#include "problems/common/report.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <regex>

#include "core/simulate.hpp"
#include "problems/ascent/mission_config.hpp"
#include "problems/common/outputs.hpp"
#include "tests/support/test_paths.hpp"

namespace {
using namespace ascentopt;
using problems::si_scale;

TEST(Report, SiScaleShowsTheLargestValueBetweenOneAndAThousand) {
  EXPECT_EQ(si_scale(9e11, "J").unit, "GJ");  // energy.png once read "9x10^11 J"
  EXPECT_DOUBLE_EQ(si_scale(9e11, "J").factor, 1e9);
  EXPECT_EQ(si_scale(1.2e6, "J").unit, "MJ");
  EXPECT_EQ(si_scale(999.0, "J").unit, "J");
  EXPECT_EQ(si_scale(1000.0, "W").unit, "kW");
  EXPECT_EQ(si_scale(1.39e13, "J").unit, "TJ");
  EXPECT_EQ(si_scale(5e18, "J").unit, "TJ");  // the largest prefix it uses
  EXPECT_EQ(si_scale(0.0, "N").unit, "N");
  EXPECT_EQ(si_scale(-3e7, "N").unit, "MN");  // by magnitude
}

// The arcs of the pie, in degrees, as gnuplot draws them.
std::vector<double> arc_lengths(const std::string& commands) {
  std::vector<double> arcs;
  const std::regex arc(R"(arc \[(-?[0-9.]+):(-?[0-9.]+)\])");
  for (auto it = std::sregex_iterator(commands.begin(), commands.end(), arc); it != std::sregex_iterator(); ++it)
    arcs.push_back(std::stod((*it)[2]) - std::stod((*it)[1]));
  return arcs;
}

TEST(Report, PieArcsAreTheSharesOfTheWhole) {
  const std::string c = problems::pie_commands("t", {{"a", 1.0}, {"b", 3.0}, {"none", 0.0}, {"c", 4.0}}, problems::decimals(1));
  const std::vector<double> arcs = arc_lengths(c);
  ASSERT_EQ(arcs.size(), 3u);  // no slice for a zero share
  EXPECT_NEAR(arcs[0], 45.0, 1e-5);
  EXPECT_NEAR(arcs[1], 135.0, 1e-5);
  EXPECT_NEAR(arcs[2], 180.0, 1e-5);
  EXPECT_NE(c.find("title 'b   3.0 (37.5 %)'"), std::string::npos) << c;
  EXPECT_NE(c.find("title 'none   0.0 (0.0 %)'"), std::string::npos) << c;  // still in the key
  const std::string empty = problems::pie_commands("t", {{"a", 0.0}}, problems::decimals(1));
  EXPECT_EQ(problems::prefixed_value("J")(1.8198e11), "182 GJ");  // each value with its own prefix
  EXPECT_EQ(problems::prefixed_value("J")(1.752e12), "1.752 TJ");
  EXPECT_TRUE(arc_lengths(empty).empty());
  EXPECT_NE(empty.find("nothing to show"), std::string::npos);
}

bool gnuplot_available() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

// A simulated flight's folder, as `simulate --out` writes it.
std::string flight_folder(const std::string& config, const std::string& tag) {
  const std::string dir = ascentopt::testing::scratch_path(tag).string();
  std::filesystem::create_directories(dir);
  const problems::LoadedMission loaded = problems::load_mission(ascentopt::testing::source_path(config));
  const core::SimulationResult r = core::simulate(loaded.mission);
  problems::write_file_atomically(dir + "/trajectory.csv", problems::trajectory_csv(r));
  problems::write_file_atomically(dir + "/summary.json", problems::summary_json(loaded.mission, r).dump(2) + "\n");
  return dir;
}

TEST(Report, MissionPlotsNameOnlyColumnsTheTrajectoryHas) {
  const std::string dir = flight_folder("configs/delta2.yaml", "plots_delta2");
  const problems::CsvTable t = problems::read_csv(dir + "/trajectory.csv");
  const auto plots = problems::mission_plots(problems::read_json_file(dir + "/summary.json"), t);
  EXPECT_EQ(plots.size(), 18u);
  for (const auto& p : plots) {
    EXPECT_FALSE(p.caption.empty()) << p.name;
    // every using-column is inside the file
    const std::regex column(R"(\$([0-9]+))");
    for (auto it = std::sregex_iterator(p.commands.begin(), p.commands.end(), column); it != std::sregex_iterator(); ++it)
      EXPECT_LE(std::stoul((*it)[1]), t.header.size()) << p.name;
  }
  // Delta II burns about 8e11 J of fuel: the energy axis reads in GJ.
  for (const auto& p : plots) {
    if (p.name == "energy_cumulative") {
      EXPECT_NE(p.commands.find("set ylabel 'energy (GJ)'"), std::string::npos) << p.commands;
    }
  }
}

TEST(Report, FolderPicturesAreDrawn) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  const std::string dir = flight_folder("configs/apollo11.yaml", "plots_apollo11");
  const std::vector<std::string> made = problems::plot_mission_report(dir);
  ASSERT_EQ(made.size(), 3u);
  for (const auto& png : made) EXPECT_GT(std::filesystem::file_size(png), 10000u) << png;
  const std::string script = ascentopt::testing::read_text(dir + "/report.gp");
  // The pies label the fractions with real subscripts (enhanced text
  // braces), not as P with a subscript K followed by "E".
  EXPECT_NE(script.find("λ_{P,KE}"), std::string::npos);
  EXPECT_EQ(script.find("P_KE"), std::string::npos);
  EXPECT_NE(script.find("energy (TJ)"), std::string::npos);  // Saturn V: 1.4e13 J
}

TEST(Report, EachPlotRendersAsSvg) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  const std::string dir = flight_folder("configs/rabcc.yaml", "plots_rabcc");
  const auto plots = problems::mission_plots(problems::read_json_file(dir + "/summary.json"),
                                             problems::read_csv(dir + "/trajectory.csv"));
  const std::vector<std::string> made = problems::render_plots(dir, "svg.gp", plots, problems::PlotFormat::svg);
  ASSERT_EQ(made.size(), plots.size());
  for (const auto& svg : made) EXPECT_NE(ascentopt::testing::read_text(svg).find("<svg"), std::string::npos) << svg;
}

}  // namespace
