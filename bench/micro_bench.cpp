// Micro-benchmarks of the hot paths (Google Benchmark): the atmosphere, the
// aerodynamics, the right-hand side of the ascent model, one collocation
// point's first and second derivatives (a Jet evaluation of AscentModel
// rates), and one whole NLP evaluation (constraints, Jacobian and Hessian
// values) of the delta2 ascent and of Betts' Delta III.
//
//   build-bench/ascentopt_microbench [--benchmark_filter=REGEX]
//
// Run from the repository root (the NLP benchmarks read configs/).
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <array>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/aero.hpp"
#include "core/atmosphere.hpp"
#include "core/simulate.hpp"
#include "optim/jet.hpp"
#include "problems/ascent/ascent_ocp.hpp"
#include "problems/launch3d/launch3d_config.hpp"
#include "problems/launch3d/launch3d_ocp.hpp"
#include "problems/ascent/mission_config.hpp"
#include "problems/tuning/tune.hpp"

namespace {
using namespace ascentopt;
using core::AeroOptions;
using core::AtmosphereModel;

// Argument 0: the thesis's 7-region table; 1: the C1 variant the NLP uses.
void BM_SevenRegionAtmosphere(benchmark::State& state) {
  AtmosphereModel atm;
  atm.smooth = state.range(0) != 0;
  double h = 0.0;
  for (auto _ : state) {
    h = h > 100000.0 ? 0.0 : h + 1234.5;
    benchmark::DoNotOptimize(atm.at(h));
  }
}
BENCHMARK(BM_SevenRegionAtmosphere)->ArgName("smooth")->Arg(0)->Arg(1);

void BM_ShockExpansionWing(benchmark::State& state) {
  AeroOptions opt;
  double m = 1.5;
  for (auto _ : state) {
    m = m > 20.0 ? 1.5 : m + 0.37;
    benchmark::DoNotOptimize(core::wing_coefficients(m, 0.05, opt));
  }
}
BENCHMARK(BM_ShockExpansionWing);

void BM_AeroForces(benchmark::State& state) {
  AeroOptions opt;
  AtmosphereModel atm;
  core::AeroGeometry geo;
  geo.wing_area = 10.0;
  geo.cross_section = 5.0;
  double v = 100.0;
  for (auto _ : state) {
    v = v > 7000.0 ? 100.0 : v + 137.0;
    const auto a = atm.at(v * 5.0);
    benchmark::DoNotOptimize(core::aero_forces(a, v, 0.03, geo, 1.0, opt));
  }
}
BENCHMARK(BM_AeroForces);

// The delta2 ascent NLP seeded with its hand-tuned flight (shared by the
// benchmarks below; built once).
problems::AscentNlp& delta2_nlp() {
  static std::unique_ptr<problems::AscentNlp> nlp = [] {
    const problems::LoadedMission m = problems::load_mission("configs/delta2.yaml");
    return problems::build_ascent_nlp(m.mission, problems::load_optimize_settings("configs/delta2.yaml"));
  }();
  return *nlp;
}

// A point of the guess: (x, u) of collocation point j of NLP phase p.
struct NodeInput {
  int phase = 0;
  std::array<double, problems::AscentModel::NX> x{};
  std::array<double, problems::AscentModel::NU> u{};
};
NodeInput delta2_node() {
  auto& a = delta2_nlp();
  const Eigen::VectorXd g = a.nlp->initial_guess();
  NodeInput n;
  n.phase = 1;
  const int j = a.nlp->points(1) / 2;
  for (int i = 0; i < problems::AscentModel::NX; ++i) n.x[i] = g[a.nlp->var(1, j, i)];
  for (int i = 0; i < problems::AscentModel::NU; ++i) n.u[i] = g[a.nlp->var(1, j, problems::AscentModel::NX + problems::AscentModel::NQ + i)];
  return n;
}

void BM_AscentRhs(benchmark::State& state) {
  const auto& model = delta2_nlp().model;
  const NodeInput n = delta2_node();
  std::array<double, problems::AscentModel::NX> dx{};
  std::array<double, problems::AscentModel::NQ> dq{};
  for (auto _ : state) {
    model.rates(n.phase, n.x.data(), n.u.data(), dx.data(), dq.data());
    benchmark::DoNotOptimize(dx);
    benchmark::DoNotOptimize(dq);
  }
}
BENCHMARK(BM_AscentRhs);

// One point's Jacobian and Hessian blocks: the rates with second-order jets
// over its NX + NU inputs (what Collocation::prepare does per point).
void BM_AscentNodeJacobianHessian(benchmark::State& state) {
  constexpr int NY = problems::AscentModel::NX + problems::AscentModel::NU;
  using J = optim::Jet<NY>;
  const auto& model = delta2_nlp().model;
  const NodeInput n = delta2_node();
  std::array<J, problems::AscentModel::NX> xs;
  std::array<J, problems::AscentModel::NU> us;
  for (int a = 0; a < problems::AscentModel::NX; ++a) xs[a] = J::variable(n.x[a], a);
  for (int a = 0; a < problems::AscentModel::NU; ++a) us[a] = J::variable(n.u[a], problems::AscentModel::NX + a);
  std::array<J, problems::AscentModel::NX + problems::AscentModel::NQ> f;
  for (auto _ : state) {
    model.rates(n.phase, xs.data(), us.data(), f.data(), f.data() + problems::AscentModel::NX);
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_AscentNodeJacobianHessian);

// One whole NLP evaluation: constraints + Jacobian values + Hessian values.
// Two points alternate so the per-x cache never answers.
template <class NlpT>
void evaluate_nlp(benchmark::State& state, NlpT& nlp) {
  const Eigen::VectorXd x0 = nlp.initial_guess();
  Eigen::VectorXd x1 = x0;
  for (Eigen::Index i = 0; i < x1.size(); ++i) x1[i] *= 1.0 + 1e-7;
  std::vector<double> g(static_cast<std::size_t>(nlp.num_constraints()));
  std::vector<double> jv(nlp.jacobian_pattern().size()), hv(nlp.hessian_pattern().size());
  std::vector<double> lambda(g.size(), 0.5);
  bool flip = false;
  for (auto _ : state) {
    const double* x = (flip = !flip) ? x0.data() : x1.data();
    nlp.constraints(x, g.data());
    nlp.jacobian_values(x, jv.data());
    nlp.hessian_values(x, 1.0, lambda.data(), hv.data());
    benchmark::DoNotOptimize(hv.data());
  }
  state.counters["variables"] = nlp.num_variables();
  state.counters["constraints"] = nlp.num_constraints();
  state.counters["jac_nnz"] = static_cast<double>(jv.size());
  state.counters["hess_nnz"] = static_cast<double>(hv.size());
}

void BM_Delta2NlpEvaluation(benchmark::State& state) { evaluate_nlp(state, *delta2_nlp().nlp); }
BENCHMARK(BM_Delta2NlpEvaluation)->Unit(benchmark::kMicrosecond);

void BM_Delta3NlpEvaluation(benchmark::State& state) {
  static std::unique_ptr<problems::Launch3dNlp> nlp = [] {
    const problems::LoadedLaunch3d l = problems::load_launch3d("configs/delta3_betts.yaml");
    return problems::build_launch3d_nlp(l.problem, l.settings);
  }();
  evaluate_nlp(state, *nlp->nlp);
}
BENCHMARK(BM_Delta3NlpEvaluation)->Unit(benchmark::kMicrosecond);

// A whole hand-tuned delta2 flight (issue 20's "flights per second per
// core"), with its trajectory rows and with its event rows alone (what a
// tuning trial or a Monte Carlo case asks for), and the reading of the
// mission text that each trial and case does before it flies.
void BM_Delta2Flight(benchmark::State& state) {
  static const problems::LoadedMission m = problems::load_mission("configs/delta2.yaml");
  const core::SimulationOptions options{state.range(0) ? core::TrajectoryRows::every_output_interval
                                                       : core::TrajectoryRows::events_only};
  long rhs = 0;
  for (auto _ : state) {
    const core::SimulationResult r = core::simulate(m.mission, options);
    rhs = r.stats.rhs_evaluations;
    benchmark::DoNotOptimize(r.final_mass);
  }
  state.counters["rhs"] = static_cast<double>(rhs);
  state.counters["flights_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Delta2Flight)->ArgName("rows")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_Delta2ReadMission(benchmark::State& state) {
  static const std::string text = [] {
    std::ifstream in("configs/delta2.yaml");
    std::ostringstream os;
    os << in.rdbuf();
    return os.str();
  }();
  for (auto _ : state) {
    const problems::LoadedMission m = problems::load_mission_from_string(text, "delta2.yaml");
    benchmark::DoNotOptimize(m.mission.vehicle.stages.data());
  }
}
BENCHMARK(BM_Delta2ReadMission)->Unit(benchmark::kMicrosecond);

// The same through MissionTemplate: the text parsed once, each read sets
// the tune: section's four values in the parsed document (tune, study).
void BM_Delta2ReadMissionTemplate(benchmark::State& state) {
  std::ifstream in("configs/delta2.yaml");
  std::ostringstream os;
  os << in.rdbuf();
  const problems::TuneSettings tune = problems::read_tune_settings(os.str(), "delta2.yaml");
  problems::MissionTemplate tmpl(os.str(), "delta2.yaml", tune.parameters);
  std::vector<double> x;
  for (const auto& p : tune.parameters) x.push_back(p.initial);
  for (auto _ : state) {
    problems::ConfigReader reader = tmpl.reader(x, "delta2.yaml");
    const problems::LoadedMission m = problems::load_mission(reader);
    benchmark::DoNotOptimize(m.mission.vehicle.stages.data());
  }
}
BENCHMARK(BM_Delta2ReadMissionTemplate)->Unit(benchmark::kMicrosecond);

// What each benchmark measures, for the Markdown table of docs/bench.md.
const std::map<std::string, std::string>& descriptions() {
  static const std::map<std::string, std::string> d{
      {"BM_SevenRegionAtmosphere/smooth:0", "thesis 7-region atmosphere at one altitude"},
      {"BM_SevenRegionAtmosphere/smooth:1", "its C1 variant (what the NLP uses)"},
      {"BM_ShockExpansionWing", "wing lift/drag coefficients, shock-expansion (eqs 66-75)"},
      {"BM_AeroForces", "lift, drag, Mach and q at one state"},
      {"BM_AscentRhs", "AscentModel rates and ledger quadratures at one delta2 collocation point"},
      {"BM_AscentNodeJacobianHessian", "the same with second-order jets over the point's inputs: its Jacobian and Hessian blocks"},
      {"BM_Delta2NlpEvaluation", "whole delta2 NLP: constraints + Jacobian + Hessian values"},
      {"BM_Delta3NlpEvaluation", "whole Delta III first-mesh NLP: constraints + Jacobian + Hessian values"},
      {"BM_Delta2Flight/rows:0", "one hand-tuned delta2 flight, summary and event rows only (a tuning trial, a Monte Carlo case)"},
      {"BM_Delta2Flight/rows:1", "the same flight with a trajectory row each output interval (simulate)"},
      {"BM_Delta2ReadMissionTemplate", "the same through MissionTemplate: parsed once, the four tuned values set in the document"},
      {"BM_Delta2ReadMission", "reading and validating configs/delta2.yaml from its text (what each trial and case did before MissionTemplate)"}};
  return d;
}

// `--markdown`: the runs as one Markdown table (name, what, CPU time, the
// NLP sizes from the counters) instead of the console table.
class MarkdownReporter final : public benchmark::BenchmarkReporter {
 public:
  bool ReportContext(const Context&) override { return true; }
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      const std::string name = r.benchmark_name();
      const auto what = descriptions().find(r.run_name.str());
      std::string sizes;
      for (const auto& [key, counter] : r.counters) sizes += fmt::format("{}{} {:.0f}", sizes.empty() ? "" : ", ", key, counter.value);
      rows_ += fmt::format("| {} | {} | {} | {} |\n", name, what == descriptions().end() ? "" : what->second,
                           human_time(r.GetAdjustedCPUTime() / benchmark::GetTimeUnitMultiplier(r.time_unit)), sizes);
    }
  }
  void Finalize() override {
    fmt::print("| benchmark | what | CPU time | NLP size, counters |\n|---|---|---:|---|\n{}", rows_);
  }

 private:
  static std::string human_time(double seconds) {
    if (seconds >= 1e-3) return fmt::format("{:.3g} ms", seconds * 1e3);
    if (seconds >= 1e-6) return fmt::format("{:.3g} us", seconds * 1e6);
    return fmt::format("{:.3g} ns", seconds * 1e9);
  }
  std::string rows_;
};

}  // namespace

int main(int argc, char** argv) {
  bool markdown = false;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::string(argv[i]) == "--markdown") markdown = true;
    else args.push_back(argv[i]);
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  if (markdown) {
    MarkdownReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
  } else {
    benchmark::RunSpecifiedBenchmarks();
  }
  benchmark::Shutdown();
  return 0;
}
