#pragma once
// Multi-phase direct collocation of an optimal-control model (optim/ocp.hpp's
// OcpModel) into an Nlp: Hermite-Simpson, separated (midpoint states and
// controls are variables) or compressed (the midpoint states are the
// nodes' Hermite interpolant, eliminated), or trapezoidal. Exact sparse
// derivatives: the
// model is evaluated once per collocation point with second-order jets over
// that point's states and controls, and every defect row is assembled from
// those small blocks (one block type bound to all points of a phase); the
// path, linkage, terminal and rate rows are the shared OcpTranscription's.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "optim/ocp.hpp"

namespace ascentopt::optim {

template <OcpModel Model>
class Collocation final : public OcpTranscription<Model> {
  using Base = OcpTranscription<Model>;

 public:
  using Base::NX, Base::NQ, Base::NU, Base::NC, Base::NT, Base::NZ, Base::NY, Base::S;
  using typename Base::PointJet;
  using Base::var, Base::duration_var, Base::width, Base::points, Base::tau, Base::spec, Base::point_has_states;
  using Base::is_variable_state, Base::variable_states, Base::variable_state;

  Collocation(const Model& model, OcpSpec spec) : Base(model, std::move(spec), grid_for(spec.transcription)) { layout(); }

  // Ipopt asks for the constraints at every trial point of its line search
  // and for the derivatives only at the point it accepts, so the values come
  // from a double evaluation and the jets only when derivatives are asked.
  void constraints(const double* x, double* g) override {
    prepare_values(x);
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

  // Relative local error of each interval: the states integrated over the
  // interval (RK4, the controls interpolated as the transcription assumes)
  // against the collocated end state, scaled per component.
  std::vector<double> interval_errors(const Eigen::VectorXd& x, std::size_t p, int substeps = 16) const {
    const PhaseSpec& ph = spec_.phases[p];
    std::vector<double> err(static_cast<std::size_t>(ph.intervals), 0.0);
    // Every state, passengers too, as the transcription's rows impose them.
    // A passenger starts from zero here: its rates do not read it, so the
    // errors are those of its true values.
    const std::vector<Eigen::VectorXd> zs = this->phase_trajectory(x, p, Eigen::VectorXd::Zero(NZ)).z;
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
      Eigen::Matrix<double, NZ, 1> z = zs[static_cast<std::size_t>(j0)];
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
      for (int i = 0; i < NZ; ++i) e = std::max(e, std::abs(z[i] - zs[static_cast<std::size_t>(j1)][i]) * ph.z_scale[i]);
      err[static_cast<std::size_t>(k)] = e;
    }
    return err;
  }

 private:
  using Base::model_, Base::spec_, Base::grid_, Base::n_, Base::m_;
  using Base::input_var, Base::defect_row, Base::state_row, Base::point_inputs, Base::evaluate_path, Base::prepare_ends;
  using Base::path_jet, Base::path_multiplier;

  static PointGrid grid_for(Transcription t) {
    if (t == Transcription::multiple_shooting)
      throw std::invalid_argument("collocation: multiple shooting is optim::MultipleShooting");
    if (t == Transcription::hermite_simpson_compressed) return PointGrid{2, 1, "collocation", false};
    return t == Transcription::hermite_simpson ? PointGrid{2, 2, "collocation"} : PointGrid{1, 1, "collocation"};
  }
  bool hs() const { return is_hermite_simpson(spec_.transcription); }
  bool compressed() const { return spec_.transcription == Transcription::hermite_simpson_compressed; }

  void layout() {
    const std::size_t np = spec_.phases.size();
    point_jets_.resize(np);
    for (std::size_t p = 0; p < np; ++p) point_jets_[p].resize(static_cast<std::size_t>(points(p)));
    // Sparsity from one structural walk (values ignored), duplicates merged.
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

  void prepare_objective(const double* x) override { prepare(x); }
  void prepare_objective_value(const double* x) override { prepare_values(x); }

  bool at(const std::vector<double>& cached, const double* x) const { return std::equal(x, x + n_, cached.data()); }

  // Every jet at x: values, first and second derivatives.
  void prepare(const double* x) {
    if (have_cache_ && at(cache_x_, x)) return;
    // Invalid until every point is evaluated: a model that throws at x (a
    // trial point outside its domain) leaves no cache claiming x.
    have_cache_ = have_values_ = false;
    cache_x_.assign(x, x + n_);
    for (std::size_t p = 0; p < spec_.phases.size(); ++p) {
      for (int j = 0; j < points(p); ++j) {
        if (!point_has_states(j)) continue;
        std::array<PointJet, NX> xs;
        std::array<PointJet, NU> us;
        point_inputs(x, p, j, xs, us);
        auto& F = point_jets_[p][static_cast<std::size_t>(j)];
        model_.rates(static_cast<int>(p), xs.data(), us.data(), F.data(), F.data() + NX);
        evaluate_path(p, j, xs, us);
      }
      // A compressed midpoint's jets are over its derived states (and its
      // controls); walk_jacobian and walk_hessian chain them to the nodes.
      for (int k = 0; compressed() && k < spec_.phases[p].intervals; ++k) {
        const std::array<double, NX> xm = midpoint_states(x, p, k);
        std::array<PointJet, NX> xs;
        std::array<PointJet, NU> us;
        for (int a = 0; a < NX; ++a) xs[a] = PointJet::variable(xm[a], a);
        for (int a = 0; a < NU; ++a) us[a] = PointJet::variable(x[var(p, 2 * k + 1, NZ + a)], NX + a);
        auto& F = point_jets_[p][static_cast<std::size_t>(2 * k + 1)];
        model_.rates(static_cast<int>(p), xs.data(), us.data(), F.data(), F.data() + NX);
        evaluate_path(p, 2 * k + 1, xs, us);
      }
    }
    prepare_ends(x);
    have_cache_ = true;
  }

  // The jets' values at x alone (their derivatives are then stale until
  // prepare(x) is called at the same point).
  void prepare_values(const double* x) {
    if ((have_cache_ && at(cache_x_, x)) || (have_values_ && at(values_x_, x))) return;
    have_cache_ = have_values_ = false;  // the values below overwrite the jets'
    values_x_.assign(x, x + n_);
    for (std::size_t p = 0; p < spec_.phases.size(); ++p) {
      auto evaluate = [&](int j, const std::array<double, NX>& xs) {
        std::array<double, NU> us;
        for (int a = 0; a < NU; ++a) us[a] = x[var(p, j, NZ + a)];
        std::array<double, NZ> f;
        model_.rates(static_cast<int>(p), xs.data(), us.data(), f.data(), f.data() + NX);
        auto& F = point_jets_[p][static_cast<std::size_t>(j)];
        for (int i = 0; i < NZ; ++i) F[i].v = f[i];
        this->evaluate_path_values(p, j, xs.data(), us.data());
      };
      for (int j = 0; j < points(p); ++j) {
        if (!point_has_states(j)) continue;
        std::array<double, NX> xs;
        for (int a = 0; a < NX; ++a) xs[a] = x[var(p, j, a)];
        evaluate(j, xs);
      }
      // A compressed midpoint's states come from both its nodes' rates.
      for (int k = 0; compressed() && k < spec_.phases[p].intervals; ++k) evaluate(2 * k + 1, midpoint_states(x, p, k));
    }
    this->prepare_end_values(x);
    have_values_ = true;
  }

  // The dynamic states at interval k's midpoint as compressed
  // Hermite-Simpson derives them, from the nodes' states and rate values
  // (prepared): x_m = (x_a + x_b) / 2 + h (f_a - f_b) / 8.
  std::array<double, NX> midpoint_states(const double* x, std::size_t p, int k) const {
    const auto& F = point_jets_[p];
    const int a = 2 * k, b = 2 * k + 2;
    const double h = x[duration_var(p)] * width(p, k);
    std::array<double, NX> xm;
    for (int i = 0; i < NX; ++i) xm[i] = hermite_midpoint(x[var(p, a, i)], x[var(p, b, i)], F[a][i].v, F[b][i].v, h);
    return xm;
  }

  // Compressed Hermite-Simpson: the derivatives of a midpoint's inputs
  // y_m = (x_m, u_m) with respect to the interval's variables Y = (inputs
  // of node a, inputs of node b, u_m, T), from the nodes' prepared jets.
  static constexpr int NM = 2 * NY + NU + 1;  // |Y|
  using MidpointChain = Eigen::Matrix<double, NY, NM>;
  MidpointChain midpoint_chain(double duration, std::size_t p, int k) const {
    const auto& F = point_jets_[p];
    const int a = 2 * k, b = 2 * k + 2;
    const double w = width(p, k), h = duration * w;
    MidpointChain D = MidpointChain::Zero();
    for (int c = 0; c < NX; ++c) {
      for (int d = 0; d < NY; ++d) {
        D(c, d) = h / 8.0 * F[a][c].g[d];
        D(c, NY + d) = -h / 8.0 * F[b][c].g[d];
      }
      D(c, c) += 0.5;
      D(c, NY + c) += 0.5;
      D(c, NM - 1) = w / 8.0 * (F[a][c].v - F[b][c].v);
    }
    for (int c = 0; c < NU; ++c) D(NX + c, 2 * NY + c) = 1.0;
    return D;
  }
  // The variable index of each entry of Y.
  std::array<int, NM> midpoint_chain_vars(std::size_t p, int k) const {
    std::array<int, NM> v;
    for (int d = 0; d < NY; ++d) {
      v[static_cast<std::size_t>(d)] = input_var(p, 2 * k, d);
      v[static_cast<std::size_t>(NY + d)] = input_var(p, 2 * k + 2, d);
    }
    for (int c = 0; c < NU; ++c) v[static_cast<std::size_t>(2 * NY + c)] = var(p, 2 * k + 1, NZ + c);
    v[NM - 1] = duration_var(p);
    return v;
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
        const int row = defect_row(p, k), nzv = variable_states();
        for (int r = 0; r < nzv; ++r) {
          const int i = variable_state(r);
          if (hs()) {
            const int a = 2 * k, m = 2 * k + 1, b = 2 * k + 2;
            g[row + r] = x[var(p, b, i)] - x[var(p, a, i)] - h / 6.0 * (F[a][i].v + 4.0 * F[m][i].v + F[b][i].v);
            if (compressed()) continue;
            g[row + nzv + r] =
                x[var(p, m, i)] - 0.5 * (x[var(p, a, i)] + x[var(p, b, i)]) - h / 8.0 * (F[a][i].v - F[b][i].v);
          } else {
            g[row + r] = x[var(p, k + 1, i)] - x[var(p, k, i)] - h / 2.0 * (F[k][i].v + F[k + 1][i].v);
          }
        }
      }
      this->phase_constraints(x, p, g);
    }
    this->end_constraints(x, g);
  }

  template <class Emit>
  void defect_rows(int k, const Emit& emit_row) const {
    // emit_row(row offset within the interval, self/neighbour variable terms, rate terms, coefficient scale)
    if (hs()) {
      const int a = 2 * k, m = 2 * k + 1, b = 2 * k + 2;
      emit_row(0, std::array<Term, 3>{{{b, 1.0}, {a, -1.0}, {a, 0.0}}}, std::array<Term, 3>{{{a, 1.0}, {m, 4.0}, {b, 1.0}}},
               1.0 / 6.0);
      emit_row(variable_states(), std::array<Term, 3>{{{m, 1.0}, {a, -0.5}, {b, -0.5}}}, std::array<Term, 3>{{{a, 1.0}, {b, -1.0}, {b, 0.0}}},
               1.0 / 8.0);
    } else {
      emit_row(0, std::array<Term, 3>{{{k + 1, 1.0}, {k, -1.0}, {k, 0.0}}},
               std::array<Term, 3>{{{k, 1.0}, {k + 1, 1.0}, {k + 1, 0.0}}}, 1.0 / 2.0);
    }
  }

  template <class Sink>
  void walk_jacobian(const double* x, const Sink& emit) const {
    for (std::size_t p = 0; p < spec_.phases.size(); ++p) {
      const int K = spec_.phases[p].intervals;
      const auto& F = point_jets_[p];
      for (int k = 0; compressed() && k < K; ++k) compressed_jacobian(x, p, k, emit);
      for (int k = 0; !compressed() && k < K; ++k) {
        const double w = width(p, k);
        const double h = structural_ ? 1.0 : x[duration_var(p)] * w;
        defect_rows(k, [&](int row_offset, const std::array<Term, 3>& self, const std::array<Term, 3>& rates, double scale) {
          for (int i = 0; i < NZ; ++i) {
            if (!is_variable_state(i)) continue;
            const int row = defect_row(p, k) + row_offset + state_row(i);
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
      this->phase_jacobian(p, emit);
    }
    this->end_jacobian(emit);
  }

  // Compressed Hermite-Simpson, interval k: the Simpson row
  // x_b - x_a - h/6 (f_a + 4 f_m + f_b), its midpoint rates chained to the
  // nodes (dense in the interval's variables), and the midpoint's path rows.
  template <class Sink>
  void compressed_jacobian(const double* x, std::size_t p, int k, const Sink& emit) const {
    const auto& F = point_jets_[p];
    const int a = 2 * k, m = 2 * k + 1, b = 2 * k + 2;
    const double duration = structural_ ? 1.0 : x[duration_var(p)];
    const double w = width(p, k), h = duration * w;
    const MidpointChain D = midpoint_chain(duration, p, k);
    const std::array<int, NM> vars = midpoint_chain_vars(p, k);
    for (int i = 0; i < NZ; ++i) {
      if (!is_variable_state(i)) continue;
      const int row = defect_row(p, k) + state_row(i);
      Eigen::Matrix<double, 1, NY> gm;
      for (int c = 0; c < NY; ++c) gm[c] = F[m][i].g[c];
      Eigen::Matrix<double, 1, NM> d = (-4.0 * h / 6.0) * (gm * D);
      for (int c = 0; c < NY; ++c) {
        d[c] -= h / 6.0 * F[a][i].g[c];
        d[NY + c] -= h / 6.0 * F[b][i].g[c];
      }
      d[NM - 1] -= w / 6.0 * (F[a][i].v + 4.0 * F[m][i].v + F[b][i].v);
      // x_b and x_a enter the row directly too (as components of Y when i
      // is a dynamic state; a quadrature state is no rate input).
      if (i < NX) {
        d[NY + i] += 1.0;
        d[i] -= 1.0;
      } else {
        emit(row, var(p, b, i), 1.0);
        emit(row, var(p, a, i), -1.0);
      }
      for (int q = 0; q < NM; ++q) emit(row, vars[static_cast<std::size_t>(q)], d[q]);
    }
    if constexpr (NC > 0) {
      const auto& C = path_jet(p, m);
      for (int l = 0; l < NC; ++l) {
        Eigen::Matrix<double, 1, NY> gc;
        for (int c = 0; c < NY; ++c) gc[c] = C[l].g[c];
        const Eigen::Matrix<double, 1, NM> d = gc * D;
        for (int q = 0; q < NM; ++q) emit(this->path_row(p, m, l), vars[static_cast<std::size_t>(q)], d[q]);
      }
    }
  }

  template <class Sink>
  void walk_hessian(const double* x, double sigma, const double* lambda, const Sink& emit) const {
    for (std::size_t p = 0; p < spec_.phases.size(); ++p) {
      const int K = spec_.phases[p].intervals;
      const double duration = structural_ ? 1.0 : x[duration_var(p)];
      const auto& F = point_jets_[p];
      // mu[j][i]: the multiplier-weighted coefficient of F_i at point j, per
      // unit of phase duration.
      mu_.assign(static_cast<std::size_t>(points(p)) * NZ, 0.0);
      if (compressed()) compressed_hessian(duration, p, lambda, emit);
      for (int k = 0; !compressed() && k < K; ++k) {
        const double w = width(p, k);
        defect_rows(k, [&](int row_offset, const std::array<Term, 3>&, const std::array<Term, 3>& rates, double scale) {
          for (int i = 0; i < NZ; ++i) {
            if (!is_variable_state(i)) continue;
            const double l = lambda[defect_row(p, k) + row_offset + state_row(i)];
            for (const Term& t : rates)
              if (t.coef != 0.0) mu_[static_cast<std::size_t>(t.point) * NZ + i] -= w * scale * t.coef * l;
          }
        });
      }
      for (int j = 0; j < points(p); ++j) {
        if (!point_has_states(j)) continue;  // chained to its nodes above
        const auto& Fj = F[static_cast<std::size_t>(j)];
        const auto& Cj = path_jet(p, j);
        for (int a = 0; a < NY; ++a) {
          double cross = 0.0;
          for (int i = 0; i < NZ; ++i) cross += mu_[static_cast<std::size_t>(j) * NZ + i] * Fj[i].g[a];
          emit(duration_var(p), input_var(p, j, a), cross);
          for (int b = 0; b <= a; ++b) {
            double v = 0.0;
            for (int i = 0; i < NZ; ++i) v += mu_[static_cast<std::size_t>(j) * NZ + i] * Fj[i].h(a, b);
            v *= duration;
            for (int l = 0; l < NC; ++l) v += path_multiplier(lambda, p, j, l) * Cj[l].h(a, b);
            emit(input_var(p, j, a), input_var(p, j, b), v);
          }
        }
      }
    }
    this->end_hessian(sigma, lambda, emit);
  }

  // Compressed Hermite-Simpson: the Simpson rows' weights on the nodes'
  // rates (into mu_), and each midpoint's share of the Lagrangian,
  // phi(y_m(Y), T) = T sum_i mu_m,i f_m,i + sum_l nu_l c_m,l, by the chain
  // rule: D' phi_yy D + sum_c phi_x,c Hess(x_m,c) + the explicit T terms.
  // x_m is linear in T f_a and T f_b, so its Hessian is the nodes' rate
  // Hessians weighted by phi_x w / 8 (added to mu_ for the node loop).
  template <class Sink>
  void compressed_hessian(double duration, std::size_t p, const double* lambda, const Sink& emit) const {
    const auto& F = point_jets_[p];
    for (int k = 0; k < spec_.phases[p].intervals; ++k) {
      const int a = 2 * k, m = 2 * k + 1, b = 2 * k + 2;
      const double w = width(p, k);
      std::array<double, NZ> mu_m;
      for (int i = 0; i < NZ; ++i) {
        const double l = is_variable_state(i) ? lambda[defect_row(p, k) + state_row(i)] : 0.0;
        mu_[static_cast<std::size_t>(a) * NZ + i] -= w / 6.0 * l;
        mu_[static_cast<std::size_t>(b) * NZ + i] -= w / 6.0 * l;
        mu_m[static_cast<std::size_t>(i)] = -4.0 * w / 6.0 * l;
      }
      Eigen::Matrix<double, NY, NY> W = Eigen::Matrix<double, NY, NY>::Zero();
      Eigen::Matrix<double, NY, 1> gbar = Eigen::Matrix<double, NY, 1>::Zero(), v;
      for (int i = 0; i < NZ; ++i)
        for (int c = 0; c < NY; ++c) {
          gbar[c] += mu_m[static_cast<std::size_t>(i)] * F[m][i].g[c];
          for (int d = 0; d <= c; ++d) W(c, d) += duration * mu_m[static_cast<std::size_t>(i)] * F[m][i].h(c, d);
        }
      v = duration * gbar;
      if constexpr (NC > 0) {
        const auto& C = path_jet(p, m);
        for (int l = 0; l < NC; ++l) {
          const double nu = this->path_multiplier(lambda, p, m, l);
          for (int c = 0; c < NY; ++c) {
            v[c] += nu * C[l].g[c];
            for (int d = 0; d <= c; ++d) W(c, d) += nu * C[l].h(c, d);
          }
        }
      }
      for (int c = 0; c < NY; ++c)
        for (int d = c + 1; d < NY; ++d) W(c, d) = W(d, c);
      for (int c = 0; c < NX; ++c) {
        mu_[static_cast<std::size_t>(a) * NZ + c] += w / 8.0 * v[c];
        mu_[static_cast<std::size_t>(b) * NZ + c] -= w / 8.0 * v[c];
      }
      const MidpointChain D = midpoint_chain(duration, p, k);
      Eigen::Matrix<double, NM, NM> B = D.transpose() * W * D;
      const Eigen::Matrix<double, 1, NM> t = gbar.transpose() * D;
      for (int q = 0; q < NM; ++q) B(NM - 1, q) += t[q];
      B(NM - 1, NM - 1) += t[NM - 1];  // the (T, T) entry takes both halves of the symmetric pair
      const std::array<int, NM> vars = midpoint_chain_vars(p, k);
      for (int q = 0; q < NM; ++q)
        for (int r = 0; r <= q; ++r) emit(vars[static_cast<std::size_t>(q)], vars[static_cast<std::size_t>(r)], B(q, r));
    }
  }

  SparsityPattern jac_pattern_, hess_pattern_;
  std::vector<int> jac_slot_, hess_slot_;
  bool structural_ = false;
  bool have_cache_ = false;   // every jet is at cache_x_
  std::vector<double> cache_x_;
  bool have_values_ = false;  // the jets' values (only) are at values_x_
  std::vector<double> values_x_;
  std::vector<std::vector<std::array<PointJet, NZ>>> point_jets_;
  mutable std::vector<double> mu_;
};

}  // namespace ascentopt::optim
