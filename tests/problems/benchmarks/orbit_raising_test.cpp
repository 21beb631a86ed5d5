// Bryson and Ho's maximum-radius orbit transfer through its registry entry:
// the published optimum, the terminal rows at the optimum, and the loader's
// own check of the constants.
#include "problems/benchmarks/orbit_raising.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "tests/support/test_paths.hpp"

namespace {
using namespace ascentopt;

TEST(OrbitRaising, PublishedMaximumRadiusAndTerminalRows) {
  // Bryson and Ho: r(t_f) = 1.5252777, within 1e-5 (the published digits).
  const problems::BenchmarkConfig c =
      problems::load_benchmark_config(ascentopt::testing::source_path("configs/orbit_raising.yaml"));
  EXPECT_EQ(c.definition, &problems::orbit_raising_benchmark());
  const problems::BenchmarkResult r = problems::solve_benchmark(c);
  ASSERT_TRUE(r.solver.success) << r.solver.status;
  EXPECT_NEAR(r.objective, 1.5252777, 1e-5);
  // Columns t, r, u, v, m, theta, phi. Terminal rows: u = 0, v = sqrt(1/r),
  // to the solver's tolerance; the mass falls at the constant rate exactly.
  const std::vector<double>& end = r.samples.back();
  ASSERT_EQ(end.size(), 7u);
  EXPECT_NEAR(end[2], 0.0, 1e-8);
  EXPECT_NEAR(end[3], std::sqrt(1.0 / end[1]), 1e-8);
  EXPECT_NEAR(end[4], 1.0 - 0.0749 * 3.32, 1e-9);
}

TEST(OrbitRaising, ABurnBelowTheMassFloorIsRefusedAtItsKey) {
  // The spec keeps m >= 0.1 of the initial mass: mass_rate x duration = 0.996.
  const std::string path = ascentopt::testing::scratch_path("orbit_raising_heavy.yaml").string();
  std::ofstream(path) << "kind: orbit_raising\nconstants:\n  mass_rate: 0.3\n";
  try {
    problems::load_benchmark_config(path);
    FAIL() << "expected a ConfigError";
  } catch (const problems::ConfigError& e) {
    ASSERT_EQ(e.issues().size(), 1u) << e.what();
    EXPECT_EQ(e.issues()[0].key_path, "constants.mass_rate");
    EXPECT_EQ(e.issues()[0].line, 3);
  }
}

}  // namespace
