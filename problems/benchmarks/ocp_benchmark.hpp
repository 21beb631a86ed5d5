#pragma once
// A benchmark model bound to its problem definition (bounds, guess, column
// names): what a model file registers. The solve is the shared mesh driver
// with the file's transcription and refinement policy.
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "optim/collocation.hpp"
#include "optim/mesh_refinement.hpp"
#include "optim/shooting.hpp"
#include "problems/benchmarks/benchmark.hpp"

namespace ascentopt::problems {

template <optim::OcpModel Model>
class OcpBenchmark final : public BenchmarkProblem {
 public:
  using SpecFunction = std::function<optim::OcpSpec(const Model&, int intervals, optim::Transcription)>;
  struct Columns {
    std::vector<std::string> states, controls;  // the trajectory.csv header after t
    std::string objective;                      // h_f, r_f, t_f
  };

  OcpBenchmark(Model model, SpecFunction spec, double duration_guess, optim::GuessFunction guess, Columns columns)
      : model_(std::move(model)), spec_(std::move(spec)), duration_guess_(duration_guess), guess_(std::move(guess)),
        columns_(std::move(columns)) {}

  const Model& model() const { return model_; }

  BenchmarkResult solve(const BenchmarkSettings& st) const override {
    constexpr int NZ = Model::NX + Model::NQ;
    optim::OcpSpec spec = spec_(model_, st.intervals_per_phase, st.transcription);  // leaves as the last mesh
    BenchmarkResult out;
    out.objective_name = columns_.objective;
    auto solve_with = [&]<class NlpT>(const auto& make) {
      auto first_guess = [&](NlpT& nlp) { nlp.set_guess({duration_guess_}, guess_); };
      return optim::solve_on_meshes<NlpT>(spec, st, make, first_guess);
    };
    optim::MeshSolveResult r;
    if (st.transcription == optim::Transcription::multiple_shooting) {
      optim::ShootingOptions o;
      o.integrator.relative_tolerance = st.shooting_tolerance;
      r = solve_with.template operator()<optim::MultipleShooting<Model>>(
          [&](const optim::OcpSpec& s) { return optim::MultipleShooting<Model>(model_, s, o); });
    } else {
      r = solve_with.template operator()<optim::Collocation<Model>>(
          [&](const optim::OcpSpec& s) { return optim::Collocation<Model>(model_, s); });
    }
    out.solver = std::move(r.solver);
    out.solver.iterations = r.total_iterations();
    out.solver.wall_seconds = r.wall_seconds;
    out.solver.eval_seconds = r.eval_seconds;
    out.mesh_iterations = r.mesh_iterations;
    out.intervals = r.intervals.empty() ? spec.phases[0].intervals : r.intervals[0];
    out.nodes = r.points;
    out.max_defect_error = r.max_defect_error;
    out.mesh_converged = !r.trajectory.empty() && r.max_defect_error <= st.mesh_tolerance;
    if (r.trajectory.empty()) return out;
    const optim::PhaseTrajectory& tr = r.trajectory.front();
    out.objective = model_.objective(tr.z.back().data());
    out.columns = {"t"};
    for (const auto& n : columns_.states) out.columns.push_back(n);
    for (const auto& n : columns_.controls) out.columns.push_back(n);
    for (std::size_t j = 0; j < tr.tau.size(); ++j) {
      std::vector<double> row{tr.start_time + tr.tau[j] * tr.duration};
      for (int i = 0; i < NZ; ++i) row.push_back(tr.z[j][i]);
      for (int i = 0; i < Model::NU; ++i) row.push_back(tr.u[j][i]);
      out.samples.push_back(std::move(row));
    }
    return out;
  }

 private:
  Model model_;
  SpecFunction spec_;
  double duration_guess_;
  optim::GuessFunction guess_;
  Columns columns_;
};

// A model file's BenchmarkDefinition::load: the published constants, those
// the file's `constants:` map changes (read(map, model)), bound to the
// problem definition (bind(model) -> OcpBenchmark<Model>).
template <optim::OcpModel Model, class Read, class Bind>
auto ocp_loader(Read read, Bind bind) {
  return [read, bind](ConfigMap* constants) -> std::shared_ptr<const BenchmarkProblem> {
    Model model;
    if (constants) read(*constants, model);
    return std::make_shared<OcpBenchmark<Model>>(bind(model));
  };
}

}  // namespace ascentopt::problems
