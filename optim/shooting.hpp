#pragma once
// Direct multiple shooting of the same optimal-control models and problem
// specification (optim/ocp.hpp) as the collocation: each phase is cut into K
// segments (equal, or on the phase's mesh); the variables are the state and
// the control at every segment boundary (controls linear across a segment)
// and the phase durations; each segment is flown by the adaptive
// Dormand-Prince integrator of core/ and its end must meet the next
// segment's start. Path, linkage, terminal and control-rate rows are the
// shared OcpTranscription's, at the segment boundaries.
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
#include "optim/ocp.hpp"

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

template <OcpModel Model>
class MultipleShooting final : public OcpTranscription<Model> {
  using Base = OcpTranscription<Model>;

 public:
  using Base::NX, Base::NQ, Base::NU, Base::NC, Base::NT, Base::NZ, Base::NY, Base::S;
  using typename Base::PointJet;
  using Base::var, Base::duration_var, Base::width, Base::points, Base::spec;
  static constexpr int NP = NZ + 2 * NU + 1;  // segment parameters: z_k, u_k, u_k+1, duration
  using Sensitivity = Eigen::Matrix<double, NZ, NP>;

  MultipleShooting(const Model& model, OcpSpec spec, ShootingOptions options = {})
      : Base(model, with_every_state(std::move(spec)), PointGrid{1, 1, "multiple shooting"}), options_(options) {
    layout();
  }
  // A segment integrates every state, passengers too: they stay variables.
  static OcpSpec with_every_state(OcpSpec spec) {
    spec.passengers.clear();
    return spec;
  }

  // Integrator work of the last evaluation (all segments).
  const core::IntegrationStats& last_stats() const { return stats_; }

  void constraints(const double* x, double* g) override {
    prepare(x, false);
    for (std::size_t p = 0; p < spec_.phases.size(); ++p) {
      for (int k = 0; k < spec_.phases[p].intervals; ++k)
        for (int i = 0; i < NZ; ++i)
          g[this->defect_row(p, k) + i] = x[var(p, k + 1, i)] - segments_[p][static_cast<std::size_t>(k)].end[i];
      this->phase_constraints(x, p, g);
    }
    this->end_constraints(x, g);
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
  using Base::model_, Base::spec_, Base::n_;
  using Base::input_var, Base::point_inputs, Base::evaluate_path, Base::prepare_ends;

  struct Segment {
    Eigen::Matrix<double, NZ, 1> end;
    Sensitivity sens;  // d end / d (z_k, u_k, u_k+1, duration)
  };

  // Variable index of segment parameter a of segment k.
  int parameter_var(std::size_t p, int k, int a) const {
    if (a < NZ) return var(p, k, a);
    if (a < NZ + NU) return var(p, k, NZ + (a - NZ));
    if (a < NZ + 2 * NU) return var(p, k + 1, NZ + (a - NZ - NU));
    return duration_var(p);
  }

  void layout() {
    const std::size_t np = spec_.phases.size();
    segments_.resize(np);
    for (std::size_t p = 0; p < np; ++p) segments_[p].resize(static_cast<std::size_t>(spec_.phases[p].intervals));
    walk_jacobian([&](int r, int c, double) {
      jac_pattern_.rows.push_back(r);
      jac_pattern_.cols.push_back(c);
    });
  }

  // One segment flown from its start node; with sensitivities when asked.
  Segment fly(const double* x, std::size_t p, int k, bool with_sensitivity, const ShootingOptions& opt,
              core::IntegrationStats& stats) const {
    const double w = width(p, k);
    const double duration = x[duration_var(p)];
    const double h = duration * w;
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
      // The variational equations need the rates' first derivatives only.
      using RateJet = Jet<NY, false>;
      std::array<RateJet, NX> xs;
      std::array<RateJet, NU> us;
      for (int a = 0; a < NX; ++a) xs[a] = RateJet::variable(y[a], a);
      for (int a = 0; a < NU; ++a) us[a] = RateJet::variable(u[a], NX + a);
      std::array<RateJet, NZ> F;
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
        row[NP - 1] += F[i].v * w;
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

  void prepare_objective(const double* x) override { prepare_ends(x); }

  void prepare(const double* x, bool with_sensitivity) {
    const bool same = have_cache_ && std::equal(x, x + n_, cache_x_.data());
    if (same && (have_sensitivity_ || !with_sensitivity)) return;
    // Invalid until every segment is flown: a segment whose integration
    // fails at x (a trial point outside the models' domain) throws and
    // leaves no cache claiming x.
    have_cache_ = false;
    cache_x_.assign(x, x + n_);
    stats_ = {};
    for (std::size_t p = 0; p < spec_.phases.size(); ++p) {
      for (int k = 0; k < spec_.phases[p].intervals; ++k)
        segments_[p][static_cast<std::size_t>(k)] = fly(x, p, k, with_sensitivity, options_, stats_);
      if constexpr (NC > 0) {
        for (int j = 0; j < points(p); ++j) {
          std::array<PointJet, NX> xs;
          std::array<PointJet, NU> us;
          point_inputs(x, p, j, xs, us);
          evaluate_path(p, j, xs, us);
        }
      }
    }
    prepare_ends(x);
    have_cache_ = true;
    have_sensitivity_ = with_sensitivity;
  }

  // Every Jacobian entry in a fixed order (the pattern is this order).
  template <class Sink>
  void walk_jacobian(const Sink& emit) const {
    for (std::size_t p = 0; p < spec_.phases.size(); ++p) {
      for (int k = 0; k < spec_.phases[p].intervals; ++k) {
        const Sensitivity& sens = segments_[p][static_cast<std::size_t>(k)].sens;
        for (int i = 0; i < NZ; ++i) {
          const int row = this->defect_row(p, k) + i;
          emit(row, var(p, k + 1, i), 1.0);
          // The duration column is shared by all segments of the phase but
          // each row lists it once.
          for (int a = 0; a < NP; ++a) emit(row, parameter_var(p, k, a), -sens(i, a));
        }
      }
      this->phase_jacobian(p, emit);
    }
    this->end_jacobian(emit);
  }

  ShootingOptions options_;
  SparsityPattern jac_pattern_, hess_pattern_;
  bool have_cache_ = false, have_sensitivity_ = false;
  std::vector<double> cache_x_;
  std::vector<std::vector<Segment>> segments_;
  core::IntegrationStats stats_;
};

}  // namespace ascentopt::optim
