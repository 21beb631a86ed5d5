// Micro-benchmarks of the hot models (atmosphere, aerodynamics).
#include <benchmark/benchmark.h>

#include "core/aero.hpp"
#include "core/atmosphere.hpp"

namespace {
using namespace ascentopt::core;

void BM_SevenRegionAtmosphere(benchmark::State& state) {
  AtmosphereModel atm;
  double h = 0.0;
  for (auto _ : state) {
    h = h > 100000.0 ? 0.0 : h + 1234.5;
    benchmark::DoNotOptimize(atm.at(h));
  }
}
BENCHMARK(BM_SevenRegionAtmosphere);

void BM_ShockExpansionWing(benchmark::State& state) {
  AeroOptions opt;
  double m = 1.5;
  for (auto _ : state) {
    m = m > 20.0 ? 1.5 : m + 0.37;
    benchmark::DoNotOptimize(wing_coefficients(m, 0.05, opt));
  }
}
BENCHMARK(BM_ShockExpansionWing);
}  // namespace

BENCHMARK_MAIN();
