// The Goddard rocket (COPS 10): its published optimum, and its registry entry
// reading the `constants:` a file changes.
#include "problems/benchmarks/goddard.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "optim/collocation.hpp"
#include "optim/ipopt_solver.hpp"
#include "problems/benchmarks/ocp_benchmark.hpp"
#include "tests/support/test_paths.hpp"

namespace {
using namespace ascentopt;

TEST(Benchmarks, GoddardMaximumAltitude) {
  // COPS 10: optimum about 1.01283 (finer meshes 1.012836); 1e-4, the
  // published digits, with Hermite-Simpson on 200 intervals.
  problems::GoddardModel model;
  optim::Collocation<problems::GoddardModel> nlp(model, problems::goddard_spec(200, optim::Transcription::hermite_simpson));
  nlp.set_guess({0.2}, problems::goddard_guess);
  optim::IpoptOptions opt;
  const optim::SolveResult r = optim::solve_with_ipopt(nlp, opt);
  ASSERT_TRUE(r.success) << r.status;
  const double hf = -r.objective;
  std::printf("Goddard: h_f = %.7f, %d iterations, %.3f s (eval %.3f s)\n", hf, r.iterations, r.wall_seconds, r.eval_seconds);
  EXPECT_NEAR(hf, 1.01283, 1e-4);
  EXPECT_LT(r.max_violation, 1e-6);
}

TEST(Benchmarks, GoddardFileConstantsReachTheModel) {
  // A heavier final mass leaves less propellant: the constants map is the
  // model's, and the optimum falls (1.01283 at 0.6; checked only as lower).
  const std::string path = ascentopt::testing::scratch_path("goddard_heavy.yaml").string();
  std::ofstream(path) << "kind: goddard\nconstants: {final_mass: 0.7, max_thrust: 3.0}\n";
  const problems::BenchmarkConfig c = problems::load_benchmark_config(path);
  const auto* g = dynamic_cast<const problems::OcpBenchmark<problems::GoddardModel>*>(c.problem.get());
  ASSERT_NE(g, nullptr);
  EXPECT_DOUBLE_EQ(g->model().final_mass, 0.7);
  EXPECT_DOUBLE_EQ(g->model().max_thrust, 3.0);
  EXPECT_EQ(c.optimize.intervals_per_phase, 200);  // the definition's default
  const problems::BenchmarkResult r = problems::solve_benchmark(c);
  ASSERT_TRUE(r.solver.success) << r.solver.status;
  EXPECT_LT(r.objective, 1.01283);
  EXPECT_GT(r.objective, 1.0);
  EXPECT_NEAR(r.samples.back()[3], 0.7, 1e-8);  // m(t_f), the terminal row
}

}  // namespace
