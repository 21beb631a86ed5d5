#pragma once
// Multi-phase direct collocation of an optimal-control model into an Nlp:
// Hermite-Simpson (separated: midpoint states and controls are variables) or
// trapezoidal. Exact sparse derivatives: the model is evaluated once per
// collocation point with second-order jets over that point's states and
// controls, and every defect, path, linkage and terminal row is assembled
// from those small blocks (one block type bound to all points of a phase).
//
// A Model provides
//   static constexpr int NX, NQ, NU, NC, NT;
//     NX dynamic states (inputs of the rates), NQ quadrature states (their
//     rates depend on the dynamic states and controls only), NU controls,
//     NC path constraints per point, NT terminal constraints.
//   template <class T> void rates(int phase, const T* x, const T* u, T* dx, T* dq) const;
//   template <class T> void path(int phase, const T* x, const T* u, T* c) const;
//   template <class T> void terminal(const T* z, T* psi) const;   // z = (x, q) at the end
//   template <class T> T objective(const T* z) const;            // Mayer term at the end
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "optim/jet.hpp"
#include "optim/nlp.hpp"

namespace ascentopt::optim {

// multiple_shooting is optim/shooting.hpp's; the OcpSpec is shared.
enum class Transcription { hermite_simpson, trapezoidal, multiple_shooting };

struct PhaseSpec {
  int intervals = 20;
  // Interval breakpoints in normalised time: intervals + 1 increasing values
  // from 0 to 1 (collocation only; mesh refinement bisects where the error
  // is). Empty: equal intervals.
  std::vector<double> mesh;
  double duration_lo = 0.0, duration_hi = 0.0, duration_guess = 0.0, duration_scale = 1.0;
  Eigen::VectorXd z_lo, z_hi, z_scale;  // NX + NQ
  Eigen::VectorXd u_lo, u_hi, u_scale;  // NU
  Eigen::VectorXd c_lo, c_hi, c_scale;  // NC
  Eigen::VectorXd jump;                 // z at this phase's start minus z at the previous phase's end
  // ... plus this times the previous phase's duration (a stage dropped with
  // the propellant a free-length burn left in it); empty means zero.
  Eigen::VectorXd jump_per_previous_duration;
  // ... plus this times the previous phase's end state (NZ x NZ; a stage
  // dropped with what a state says is left in it, or a state reset); empty
  // means zero.
  Eigen::MatrixXd jump_per_previous_state;
  // Weight per control (objective units per control unit squared) of a
  // penalty w * integral over normalised time of (du/dtau)^2, added to the
  // minimised objective; empty or zero means none. A control whose effect is
  // linear (a subsonic wing: lift and drag both proportional to |alpha|) or
  // nil (a wing above the atmosphere) is otherwise singular, and the
  // collocated problem chatters instead of converging.
  Eigen::VectorXd control_smoothing;
  // Per control, a bound on |du/dt| (control units per second) between
  // consecutive points, as two rows linear in the controls and the phase
  // duration: u[j+1] - u[j] -/+ rate * dtau * T <=/>= 0. Empty or
  // non-finite entries: none. Collocation only.
  Eigen::VectorXd u_rate_max;
};

inline bool has_rate_bounds(const PhaseSpec& ph) {
  for (int c = 0; c < ph.u_rate_max.size(); ++c)
    if (std::isfinite(ph.u_rate_max[c])) return true;
  return false;
}

// One term w * (x[second] - x[first])^2 of a control-smoothing penalty.
struct SmoothingTerm {
  int first, second;
  double weight;
};

// The terms for the controls of consecutive points of a phase, at
// normalised times tau[j] and variable index control_var(j, c).
template <class ControlVar>
void add_smoothing_terms(const PhaseSpec& ph, const std::vector<double>& tau, const ControlVar& control_var,
                         std::vector<SmoothingTerm>& terms) {
  for (int c = 0; c < ph.control_smoothing.size(); ++c) {
    const double w = ph.control_smoothing[c];
    if (!(w > 0.0)) continue;
    for (std::size_t j = 0; j + 1 < tau.size(); ++j)
      terms.push_back({control_var(static_cast<int>(j), c), control_var(static_cast<int>(j) + 1, c),
                       w / (tau[j + 1] - tau[j])});
  }
}

inline double smoothing_value(const std::vector<SmoothingTerm>& terms, const double* x) {
  double v = 0.0;
  for (const SmoothingTerm& t : terms) v += t.weight * (x[t.second] - x[t.first]) * (x[t.second] - x[t.first]);
  return v;
}

inline void add_smoothing_gradient(const std::vector<SmoothingTerm>& terms, const double* x, double* grad) {
  for (const SmoothingTerm& t : terms) {
    const double d = 2.0 * t.weight * (x[t.second] - x[t.first]);
    grad[t.second] += d;
    grad[t.first] -= d;
  }
}

// The linear part of a phase linkage: z_start(p) - z_end(p-1) - rate T(p-1)
// - E z_end(p-1) = jump. Shared by every transcription.
inline double jump_state_coefficient(const PhaseSpec& ph, int i, int k) {
  const Eigen::MatrixXd& e = ph.jump_per_previous_state;
  return e.rows() > i && e.cols() > k ? e(i, k) : 0.0;
}

struct OcpSpec {
  std::vector<PhaseSpec> phases;
  Eigen::VectorXd initial_lo, initial_hi;                  // z at the very first point
  Eigen::VectorXd terminal_lo, terminal_hi, terminal_scale;  // NT
  bool maximize = true;
  double objective_scale = 1.0;
  Transcription transcription = Transcription::hermite_simpson;
};

// Trajectory samples of one phase at its collocation points.
struct PhaseTrajectory {
  double start_time = 0.0, duration = 0.0;
  std::vector<double> tau;                 // normalised time in [0, 1]
  std::vector<Eigen::VectorXd> z, u;
};

using GuessFunction = std::function<void(int phase, double tau, double* z, double* u)>;

template <class Model>
class Collocation final : public Nlp {
 public:
  static constexpr int NX = Model::NX, NQ = Model::NQ, NU = Model::NU, NC = Model::NC, NT = Model::NT;
  static constexpr int NZ = NX + NQ;  // states per point
  static constexpr int NY = NX + NU;  // inputs of the rates
  static constexpr int S = NZ + NU;   // variables per point
  using PointJet = Jet<NY>;
  using EndJet = Jet<NZ>;

  Collocation(const Model& model, OcpSpec spec) : model_(model), spec_(std::move(spec)) { layout(); }

  void set_guess(const std::vector<double>& durations, const GuessFunction& guess) {
    guess_ = Eigen::VectorXd::Zero(n_);
    for (std::size_t p = 0; p < spec_.phases.size(); ++p) {
      guess_[phase_offset_[p]] = durations[p];
      for (int j = 0; j < points_[p]; ++j) guess(static_cast<int>(p), tau(p, j), &guess_[var(p, j, 0)], &guess_[var(p, j, NZ)]);
    }
  }
  void set_start(const Eigen::VectorXd& x) { guess_ = x; }

  int num_variables() const override { return n_; }
  int num_constraints() const override { return m_; }
  int points(std::size_t p) const { return points_[p]; }
  int intervals(std::size_t p) const { return spec_.phases[p].intervals; }
  double tau(std::size_t p, int j) const {
    const std::vector<double>& node = node_tau_[p];
    if (!hs()) return node[static_cast<std::size_t>(j)];
    const auto k = static_cast<std::size_t>(j / 2);
    return j % 2 == 0 ? node[k] : 0.5 * (node[k] + node[k + 1]);
  }
  // Normalised width of interval k of phase p.
  double width(std::size_t p, int k) const {
    return node_tau_[p][static_cast<std::size_t>(k) + 1] - node_tau_[p][static_cast<std::size_t>(k)];
  }
  int var(std::size_t p, int j, int comp) const { return phase_offset_[p] + 1 + j * S + comp; }
  int duration_var(std::size_t p) const { return phase_offset_[p]; }
  const OcpSpec& spec() const { return spec_; }
  const Model& model() const { return model_; }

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
      for (int j = 0; j < points_[p]; ++j) {
        for (int l = 0; l < NC; ++l) {
          gl[path_row_[p] + j * NC + l] = ph.c_lo[l];
          gu[path_row_[p] + j * NC + l] = ph.c_hi[l];
        }
      }
      if (p > 0) {
        for (int i = 0; i < NZ; ++i) gl[link_row_[p] + i] = gu[link_row_[p] + i] = ph.jump[i];
      }
    }
    for (int l = 0; l < NT; ++l) {
      gl[terminal_row_ + l] = spec_.terminal_lo[l];
      gu[terminal_row_ + l] = spec_.terminal_hi[l];
    }
    for (const RateRow& r : rate_rows_) {
      gl[r.row] = r.upper ? -1e20 : 0.0;
      gu[r.row] = r.upper ? 0.0 : 1e20;
    }
  }

  Eigen::VectorXd initial_guess() const override { return guess_; }

  double objective(const double* x) override {
    prepare(x);
    return sign() * end_objective_.v + smoothing_value(smoothing_, x);
  }
  void objective_gradient(const double* x, double* grad) override {
    prepare(x);
    std::fill(grad, grad + n_, 0.0);
    for (int a = 0; a < NZ; ++a) grad[end_var(a)] = sign() * end_objective_.g[a];
    add_smoothing_gradient(smoothing_, x, grad);
  }

  void constraints(const double* x, double* g) override {
    prepare(x);
    walk_constraints(x, g);
  }

  const SparsityPattern& jacobian_pattern() const override { return jac_pattern_; }
  void jacobian_values(const double* x, double* values) override {
    prepare(x);
    std::fill(values, values + jac_pattern_.size(), 0.0);
    std::size_t e = 0;
    walk_jacobian(x, [&](int, int, double v) { values[jac_slot_[e++]] += v; });
  }

  const SparsityPattern& hessian_pattern() const override { return hess_pattern_; }
  void hessian_values(const double* x, double sigma, const double* lambda, double* values) override {
    prepare(x);
    std::fill(values, values + hess_pattern_.size(), 0.0);
    std::size_t e = 0;
    walk_hessian(x, sigma, lambda, [&](int, int, double v) { values[hess_slot_[e++]] += v; });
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
      const int per = hs() ? 2 * NZ : NZ;
      for (int k = 0; k < ph.intervals; ++k)
        for (int r = 0; r < per; ++r) s[defect_row_[p] + k * per + r] = ph.z_scale[r % NZ];
      for (int j = 0; j < points_[p]; ++j)
        for (int l = 0; l < NC; ++l) s[path_row_[p] + j * NC + l] = ph.c_scale[l];
      if (p > 0)
        for (int i = 0; i < NZ; ++i) s[link_row_[p] + i] = ph.z_scale[i];
    }
    for (int l = 0; l < NT; ++l) s[terminal_row_ + l] = spec_.terminal_scale[l];
    for (const RateRow& r : rate_rows_) s[r.row] = r.scale;
    return s;
  }
  double objective_scaling() const override { return spec_.objective_scale; }

  // The trajectory at the collocation points of a solution x.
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

  // Relative local error of each interval: the states integrated over the
  // interval (RK4, the controls interpolated as the transcription assumes)
  // against the collocated end state, scaled per component.
  std::vector<double> interval_errors(const Eigen::VectorXd& x, std::size_t p, int substeps = 16) const {
    const PhaseSpec& ph = spec_.phases[p];
    std::vector<double> err(static_cast<std::size_t>(ph.intervals), 0.0);
    for (int k = 0; k < ph.intervals; ++k) {
      const double h = x[duration_var(p)] * width(p, k);
      const int j0 = hs() ? 2 * k : k, j1 = hs() ? 2 * k + 2 : k + 1;
      auto control = [&](double s) {  // s in [0, 1] across the interval
        Eigen::Matrix<double, NU, 1> u;
        for (int i = 0; i < NU; ++i) {
          const double a = x[var(p, j0, NZ + i)], b = x[var(p, j1, NZ + i)];
          if (hs()) {
            const double m = x[var(p, j0 + 1, NZ + i)];  // quadratic through the three points
            u[i] = a * (1 - s) * (1 - 2 * s) + 4 * m * s * (1 - s) + b * s * (2 * s - 1);
          } else {
            u[i] = a + s * (b - a);
          }
        }
        return u;
      };
      auto f = [&](const Eigen::Matrix<double, NZ, 1>& z, double s) {
        Eigen::Matrix<double, NZ, 1> dz;
        const Eigen::Matrix<double, NU, 1> u = control(s);
        model_.rates(static_cast<int>(p), z.data(), u.data(), dz.data(), dz.data() + NX);
        return dz;
      };
      Eigen::Matrix<double, NZ, 1> z = x.segment(var(p, j0, 0), NZ);
      const double ds = 1.0 / substeps;
      for (int n = 0; n < substeps; ++n) {
        const double s = n * ds;
        const auto k1 = f(z, s);
        const auto k2 = f(z + 0.5 * h * ds * k1, s + 0.5 * ds);
        const auto k3 = f(z + 0.5 * h * ds * k2, s + 0.5 * ds);
        const auto k4 = f(z + h * ds * k3, s + ds);
        z += h * ds / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
      }
      double e = 0.0;
      for (int i = 0; i < NZ; ++i) e = std::max(e, std::abs(z[i] - x[var(p, j1, i)]) * ph.z_scale[i]);
      err[static_cast<std::size_t>(k)] = e;
    }
    return err;
  }

 private:
  bool hs() const { return spec_.transcription == Transcription::hermite_simpson; }
  double jump_rate(std::size_t p, int i) const {
    const Eigen::VectorXd& r = spec_.phases[p].jump_per_previous_duration;
    return r.size() == NZ ? r[i] : 0.0;
  }
  double sign() const { return spec_.maximize ? -1.0 : 1.0; }
  int end_var(int a) const {
    const std::size_t p = spec_.phases.size() - 1;
    return var(p, points_[p] - 1, a);
  }
  // Variable index of rate input a (state x_a for a < NX, else control) at point j.
  int input_var(std::size_t p, int j, int a) const { return a < NX ? var(p, j, a) : var(p, j, NZ + (a - NX)); }

  void layout() {
    const std::size_t np = spec_.phases.size();
    if (np == 0) throw std::invalid_argument("collocation: no phases");
    if (spec_.transcription == Transcription::multiple_shooting)
      throw std::invalid_argument("collocation: multiple shooting is optim::MultipleShooting");
    phase_offset_.resize(np);
    node_tau_.clear();
    points_.resize(np);
    defect_row_.resize(np);
    path_row_.resize(np);
    link_row_.assign(np, -1);
    n_ = 0;
    m_ = 0;
    for (std::size_t p = 0; p < np; ++p) {
      const int k = spec_.phases[p].intervals;
      if (k < 1) throw std::invalid_argument("collocation: a phase needs at least one interval");
      std::vector<double> node = spec_.phases[p].mesh;
      if (node.empty()) {
        for (int i = 0; i <= k; ++i) node.push_back(static_cast<double>(i) / k);
      } else {
        bool ok = static_cast<int>(node.size()) == k + 1 && node.front() == 0.0 && node.back() == 1.0;
        for (std::size_t i = 1; ok && i < node.size(); ++i) ok = node[i] > node[i - 1];
        if (!ok) throw std::invalid_argument("collocation: a phase mesh must rise from 0 to 1 in intervals + 1 points");
      }
      node_tau_.push_back(std::move(node));
      points_[p] = hs() ? 2 * k + 1 : k + 1;
      phase_offset_[p] = n_;
      n_ += 1 + points_[p] * S;
      defect_row_[p] = m_;
      m_ += k * (hs() ? 2 * NZ : NZ);
      path_row_[p] = m_;
      m_ += points_[p] * NC;
      if (p > 0) {
        link_row_[p] = m_;
        m_ += NZ;
      }
    }
    terminal_row_ = m_;
    m_ += NT;
    rate_rows_.clear();
    for (std::size_t p = 0; p < np; ++p) {
      const PhaseSpec& ph = spec_.phases[p];
      for (int c = 0; c < ph.u_rate_max.size() && c < NU; ++c) {
        const double r = ph.u_rate_max[c];
        if (!std::isfinite(r)) continue;
        if (!(r >= 0.0)) throw std::invalid_argument("collocation: a control rate bound must be >= 0");
        for (int j = 0; j + 1 < points_[p]; ++j) {
          const double dtau = tau(p, j + 1) - tau(p, j);
          for (const bool upper : {true, false})
            rate_rows_.push_back({m_++, var(p, j, NZ + c), var(p, j + 1, NZ + c), duration_var(p),
                                  (upper ? -1.0 : 1.0) * r * dtau, upper, ph.u_scale[c]});
        }
      }
    }
    point_jets_.resize(np);
    path_jets_.resize(np);
    for (std::size_t p = 0; p < np; ++p) {
      point_jets_[p].resize(static_cast<std::size_t>(points_[p]));
      path_jets_[p].resize(static_cast<std::size_t>(points_[p]));
    }
    smoothing_.clear();
    for (std::size_t p = 0; p < np; ++p) {
      std::vector<double> taus(static_cast<std::size_t>(points_[p]));
      for (int j = 0; j < points_[p]; ++j) taus[static_cast<std::size_t>(j)] = tau(p, j);
      add_smoothing_terms(spec_.phases[p], taus, [&](int j, int c) { return var(p, j, NZ + c); }, smoothing_);
    }
    guess_ = Eigen::VectorXd::Zero(n_);
    // Sparsity from one structural walk (values ignored), duplicates merged.
    Eigen::VectorXd x0 = Eigen::VectorXd::Zero(n_);
    build_pattern(jac_pattern_, jac_slot_, false);
    build_pattern(hess_pattern_, hess_slot_, true);
  }

  void build_pattern(SparsityPattern& pattern, std::vector<int>& slots, bool hessian) {
    std::unordered_map<long long, int> index;
    auto add = [&](int r, int c, double) {
      if (hessian && c > r) std::swap(r, c);
      const long long key = static_cast<long long>(r) * n_ + c;
      auto it = index.find(key);
      if (it == index.end()) {
        it = index.emplace(key, static_cast<int>(pattern.rows.size())).first;
        pattern.rows.push_back(r);
        pattern.cols.push_back(c);
      }
      slots.push_back(it->second);
    };
    structural_ = true;
    if (hessian) {
      std::vector<double> lambda(static_cast<std::size_t>(m_), 1.0);
      walk_hessian(nullptr, 1.0, lambda.data(), add);
    } else {
      walk_jacobian(nullptr, add);
    }
    structural_ = false;
  }

  void prepare(const double* x) {
    if (have_cache_ && std::equal(x, x + n_, cache_x_.data())) return;
    cache_x_.assign(x, x + n_);
    have_cache_ = true;
    for (std::size_t p = 0; p < spec_.phases.size(); ++p) {
      for (int j = 0; j < points_[p]; ++j) {
        std::array<PointJet, NX> xs;
        std::array<PointJet, NU> us;
        for (int a = 0; a < NX; ++a) xs[a] = PointJet::variable(x[var(p, j, a)], a);
        for (int a = 0; a < NU; ++a) us[a] = PointJet::variable(x[var(p, j, NZ + a)], NX + a);
        auto& F = point_jets_[p][static_cast<std::size_t>(j)];
        model_.rates(static_cast<int>(p), xs.data(), us.data(), F.data(), F.data() + NX);
        if constexpr (NC > 0) model_.path(static_cast<int>(p), xs.data(), us.data(), path_jets_[p][static_cast<std::size_t>(j)].data());
      }
    }
    std::array<EndJet, NZ> zf;
    for (int a = 0; a < NZ; ++a) zf[a] = EndJet::variable(x[end_var(a)], a);
    if constexpr (NT > 0) model_.terminal(zf.data(), terminal_jets_.data());
    end_objective_ = model_.objective(zf.data());
  }

  // Defect coefficient of point j's rates in each row type: HS Simpson uses
  // (1, 4, 1)/6 over (node k, midpoint, node k+1), the HS midpoint row
  // (1, -1)/8 over the two nodes, the trapezoid (1, 1)/2.
  struct Term {
    int point;
    double coef;
  };

  void walk_constraints(const double* x, double* g) const {
    for (std::size_t p = 0; p < spec_.phases.size(); ++p) {
      const PhaseSpec& ph = spec_.phases[p];
      const auto& F = point_jets_[p];
      for (int k = 0; k < ph.intervals; ++k) {
        const double h = x[duration_var(p)] * width(p, k);
        for (int i = 0; i < NZ; ++i) {
          if (hs()) {
            const int a = 2 * k, m = 2 * k + 1, b = 2 * k + 2;
            g[defect_row_[p] + k * 2 * NZ + i] =
                x[var(p, b, i)] - x[var(p, a, i)] - h / 6.0 * (F[a][i].v + 4.0 * F[m][i].v + F[b][i].v);
            g[defect_row_[p] + k * 2 * NZ + NZ + i] =
                x[var(p, m, i)] - 0.5 * (x[var(p, a, i)] + x[var(p, b, i)]) - h / 8.0 * (F[a][i].v - F[b][i].v);
          } else {
            g[defect_row_[p] + k * NZ + i] =
                x[var(p, k + 1, i)] - x[var(p, k, i)] - h / 2.0 * (F[k][i].v + F[k + 1][i].v);
          }
        }
      }
      for (int j = 0; j < points_[p]; ++j)
        for (int l = 0; l < NC; ++l) g[path_row_[p] + j * NC + l] = path_jets_[p][static_cast<std::size_t>(j)][l].v;
      if (p > 0) {
        for (int i = 0; i < NZ; ++i)
        {
          double v = x[var(p, 0, i)] - x[var(p - 1, points_[p - 1] - 1, i)] - jump_rate(p, i) * x[duration_var(p - 1)];
          for (int k = 0; k < NZ; ++k) v -= jump_state_coefficient(ph, i, k) * x[var(p - 1, points_[p - 1] - 1, k)];
          g[link_row_[p] + i] = v;
        }
      }
    }
    for (int l = 0; l < NT; ++l) g[terminal_row_ + l] = terminal_jets_[l].v;
    for (const RateRow& r : rate_rows_) g[r.row] = x[r.second] - x[r.first] + r.duration_coef * x[r.duration];
  }

  template <class Emit>
  void defect_rows(int k, const Emit& emit_row) const {
    // emit_row(row offset within the interval, self/neighbour variable terms, rate terms, coefficient scale)
    if (hs()) {
      const int a = 2 * k, m = 2 * k + 1, b = 2 * k + 2;
      emit_row(0, std::array<Term, 3>{{{b, 1.0}, {a, -1.0}, {a, 0.0}}}, std::array<Term, 3>{{{a, 1.0}, {m, 4.0}, {b, 1.0}}},
               1.0 / 6.0);
      emit_row(NZ, std::array<Term, 3>{{{m, 1.0}, {a, -0.5}, {b, -0.5}}}, std::array<Term, 3>{{{a, 1.0}, {b, -1.0}, {b, 0.0}}},
               1.0 / 8.0);
    } else {
      emit_row(0, std::array<Term, 3>{{{k + 1, 1.0}, {k, -1.0}, {k, 0.0}}},
               std::array<Term, 3>{{{k, 1.0}, {k + 1, 1.0}, {k + 1, 0.0}}}, 1.0 / 2.0);
    }
  }

  template <class Sink>
  void walk_jacobian(const double* x, const Sink& emit) const {
    for (std::size_t p = 0; p < spec_.phases.size(); ++p) {
      const PhaseSpec& ph = spec_.phases[p];
      const int K = ph.intervals;
      const int per = hs() ? 2 * NZ : NZ;
      const auto& F = point_jets_[p];
      for (int k = 0; k < K; ++k) {
        const double w = width(p, k);
        const double h = structural_ ? 1.0 : x[duration_var(p)] * w;
        defect_rows(k, [&](int row_offset, const std::array<Term, 3>& self, const std::array<Term, 3>& rates, double scale) {
          for (int i = 0; i < NZ; ++i) {
            const int row = defect_row_[p] + k * per + row_offset + i;
            for (const Term& t : self)
              if (t.coef != 0.0) emit(row, var(p, t.point, i), t.coef);
            double dT = 0.0;
            for (const Term& t : rates) {
              if (t.coef == 0.0) continue;
              const auto& Fi = F[static_cast<std::size_t>(t.point)][i];
              for (int a = 0; a < NY; ++a) emit(row, input_var(p, t.point, a), -h * scale * t.coef * Fi.g[a]);
              dT += t.coef * Fi.v;
            }
            emit(row, duration_var(p), -scale * dT * w);
          }
        });
      }
      for (int j = 0; j < points_[p]; ++j)
        for (int l = 0; l < NC; ++l)
          for (int a = 0; a < NY; ++a)
            emit(path_row_[p] + j * NC + l, input_var(p, j, a), path_jets_[p][static_cast<std::size_t>(j)][l].g[a]);
      if (p > 0) {
        for (int i = 0; i < NZ; ++i) {
          emit(link_row_[p] + i, var(p, 0, i), 1.0);
          emit(link_row_[p] + i, var(p - 1, points_[p - 1] - 1, i), -1.0);
          if (jump_rate(p, i) != 0.0) emit(link_row_[p] + i, duration_var(p - 1), -jump_rate(p, i));
          for (int k = 0; k < NZ; ++k)
            if (jump_state_coefficient(ph, i, k) != 0.0)
              emit(link_row_[p] + i, var(p - 1, points_[p - 1] - 1, k), -jump_state_coefficient(ph, i, k));
        }
      }
    }
    for (int l = 0; l < NT; ++l)
      for (int a = 0; a < NZ; ++a) emit(terminal_row_ + l, end_var(a), terminal_jets_[l].g[a]);
    for (const RateRow& r : rate_rows_) {
      emit(r.row, r.second, 1.0);
      emit(r.row, r.first, -1.0);
      emit(r.row, r.duration, r.duration_coef);
    }
  }

  template <class Sink>
  void walk_hessian(const double* x, double sigma, const double* lambda, const Sink& emit) const {
    for (std::size_t p = 0; p < spec_.phases.size(); ++p) {
      const PhaseSpec& ph = spec_.phases[p];
      const int K = ph.intervals;
      const double duration = structural_ ? 1.0 : x[duration_var(p)];
      const int per = hs() ? 2 * NZ : NZ;
      const auto& F = point_jets_[p];
      // mu[j][i]: the multiplier-weighted coefficient of F_i at point j, per
      // unit of phase duration.
      mu_.assign(static_cast<std::size_t>(points_[p]) * NZ, 0.0);
      for (int k = 0; k < K; ++k) {
        const double w = width(p, k);
        defect_rows(k, [&](int row_offset, const std::array<Term, 3>&, const std::array<Term, 3>& rates, double scale) {
          for (int i = 0; i < NZ; ++i) {
            const double l = lambda[defect_row_[p] + k * per + row_offset + i];
            for (const Term& t : rates)
              if (t.coef != 0.0) mu_[static_cast<std::size_t>(t.point) * NZ + i] -= w * scale * t.coef * l;
          }
        });
      }
      for (int j = 0; j < points_[p]; ++j) {
        const auto& Fj = F[static_cast<std::size_t>(j)];
        const auto& Cj = path_jets_[p][static_cast<std::size_t>(j)];
        for (int a = 0; a < NY; ++a) {
          double cross = 0.0;
          for (int i = 0; i < NZ; ++i) cross += mu_[static_cast<std::size_t>(j) * NZ + i] * Fj[i].g[a];
          emit(duration_var(p), input_var(p, j, a), cross);
          for (int b = 0; b <= a; ++b) {
            double v = 0.0;
            for (int i = 0; i < NZ; ++i) v += mu_[static_cast<std::size_t>(j) * NZ + i] * Fj[i].h(a, b);
            v *= duration;
            for (int l = 0; l < NC; ++l) v += lambda[path_row_[p] + j * NC + l] * Cj[l].h(a, b);
            emit(input_var(p, j, a), input_var(p, j, b), v);
          }
        }
      }
    }
    for (int a = 0; a < NZ; ++a) {
      for (int b = 0; b <= a; ++b) {
        double v = sigma * sign() * end_objective_.h(a, b);
        for (int l = 0; l < NT; ++l) v += lambda[terminal_row_ + l] * terminal_jets_[l].h(a, b);
        emit(end_var(a), end_var(b), v);
      }
    }
    for (const SmoothingTerm& t : smoothing_) {
      const double v = 2.0 * sigma * t.weight;
      emit(t.first, t.first, v);
      emit(t.second, t.second, v);
      emit(t.second, t.first, -v);
    }
  }

  const Model& model_;
  OcpSpec spec_;
  int n_ = 0, m_ = 0, terminal_row_ = 0;
  std::vector<int> phase_offset_, points_, defect_row_, path_row_, link_row_;
  std::vector<std::vector<double>> node_tau_;  // per phase, the interval breakpoints
  Eigen::VectorXd guess_;
  SparsityPattern jac_pattern_, hess_pattern_;
  std::vector<int> jac_slot_, hess_slot_;
  std::vector<SmoothingTerm> smoothing_;
  struct RateRow {
    int row, first, second, duration;
    double duration_coef;  // -/+ rate * dtau
    bool upper;            // <= 0, else >= 0
    double scale;
  };
  std::vector<RateRow> rate_rows_;
  bool structural_ = false;
  bool have_cache_ = false;
  std::vector<double> cache_x_;
  std::vector<std::vector<std::array<PointJet, NZ>>> point_jets_;
  std::vector<std::vector<std::array<PointJet, (NC > 0 ? NC : 1)>>> path_jets_;
  std::array<EndJet, (NT > 0 ? NT : 1)> terminal_jets_{};
  EndJet end_objective_;
  mutable std::vector<double> mu_;
};

}  // namespace ascentopt::optim
