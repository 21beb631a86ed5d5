// The HTML report of a run folder (problems/common/html_report.hpp): what it
// shows is the folder's numbers, it is self-contained, and a folder it cannot
// read is a ReportInputError naming the file.
#include "problems/common/html_report.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <set>

#include "core/simulate.hpp"
#include "problems/ascent/mission_config.hpp"
#include "problems/common/outputs.hpp"
#include "problems/common/report.hpp"
#include "tests/support/test_paths.hpp"

namespace {
using namespace ascentopt;
namespace fs = std::filesystem;

bool gnuplot_available() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

std::string flight_folder(const std::string& config, const std::string& tag) {
  const std::string dir = ascentopt::testing::scratch_path(tag).string();
  fs::create_directories(dir);
  const problems::LoadedMission loaded = problems::load_mission(ascentopt::testing::source_path(config));
  const core::SimulationResult r = core::simulate(loaded.mission);
  problems::write_file_atomically(dir + "/trajectory.csv", problems::trajectory_csv(r));
  problems::write_file_atomically(dir + "/summary.json", problems::summary_json(loaded.mission, r).dump(2) + "\n");
  return dir;
}

std::set<std::string> listing(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

// The table row that a row-header cell starts.
std::string row_of(const std::string& html, const std::string& header) {
  const auto at = html.find("<th scope=\"row\">" + problems::html_escape(header) + "</th>");
  if (at == std::string::npos) return "";
  return html.substr(at, html.find("</tr>", at) - at);
}

TEST(HtmlReport, Base64MatchesRfc4648) {
  // RFC 4648 section 10 test vectors.
  EXPECT_EQ(problems::base64(""), "");
  EXPECT_EQ(problems::base64("f"), "Zg==");
  EXPECT_EQ(problems::base64("fo"), "Zm8=");
  EXPECT_EQ(problems::base64("foo"), "Zm9v");
  EXPECT_EQ(problems::base64("foob"), "Zm9vYg==");
  EXPECT_EQ(problems::base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(problems::base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(problems::base64(std::string("\xff\x00\x80", 3)), "/wCA");
}

TEST(HtmlReport, EscapesMarkup) {
  EXPECT_EQ(problems::html_escape("<a href=\"x\">R&D's</a>"), "&lt;a href=&quot;x&quot;&gt;R&amp;D&#39;s&lt;/a&gt;");
}

TEST(HtmlReport, ThesisFiguresAreTheTestDataFigures) {
  // The report's own copy of the thesis's figures against tests/data.
  const YAML::Node data = YAML::LoadFile(ascentopt::testing::test_data_path("thesis_data.yaml"));
  const auto delta = problems::thesis_reference("Delta II (thesis Table 5.6, Appendix D deck)");
  ASSERT_TRUE(delta);
  ASSERT_EQ(delta->mass_fractions.size(), 2u);
  EXPECT_DOUBLE_EQ(delta->mass_fractions[0].value, data["delta_ii_reported"]["structural_fraction"].as<double>());
  EXPECT_DOUBLE_EQ(delta->mass_fractions[1].value, data["delta_ii_reported"]["propellant_fraction"].as<double>());
  const auto rabcc = problems::thesis_reference("RABCC (thesis Table 5.7)");
  ASSERT_TRUE(rabcc);
  EXPECT_DOUBLE_EQ(rabcc->mass_fractions[0].value, data["rabcc_reported"]["structural_fraction"].as<double>());
  EXPECT_DOUBLE_EQ(rabcc->mass_fractions[1].value, data["rabcc_reported"]["propellant_fraction"].as<double>());
  const auto apollo = problems::thesis_reference("Apollo 11 (Saturn V, thesis Table 5.1)");
  ASSERT_TRUE(apollo);
  ASSERT_EQ(apollo->lost_work_eq81.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_DOUBLE_EQ(apollo->lost_work_eq81[i].value, data["lost_work_eq81"]["table_5_4"][i]["LW"].as<double>());
  EXPECT_FALSE(problems::thesis_reference("Delta II, 20 % lighter payload"));
}

// A globe-model flight shows its site, azimuth and orbit inclination from
// summary.json's `globe` block; a planar flight has no such rows.
TEST(HtmlReport, GlobeFlightShowsItsSiteAndOrbitPlane) {
  const std::string dir = flight_folder("configs/apollo11_cape.yaml", "report_cape");
  const nlohmann::json s = problems::read_json_file(dir + "/summary.json");
  const std::string html = problems::html_report(dir, "test").html;
  EXPECT_NE(row_of(html, "launch site (globe model)").find("28.608 deg, -80.604 deg; azimuth 72.000 deg"), std::string::npos)
      << row_of(html, "launch site (globe model)");
  EXPECT_NE(row_of(html, "orbit inclination").find(fmt::format("{:.3f} deg", s["globe"]["inclination_deg"].get<double>())),
            std::string::npos)
      << row_of(html, "orbit inclination");
  EXPECT_NE(row_of(html, "the site's rotation").find("408."), std::string::npos) << row_of(html, "the site's rotation");
  const std::string planar = problems::html_report(flight_folder("configs/delta2.yaml", "report_planar"), "test").html;
  EXPECT_EQ(row_of(planar, "launch site (globe model)"), "");
}

TEST(HtmlReport, FlightPageShowsTheFoldersNumbersAndIsSelfContained) {
  const std::string dir = flight_folder("configs/delta2.yaml", "report_delta2");
  const nlohmann::json s = problems::read_json_file(dir + "/summary.json");
  const auto before = listing(dir);
  const problems::HtmlReport r = problems::html_report(dir, "test");
  EXPECT_EQ(listing(dir), before) << "the report only reads the run folder";
  EXPECT_EQ(problems::run_folder_kind(dir), problems::RunFolderKind::flight);
  const std::string& html = r.html;
  for (const char* id : {"summary", "events", "lambda", "thesis", "energy", "losses", "delta_v", "stages"})
    EXPECT_NE(html.find(fmt::format("<table id=\"{}\">", id)), std::string::npos) << id;
  EXPECT_EQ(html.find("id=\"solver\""), std::string::npos);  // a simulation has no solver block
  EXPECT_NE(row_of(html, "mass in orbit").find(fmt::format("{:.2f} kg", s["final_mass_kg"].get<double>())), std::string::npos)
      << row_of(html, "mass in orbit");
  EXPECT_NE(row_of(html, "λ_P,LOSS: propellant lost to irreversibilities")
                .find(fmt::format("{:.5f}", s["lambda"]["P_LOSS"].get<double>())),
            std::string::npos);
  EXPECT_NE(row_of(html, "structural fraction").find("0.082"), std::string::npos);  // the thesis's Fig 5.16 figure beside it
  EXPECT_NE(row_of(html, "drag loss").find(fmt::format("{:.1f}", s["delta_v_m_s"]["drag"].get<double>())), std::string::npos);
  for (const auto& e : s["events"])
    EXPECT_NE(html.find("<th scope=\"row\">" + problems::html_escape(e["name"].get<std::string>()) + "</th>"), std::string::npos);
  // Offline: nothing to fetch, nothing to run.
  for (const char* remote : {"http://", "https://", "<script", "<link", "src=\"file:", "<iframe"})
    EXPECT_EQ(html.find(remote), std::string::npos) << remote;
  if (!gnuplot_available()) return;
  EXPECT_EQ(r.figures, 18);
  EXPECT_TRUE(r.plotted);
  int images = 0;
  const std::string prefix = "src=\"data:image/svg+xml;base64,";
  for (auto at = html.find(prefix); at != std::string::npos; at = html.find(prefix, at + 1)) {
    const auto start = at + prefix.size(), end = html.find('"', start);
    const std::string data = html.substr(start, end - start);
    EXPECT_EQ(data.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/="), std::string::npos);
    EXPECT_EQ(data.size() % 4, 0u);
    EXPECT_EQ(data.substr(0, 8), problems::base64("<?xml ve").substr(0, 8));  // an SVG document
    ++images;
  }
  EXPECT_EQ(images, 18);
}

TEST(HtmlReport, AnOptimumShowsItsSolverAndTheHandTunedFigure) {
  const std::string dir = flight_folder("configs/apollo11.yaml", "report_optimum");
  nlohmann::json s = problems::read_json_file(dir + "/summary.json");
  s["hand_tuned_final_mass_kg"] = s["final_mass_kg"].get<double>() - 100.0;
  s["solver"] = {{"status", "success"}, {"iterations", 13}, {"intervals", {5, 40}}};
  problems::write_file_atomically(dir + "/summary.json", s.dump(2));
  const std::string html = problems::html_report(dir, "test").html;
  EXPECT_NE(html.find("optimize: the Ipopt optimum"), std::string::npos);
  EXPECT_NE(row_of(html, "hand-tuned mass in orbit (the same file)").find("(optimum +100.00 kg)"), std::string::npos);
  EXPECT_NE(row_of(html, "intervals").find("5, 40"), std::string::npos);
  EXPECT_NE(html.find("<table id=\"thesis_eq81\">"), std::string::npos);  // Table 5.4 beside the Saturn V stages
}

TEST(HtmlReport, ATuneFolderShowsTheTunedParametersAndTheSearch) {
  // `tune --out` writes summary.json (the tuned flight plus `tuned`) and
  // tune_history.csv, no trajectory.csv.
  const std::string dir = flight_folder("configs/delta2.yaml", "report_tune");
  nlohmann::json s = problems::read_json_file(dir + "/summary.json");
  s["tuned"] = {{"guidance.launch_angle_deg", 89.98}};
  s["algorithm"] = "sbplx";
  s["evaluations"] = 3;
  s["hand_tuned_final_mass_kg"] = s["final_mass_kg"].get<double>() - 41.5;
  problems::write_file_atomically(dir + "/summary.json", s.dump());
  fs::remove(dir + "/trajectory.csv");
  problems::write_file_atomically(dir + "/tune_history.csv",
                                  "evaluation,time_s,objective_kg,feasible,reason\n1,0.1,3800,1,\"\"\n2,0.2,-1,0,\"fell\"\n"
                                  "3,0.3,3841.5,1,\"\"\n");
  const problems::HtmlReport r = problems::html_report(dir, "test");
  EXPECT_NE(r.html.find("tune: the hand-tuned guidance with its constants searched by NLopt"), std::string::npos);
  EXPECT_NE(row_of(r.html, "guidance.launch_angle_deg").find("89.98"), std::string::npos);
  EXPECT_NE(row_of(r.html, "hand-tuned mass in orbit (the same file)").find("(tuned +41.50 kg)"), std::string::npos);
  if (gnuplot_available()) {
    EXPECT_EQ(r.figures, 1);
  }
}

TEST(HtmlReport, ComparisonAndOptimumFolders) {
  const std::string dir = ascentopt::testing::scratch_path("report_comparison").string();
  fs::create_directories(dir);
  const nlohmann::json c = {{"mission", "m & n"},
                            {"hand_tuned", {{"reached_orbit", true}, {"final_mass_kg", 100.0}, {"lambda", {{"PL", 0.25}}}}},
                            {"tuned", {{"reached_orbit", true}, {"final_mass_kg", 120.0}}},
                            {"optimal", {{"error", "no NLP for air-breathing legs"}, {"final_mass_kg", nullptr}}}};
  problems::write_file_atomically(dir + "/comparison.json", c.dump());
  EXPECT_EQ(problems::run_folder_kind(dir), problems::RunFolderKind::comparison);
  const std::string html = problems::html_report(dir, "test").html;
  EXPECT_NE(html.find("<title>m &amp; n</title>"), std::string::npos);
  const std::string mass = row_of(html, "mass in orbit");
  EXPECT_NE(mass.find("<td>100.00 kg</td><td>120.00 kg</td><td>—</td>"), std::string::npos) << mass;
  EXPECT_NE(row_of(html, "λ_PL").find("0.25000"), std::string::npos);
  EXPECT_NE(html.find("No optimum: no NLP for air-breathing legs"), std::string::npos);
  EXPECT_NE(html.find("no overlays"), std::string::npos);

  const std::string bench = ascentopt::testing::scratch_path("report_benchmark").string();
  fs::create_directories(bench);
  problems::write_file_atomically(bench + "/summary.json",
                                  R"({"kind": "goddard", "name": "goddard", "objective": 1.0128, "solver": {"status": "success"}})");
  problems::write_file_atomically(bench + "/trajectory.csv", "t,h,v\n0,1,0\n0.1,1.01,0.1\n0.2,1.0128,0\n");
  EXPECT_EQ(problems::run_folder_kind(bench), problems::RunFolderKind::optimum);
  const problems::HtmlReport b = problems::html_report(bench, "test");
  EXPECT_NE(row_of(b.html, "objective").find("1.0128"), std::string::npos);
  EXPECT_NE(row_of(b.html, "status").find("success"), std::string::npos);
  if (gnuplot_available()) {
    EXPECT_EQ(b.figures, 2);  // h and v against t
  }
}

TEST(HtmlReport, FoldersItCannotReadAreErrorsNamingTheFile) {
  using problems::ReportInputError;
  EXPECT_THROW((void)problems::html_report("/nonexistent/run", "test"), ReportInputError);
  const std::string empty = ascentopt::testing::scratch_path("report_empty").string();
  fs::create_directories(empty);
  try {
    (void)problems::html_report(empty, "test");
    FAIL();
  } catch (const ReportInputError& e) {
    EXPECT_NE(std::string(e.what()).find("no summary.json or comparison.json"), std::string::npos) << e.what();
  }
  problems::write_file_atomically(empty + "/summary.json", "{\"events\": [");
  try {
    (void)problems::html_report(empty, "test");
    FAIL();
  } catch (const ReportInputError& e) {
    EXPECT_NE(std::string(e.what()).find(empty + "/summary.json: not valid JSON"), std::string::npos) << e.what();
  }
  // A flight summary whose trajectory lost a column.
  const std::string dir = flight_folder("configs/delta2.yaml", "report_truncated");
  const std::string csv = ascentopt::testing::read_text(dir + "/trajectory.csv");
  problems::write_file_atomically(dir + "/trajectory.csv", "time_s,altitude_m\n0,0\n");
  try {
    (void)problems::html_report(dir, "test");
    FAIL();
  } catch (const ReportInputError& e) {
    EXPECT_NE(std::string(e.what()).find("trajectory.csv: no column"), std::string::npos) << e.what();
  }
  // A summary that is JSON but not ascentopt's.
  problems::write_file_atomically(dir + "/trajectory.csv", csv);
  problems::write_file_atomically(dir + "/summary.json",
                                  R"({"events": [], "energy": {}, "lambda_velocity_change": {}})");
  EXPECT_THROW((void)problems::html_report(dir, "test"), ReportInputError);
}

}  // namespace
