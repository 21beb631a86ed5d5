// The ascentopt binary end to end: exit codes 0 (success), 1 (mission
// failure), 2 (bad input or usage), and the files it writes.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <algorithm>
#include <sys/wait.h>

#include "tests/support/test_paths.hpp"

namespace {
using namespace ascentopt::testing;

std::string temp_dir(const std::string& tag) {
  const auto dir = ascentopt::testing::scratch_path(tag);
  return dir.string();
}

TEST(Cli, HelpListsSubcommands) {
  const CommandResult r = run("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("simulate"), std::string::npos);
}

TEST(Cli, VersionAndUnknownSubcommands) {
  const CommandResult v = run("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.output.find("ascentopt 0."), std::string::npos) << v.output;
  const CommandResult slip = run("simulat " + source_path("configs/delta2.yaml"));
  EXPECT_EQ(slip.code, 2);
  EXPECT_NE(slip.output.find("unknown subcommand 'simulat' (did you mean 'simulate'?)"), std::string::npos) << slip.output;
  const CommandResult far = run("frobnicate");
  EXPECT_EQ(far.code, 2);
  EXPECT_NE(far.output.find("unknown subcommand 'frobnicate'; the subcommands are simulate,"), std::string::npos)
      << far.output;
}

TEST(Cli, UsageErrorExitsTwo) {
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("simulate").code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
}

TEST(Cli, SimulateWritesSummaryAndTrajectory) {
  const std::string dir = temp_dir("ok");
  const CommandResult r = run("simulate " + source_path("configs/delta2.yaml") + " --out " + dir);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("reached the 189000 m circular orbit"), std::string::npos) << r.output;
  std::ifstream in(dir + "/summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_TRUE(j["orbit"]["reached"].get<bool>());
  EXPECT_GT(j["final_mass_kg"].get<double>(), 2032.1);
  EXPECT_TRUE(std::filesystem::exists(dir + "/trajectory.csv"));
  std::filesystem::remove_all(dir);
}

// The globe model's file: simulate writes the site, plane and orbit plane;
// optimize flies the globe NLP into the same inclination and writes its
// launch azimuth beside the re-flight's globe block.
TEST(Cli, TheGlobeFileSimulatesAndOptimizes) {
  const std::string dir = temp_dir("globe");
  const std::string cfg = source_path("configs/delta2_cape.yaml");
  const CommandResult r = run("simulate " + cfg + " --out " + dir);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("orbit inclination 28.700 deg"), std::string::npos) << r.output;
  std::ifstream in(dir + "/summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_NEAR(j["globe"]["inclination_deg"].get<double>(), 28.7, 1e-6);
  EXPECT_NEAR(j["globe"]["earth_rotation_speed_m_s"].get<double>(), 7.292115e-5 * 6378137.0 * std::cos(28.45 * M_PI / 180), 1e-6);
  EXPECT_TRUE(j["energy"].contains("rotating_air_work_J"));
  std::ifstream csv(dir + "/trajectory.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_NE(header.find(",inertial_speed_m_s,latitude_deg,longitude_deg,heading_deg"), std::string::npos) << header;
  const CommandResult o = run("optimize " + cfg + " --out " + dir + "/opt");
  EXPECT_EQ(o.code, 0) << o.output;
  EXPECT_NE(o.output.find("orbit inclination 28.70000 deg (target 28.70000 deg)"), std::string::npos) << o.output;
  std::ifstream oin(dir + "/opt/summary.json");
  const nlohmann::json oj = nlohmann::json::parse(oin);
  EXPECT_TRUE(oj["optimal"].get<bool>());
  EXPECT_GT(oj["mass_in_orbit_kg"].get<double>(), oj["hand_tuned_final_mass_kg"].get<double>());
  EXPECT_NEAR(oj["globe_optimum"]["inclination_deg"].get<double>(), 28.7, 1e-6);
  // The re-flight of the optimal controls, in the optimum's launch plane.
  EXPECT_NEAR(oj["globe"]["launch_azimuth_deg"].get<double>(), oj["globe_optimum"]["launch_azimuth_deg"].get<double>(), 1e-12);
  EXPECT_NEAR(oj["globe"]["inclination_deg"].get<double>(), 28.7, 1e-3);
  std::ifstream ocsv(dir + "/opt/trajectory.csv");
  std::getline(ocsv, header);
  EXPECT_NE(header.find(",latitude_deg,longitude_deg,heading_deg"), std::string::npos) << header;
  std::ifstream sol(dir + "/opt/solution.json");
  const nlohmann::json sj = nlohmann::json::parse(sol);
  EXPECT_EQ(sj["site"], nlohmann::json({"latitude_rad", "heading_from_east_rad"}));
  EXPECT_EQ(sj["phases"][0]["site"].size(), sj["phases"][0]["tau"].size());
  // A planar mission refuses the globe solution as its warm start.
  const CommandResult w = run("optimize " + source_path("configs/delta2.yaml") + " --warm " + dir + "/opt");
  EXPECT_EQ(w.code, 2) << w.output;
  EXPECT_NE(w.output.find("globe-model solution"), std::string::npos) << w.output;
  std::filesystem::remove_all(dir);
}

TEST(Cli, BadConfigExitsTwoWithKeyPath) {
  const std::string dir = temp_dir("bad");
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/bad.yaml") << "name: x\ntarget: {orbital_altitude_m: -5}\n";
  const CommandResult r = run("simulate " + dir + "/bad.yaml --out " + dir + "/out");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("target.orbital_altitude_m"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(":2:"), std::string::npos) << r.output;  // the line
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/summary.json"));
  std::filesystem::remove_all(dir);
}

TEST(Cli, WarmAndFromTunedAreForThesisMissionsOnly) {
  // A benchmark or launch3d file has no hand-tuned flight to tune and no
  // solution.json layout of the thesis ascent: the flags are a usage error
  // naming the root kind and its line, not silently ignored.
  for (const std::string config : {"configs/goddard.yaml", "configs/delta3_betts.yaml"}) {
    for (const std::string& flag : {"--warm " + temp_dir("warm_unused"), std::string("--from-tuned")}) {
      const CommandResult r = run("optimize " + source_path(config) + " " + flag);
      EXPECT_EQ(r.code, 2) << config << " " << flag << r.output;
      EXPECT_NE(r.output.find("kind"), std::string::npos) << r.output;
      EXPECT_NE(r.output.find("apply to thesis missions"), std::string::npos) << r.output;
    }
  }
}

TEST(Cli, AFileOfAnotherKindNamesTheCommandThatRunsIt) {
  // One error at the root `kind` (exit 2), not one per section the loader misses.
  struct Case {
    std::string command, config, expect;
  };
  for (const Case& c : {Case{"simulate", "configs/goddard.yaml", "a benchmark of kind goddard"},
                        Case{"tune", "configs/delta3_betts.yaml", "kind launch3d"},
                        Case{"compare", "configs/ssto.yaml", "a benchmark of kind ssto"},
                        Case{"simulate", "configs/power_limited_eq1.yaml", "kind power_limited"},
                        Case{"optimize", "configs/power_limited_eq1.yaml", "ascentopt powerlimited"},
                        Case{"powerlimited", "configs/delta2.yaml", "ascentopt simulate, optimize, tune or compare"}}) {
    const CommandResult r = run(c.command + " " + source_path(c.config));
    EXPECT_EQ(r.code, 2) << c.command << " " << c.config << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("kind"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("missing"), std::string::npos) << r.output;  // not the sections it lacks
  }
}

TEST(Cli, AnUnknownKindListsTheKindsTheCommandReads) {
  const std::string dir = temp_dir("unknown_kind");
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/rover.yaml") << "name: x\nkind: rover\n";
  const CommandResult r = run("optimize " + dir + "/rover.yaml");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(":2:"), std::string::npos) << r.output;  // the kind's line
  for (const char* kind : {"launch", "launch3d", "goddard", "orbit_raising", "ssto"})
    EXPECT_NE(r.output.find(kind), std::string::npos) << kind << r.output;
  std::filesystem::remove_all(dir);
}

TEST(Cli, AFileIsCheckedWholeWhicheverCommandReadsIt) {
  // A bad value in optimize: or tune: fails simulate too, and every section's
  // problems come together in one report.
  const std::string dir = temp_dir("whole");
  std::filesystem::create_directories(dir);
  std::string text = read_text(source_path("configs/delta2.yaml"));
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"  payload_kg:", "  colour: red\n  payload_kg:"},
                                 {"  mesh_iterations: 3", "  mesh_iterations: not_a_number"},
                                 {"  max_evaluations: 300", "  max_evaluations: -3"}}) {
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  }
  std::ofstream(dir + "/bad.yaml") << text;
  for (const char* command : {"simulate", "optimize", "tune", "compare"}) {
    const CommandResult r = run(std::string(command) + " " + dir + "/bad.yaml");
    EXPECT_EQ(r.code, 2) << command << r.output;
    for (const char* key : {"vehicle.colour", "optimize.mesh_iterations", "tune.max_evaluations"})
      EXPECT_NE(r.output.find(key), std::string::npos) << command << " " << key << r.output;
    EXPECT_EQ(r.output.find("reached"), std::string::npos) << r.output;  // nothing flown
  }
  std::filesystem::remove_all(dir);
}

TEST(Cli, AnUnwritableOutputFolderIsAUsageErrorBeforeAnyWork) {
  for (const char* command : {"simulate", "optimize"}) {
    const CommandResult r = run(std::string(command) + " " + source_path("configs/delta2.yaml") + " --out /proc/ascentopt_nope");
    EXPECT_EQ(r.code, 2) << command << r.output;
    EXPECT_NE(r.output.find("--out /proc/ascentopt_nope"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("mission:"), std::string::npos) << r.output;  // nothing flown or solved
  }
  const CommandResult limits = run("limits --h-prop 1.3e7 --altitude 1e5 --speed 7800 --out /proc/ascentopt_nope");
  EXPECT_EQ(limits.code, 2) << limits.output;
}

TEST(Cli, ARangeErrorSaysTheRangeInWords) {
  const CommandResult r = run("limits --h-prop -5 --altitude 1 --speed 1");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--h-prop: Value -5 must be a positive finite number"), std::string::npos) << r.output;
  EXPECT_LT(r.output.size(), 300u) << r.output;  // not CLI11's 309-digit upper bound
  const CommandResult word = run("limits --h-prop 1e7 --altitude high --speed 1");
  EXPECT_EQ(word.code, 2) << word.output;
  EXPECT_NE(word.output.find("--altitude: Value high is not a number"), std::string::npos) << word.output;
}

TEST(Cli, LimitsPrintsTheSstoMinimumAndWritesTheBreakdown) {
  // Thesis 3.4: H2-O2 rocket (H = 1.34e7 J/kg) to 300 km at 7900 m/s needs at
  // least lambda_P = 0.7411 (thesis_data.yaml ssto_limit).
  const std::string dir = temp_dir("limits");
  const CommandResult r = run("limits --h-prop 1.34e7 --altitude 300000 --speed 7900 --out " + dir);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("0.7411"), std::string::npos) << r.output;
  std::ifstream in(dir + "/lambda_breakdown.csv");
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(header, "lambda_P,lambda_P_KE,lambda_P_PE,lambda_P_LOSS");
  EXPECT_EQ(first.substr(0, 6), "0.7411");  // the first row is the minimum, where LOSS = 0
  EXPECT_NE(first.find(",0.000000"), std::string::npos) << first;
  EXPECT_EQ(run("limits --h-prop -1 --altitude 300000 --speed 7900").code, 2);
  std::filesystem::remove_all(dir);
}

TEST(Cli, InterruptedOptimizeKeepsTheBestPointAndWholeFiles) {
  // Ctrl-C during optimize stops the solve at its next iteration, writes the
  // best point and exits 1; the files are whole (written to a temporary and
  // renamed). The interrupt is the real SIGINT and handler, sent by the
  // process itself at Ipopt iteration 5 (ASCENTOPT_INTERRUPT_AT_ITERATION),
  // so the test does not depend on the machine's speed.
  const std::string dir = temp_dir("sigint");
  std::filesystem::create_directories(dir);
  const std::string cmd = "ASCENTOPT_INTERRUPT_AT_ITERATION=5 " + binary_path() + " optimize " +
                          source_path("configs/delta2.yaml") + " --out " + dir + "/out > " + dir + "/log.txt 2>&1";
  const int status = std::system(cmd.c_str());
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream log(dir + "/log.txt");
  const std::string output((std::istreambuf_iterator<char>(log)), {});
  ASSERT_EQ(code, 1) << output;
  EXPECT_NE(output.find("user requested stop"), std::string::npos) << output;
  std::ifstream s(dir + "/out/summary.json");
  const nlohmann::json j = nlohmann::json::parse(s);  // throws on a truncated file
  EXPECT_EQ(j["solver"]["status"].get<std::string>(), "user requested stop");
  EXPECT_EQ(j["solver"]["iterations"].get<int>(), 5);
  std::ifstream solution_file(dir + "/out/solution.json");
  const nlohmann::json solution = nlohmann::json::parse(solution_file);
  EXPECT_FALSE(solution["phases"].empty());
  // trajectory.csv whole: a header, rows of the header's width, a final newline.
  std::ifstream csv_file(dir + "/out/trajectory.csv");
  const std::string csv((std::istreambuf_iterator<char>(csv_file)), {});
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');
  std::istringstream lines(csv);
  std::string header, line;
  std::getline(lines, header);
  const auto columns = std::count(header.begin(), header.end(), ',');
  int rows = 0;
  while (std::getline(lines, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), columns) << "row " << rows;
    ++rows;
  }
  EXPECT_GT(rows, 10);
  for (const auto& entry : std::filesystem::directory_iterator(dir + "/out"))
    EXPECT_NE(entry.path().extension(), ".tmp") << entry.path();
  // A stopped solve has no optimum: no number is printed as "optimal".
  EXPECT_EQ(output.find("optimal "), std::string::npos) << output;
  EXPECT_NE(output.find("no optimum: Ipopt stopped with \"user requested stop\""), std::string::npos) << output;
  EXPECT_FALSE(j["optimal"].get<bool>());
}

TEST(Cli, AnUnconvergedSolvePrintsNoOptimum) {
  // Ipopt stopped by its iteration limit: exit 1, the last iterate reported
  // as such, summary.json "optimal": false.
  std::string text = read_text(source_path("configs/delta2.yaml"));
  const std::string key = "  mesh_iterations: 3\n";
  const auto at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, key.size(), "  mesh_iterations: 1\n  ipopt: {max_iter: 3}\n");
  const std::string dir = temp_dir("unconverged");
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/m.yaml") << text;
  const CommandResult r = run("optimize " + dir + "/m.yaml --out " + dir + "/out");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_EQ(r.output.find("optimal "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no optimum: Ipopt stopped with \"maximum iterations exceeded\""), std::string::npos)
      << r.output;
  std::ifstream s(dir + "/out/summary.json");
  EXPECT_FALSE(nlohmann::json::parse(s)["optimal"].get<bool>());
}

TEST(Cli, MissionFailureExitsOneWithAdvice) {
  const std::string dir = temp_dir("fail");
  std::filesystem::create_directories(dir);
  std::ifstream in(source_path("configs/delta2.yaml"));
  std::string text((std::istreambuf_iterator<char>(in)), {});
  text.replace(text.find("launch_angle_deg: 89.983"), 24, "launch_angle_deg: 80.000");
  // Without its tune: section (the last), whose range for the launch angle
  // no longer holds the file's value: the file is checked whole.
  text.erase(text.find("\ntune:") + 1);
  std::ofstream(dir + "/fail.yaml") << text;
  const CommandResult r = run("simulate " + dir + "/fail.yaml --out " + dir + "/out");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("advice"), std::string::npos) << r.output;
  std::ifstream s(dir + "/out/summary.json");
  const nlohmann::json j = nlohmann::json::parse(s);
  EXPECT_FALSE(j["orbit"]["reached"].get<bool>());
  EXPECT_FALSE(j["failure"]["reason"].get<std::string>().empty());
  std::filesystem::remove_all(dir);
}

}  // namespace
