#pragma once
// Direct multiple shooting of the same optimal-control models and problem
// specification (OcpSpec) as the collocation: each phase is cut into K
// segments; the variables are the state and the control at every segment
// boundary (controls linear across a segment) and the phase durations; each
// segment is flown by the adaptive Dormand-Prince integrator of core/ and its
// end must meet the next segment's start.
//
// Derivatives: the variational equations (the state's sensitivity to the
// segment's start state, its two control values and the phase duration) are
// integrated with the state, on the same steps; the step size is controlled
// by the state alone. Integrating the variational equations with the same
// explicit Runge-Kutta steps gives the exact derivative of the discrete
// flow map for those steps, so the Jacobian is exact for the integrator's
// answer, not a finite-difference approximation. Each right-hand side
// evaluation gets the model's partial derivatives from one jet evaluation.
// The Hessian of the Lagrangian would need second-order sensitivities of
// every segment (O(n^2) more work per step); Ipopt's L-BFGS approximation is
// used instead, which is what shooting codes normally do.
#include <Eigen/Core>
#include <array>
#include <chrono>
#include <stdexcept>
#include <vector>

#include "core/integrator.hpp"
#include "optim/collocation.hpp"

namespace ascentopt::optim {

struct ShootingOptions {
  // Segment time is normalised to [0, 1]: steps are fractions of a segment.
  core::IntegratorOptions integrator = [] {
    core::IntegratorOptions o;
    o.relative_tolerance = 1e-10;
    o.initial_step = 0.05;
    o.max_step = 0.5;
    o.min_step = 1e-9;
    return o;
  }();
};

template <class Model>
class MultipleShooting final : public Nlp {
 public:
  static constexpr int NX = Model::NX, NQ = Model::NQ, NU = Model::NU, NC = Model::NC, NT = Model::NT;
  static constexpr int NZ = NX + NQ;
  static constexpr int NY = NX + NU;
  static constexpr int S = NZ + NU;       // variables per node
  static constexpr int NP = NZ + 2 * NU + 1;  // segment parameters: z_k, u_k, u_k+1, duration
  using PointJet = Jet<NY>;
  using EndJet = Jet<NZ>;
  using Sensitivity = Eigen::Matrix<double, NZ, NP>;

  MultipleShooting(const Model& model, OcpSpec spec, ShootingOptions options = {})
      : model_(model), spec_(std::move(spec)), options_(options) {
    layout();
  }

  void set_guess(const std::vector<double>& durations, const GuessFunction& guess) {
    guess_ = Eigen::VectorXd::Zero(n_);
    for (std::size_t p = 0; p < spec_.phases.size(); ++p) {
      guess_[duration_var(p)] = durations[p];
      for (int j = 0; j < points_[p]; ++j) guess(static_cast<int>(p), tau(p, j), &guess_[var(p, j, 0)], &guess_[var(p, j, NZ)]);
    }
  }
  void set_start(const Eigen::VectorXd& x) { guess_ = x; }

  int num_variables() const override { return n_; }
  int num_constraints() const override { return m_; }
  int points(std::size_t p) const { return points_[p]; }
  int intervals(std::size_t p) const { return spec_.phases[p].intervals; }
  double tau(std::size_t p, int j) const { return static_cast<double>(j) / spec_.phases[p].intervals; }
  int var(std::size_t p, int j, int comp) const { return phase_offset_[p] + 1 + j * S + comp; }
  int duration_var(std::size_t p) const { return phase_offset_[p]; }
  const OcpSpec& spec() const { return spec_; }
  // Integrator work of the last evaluation (all segments).
  const core::IntegrationStats& last_stats() const { return stats_; }

  void bounds(Eigen::VectorXd& xl, Eigen::VectorXd& xu, Eigen::VectorXd& gl, Eigen::VectorXd& gu) const override {
    xl.resize(n_);
    xu.resize(n_);
    for (std::size_t p = 0; p < spec_.phases.size(); ++p) {
      const PhaseSpec& ph = spec_.phases[p];
      xl[duration_var(p)] = ph.duration_lo;
      xu[duration_var(p)] = ph.duration_hi;
      for (int j = 0; j < points_[p]; ++j) {
        for (int i = 0; i < NZ; ++i) {
          xl[var(p, j, i)] = ph.z_lo[i];
          xu[var(p, j, i)] = ph.z_hi[i];
        }
        for (int i = 0; i < NU; ++i) {
          xl[var(p, j, NZ + i)] = ph.u_lo[i];
          xu[var(p, j, NZ + i)] = ph.u_hi[i];
        }
      }
    }
    for (int i = 0; i < NZ; ++i) {
      xl[var(0, 0, i)] = std::max(xl[var(0, 0, i)], spec_.initial_lo[i]);
      xu[var(0, 0, i)] = std::min(xu[var(0, 0, i)], spec_.initial_hi[i]);
    }
    gl = Eigen::VectorXd::Zero(m_);
    gu = Eigen::VectorXd::Zero(m_);
    for (std::size_t p = 0; p < spec_.phases.size(); ++p) {
      const PhaseSpec& ph = spec_.phases[p];
      for (int j = 0; j < points_[p]; ++j)
        for (int l = 0; l < NC; ++l) {
          gl[path_row_[p] + j * NC + l] = ph.c_lo[l];
          gu[path_row_[p] + j * NC + l] = ph.c_hi[l];
        }
      if (p > 0)
        for (int i = 0; i < NZ; ++i) gl[link_row_[p] + i] = gu[link_row_[p] + i] = ph.jump[i];
    }
    for (int l = 0; l < NT; ++l) {
      gl[terminal_row_ + l] = spec_.terminal_lo[l];
      gu[terminal_row_ + l] = spec_.terminal_hi[l];
    }
  }

  Eigen::VectorXd initial_guess() const override { return guess_; }

  double objective(const double* x) override {
    prepare_ends(x);
    return sign() * end_objective_.v + smoothing_value(smoothing_, x);
  }
  void objective_gradient(const double* x, double* grad) override {
    prepare_ends(x);
    std::fill(grad, grad + n_, 0.0);
    for (int a = 0; a < NZ; ++a) grad[end_var(a)] = sign() * end_objective_.g[a];
    add_smoothing_gradient(smoothing_, x, grad);
  }

  void constraints(const double* x, double* g) override {
    prepare(x, false);
    for (std::size_t p = 0; p < spec_.phases.size(); ++p) {
      const PhaseSpec& ph = spec_.phases[p];
      for (int k = 0; k < ph.intervals; ++k)
        for (int i = 0; i < NZ; ++i)
          g[defect_row_[p] + k * NZ + i] = x[var(p, k + 1, i)] - segments_[p][static_cast<std::size_t>(k)].end[i];
      for (int j = 0; j < points_[p]; ++j)
        for (int l = 0; l < NC; ++l) g[path_row_[p] + j * NC + l] = path_jets_[p][static_cast<std::size_t>(j)][l].v;
      if (p > 0)
        for (int i = 0; i < NZ; ++i) {
          double v = x[var(p, 0, i)] - x[var(p - 1, points_[p - 1] - 1, i)] - jump_rate(p, i) * x[duration_var(p - 1)];
          for (int k = 0; k < NZ; ++k) v -= jump_state_coefficient(ph, i, k) * x[var(p - 1, points_[p - 1] - 1, k)];
          g[link_row_[p] + i] = v;
        }
    }
    for (int l = 0; l < NT; ++l) g[terminal_row_ + l] = terminal_jets_[l].v;
  }

  const SparsityPattern& jacobian_pattern() const override { return jac_pattern_; }
  void jacobian_values(const double* x, double* values) override {
    prepare(x, true);
    std::size_t e = 0;
    walk_jacobian([&](int, int, double v) { values[e++] = v; });
  }

  // No exact Hessian: solve with Ipopt's limited-memory approximation.
  bool has_exact_hessian() const override { return false; }
  const SparsityPattern& hessian_pattern() const override { return hess_pattern_; }
  void hessian_values(const double*, double, const double*, double*) override {
    throw std::logic_error("multiple shooting has no exact Hessian: use the L-BFGS approximation");
  }

  Eigen::VectorXd variable_scaling() const override {
    Eigen::VectorXd s(n_);
    for (std::size_t p = 0; p < spec_.phases.size(); ++p) {
      const PhaseSpec& ph = spec_.phases[p];
      s[duration_var(p)] = ph.duration_scale;
      for (int j = 0; j < points_[p]; ++j) {
        for (int i = 0; i < NZ; ++i) s[var(p, j, i)] = ph.z_scale[i];
        for (int i = 0; i < NU; ++i) s[var(p, j, NZ + i)] = ph.u_scale[i];
      }
    }
    return s;
  }
  Eigen::VectorXd constraint_scaling() const override {
    Eigen::VectorXd s = Eigen::VectorXd::Ones(m_);
    for (std::size_t p = 0; p < spec_.phases.size(); ++p) {
      const PhaseSpec& ph = spec_.phases[p];
      for (int k = 0; k < ph.intervals; ++k)
        for (int i = 0; i < NZ; ++i) s[defect_row_[p] + k * NZ + i] = ph.z_scale[i];
      for (int j = 0; j < points_[p]; ++j)
        for (int l = 0; l < NC; ++l) s[path_row_[p] + j * NC + l] = ph.c_scale[l];
      if (p > 0)
        for (int i = 0; i < NZ; ++i) s[link_row_[p] + i] = ph.z_scale[i];
    }
    for (int l = 0; l < NT; ++l) s[terminal_row_ + l] = spec_.terminal_scale[l];
    return s;
  }
  double objective_scaling() const override { return spec_.objective_scale; }

  std::vector<PhaseTrajectory> trajectory(const Eigen::VectorXd& x) const {
    std::vector<PhaseTrajectory> out;
    double t0 = 0.0;
    for (std::size_t p = 0; p < spec_.phases.size(); ++p) {
      PhaseTrajectory tr;
      tr.start_time = t0;
      tr.duration = x[duration_var(p)];
      for (int j = 0; j < points_[p]; ++j) {
        tr.tau.push_back(tau(p, j));
        tr.z.push_back(x.segment(var(p, j, 0), NZ));
        tr.u.push_back(x.segment(var(p, j, NZ), NU));
      }
      t0 += tr.duration;
      out.push_back(std::move(tr));
    }
    return out;
  }

  // Local error of each segment: the flight at the working tolerance
  // against one 100 times tighter, scaled per component. The integrator
  // controls the state error, so this stays near the tolerance; the control
  // parameterisation is what the segment count sets.
  std::vector<double> interval_errors(const Eigen::VectorXd& x, std::size_t p) const {
    std::vector<double> err(static_cast<std::size_t>(spec_.phases[p].intervals), 0.0);
    ShootingOptions tight = options_;
    tight.integrator.relative_tolerance = options_.integrator.relative_tolerance * 1e-2;
    core::IntegrationStats stats;
    for (int k = 0; k < spec_.phases[p].intervals; ++k) {
      const Segment a = fly(x.data(), p, k, false, options_, stats);
      const Segment b = fly(x.data(), p, k, false, tight, stats);
      double e = 0.0;
      for (int i = 0; i < NZ; ++i) e = std::max(e, std::abs(a.end[i] - b.end[i]) * spec_.phases[p].z_scale[i]);
      err[static_cast<std::size_t>(k)] = e;
    }
    return err;
  }

 private:
  struct Segment {
    Eigen::Matrix<double, NZ, 1> end;
    Sensitivity sens;  // d end / d (z_k, u_k, u_k+1, duration)
  };

  double sign() const { return spec_.maximize ? -1.0 : 1.0; }
  double jump_rate(std::size_t p, int i) const {
    const Eigen::VectorXd& r = spec_.phases[p].jump_per_previous_duration;
    return r.size() == NZ ? r[i] : 0.0;
  }
  int end_var(int a) const {
    const std::size_t p = spec_.phases.size() - 1;
    return var(p, points_[p] - 1, a);
  }
  int input_var(std::size_t p, int j, int a) const { return a < NX ? var(p, j, a) : var(p, j, NZ + (a - NX)); }
  // Variable index of segment parameter a of segment k.
  int parameter_var(std::size_t p, int k, int a) const {
    if (a < NZ) return var(p, k, a);
    if (a < NZ + NU) return var(p, k, NZ + (a - NZ));
    if (a < NZ + 2 * NU) return var(p, k + 1, NZ + (a - NZ - NU));
    return duration_var(p);
  }

  void layout() {
    const std::size_t np = spec_.phases.size();
    if (np == 0) throw std::invalid_argument("multiple shooting: no phases");
    phase_offset_.resize(np);
    points_.resize(np);
    defect_row_.resize(np);
    path_row_.resize(np);
    link_row_.assign(np, -1);
    n_ = 0;
    m_ = 0;
    for (std::size_t p = 0; p < np; ++p) {
      const int k = spec_.phases[p].intervals;
      if (k < 1) throw std::invalid_argument("multiple shooting: a phase needs at least one segment");
      if (!spec_.phases[p].mesh.empty()) throw std::invalid_argument("multiple shooting: segments are equal (no phase mesh)");
      if (has_rate_bounds(spec_.phases[p])) throw std::invalid_argument("multiple shooting: no control rate bounds");
      points_[p] = k + 1;
      phase_offset_[p] = n_;
      n_ += 1 + points_[p] * S;
      defect_row_[p] = m_;
      m_ += k * NZ;
      path_row_[p] = m_;
      m_ += points_[p] * NC;
      if (p > 0) {
        link_row_[p] = m_;
        m_ += NZ;
      }
    }
    terminal_row_ = m_;
    m_ += NT;
    segments_.resize(np);
    path_jets_.resize(np);
    for (std::size_t p = 0; p < np; ++p) {
      segments_[p].resize(static_cast<std::size_t>(spec_.phases[p].intervals));
      path_jets_[p].resize(static_cast<std::size_t>(points_[p]));
      std::vector<double> taus(static_cast<std::size_t>(points_[p]));
      for (int j = 0; j < points_[p]; ++j) taus[static_cast<std::size_t>(j)] = tau(p, j);
      add_smoothing_terms(spec_.phases[p], taus, [&](int j, int c) { return var(p, j, NZ + c); }, smoothing_);
    }
    guess_ = Eigen::VectorXd::Zero(n_);
    walk_jacobian([&](int r, int c, double) {
      jac_pattern_.rows.push_back(r);
      jac_pattern_.cols.push_back(c);
    });
  }

  // One segment flown from its start node; with sensitivities when asked.
  Segment fly(const double* x, std::size_t p, int k, bool with_sensitivity, const ShootingOptions& opt,
              core::IntegrationStats& stats) const {
    const int K = spec_.phases[p].intervals;
    const double duration = x[duration_var(p)];
    const double h = duration / K;
    Eigen::Matrix<double, NU, 1> u0, u1;
    for (int i = 0; i < NU; ++i) {
      u0[i] = x[var(p, k, NZ + i)];
      u1[i] = x[var(p, k + 1, NZ + i)];
    }
    const int n = with_sensitivity ? NZ * (1 + NP) : NZ;
    core::StateVector y0 = core::StateVector::Zero(n);
    for (int i = 0; i < NZ; ++i) y0[i] = x[var(p, k, i)];
    if (with_sensitivity)
      for (int i = 0; i < NZ; ++i) y0[NZ + i * NP + i] = 1.0;  // d z / d z_k = I at the start
    const int phase = static_cast<int>(p);
    core::RightHandSide rhs = [&](double s, const core::StateVector& y, core::StateVector& dy) {
      dy.resize(n);
      const Eigen::Matrix<double, NU, 1> u = (1.0 - s) * u0 + s * u1;
      if (!with_sensitivity) {
        std::array<double, NZ> f{};
        model_.rates(phase, y.data(), u.data(), f.data(), f.data() + NX);
        for (int i = 0; i < NZ; ++i) dy[i] = h * f[i];
        return;
      }
      std::array<PointJet, NX> xs;
      std::array<PointJet, NU> us;
      for (int a = 0; a < NX; ++a) xs[a] = PointJet::variable(y[a], a);
      for (int a = 0; a < NU; ++a) us[a] = PointJet::variable(u[a], NX + a);
      std::array<PointJet, NZ> F;
      model_.rates(phase, xs.data(), us.data(), F.data(), F.data() + NX);
      Eigen::Map<const Eigen::Matrix<double, NP, NZ>> sens(y.data() + NZ);  // row-major NZ x NP as NP x NZ
      Eigen::Map<Eigen::Matrix<double, NP, NZ>> dsens(dy.data() + NZ);
      for (int i = 0; i < NZ; ++i) {
        dy[i] = h * F[i].v;
        Eigen::Matrix<double, NP, 1> row = Eigen::Matrix<double, NP, 1>::Zero();
        for (int a = 0; a < NX; ++a) row += F[i].g[a] * sens.col(a);
        for (int a = 0; a < NU; ++a) {
          row[NZ + a] += F[i].g[NX + a] * (1.0 - s);
          row[NZ + NU + a] += F[i].g[NX + a] * s;
        }
        row *= h;
        row[NP - 1] += F[i].v / K;
        dsens.col(i) = row;
      }
    };
    core::Integrator integrator(opt.integrator);
    core::StateVector atol(n);
    for (int i = 0; i < n; ++i) atol[i] = i < NZ ? opt.integrator.relative_tolerance / spec_.phases[p].z_scale[i] : 1e300;
    integrator.set_absolute_tolerances(atol);
    core::IntegrationStats local;
    const core::IntegrationOutcome out = integrator.integrate(rhs, 0.0, y0, 1.0, {}, nullptr, local);
    stats.rhs_evaluations += local.rhs_evaluations;
    stats.accepted_steps += local.accepted_steps;
    stats.rejected_steps += local.rejected_steps;
    Segment seg;
    for (int i = 0; i < NZ; ++i) seg.end[i] = out.y[i];
    if (with_sensitivity)
      seg.sens = Eigen::Map<const Eigen::Matrix<double, NP, NZ>>(out.y.data() + NZ).transpose();
    else
      seg.sens.setZero();
    return seg;
  }

  void prepare_ends(const double* x) {
    std::array<EndJet, NZ> zf;
    for (int a = 0; a < NZ; ++a) zf[a] = EndJet::variable(x[end_var(a)], a);
    if constexpr (NT > 0) model_.terminal(zf.data(), terminal_jets_.data());
    end_objective_ = model_.objective(zf.data());
  }

  void prepare(const double* x, bool with_sensitivity) {
    const bool same = have_cache_ && std::equal(x, x + n_, cache_x_.data());
    if (same && (have_sensitivity_ || !with_sensitivity)) return;
    cache_x_.assign(x, x + n_);
    have_cache_ = true;
    have_sensitivity_ = with_sensitivity;
    stats_ = {};
    for (std::size_t p = 0; p < spec_.phases.size(); ++p) {
      for (int k = 0; k < spec_.phases[p].intervals; ++k)
        segments_[p][static_cast<std::size_t>(k)] = fly(x, p, k, with_sensitivity, options_, stats_);
      for (int j = 0; j < points_[p]; ++j) {
        if constexpr (NC > 0) {
          std::array<PointJet, NX> xs;
          std::array<PointJet, NU> us;
          for (int a = 0; a < NX; ++a) xs[a] = PointJet::variable(x[var(p, j, a)], a);
          for (int a = 0; a < NU; ++a) us[a] = PointJet::variable(x[var(p, j, NZ + a)], NX + a);
          model_.path(static_cast<int>(p), xs.data(), us.data(), path_jets_[p][static_cast<std::size_t>(j)].data());
        }
      }
    }
    prepare_ends(x);
  }

  // Every Jacobian entry in a fixed order (the pattern is this order).
  template <class Sink>
  void walk_jacobian(const Sink& emit) const {
    for (std::size_t p = 0; p < spec_.phases.size(); ++p) {
      const PhaseSpec& ph = spec_.phases[p];
      for (int k = 0; k < ph.intervals; ++k) {
        const Sensitivity& sens = segments_[p][static_cast<std::size_t>(k)].sens;
        for (int i = 0; i < NZ; ++i) {
          const int row = defect_row_[p] + k * NZ + i;
          emit(row, var(p, k + 1, i), 1.0);
          for (int a = 0; a < NP; ++a) {
            // The node's own start value and the sensitivity to it share a
            // column only when k + 1 == k, never; the duration column is
            // shared by all segments of the phase but each row lists it once.
            emit(row, parameter_var(p, k, a), -sens(i, a));
          }
        }
      }
      for (int j = 0; j < points_[p]; ++j)
        for (int l = 0; l < NC; ++l)
          for (int a = 0; a < NY; ++a)
            emit(path_row_[p] + j * NC + l, input_var(p, j, a), path_jets_[p][static_cast<std::size_t>(j)][l].g[a]);
      if (p > 0) {
        for (int i = 0; i < NZ; ++i) {
          emit(link_row_[p] + i, var(p, 0, i), 1.0);
          emit(link_row_[p] + i, var(p - 1, points_[p - 1] - 1, i), -1.0);
          emit(link_row_[p] + i, duration_var(p - 1), -jump_rate(p, i));
          for (int k = 0; k < NZ; ++k)
            if (jump_state_coefficient(ph, i, k) != 0.0)
              emit(link_row_[p] + i, var(p - 1, points_[p - 1] - 1, k), -jump_state_coefficient(ph, i, k));
        }
      }
    }
    for (int l = 0; l < NT; ++l)
      for (int a = 0; a < NZ; ++a) emit(terminal_row_ + l, end_var(a), terminal_jets_[l].g[a]);
  }

  const Model& model_;
  OcpSpec spec_;
  ShootingOptions options_;
  int n_ = 0, m_ = 0, terminal_row_ = 0;
  std::vector<int> phase_offset_, points_, defect_row_, path_row_, link_row_;
  std::vector<SmoothingTerm> smoothing_;
  Eigen::VectorXd guess_;
  SparsityPattern jac_pattern_, hess_pattern_;
  bool have_cache_ = false, have_sensitivity_ = false;
  std::vector<double> cache_x_;
  std::vector<std::vector<Segment>> segments_;
  std::vector<std::vector<std::array<PointJet, (NC > 0 ? NC : 1)>>> path_jets_;
  std::array<EndJet, (NT > 0 ? NT : 1)> terminal_jets_{};
  EndJet end_objective_;
  core::IntegrationStats stats_;
};

}  // namespace ascentopt::optim
