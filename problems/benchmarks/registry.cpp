// The benchmark registry: one line per benchmark, in the bench table's order.
#include "problems/benchmarks/goddard.hpp"
#include "problems/benchmarks/orbit_raising.hpp"
#include "problems/benchmarks/ssto.hpp"

namespace ascentopt::problems {

const std::vector<const BenchmarkDefinition*>& benchmark_registry() {
  static const std::vector<const BenchmarkDefinition*> registry{
      &goddard_benchmark(),
      &orbit_raising_benchmark(),
      &ssto_benchmark(),
  };
  return registry;
}

const BenchmarkDefinition* find_benchmark(const std::string& kind) {
  for (const BenchmarkDefinition* d : benchmark_registry())
    if (d->kind == kind) return d;
  return nullptr;
}

}  // namespace ascentopt::problems
