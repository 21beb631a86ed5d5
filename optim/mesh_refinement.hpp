#pragma once
// One mesh-refinement driver for every transcription and every problem:
// solve, measure each interval's local error, refine by a named policy,
// re-solve warm from the previous mesh's solution (interpolated by one
// interpolator), and polish a solve that stopped at Ipopt's acceptable level.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "optim/ipopt_solver.hpp"
#include "optim/ocp.hpp"

namespace ascentopt::optim {

enum class RefinementPolicy {
  double_intervals,  // every interval of a phase whose worst error is above the tolerance splits in two
  bisect_intervals,  // only the intervals above the tolerance, the worst first
  error_order,       // a phase's intervals grow by what the transcription's error order says brings its worst under
};

// How an optimal-control problem is transcribed and solved: the part of
// every optimize section that is not about the mission.
struct OcpSolveSettings {
  Transcription transcription = Transcription::hermite_simpson;
  int intervals_per_phase = 20;
  std::vector<int> intervals;  // per phase, of the first mesh; empty: intervals_per_phase everywhere
  int mesh_iterations = 3;     // solves at most; it stops once every interval meets the tolerance
  double mesh_tolerance = 1e-6;  // scaled local error per interval
  int max_intervals = 320;       // per phase
  RefinementPolicy refinement = RefinementPolicy::double_intervals;
  double shooting_tolerance = 1e-10;  // relative, the integrator of each shooting segment
  IpoptOptions ipopt;
  // Ipopt numeric options of a warm solve (started from a converged
  // neighbour), applied unless `ipopt` sets them: a small barrier parameter,
  // and bound pushes that keep the start where it is.
  std::map<std::string, double> warm_options{{"mu_init", 1e-5}};
  // A Hermite-Simpson solution carried to the next mesh by its quadratics
  // (true) or piecewise linearly through its points.
  bool quadratic_restart = false;

  int first_intervals(std::size_t phase) const {
    return intervals.empty() ? intervals_per_phase : intervals[phase];
  }
};

// A converged solution on one mesh, evaluated at normalised time tau on
// another: piecewise linear through the points, or (quadratic) the
// quadratic through each interval's node, midpoint and node, as
// Hermite-Simpson represents its states and controls.
inline void interpolate(const PhaseTrajectory& tr, double tau, bool quadratic, double* z, double* u) {
  const std::size_t n = tr.tau.size();
  const std::size_t step = quadratic && n >= 3 ? 2 : 1;
  // The interval [j0, j0 + step] holding tau (the first one at its start,
  // the last one beyond its end).
  std::size_t j0 = 0;
  while (j0 + 2 * step < n && tr.tau[j0 + step] < tau) j0 += step;
  const std::size_t j1 = std::min(j0 + step, n - 1);
  const double width = tr.tau[j1] - tr.tau[j0];
  const double s = width > 0.0 ? std::clamp((tau - tr.tau[j0]) / width, 0.0, 1.0) : 0.0;
  auto blend = [&](const std::vector<Eigen::VectorXd>& v, Eigen::Index i) {
    if (step == 1) return v[j0][i] + s * (v[j1][i] - v[j0][i]);
    return v[j0][i] * (1 - s) * (1 - 2 * s) + 4 * v[j0 + 1][i] * s * (1 - s) + v[j1][i] * s * (2 * s - 1);
  };
  for (Eigen::Index i = 0; i < tr.z.front().size(); ++i) z[i] = blend(tr.z, i);
  for (Eigen::Index i = 0; i < tr.u.front().size(); ++i) u[i] = blend(tr.u, i);
}

inline GuessFunction guess_from_trajectory(const std::vector<PhaseTrajectory>& tr, bool quadratic) {
  return [&tr, quadratic](int p, double tau, double* z, double* u) {
    interpolate(tr[static_cast<std::size_t>(p)], tau, quadratic, z, u);
  };
}

// Refines one phase's mesh by the policy; false when it cannot (at the
// interval limit) or need not (every interval meets the tolerance).
inline bool refine_phase(PhaseSpec& ph, const std::vector<double>& err, const OcpSolveSettings& st) {
  const double worst = err.empty() ? 0.0 : *std::max_element(err.begin(), err.end());
  if (!(worst > st.mesh_tolerance) || ph.intervals >= st.max_intervals) return false;
  switch (st.refinement) {
    case RefinementPolicy::double_intervals:
      ph.intervals = std::min(st.max_intervals, 2 * ph.intervals);
      ph.mesh.clear();
      break;
    case RefinementPolicy::error_order: {
      // The local error falls as h^5 for Hermite-Simpson, h^3 for the
      // trapezoid; a shooting segment's control error as h^2. The intervals
      // that bring the worst one under the tolerance, with a margin, at most
      // four times as many.
      const double order = is_hermite_simpson(st.transcription) ? 5.0
                           : st.transcription == Transcription::trapezoidal   ? 3.0
                                                                              : 2.0;
      const double grow = std::clamp(1.2 * std::pow(worst / st.mesh_tolerance, 1.0 / order), 1.25, 4.0);
      ph.intervals = std::min(st.max_intervals, static_cast<int>(std::ceil(ph.intervals * grow)));
      ph.mesh.clear();
      break;
    }
    case RefinementPolicy::bisect_intervals: {
      // A short violent stretch (an air-breather through the transonic bands
      // at several g) gets fine intervals without refining the whole phase.
      std::vector<double> node = ph.mesh;
      if (node.empty())
        for (int k = 0; k <= ph.intervals; ++k) node.push_back(static_cast<double>(k) / ph.intervals);
      std::vector<std::size_t> order(err.size());
      for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
      std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return err[a] > err[b]; });
      std::vector<bool> split(err.size(), false);
      int intervals = ph.intervals;
      for (std::size_t k : order) {
        if (!(err[k] > st.mesh_tolerance) || intervals >= st.max_intervals) break;
        split[k] = true;
        ++intervals;
      }
      std::vector<double> refined{0.0};
      for (std::size_t k = 0; k + 1 < node.size(); ++k) {
        if (split[k]) refined.push_back(0.5 * (node[k] + node[k + 1]));
        refined.push_back(node[k + 1]);
      }
      refined.back() = 1.0;
      ph.mesh = std::move(refined);
      ph.intervals = intervals;
      break;
    }
  }
  return true;
}

struct MeshSolveResult {
  SolveResult solver;                     // the last mesh's solve (with its polish)
  std::vector<int> iterations_per_mesh;   // Ipopt iterations of each solve
  int mesh_iterations = 0;                // solves made
  std::vector<int> intervals;             // per phase, of the last mesh solved
  int points = 0;                         // all phases, of the last mesh solved
  int variables = 0, constraints = 0;     // of the last NLP
  double max_defect_error = 0.0;          // largest scaled interval error on the last mesh
  double wall_seconds = 0.0, eval_seconds = 0.0;  // all solves
  std::vector<PhaseTrajectory> trajectory;  // the last solution (empty when no point came back)
  Eigen::VectorXd parameters;             // its static parameters (OcpSpec::parameter_lo)

  int total_iterations() const {
    int n = 0;
    for (int k : iterations_per_mesh) n += k;
    return n;
  }
};

// Solves on refined meshes. spec's first mesh is solved from first_guess
// (a callable that sets the guess of the NLP it is given); when
// first_is_warm, that guess is a converged solution and the first solve
// takes the warm options too. make_nlp(spec) builds the transcription; spec
// leaves with the last mesh solved.
// first_start: a primal-dual point of the first mesh's NLP (a neighbour's
// converged solution on the same mesh), used when its sizes fit.
template <class NlpT, class MakeNlp, class FirstGuess>
MeshSolveResult solve_on_meshes(OcpSpec& spec, const OcpSolveSettings& st, const MakeNlp& make_nlp,
                                const FirstGuess& first_guess, bool first_is_warm = false,
                                const PrimalDualStart* first_start = nullptr) {
  MeshSolveResult out;
  const bool quadratic = st.quadratic_restart && is_hermite_simpson(st.transcription);
  std::vector<double> durations;
  for (int it = 0; it < st.mesh_iterations; ++it) {
    NlpT nlp = make_nlp(spec);
    if (it == 0) first_guess(nlp);
    else nlp.set_guess(durations, guess_from_trajectory(out.trajectory, quadratic));
    IpoptOptions ipopt = st.ipopt;
    if (it > 0 || first_is_warm)
      for (const auto& [name, value] : st.warm_options)
        if (!ipopt.numeric_options.count(name)) ipopt.numeric_options[name] = value;
    out.solver = solve_with_ipopt(nlp, ipopt, it == 0 ? first_start : nullptr);
    if (out.solver.success && out.solver.status != "success" && out.solver.x.size() == nlp.num_variables()) {
      // Stopped at the acceptable level: restart from that point with a
      // small barrier parameter, which usually finishes the last digits.
      nlp.set_start(out.solver.x);
      IpoptOptions polish = ipopt;
      polish.numeric_options["mu_init"] = 1e-9;
      SolveResult again = solve_with_ipopt(nlp, polish);
      if (again.success) {
        again.iterations += out.solver.iterations;
        again.wall_seconds += out.solver.wall_seconds;
        again.eval_seconds += out.solver.eval_seconds;
        out.solver = std::move(again);
      }
    }
    out.mesh_iterations = it + 1;
    out.iterations_per_mesh.push_back(out.solver.iterations);
    out.wall_seconds += out.solver.wall_seconds;
    out.eval_seconds += out.solver.eval_seconds;
    out.variables = nlp.num_variables();
    out.constraints = nlp.num_constraints();
    const Eigen::VectorXd& x = out.solver.x;
    if (x.size() != nlp.num_variables()) break;  // no point came back
    out.trajectory = nlp.trajectory(x);
    // The next mesh starts from these parameters too (its NLP is built from spec).
    out.parameters = nlp.parameter_values(x);
    if (out.parameters.size() > 0) spec.parameter_guess = out.parameters;
    durations.clear();
    for (const auto& p : out.trajectory) durations.push_back(p.duration);
    out.intervals.clear();
    out.points = 0;
    out.max_defect_error = 0.0;
    bool refined = false;
    for (std::size_t p = 0; p < spec.phases.size(); ++p) {
      std::vector<double> err;
      try {
        err = nlp.interval_errors(x, p);
      } catch (const core::ModelDomainError&) {  // an unconverged point may leave the models' domain
        err.assign(1, std::numeric_limits<double>::infinity());
      }
      for (double e : err) out.max_defect_error = std::max(out.max_defect_error, e);
      out.intervals.push_back(spec.phases[p].intervals);
      out.points += nlp.points(p);
      // An infinite error has no interval to bisect: the whole phase doubles.
      if (err.size() != static_cast<std::size_t>(spec.phases[p].intervals)) {
        OcpSolveSettings whole = st;
        whole.refinement = RefinementPolicy::double_intervals;
        refined = refine_phase(spec.phases[p], err, whole) || refined;
      } else {
        refined = refine_phase(spec.phases[p], err, st) || refined;
      }
    }
    if (!out.solver.success || !refined) break;
  }
  return out;
}

}  // namespace ascentopt::optim
