// app/study_command.hpp (and app/study_mpi.hpp): `ascentopt study`.
// Claims checked: the rows do not depend on how many processes (or MPI
// ranks) ran them, wall time aside; a study killed with SIGKILL and started
// again with the same --out finishes with every case exactly once and the
// rows of an uninterrupted run; Ctrl-C stops with every finished row kept and
// a resume completes it; a folder of another study is refused (exit 2); a
// bad key names the study file's line (exit 2); along a sweep an optimize
// case started from its converged neighbour takes fewer Ipopt iterations
// than the same case cold, and reaches the same optimum.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <memory>
#include <nlohmann/json.hpp>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "problems/study/study.hpp"
#include "tests/support/test_paths.hpp"

namespace {
using namespace ascentopt::testing;
namespace problems = ascentopt::problems;

std::string write_study(const std::string& tag, const std::string& mission, const std::string& body) {
  const std::string path = scratch_path(tag + ".yaml").string();
  std::ofstream(path) << "kind: study\nmission: " << source_path(mission) << "\n" << body;
  return path;
}

std::string monte_carlo(int samples) {
  return "monte_carlo:\n  samples: " + std::to_string(samples) +
         "\n  seed: 3\n  dispersions:\n"
         "    - {key: vehicle.stages.stage1.engine.thrust_n, distribution: normal, sigma: 0.01}\n"
         "    - {key: vehicle.stages.stage2.empty_mass_kg, distribution: normal, sigma: 0.02}\n"
         "    - {key: models.density_scale, distribution: normal, sigma: 0.05}\n";
}

// The rows by case index, the wall-time column left out.
std::map<int, std::vector<std::string>> rows_of(const std::string& dir) {
  std::map<int, std::vector<std::string>> out;
  std::istringstream in(read_text(dir + "/results.csv"));
  std::string line;
  int wall = -1;
  bool header = true;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::string field;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      if (c == ',' && !quoted) {
        f.push_back(field);
        field.clear();
      } else {
        field += c;
      }
    }
    f.push_back(field);
    if (header) {
      for (std::size_t i = 0; i < f.size(); ++i)
        if (f[i] == "wall_s") wall = static_cast<int>(i);
      header = false;
      continue;
    }
    if (wall >= 0) f.erase(f.begin() + wall);
    const int index = std::stoi(f[0]);
    EXPECT_EQ(out.count(index), 0u) << "case " << index << " twice in " << dir;
    out[index] = f;
  }
  return out;
}

std::size_t lines_in(const std::string& path) {
  const std::string t = read_text(path);
  return static_cast<std::size_t>(std::count(t.begin(), t.end(), '\n'));
}

// Starts the binary in the background; returns its pid.
pid_t spawn(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    std::string bin = binary_path();
    argv.push_back(bin.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int null = ::open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    execv(bin.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

bool wait_for_lines(const std::string& path, std::size_t lines, pid_t pid) {
  for (int i = 0; i < 20000; ++i) {
    if (lines_in(path) >= lines) return true;
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return false;  // it finished first
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

TEST(StudyCommand, RowsDoNotDependOnTheNumberOfProcesses) {
  const std::string study = write_study("jobs", "configs/delta2.yaml", "name: Delta II dispersions\n" + monte_carlo(40));
  const std::string serial = scratch_path("jobs_serial").string(), two = scratch_path("jobs_two").string();
  const CommandResult a = run("study " + study + " --out " + serial + " --jobs 1 --no-plots");
  ASSERT_EQ(a.code, 0) << a.output;
  const CommandResult b = run("study " + study + " --out " + two + " --jobs 2 --no-plots");
  ASSERT_EQ(b.code, 0) << b.output;
  const auto ra = rows_of(serial), rb = rows_of(two);
  EXPECT_EQ(ra.size(), 40u);
  EXPECT_EQ(ra, rb);
  // summary.json: the statistics of the rows.
  const auto j = nlohmann::json::parse(read_text(serial + "/summary.json"));
  EXPECT_EQ(j["cases"], 40);
  EXPECT_EQ(j["finished"], 40);
  EXPECT_EQ(j["succeeded"].get<int>() + j["failed"].get<int>(), 40);
  EXPECT_GT(j["outputs"]["mass_in_orbit_kg"]["count"].get<int>(), 0);
  EXPECT_EQ(j["name"], "Delta II dispersions");  // the study file's name:

  // The folder's page: the statistics, the cases and the histogram.
  const CommandResult page = run("report " + serial);
  ASSERT_EQ(page.code, 0) << page.output;
  const std::string html = read_text(serial + "/report.html");
  EXPECT_NE(html.find("Statistics over the cases that succeeded"), std::string::npos);
  EXPECT_NE(html.find("<title>Delta II dispersions</title>"), std::string::npos) << "the study's name: is the page's title";
  EXPECT_NE(html.find("mass_in_orbit_kg"), std::string::npos);
  EXPECT_NE(html.find("data:image/svg+xml;base64,"), std::string::npos) << "no figure on the page";
}

#ifdef ASCENTOPT_TEST_MPIRUN
TEST(StudyCommand, ThreeMpiRanksGiveTheSerialRows) {
  const std::string study = write_study("mpi", "configs/delta2.yaml", monte_carlo(30));
  const std::string serial = scratch_path("mpi_serial").string(), ranks = scratch_path("mpi_ranks").string();
  ASSERT_EQ(run("study " + study + " --out " + serial + " --jobs 1 --no-plots").code, 0);
  // In the sanitizer build: OpenMPI does not free what its dlopen'd
  // components allocate by MPI_Finalize, which LeakSanitizer reports at every
  // rank's exit; leaks are not checked on the ranks (the coordinator, the
  // runner and the cases are, by the --jobs tests above). ASan's other
  // checks stay on.
  const char* asan = std::getenv("ASAN_OPTIONS");
  const std::string asan_saved = asan ? asan : "";
  const std::string options = std::string(asan ? asan : "") + (asan && *asan ? ":" : "") + "detect_leaks=0";
  setenv("ASAN_OPTIONS", options.c_str(), 1);
  const std::string cmd = std::string(ASCENTOPT_TEST_MPIRUN) + " --allow-run-as-root --oversubscribe -x ASAN_OPTIONS -n 3 " +
                          binary_path() + " study " + study + " --out " + ranks + " --no-plots 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  std::string out;
  char buf[4096];
  while (pipe && fgets(buf, sizeof buf, pipe.get())) out += buf;
  const int status = pclose(pipe.release());
  if (asan) setenv("ASAN_OPTIONS", asan_saved.c_str(), 1);
  else unsetenv("ASAN_OPTIONS");
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << out;
  EXPECT_NE(out.find("MPI: 3 ranks"), std::string::npos) << out;
  EXPECT_EQ(rows_of(ranks), rows_of(serial));
}
#endif

TEST(StudyCommand, AKilledStudyResumesWithoutRedoingOrDuplicatingCases) {
  const std::string study = write_study("kill", "configs/delta2.yaml", monte_carlo(400));
  const std::string whole = scratch_path("kill_whole").string(), cut = scratch_path("kill_cut").string();
  ASSERT_EQ(run("study " + study + " --out " + whole + " --jobs 2 --no-plots").code, 0);
  const pid_t pid = spawn({"study", study, "--out", cut, "--jobs", "2", "--no-plots"});
  ASSERT_TRUE(wait_for_lines(cut + "/results.csv", 60, pid)) << "the study ended before it could be killed";
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  const std::size_t kept = lines_in(cut + "/results.csv") - 1;
  ASSERT_LT(kept, 400u);
  const CommandResult again = run("study " + study + " --out " + cut + " --jobs 2 --no-plots");
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find(std::to_string(kept) + " resumed"), std::string::npos) << again.output;
  EXPECT_EQ(rows_of(cut), rows_of(whole));  // every case once, the same rows
  // A finished folder resumes to nothing new.
  const CommandResult third = run("study " + study + " --out " + cut + " --jobs 2 --no-plots");
  EXPECT_NE(third.output.find("0 ran now, 400 resumed"), std::string::npos) << third.output;
}

TEST(StudyCommand, CtrlCKeepsTheFinishedRows) {
  const std::string study = write_study("int", "configs/delta2.yaml", monte_carlo(400));
  const std::string dir = scratch_path("int_dir").string();
  const pid_t pid = spawn({"study", study, "--out", dir, "--jobs", "2", "--no-plots"});
  ASSERT_TRUE(wait_for_lines(dir + "/results.csv", 40, pid));
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const auto j = nlohmann::json::parse(read_text(dir + "/summary.json"));
  EXPECT_TRUE(j["interrupted"].get<bool>());
  const std::size_t kept = rows_of(dir).size();
  EXPECT_EQ(j["finished"].get<std::size_t>(), kept);
  EXPECT_LT(kept, 400u);
  const CommandResult again = run("study " + study + " --out " + dir + " --jobs 2 --no-plots");
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_EQ(rows_of(dir).size(), 400u);
}

TEST(StudyCommand, AWorkerThatDiesFailsItsCaseOnly) {
  // ASCENTOPT_STUDY_ABORT_CASE makes the worker process abort on that case.
  const std::string study = write_study("crash", "configs/delta2.yaml", monte_carlo(12));
  const std::string dir = scratch_path("crash_dir").string(), ref = scratch_path("crash_ref").string();
  ASSERT_EQ(run("study " + study + " --out " + ref + " --jobs 1 --no-plots").code, 0);
  setenv("ASCENTOPT_STUDY_ABORT_CASE", "5", 1);  // popen's shell inherits it
  const CommandResult r = run("study " + study + " --out " + dir + " --jobs 2 --no-plots");
  unsetenv("ASCENTOPT_STUDY_ABORT_CASE");
  ASSERT_EQ(r.code, 0) << r.output;
  auto rows = rows_of(dir), expected = rows_of(ref);
  ASSERT_EQ(rows.size(), 12u);
  const auto& f = rows.at(5);
  EXPECT_NE(std::find(f.begin(), f.end(), "failed"), f.end());
  EXPECT_NE(f.back().find("worker process died: signal 6"), std::string::npos) << f.back();
  rows.erase(5);
  expected.erase(5);
  EXPECT_EQ(rows, expected);  // the replacement worker ran the rest as a serial run does
}

TEST(StudyCommand, AnotherStudysFolderAndBadKeysAreExitTwo) {
  const std::string a = write_study("fa", "configs/delta2.yaml", monte_carlo(3));
  const std::string b = write_study("fb", "configs/delta2.yaml", monte_carlo(4));
  const std::string dir = scratch_path("shared").string();
  ASSERT_EQ(run("study " + a + " --out " + dir + " --no-plots").code, 0);
  const CommandResult other = run("study " + b + " --out " + dir + " --no-plots");
  EXPECT_EQ(other.code, 2) << other.output;
  EXPECT_NE(other.output.find("different study"), std::string::npos) << other.output;
  // A simulate's folder is not overwritten by a study.
  const std::string flight = scratch_path("flight").string();
  ASSERT_EQ(run("simulate " + source_path("configs/delta2.yaml") + " --out " + flight).code, 0);
  const CommandResult over = run("study " + a + " --out " + flight + " --no-plots");
  EXPECT_EQ(over.code, 2) << over.output;
  EXPECT_NE(over.output.find("another command's outputs"), std::string::npos) << over.output;

  const std::string bad = write_study("bad", "configs/delta2.yaml",
                                      "sweep:\n  - {key: vehicle.stages.stage9.fueled_mass_kg, values: [1]}\n");
  const CommandResult r = run("study " + bad + " --out " + scratch_path("bad_out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:4:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("stage9"), std::string::npos) << r.output;
  // The other commands send a study file to `ascentopt study`.
  const CommandResult sim = run("simulate " + a);
  EXPECT_EQ(sim.code, 2);
  EXPECT_NE(sim.output.find("ascentopt study"), std::string::npos) << sim.output;
}

TEST(StudyCommand, ANeighboursSolutionSavesIterations) {
  // Three orbits 25 km apart on the two-stage Delta II: the middle one cold,
  // each side from it; then the same three cold.
  const std::string sweep =
      "command: optimize\nsweep:\n"
      "  - {key: target.orbital_altitude_m, also: [target.burnout_altitude_m], values: [164000, 189000, 214000]}\n";
  const std::string warm = write_study("warm", "configs/delta2_leo.yaml", sweep);
  const std::string cold = write_study("cold", "configs/delta2_leo.yaml", sweep + "continuation: false\n");
  const std::string dw = scratch_path("warm_out").string(), dc = scratch_path("cold_out").string();
  ASSERT_EQ(run("study " + warm + " --out " + dw + " --jobs 2 --no-plots").code, 0);
  ASSERT_EQ(run("study " + cold + " --out " + dc + " --jobs 2 --no-plots").code, 0);
  const auto rw = problems::parse_results(read_text(dw + "/results.csv"), "warm");
  const auto rc = problems::parse_results(read_text(dc + "/results.csv"), "cold");
  const auto& cols = rw.output_columns;
  const auto at = [&](const std::string& n) { return static_cast<std::size_t>(std::find(cols.begin(), cols.end(), n) - cols.begin()); };
  std::map<int, const problems::StudyRow*> w, c;
  for (const auto& r : rw.rows) w[r.index] = &r;
  for (const auto& r : rc.rows) c[r.index] = &r;
  ASSERT_EQ(w.size(), 3u);
  ASSERT_EQ(c.size(), 3u);
  for (int i : {0, 2}) {
    ASSERT_TRUE(w[i]->ok && c[i]->ok) << w[i]->reason << c[i]->reason;
    EXPECT_EQ(w[i]->outputs[at("warm_start")], 1.0);
    EXPECT_EQ(c[i]->outputs[at("warm_start")], 0.0);
    EXPECT_LT(w[i]->outputs[at("iterations")], c[i]->outputs[at("iterations")]) << "case " << i;
    // The same optimum: both within Ipopt's tolerance of it (1e-8 relative
    // on the objective, a few grams on 5.8 t).
    EXPECT_NEAR(w[i]->outputs[at("mass_in_orbit_kg")], c[i]->outputs[at("mass_in_orbit_kg")], 0.05) << "case " << i;
  }
  EXPECT_EQ(w[1]->outputs[at("warm_start")], 0.0);  // the middle starts cold
  // Higher orbits carry less: the payload curve falls.
  EXPECT_GT(w[0]->outputs[at("payload_capability_kg")], w[1]->outputs[at("payload_capability_kg")]);
  EXPECT_GT(w[1]->outputs[at("payload_capability_kg")], w[2]->outputs[at("payload_capability_kg")]);
}

}  // namespace
