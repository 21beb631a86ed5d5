// summary.json and trajectory.csv: the fields docs/config.md documents,
// consistent with the simulation result, written whole.
#include "problems/common/outputs.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "problems/ascent/mission_config.hpp"
#include "tests/support/test_paths.hpp"

namespace {
using namespace ascentopt;

TEST(Summary, HasTheRequiredFieldsAndValues) {
  const core::Mission m = problems::load_mission(ascentopt::testing::source_path("configs/delta2.yaml")).mission;
  const core::SimulationResult r = core::simulate(m);
  const nlohmann::json j = problems::summary_json(m, r);
  for (const char* key : {"final_mass_kg", "payload_mass_kg", "orbit", "burnout", "max_dynamic_pressure_pa",
                          "max_axial_accel_g", "events"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["final_mass_kg"].get<double>(), r.final_mass);
  EXPECT_EQ(j["orbit"]["target_altitude_m"].get<double>(), 189000.0);
  EXPECT_TRUE(j["orbit"]["reached"].get<bool>());
  EXPECT_EQ(j["orbit"]["circularisation_delta_v_m_s"].get<double>(), r.circularisation_delta_v);
  for (const char* key : {"time_s", "altitude_m", "speed_m_s"}) EXPECT_TRUE(j["burnout"].contains(key)) << key;
  ASSERT_EQ(j["events"].size(), r.events.size());
  for (const auto& e : j["events"])
    for (const char* key : {"name", "time_s", "altitude_m", "speed_m_s"}) EXPECT_TRUE(e.contains(key)) << key;
}

TEST(Trajectory, CsvHasTheColumnsAndOneRowPerSample) {
  const core::Mission m = problems::load_mission(ascentopt::testing::source_path("configs/delta2.yaml")).mission;
  const core::SimulationResult r = core::simulate(m);
  const std::string csv = problems::trajectory_csv(r);
  std::istringstream in(csv);
  std::string header;
  std::getline(in, header);
  for (const char* col : {"time_s", "downrange_m", "altitude_m", "speed_m_s", "flight_path_angle_deg", "body_angle_deg",
                          "angle_of_attack_deg", "mach", "dynamic_pressure_pa", "thrust_n", "lift_n", "drag_n", "mass_kg",
                          "axial_accel_g", "phase"})
    EXPECT_NE(header.find(col), std::string::npos) << col;
  std::size_t rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, r.trajectory.size());
}

TEST(AtomicWrite, ReplacesTheFileByRename) {
  const std::string dir = ascentopt::testing::scratch_path("atomic").string();
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/summary.json";
  problems::write_file_atomically(path, "first");
  struct stat before {};
  ASSERT_EQ(::stat(path.c_str(), &before), 0);
  // A reader that opened the old file keeps reading the old file: the new
  // content arrives as a new inode renamed over the name, never by
  // truncating and rewriting the file a reader (or a crash) could see half of.
  std::ifstream reader(path);
  problems::write_file_atomically(path, "second");
  struct stat after {};
  ASSERT_EQ(::stat(path.c_str(), &after), 0);
  EXPECT_NE(before.st_ino, after.st_ino);
  const std::string old_text((std::istreambuf_iterator<char>(reader)), {});
  EXPECT_EQ(old_text, "first");
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(text, "second");
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

TEST(AtomicWrite, AFailedWriteLeavesTheOldFileWhole) {
  const std::string dir = ascentopt::testing::scratch_path("atomic_fail").string();
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/summary.json";
  problems::write_file_atomically(path, "old and whole");
  // Injected failure: the temporary's name is taken by a folder, so the write
  // cannot start; the old file must be untouched.
  std::filesystem::create_directories(path + ".tmp");
  EXPECT_THROW(problems::write_file_atomically(path, "new"), std::runtime_error);
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(text, "old and whole");
  // A write that fails half-way (a full disk) leaves the old file too.
  if (std::filesystem::exists("/dev/full")) {
    const std::string full = dir + "/full.json";
    problems::write_file_atomically(full, "old");
    std::filesystem::create_symlink("/dev/full", full + ".tmp");
    EXPECT_THROW(problems::write_file_atomically(full, std::string(1 << 20, 'x')), std::runtime_error);
    std::ifstream f(full);
    EXPECT_EQ(std::string((std::istreambuf_iterator<char>(f)), {}), "old");
    EXPECT_FALSE(std::filesystem::is_symlink(full + ".tmp"));  // the failed temporary is removed
  }
  EXPECT_THROW(problems::write_file_atomically("/nonexistent-dir/x/summary.json", "x"), std::runtime_error);
}

}  // namespace
