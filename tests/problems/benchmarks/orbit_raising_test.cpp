// Bryson and Ho's maximum-radius orbit transfer: its published optimum.
#include "problems/benchmarks/orbit_raising.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include "optim/collocation.hpp"
#include "optim/ipopt_solver.hpp"

namespace {
using namespace ascentopt;

TEST(Benchmarks, OrbitRaisingMaximumRadius) {
  // Bryson and Ho: r(t_f) = 1.5252777; within 1e-5.
  problems::OrbitRaisingModel model;
  optim::Collocation<problems::OrbitRaisingModel> nlp(model, problems::orbit_raising_spec(100, optim::Transcription::hermite_simpson));
  nlp.set_guess({3.32}, problems::orbit_raising_guess);
  const optim::SolveResult r = optim::solve_with_ipopt(nlp, optim::IpoptOptions{});
  ASSERT_TRUE(r.success) << r.status;
  const double rf = -r.objective;
  std::printf("orbit raising: r_f = %.8f, %d iterations, %.3f s\n", rf, r.iterations, r.wall_seconds);
  EXPECT_NEAR(rf, 1.5252777, 1e-5);
}

}  // namespace
