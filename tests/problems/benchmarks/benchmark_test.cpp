// Benchmark files (problems/benchmarks/benchmark.hpp) through the CLI:
// `ascentopt optimize` on configs/goddard.yaml, orbit_raising.yaml and
// ssto.yaml against the published optima (COPS 10, Bryson and Ho, Longuski et al.),
// the result files, and bad files (exit 2 naming the key path and line).
#include "problems/benchmarks/benchmark.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "problems/benchmarks/ocp_benchmark.hpp"
#include "problems/benchmarks/ssto.hpp"
#include "problems/common/config_reader.hpp"
#include "tests/support/test_paths.hpp"

namespace {
using namespace ascentopt;
using ascentopt::testing::run;
using ascentopt::testing::source_path;

std::string temp_dir(const std::string& name) {
  const auto d = ascentopt::testing::scratch_path(name);
  std::filesystem::create_directories(d);
  return d.string();
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::string write_file(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string p = dir + "/" + name;
  std::ofstream(p) << text;
  return p;
}

TEST(BenchmarkCli, GoddardMaximumAltitude) {
  // h_f within 1e-4 of the published 1.01283 (Hermite-Simpson, 200 intervals:
  // its discretisation error, 1e-5, is well inside).
  const std::string out = temp_dir("goddard");
  const auto r = run("optimize " + source_path("configs/goddard.yaml") + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = read_json(out + "/summary.json");
  std::printf("Goddard h_f = %.8f, %d iterations\n", j["objective"].get<double>(), j["solver"]["iterations"].get<int>());
  EXPECT_NEAR(j["objective"].get<double>(), 1.01283, 1e-4);
  EXPECT_EQ(j["objective_name"], "h_f");
  EXPECT_EQ(j["solver"]["status"], "success");
  EXPECT_EQ(j["solver"]["nodes"], 401);  // 200 Hermite-Simpson intervals: nodes and midpoints
  for (const char* k : {"iterations", "wall_s", "eval_s", "max_violation", "mesh_iterations", "nodes"})
    EXPECT_TRUE(j["solver"].contains(k)) << k;
  EXPECT_LT(j["solver"]["max_violation"].get<double>(), 1e-6);
  // trajectory.csv: a header and one row per collocation point; the mass ends at 0.6.
  std::ifstream csv(out + "/trajectory.csv");
  std::string header, line, last;
  std::getline(csv, header);
  EXPECT_EQ(header, "t,h,v,m,thrust");
  int rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, 401);
  double t, h, v, m;
  ASSERT_EQ(std::sscanf(last.c_str(), "%lf,%lf,%lf,%lf", &t, &h, &v, &m), 4);
  EXPECT_NEAR(m, 0.6, 1e-8);
  EXPECT_NEAR(h, j["objective"].get<double>(), 1e-10);  // the CSV keeps 12 significant digits
}

TEST(BenchmarkCli, OrbitRaisingMaximumRadius) {
  // r_f within 1e-5 of 1.5252777 (Bryson and Ho), about the published digits.
  const std::string out = temp_dir("orbit_raising");
  const auto r = run("optimize " + source_path("configs/orbit_raising.yaml") + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = read_json(out + "/summary.json");
  EXPECT_NEAR(j["objective"].get<double>(), 1.5252777, 1e-5);
  EXPECT_EQ(j["objective_name"], "r_f");
}

TEST(BenchmarkCli, SstoMinimumTime) {
  // Longuski et al.: t_f about 143 s (1 s: the published precision); the
  // config refines 50 -> 200 intervals.
  const std::string out = temp_dir("ssto");
  const auto r = run("optimize " + source_path("configs/ssto.yaml") + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = read_json(out + "/summary.json");
  EXPECT_NEAR(j["objective"].get<double>(), 143.0, 1.0);
  EXPECT_EQ(j["objective_name"], "t_f");
  EXPECT_GT(j["solver"]["mesh_iterations"].get<int>(), 1);
  // The mass runs down to ~1 t by t_f (2.1 MN: ~170 g at the end), so the
  // interval error stays above 1e-6 on these meshes, and the summary says so.
  EXPECT_FALSE(j["solver"]["mesh_converged"].get<bool>());
  EXPECT_GT(j["solver"]["max_defect_error"].get<double>(), j["solver"]["mesh_tolerance"].get<double>());
  // The terminal conditions hold at the last point.
  EXPECT_NEAR(j["final_point"]["y_m"].get<double>(), 185000.0, 1e-3);
  EXPECT_NEAR(j["final_point"]["vx_m_s"].get<double>(), 7796.6961, 1e-4);
  EXPECT_NEAR(j["final_point"]["vy_m_s"].get<double>(), 0.0, 1e-4);
}

TEST(BenchmarkCli, SstoVacuumSwitch) {
  // vacuum: true drops the drag: the same target is reached sooner (measured
  // 143.351 s against 143.580 s with drag on the same 50 -> 200 meshes;
  // benchmark_ocp_test checks the linear-tangent law itself).
  const std::string dir = temp_dir("ssto_vacuum");
  std::ifstream in(source_path("configs/ssto.yaml"));
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::size_t at = yaml.find("  vacuum: false");
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, 15, "  vacuum: true");
  const auto r = run("optimize " + write_file(dir, "vacuum.yaml", yaml) + " --out " + dir + "/out");
  ASSERT_EQ(r.code, 0) << r.output;
  const double tf = read_json(dir + "/out/summary.json")["objective"].get<double>();
  EXPECT_NEAR(tf, 143.351, 0.01);  // mesh-converged value (400 intervals: 143.3509 s)
}

TEST(BenchmarkCli, NotConvergedExitsOneAndWritesTheLastPoint) {
  const std::string dir = temp_dir("not_converged");
  std::ifstream in(source_path("configs/orbit_raising.yaml"));
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  yaml.replace(yaml.find("    tol: 1.0e-8"), 15, "    tol: 1.0e-8\n    max_iter: 3");
  const std::string cfg = write_file(dir, "short.yaml", yaml);
  const auto r = run("optimize " + cfg + " --out " + dir + "/out");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("maximum iterations exceeded"), std::string::npos) << r.output;
  const nlohmann::json j = read_json(dir + "/out/summary.json");
  EXPECT_EQ(j["solver"]["status"], "maximum iterations exceeded");
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/trajectory.csv"));
}

TEST(BenchmarkCli, BadFilesExitTwoWithKeyPathAndLine) {
  const std::string dir = temp_dir("bad");
  struct Case {
    std::string yaml, expect;
  };
  const std::vector<Case> cases = {
      {"kind: goddard\nconstants:\n  drag_coeficient: 310\n", "bad.yaml:3:3: constants.drag_coeficient: unknown key"},
      {"kind: goddard\nconstants:\n  final_mass: 1.5\n", "bad.yaml:3:15: constants.final_mass"},
      {"kind: orbit_raising\noptimize:\n  intervals: 0\n", "bad.yaml:3:14: optimize.intervals"},
      {"kind: orbit_raising\noptimize:\n  transcription: spline\n", "bad.yaml:3:18: optimize.transcription"},
      {"kind: ssto\noptimize:\n  ipopt:\n    hessian: bfgs\n", "bad.yaml:4:14: optimize.ipopt.hessian"},
      {"kind: ssto\nconstants:\n  thrust_n: 1.0e6\n", "bad.yaml:3:13: constants.thrust_n"},  // does not lift off
      {"kind: ssto\nconstants:\n  vacuum: maybe\n", "bad.yaml:3:11: constants.vacuum"},
      {"kind: ssto\nextra: 1\n", "bad.yaml:2:1: extra: unknown key"},
  };
  for (const Case& c : cases) {
    const std::string cfg = write_file(dir, "bad.yaml", c.yaml);
    const auto r = run("optimize " + cfg);
    EXPECT_EQ(r.code, 2) << c.yaml << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.yaml << r.output;
  }
}

TEST(BenchmarkConfig, LoaderReadsTheConstantsAndTheKind) {
  const problems::BenchmarkConfig c = problems::load_benchmark_config(source_path("configs/ssto.yaml"));
  EXPECT_EQ(c.kind(), "ssto");
  const auto* ssto = dynamic_cast<const problems::OcpBenchmark<problems::SstoModel>*>(c.problem.get());
  ASSERT_NE(ssto, nullptr);
  EXPECT_DOUBLE_EQ(ssto->model().p.initial_mass, 117000.0);
  EXPECT_DOUBLE_EQ(ssto->model().p.target_speed, 7796.6961);
  EXPECT_FALSE(ssto->model().p.vacuum);
  problems::ConfigReader goddard(source_path("configs/goddard.yaml"));
  EXPECT_EQ(problems::file_kind(goddard), "goddard");
  EXPECT_NE(problems::find_benchmark("goddard"), nullptr);
  EXPECT_EQ(problems::find_benchmark("launch3d"), nullptr);
  EXPECT_EQ(problems::find_benchmark("launch"), nullptr);
}

// The registry is what the loader, `optimize`, and the bench suite read: each
// registered kind has a distinct name, a shipped config that loads as that
// kind, and a bench case of its own.
TEST(BenchmarkRegistry, EveryKindLoadsItsShippedConfig) {
  std::set<std::string> kinds;
  ASSERT_FALSE(problems::benchmark_registry().empty());
  for (const problems::BenchmarkDefinition* d : problems::benchmark_registry()) {
    EXPECT_TRUE(kinds.insert(d->kind).second) << d->kind;
    const problems::BenchmarkConfig c = problems::load_benchmark_config(source_path("configs/" + d->config_file));
    EXPECT_EQ(c.definition, d) << d->config_file;
    EXPECT_TRUE(c.reference_objective.has_value()) << d->config_file << ": the bench suite checks against it";
    EXPECT_GT(d->bench_tolerance, 0.0);
    EXPECT_GT(d->default_intervals, 1);
  }
}

TEST(BenchmarkRegistry, AMissionKindIsNotABenchmark) {
  // A benchmark kind in a mission file's place is refused by the loader with
  // the list of kinds.
  const std::string path = ascentopt::testing::scratch_path("not_a_benchmark.yaml").string();
  std::ofstream(path) << "kind: launch3d\n";
  try {
    problems::load_benchmark_config(path);
    FAIL() << "expected a ConfigError";
  } catch (const problems::ConfigError& e) {
    const std::string what = e.what();
    for (const problems::BenchmarkDefinition* d : problems::benchmark_registry())
      EXPECT_NE(what.find(d->kind), std::string::npos) << what;
  }
}

}  // namespace
