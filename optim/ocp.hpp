#pragma once
// The multi-phase optimal-control problem shared by every transcription: the
// model contract (a C++20 concept), the problem specification (OcpSpec), and
// OcpTranscription, the base of optim::Collocation and optim::MultipleShooting
// that owns what they share: the variable layout (per phase a duration, then
// the states and controls of every point), the bounds and the scaling, the
// path, linkage, terminal and control-rate rows, the objective with its
// control smoothing, and the trajectory of a solution. A transcription adds
// only its defect rows (collocation: Hermite-Simpson or trapezoid; shooting:
// integrated segments) and how it evaluates them.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <concepts>
#include <functional>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "optim/jet.hpp"
#include "optim/nlp.hpp"

namespace ascentopt::optim {

// The model contract. NX dynamic states (inputs of the rates), NQ quadrature
// states (their rates depend on the dynamic states and controls only), NU
// controls, NC path constraints per point, NT terminal constraints; every
// function templated on the scalar (double and jets), z = (x, q) at the end.
template <class M>
concept OcpModel = requires(const M& m, int phase, const double* in, double* out, const Jet<2>* jet_in, Jet<2>* jet_out) {
  std::integral_constant<int, M::NX>{};
  std::integral_constant<int, M::NQ>{};
  std::integral_constant<int, M::NU>{};
  std::integral_constant<int, M::NC>{};
  std::integral_constant<int, M::NT>{};
  m.rates(phase, in, in, out, out);
  m.path(phase, in, in, out);
  m.terminal(in, out);
  { m.objective(in) } -> std::convertible_to<double>;
  m.rates(phase, jet_in, jet_in, jet_out, jet_out);
  { m.objective(jet_in) } -> std::convertible_to<Jet<2>>;
};

// Hermite-Simpson comes in two forms with the same solutions: separated
// (the midpoint states are variables, tied by the midpoint interpolation
// rows) and compressed (the midpoint states are the Hermite interpolant of
// the nodes, eliminated: fewer variables and rows, denser interval blocks).
enum class Transcription { hermite_simpson, trapezoidal, multiple_shooting, hermite_simpson_compressed };

// Whether a transcription places node, midpoint, node on every interval,
// the controls quadratic through them.
inline bool is_hermite_simpson(Transcription t) {
  return t == Transcription::hermite_simpson || t == Transcription::hermite_simpson_compressed;
}

// The name the optimize sections use (`transcription:`).
inline const char* transcription_name(Transcription t) {
  switch (t) {
    case Transcription::hermite_simpson: return "hermite_simpson";
    case Transcription::trapezoidal: return "trapezoidal";
    case Transcription::multiple_shooting: return "multiple_shooting";
    case Transcription::hermite_simpson_compressed: return "hermite_simpson_compressed";
  }
  return "?";
}

struct PhaseSpec {
  int intervals = 20;
  // Interval breakpoints in normalised time: intervals + 1 increasing values
  // from 0 to 1 (mesh refinement bisects where the error is). Empty: equal
  // intervals.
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
  // ... plus this times the static parameters (NZ x NP; a stage whose
  // propellant load is a design variable drops what it weighs); empty means zero.
  Eigen::MatrixXd jump_per_parameter;
  // Weight per control (objective units per control unit squared) of a
  // penalty w * integral over normalised time of (du/dtau)^2, added to the
  // minimised objective; empty or zero means none. A control whose effect is
  // linear (a subsonic wing: lift and drag both proportional to |alpha|) or
  // nil (a wing above the atmosphere) is otherwise singular, and the
  // transcribed problem chatters instead of converging.
  Eigen::VectorXd control_smoothing;
  // Per control, a bound on |du/dt| (control units per second) between
  // consecutive points, as two rows linear in the controls and the phase
  // duration: u[j+1] - u[j] -/+ rate * dtau * T <=/>= 0. Empty or
  // non-finite entries: none.
  Eigen::VectorXd u_rate_max;
};

// A constraint row linear in phase durations, first-point states and static
// parameters: lo <= sum of coefficient * variable <= hi.
struct LinearTerm {
  enum class Of { duration, initial_state, parameter };
  Of of;
  int index;  // the phase, the state component or the parameter
  double coefficient;
};
struct LinearRow {
  std::vector<LinearTerm> terms;
  double lo = 0.0, hi = 0.0, scale = 1.0;
};

struct OcpSpec {
  std::vector<PhaseSpec> phases;
  // Static parameters (a vehicle's design: stage propellant loads), after
  // every phase's variables, with their bounds, scaling and guess (NP
  // entries each; empty: none). They enter linearly only: in the phase
  // jumps, the terminal rows, the objective and the linear rows.
  Eigen::VectorXd parameter_lo, parameter_hi, parameter_scale, parameter_guess;
  Eigen::MatrixXd terminal_per_parameter;  // NT x NP; empty means zero
  Eigen::VectorXd objective_per_parameter; // NP; empty means zero
  std::vector<LinearRow> linear_rows;
  Eigen::VectorXd initial_lo, initial_hi;                  // z at the very first point
  Eigen::VectorXd terminal_lo, terminal_hi, terminal_scale;  // NT
  // Linear terms in the very first point's state: terminal row l gains
  // sum_k terminal_per_initial_state(l, k) z0[k] (NT x NZ), the objective
  // sum_k objective_per_initial_state[k] z0[k] (NZ), maximised or minimised
  // with the rest. A free liftoff mass is the payload a vehicle carries:
  // the mass that must remain in orbit and the objective both follow it.
  // Empty means zero.
  Eigen::MatrixXd terminal_per_initial_state;
  Eigen::VectorXd objective_per_initial_state;
  bool maximize = true;
  double objective_scale = 1.0;
  Transcription transcription = Transcription::hermite_simpson;
  // Passenger quadratures: quadrature states (indices >= NX) that nothing
  // in the problem reads back (an energy ledger's). No bounds in any phase,
  // a fixed initial value, phase jumps that are constants (no
  // jump_per_previous_state, _duration or _parameter entries in their rows
  // or columns), no linear or first-point terms; the terminal rows and the
  // objective must not depend on them (checked at the first evaluation).
  // The collocation transcriptions then carry them as no variables and no
  // rows, and integrate them after the solve by the transcription's own
  // quadrature rule, so trajectory() reports the values the rows would have
  // imposed. Multiple shooting keeps them as states.
  std::vector<int> passengers;
};

// Trajectory samples of one phase at its points.
struct PhaseTrajectory {
  double start_time = 0.0, duration = 0.0;
  std::vector<double> tau;                 // normalised time in [0, 1]
  std::vector<Eigen::VectorXd> z, u;
};

// Ipopt's default "no bound", and a vector written out in a problem's spec.
inline constexpr double kNoBound = 1e20;
inline Eigen::VectorXd vector_of(std::initializer_list<double> v) {
  return Eigen::Map<const Eigen::VectorXd>(v.begin(), static_cast<Eigen::Index>(v.size()));
}

// A one-phase problem on `intervals` equal intervals, its bounds to be filled in.
inline OcpSpec one_phase_spec(int intervals, Transcription transcription) {
  OcpSpec s;
  s.transcription = transcription;
  s.phases.emplace_back().intervals = intervals;
  return s;
}

using GuessFunction = std::function<void(int phase, double tau, double* z, double* u)>;

// The linear part of a phase linkage: z_start(p) - z_end(p-1) - rate T(p-1)
// - E z_end(p-1) = jump.
inline double jump_state_coefficient(const PhaseSpec& ph, int i, int k) {
  const Eigen::MatrixXd& e = ph.jump_per_previous_state;
  return e.rows() > i && e.cols() > k ? e(i, k) : 0.0;
}

// Hermite-Simpson's midpoint value of a state from its node values and
// rates over an interval of length h: (z_a + z_b)/2 + h (f_a - f_b)/8.
template <class T>
T hermite_midpoint(const T& za, const T& zb, const T& fa, const T& fb, double h) {
  return 0.5 * (za + zb) + h / 8.0 * (fa - fb);
}

// How a transcription places its points and defect rows on each interval.
struct PointGrid {
  int points_per_interval;        // 2 for Hermite-Simpson (node and midpoint), else 1
  int defect_rows_per_interval;   // in units of NZ
  const char* name;               // for error messages
  // Whether every point carries states; false: the midpoints (odd points of
  // a two-point grid) carry controls only, their states derived.
  bool midpoint_states = true;
};

template <OcpModel Model>
class OcpTranscription : public Nlp {
 public:
  static constexpr int NX = Model::NX, NQ = Model::NQ, NU = Model::NU, NC = Model::NC, NT = Model::NT;
  static constexpr int NZ = NX + NQ;  // states per point
  static constexpr int NY = NX + NU;  // inputs of the rates
  static constexpr int S = NZ + NU;   // states and controls per point
  using PointJet = Jet<NY>;
  using EndJet = Jet<NZ>;

  void set_guess(const std::vector<double>& durations, const GuessFunction& guess) {
    guess_ = Eigen::VectorXd::Zero(n_);
    for (std::size_t p = 0; p < spec_.phases.size(); ++p) {
      guess_[duration_var(p)] = durations[p];
      for (int j = 0; j < points_[p]; ++j) {
        std::array<double, NZ> z{};
        guess(static_cast<int>(p), tau(p, j), z.data(), &guess_[var(p, j, NZ)]);
        for (int i = 0; i < NZ && point_has_states(j); ++i)
          if (is_variable_state(i)) guess_[var(p, j, i)] = z[static_cast<std::size_t>(i)];
      }
    }
    for (int j = 0; j < np_; ++j) guess_[parameter_var(j)] = spec_.parameter_guess.size() == np_ ? spec_.parameter_guess[j] : 0.0;
  }
  void set_start(const Eigen::VectorXd& x) { guess_ = x; }

  int num_variables() const override { return n_; }
  int num_constraints() const override { return m_; }
  int points(std::size_t p) const { return points_[p]; }
  int intervals(std::size_t p) const { return spec_.phases[p].intervals; }
  // Normalised time of point j of phase p (Hermite-Simpson: nodes and midpoints).
  double tau(std::size_t p, int j) const {
    const std::vector<double>& node = node_tau_[p];
    if (grid_.points_per_interval == 1) return node[static_cast<std::size_t>(j)];
    const auto k = static_cast<std::size_t>(j / 2);
    return j % 2 == 0 ? node[k] : 0.5 * (node[k] + node[k + 1]);
  }
  // Normalised width of interval k of phase p.
  double width(std::size_t p, int k) const {
    return node_tau_[p][static_cast<std::size_t>(k) + 1] - node_tau_[p][static_cast<std::size_t>(k)];
  }
  // Variable index of component comp (states, then controls) at point j. A
  // point without state variables (point_has_states false) has only its
  // controls, comp >= NZ; a passenger quadrature (OcpSpec::passengers) has
  // no variable at any point.
  int var(std::size_t p, int j, int comp) const {
    const int slot = comp < NZ ? state_slot_[static_cast<std::size_t>(comp)] : nzv_ + comp - NZ;
    assert(slot >= 0 && (point_has_states(j) || comp >= NZ));  // a passenger, or a derived midpoint state, has no variable
    if (grid_.midpoint_states) return phase_offset_[p] + 1 + j * stride_ + slot;
    return phase_offset_[p] + 1 + (j / 2) * (stride_ + NU) + (j % 2 == 0 ? slot : stride_ + comp - NZ);
  }
  bool point_has_states(int j) const { return grid_.midpoint_states || j % 2 == 0; }
  bool is_variable_state(int comp) const { return state_slot_[static_cast<std::size_t>(comp)] >= 0; }
  // The states that are variables, in order (all NZ without passengers);
  // the defect and linkage rows follow this order.
  int variable_states() const { return nzv_; }
  int variable_state(int slot) const { return variable_state_[static_cast<std::size_t>(slot)]; }
  int duration_var(std::size_t p) const { return phase_offset_[p]; }
  int parameters() const { return np_; }
  int parameter_var(int j) const { return parameter_offset_ + j; }
  // The static parameters of a solution x.
  Eigen::VectorXd parameter_values(const Eigen::VectorXd& x) const { return x.segment(parameter_offset_, np_); }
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
        for (int i = 0; i < NZ && point_has_states(j); ++i) {
          if (!is_variable_state(i)) continue;
          xl[var(p, j, i)] = ph.z_lo[i];
          xu[var(p, j, i)] = ph.z_hi[i];
        }
        for (int i = 0; i < NU; ++i) {
          xl[var(p, j, NZ + i)] = ph.u_lo[i];
          xu[var(p, j, NZ + i)] = ph.u_hi[i];
        }
      }
    }
    for (int j = 0; j < np_; ++j) {
      xl[parameter_var(j)] = spec_.parameter_lo[j];
      xu[parameter_var(j)] = spec_.parameter_hi[j];
    }
    for (int i = 0; i < NZ; ++i) {
      if (!is_variable_state(i)) continue;
      xl[var(0, 0, i)] = std::max(xl[var(0, 0, i)], spec_.initial_lo[i]);
      xu[var(0, 0, i)] = std::min(xu[var(0, 0, i)], spec_.initial_hi[i]);
    }
    gl = Eigen::VectorXd::Zero(m_);  // defects: zero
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
        for (int r = 0; r < nzv_; ++r) gl[link_row_[p] + r] = gu[link_row_[p] + r] = ph.jump[variable_state(r)];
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
    for (std::size_t r = 0; r < spec_.linear_rows.size(); ++r) {
      gl[linear_row_ + static_cast<int>(r)] = spec_.linear_rows[r].lo;
      gu[linear_row_ + static_cast<int>(r)] = spec_.linear_rows[r].hi;
    }
  }

  Eigen::VectorXd initial_guess() const override { return guess_; }

  double objective(const double* x) override {
    prepare_objective_value(x);
    double smoothing = 0.0;
    for (const SmoothingTerm& t : smoothing_) smoothing += t.weight * (x[t.second] - x[t.first]) * (x[t.second] - x[t.first]);
    double initial = 0.0;
    for (const auto& [k, c] : initial_objective_) initial += c * x[var(0, 0, k)];
    for (const auto& [j, c] : parameter_objective_) initial += c * x[parameter_var(j)];
    return sign() * (end_objective_.v + initial) + smoothing;
  }
  void objective_gradient(const double* x, double* grad) override {
    prepare_objective(x);
    std::fill(grad, grad + n_, 0.0);
    for (int a = 0; a < NZ; ++a)
      if (is_variable_state(a)) grad[end_var(a)] = sign() * end_objective_.g[a];
    for (const auto& [k, c] : initial_objective_) grad[var(0, 0, k)] += sign() * c;
    for (const auto& [j, c] : parameter_objective_) grad[parameter_var(j)] += sign() * c;
    for (const SmoothingTerm& t : smoothing_) {
      const double d = 2.0 * t.weight * (x[t.second] - x[t.first]);
      grad[t.second] += d;
      grad[t.first] -= d;
    }
  }

  Eigen::VectorXd variable_scaling() const override {
    Eigen::VectorXd s(n_);
    for (std::size_t p = 0; p < spec_.phases.size(); ++p) {
      const PhaseSpec& ph = spec_.phases[p];
      s[duration_var(p)] = ph.duration_scale;
      for (int j = 0; j < points_[p]; ++j) {
        for (int i = 0; i < NZ && point_has_states(j); ++i)
          if (is_variable_state(i)) s[var(p, j, i)] = ph.z_scale[i];
        for (int i = 0; i < NU; ++i) s[var(p, j, NZ + i)] = ph.u_scale[i];
      }
    }
    for (int j = 0; j < np_; ++j) s[parameter_var(j)] = spec_.parameter_scale.size() == np_ ? spec_.parameter_scale[j] : 1.0;
    return s;
  }
  Eigen::VectorXd constraint_scaling() const override {
    Eigen::VectorXd s = Eigen::VectorXd::Ones(m_);
    const int per = grid_.defect_rows_per_interval * nzv_;
    for (std::size_t p = 0; p < spec_.phases.size(); ++p) {
      const PhaseSpec& ph = spec_.phases[p];
      for (int k = 0; k < ph.intervals; ++k)
        for (int r = 0; r < per; ++r) s[defect_row_[p] + k * per + r] = ph.z_scale[variable_state(r % nzv_)];
      for (int j = 0; j < points_[p]; ++j)
        for (int l = 0; l < NC; ++l) s[path_row_[p] + j * NC + l] = ph.c_scale[l];
      if (p > 0)
        for (int r = 0; r < nzv_; ++r) s[link_row_[p] + r] = ph.z_scale[variable_state(r)];
    }
    for (int l = 0; l < NT; ++l) s[terminal_row_ + l] = spec_.terminal_scale[l];
    for (const RateRow& r : rate_rows_) s[r.row] = r.scale;
    for (std::size_t r = 0; r < spec_.linear_rows.size(); ++r) s[linear_row_ + static_cast<int>(r)] = spec_.linear_rows[r].scale;
    return s;
  }
  double objective_scaling() const override { return spec_.objective_scale; }

  // The trajectory at the points of a solution x.
  std::vector<PhaseTrajectory> trajectory(const Eigen::VectorXd& x) const {
    std::vector<PhaseTrajectory> out;
    double t0 = 0.0;
    for (std::size_t p = 0; p < spec_.phases.size(); ++p) {
      // A passenger carries on from the previous phase's end, plus its jump.
      Eigen::VectorXd first = p == 0 ? spec_.initial_lo : Eigen::VectorXd(out.back().z.back() + spec_.phases[p].jump);
      PhaseTrajectory tr = phase_trajectory(x, p, first);
      tr.start_time = t0;
      t0 += tr.duration;
      out.push_back(std::move(tr));
    }
    return out;
  }

  // Phase p's trajectory at its points (start_time 0). The states that are
  // no variables are reconstructed as the transcription's rows impose them,
  // from each point's rates evaluated once: a compressed midpoint's as the
  // nodes' Hermite interpolant, a passenger by the transcription's
  // quadrature rule (Simpson over node, midpoint, node, else the trapezoid)
  // from its value in first (only passengers are read from first).
  PhaseTrajectory phase_trajectory(const Eigen::VectorXd& x, std::size_t p, const Eigen::VectorXd& first) const {
    PhaseTrajectory tr;
    tr.duration = x[duration_var(p)];
    for (int j = 0; j < points_[p]; ++j) {
      tr.tau.push_back(tau(p, j));
      Eigen::VectorXd z = Eigen::VectorXd::Zero(NZ);
      for (int i = 0; i < NZ && point_has_states(j); ++i)
        if (is_variable_state(i)) z[i] = x[var(p, j, i)];
      tr.z.push_back(std::move(z));
      tr.u.push_back(x.segment(var(p, j, NZ), NU));
    }
    if (nzv_ == NZ && grid_.midpoint_states) return tr;  // every state is a variable
    std::vector<std::array<double, NZ>> f(tr.z.size());
    auto rates_at = [&](std::size_t j) {
      model_.rates(static_cast<int>(p), tr.z[j].data(), tr.u[j].data(), f[j].data(), f[j].data() + NX);
    };
    const auto step = static_cast<std::size_t>(grid_.points_per_interval);
    for (std::size_t j = 0; j < tr.z.size(); j += step) rates_at(j);  // the nodes
    for (int k = 0; k < spec_.phases[p].intervals && step == 2; ++k) {
      const auto a = static_cast<std::size_t>(2 * k), m = a + 1, b = a + 2;
      const double h = tr.duration * width(p, k);
      if (!point_has_states(static_cast<int>(m)))
        for (int i = 0; i < NZ; ++i)
          if (is_variable_state(i)) tr.z[m][i] = hermite_midpoint(tr.z[a][i], tr.z[b][i], f[a][i], f[b][i], h);
      rates_at(m);
    }
    for (int i : spec_.passengers) tr.z[0][i] = first[i];
    for (int k = 0; k < spec_.phases[p].intervals && !spec_.passengers.empty(); ++k) {
      const auto a = step * static_cast<std::size_t>(k), b = a + step;
      const double h = tr.duration * width(p, k);
      for (int i : spec_.passengers) {
        const auto c = static_cast<std::size_t>(i);
        if (step == 2) {
          tr.z[b][i] = tr.z[a][i] + h / 6.0 * (f[a][c] + 4.0 * f[a + 1][c] + f[b][c]);
          tr.z[a + 1][i] = hermite_midpoint(tr.z[a][i], tr.z[b][i], f[a][c], f[b][c], h);
        } else {
          tr.z[b][i] = tr.z[a][i] + h / 2.0 * (f[a][c] + f[b][c]);
        }
      }
    }
    return tr;
  }

 protected:
  OcpTranscription(const Model& model, OcpSpec spec, PointGrid grid)
      : model_(model), spec_(std::move(spec)), grid_(grid) {
    lay_out();
  }

  // What the objective needs at x (the end-point jets, or everything), and
  // what its value alone needs.
  virtual void prepare_objective(const double* x) = 0;
  virtual void prepare_objective_value(const double* x) { prepare_objective(x); }

  double sign() const { return spec_.maximize ? -1.0 : 1.0; }
  double jump_parameter_coefficient(const PhaseSpec& ph, int i, int j) const {
    const Eigen::MatrixXd& e = ph.jump_per_parameter;
    return e.rows() > i && e.cols() > j ? e(i, j) : 0.0;
  }
  int linear_var(const LinearTerm& t) const {
    switch (t.of) {
      case LinearTerm::Of::duration: return duration_var(static_cast<std::size_t>(t.index));
      case LinearTerm::Of::initial_state: return var(0, 0, t.index);
      case LinearTerm::Of::parameter: return parameter_var(t.index);
    }
    return 0;
  }
  double jump_rate(std::size_t p, int i) const {
    const Eigen::VectorXd& r = spec_.phases[p].jump_per_previous_duration;
    return r.size() == NZ ? r[i] : 0.0;
  }
  int end_var(int a) const {
    const std::size_t p = spec_.phases.size() - 1;
    return var(p, points_[p] - 1, a);
  }
  // Variable index of rate input a (state x_a for a < NX, else control) at point j.
  int input_var(std::size_t p, int j, int a) const { return a < NX ? var(p, j, a) : var(p, j, NZ + (a - NX)); }
  int defect_row(std::size_t p, int k) const { return defect_row_[p] + k * grid_.defect_rows_per_interval * nzv_; }
  // Row offset of state comp's defect within a block of defect rows.
  int state_row(int comp) const { return state_slot_[static_cast<std::size_t>(comp)]; }

  // Point j's states and controls as jets over its rate inputs.
  void point_inputs(const double* x, std::size_t p, int j, std::array<PointJet, NX>& xs, std::array<PointJet, NU>& us) const {
    for (int a = 0; a < NX; ++a) xs[a] = PointJet::variable(x[var(p, j, a)], a);
    for (int a = 0; a < NU; ++a) us[a] = PointJet::variable(x[var(p, j, NZ + a)], NX + a);
  }
  void evaluate_path(std::size_t p, int j, const std::array<PointJet, NX>& xs, const std::array<PointJet, NU>& us) {
    if constexpr (NC > 0) model_.path(static_cast<int>(p), xs.data(), us.data(), path_jets_[p][static_cast<std::size_t>(j)].data());
  }
  void prepare_ends(const double* x) {
    std::array<EndJet, NZ> zf;
    for (int a = 0; a < NZ; ++a) zf[a] = EndJet::variable(is_variable_state(a) ? x[end_var(a)] : 0.0, a);
    if constexpr (NT > 0) model_.terminal(zf.data(), terminal_jets_.data());
    end_objective_ = model_.objective(zf.data());
    for (int i : spec_.passengers) {
      bool read = end_objective_.g[i] != 0.0;
      for (int l = 0; l < NT; ++l) read = read || terminal_jets_[static_cast<std::size_t>(l)].g[i] != 0.0;
      if (read) throw std::logic_error(std::string(grid_.name) + ": the objective or a terminal row reads passenger state " + std::to_string(i));
    }
  }
  // The values alone, in double, into the jets' value fields (whose
  // derivatives are then stale): what a line search's trial point needs.
  void evaluate_path_values(std::size_t p, int j, const double* xs, const double* us) {
    if constexpr (NC > 0) {
      std::array<double, NC> c;
      model_.path(static_cast<int>(p), xs, us, c.data());
      for (int l = 0; l < NC; ++l) path_jets_[p][static_cast<std::size_t>(j)][l].v = c[l];
    }
  }
  void prepare_end_values(const double* x) {
    std::array<double, NZ> zf;
    for (int a = 0; a < NZ; ++a) zf[a] = is_variable_state(a) ? x[end_var(a)] : 0.0;
    if constexpr (NT > 0) {
      std::array<double, NT> t;
      model_.terminal(zf.data(), t.data());
      for (int l = 0; l < NT; ++l) terminal_jets_[l].v = t[l];
    }
    end_objective_.v = model_.objective(zf.data());
  }

  // The rows every transcription shares, from the prepared jets: path and
  // linkage rows of phase p, and the terminal and control-rate rows.
  void phase_constraints(const double* x, std::size_t p, double* g) const {
    const PhaseSpec& ph = spec_.phases[p];
    for (int j = 0; j < points_[p]; ++j)
      for (int l = 0; l < NC; ++l) g[path_row_[p] + j * NC + l] = path_jets_[p][static_cast<std::size_t>(j)][l].v;
    if (p == 0) return;
    const int prev_end = points_[p - 1] - 1;
    for (int r = 0; r < nzv_; ++r) {
      const int i = variable_state(r);
      double v = x[var(p, 0, i)] - x[var(p - 1, prev_end, i)] - jump_rate(p, i) * x[duration_var(p - 1)];
      for (int q = 0; q < nzv_; ++q) v -= jump_state_coefficient(ph, i, variable_state(q)) * x[var(p - 1, prev_end, variable_state(q))];
      for (int j = 0; j < np_; ++j) v -= jump_parameter_coefficient(ph, i, j) * x[parameter_var(j)];
      g[link_row_[p] + r] = v;
    }
  }
  void end_constraints(const double* x, double* g) const {
    for (int l = 0; l < NT; ++l) g[terminal_row_ + l] = terminal_jets_[l].v;
    for (const InitialTerm& t : initial_terminal_) g[terminal_row_ + t.row] += t.coefficient * x[var(0, 0, t.state)];
    for (const InitialTerm& t : parameter_terminal_) g[terminal_row_ + t.row] += t.coefficient * x[parameter_var(t.state)];
    for (const RateRow& r : rate_rows_) g[r.row] = x[r.second] - x[r.first] + r.duration_coef * x[r.duration];
    for (std::size_t r = 0; r < spec_.linear_rows.size(); ++r) {
      double v = 0.0;
      for (const LinearTerm& t : spec_.linear_rows[r].terms) v += t.coefficient * x[linear_var(t)];
      g[linear_row_ + static_cast<int>(r)] = v;
    }
  }
  template <class Sink>
  void phase_jacobian(std::size_t p, const Sink& emit) const {
    const PhaseSpec& ph = spec_.phases[p];
    // The path rows of a point without state variables depend on the
    // states it is derived from: the transcription emits them.
    for (int j = 0; j < points_[p]; ++j)
      for (int l = 0; l < NC && point_has_states(j); ++l)
        for (int a = 0; a < NY; ++a)
          emit(path_row_[p] + j * NC + l, input_var(p, j, a), path_jets_[p][static_cast<std::size_t>(j)][l].g[a]);
    if (p == 0) return;
    const int prev_end = points_[p - 1] - 1;
    for (int r = 0; r < nzv_; ++r) {
      const int i = variable_state(r), row = link_row_[p] + r;
      emit(row, var(p, 0, i), 1.0);
      emit(row, var(p - 1, prev_end, i), -1.0);
      if (jump_rate(p, i) != 0.0) emit(row, duration_var(p - 1), -jump_rate(p, i));
      for (int q = 0; q < nzv_; ++q) {
        const int k = variable_state(q);
        if (jump_state_coefficient(ph, i, k) != 0.0) emit(row, var(p - 1, prev_end, k), -jump_state_coefficient(ph, i, k));
      }
      for (int j = 0; j < np_; ++j)
        if (jump_parameter_coefficient(ph, i, j) != 0.0) emit(row, parameter_var(j), -jump_parameter_coefficient(ph, i, j));
    }
  }
  template <class Sink>
  void end_jacobian(const Sink& emit) const {
    for (int l = 0; l < NT; ++l)
      for (int a = 0; a < NZ; ++a)
        if (is_variable_state(a)) emit(terminal_row_ + l, end_var(a), terminal_jets_[l].g[a]);
    for (const InitialTerm& t : initial_terminal_) emit(terminal_row_ + t.row, var(0, 0, t.state), t.coefficient);
    for (const InitialTerm& t : parameter_terminal_) emit(terminal_row_ + t.row, parameter_var(t.state), t.coefficient);
    for (std::size_t r = 0; r < spec_.linear_rows.size(); ++r)
      for (const LinearTerm& t : spec_.linear_rows[r].terms) emit(linear_row_ + static_cast<int>(r), linear_var(t), t.coefficient);
    for (const RateRow& r : rate_rows_) {
      emit(r.row, r.second, 1.0);
      emit(r.row, r.first, -1.0);
      emit(r.row, r.duration, r.duration_coef);
    }
  }
  // The objective's and terminal rows' second derivatives at the end point,
  // and the control smoothing's (constant) ones.
  template <class Sink>
  void end_hessian(double sigma, const double* lambda, const Sink& emit) const {
    for (int a = 0; a < NZ; ++a) {
      for (int b = 0; b <= a; ++b) {
        if (!is_variable_state(a) || !is_variable_state(b)) continue;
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
  double path_multiplier(const double* lambda, std::size_t p, int j, int l) const { return lambda[path_row_[p] + j * NC + l]; }
  int path_row(std::size_t p, int j, int l) const { return path_row_[p] + j * NC + l; }
  const auto& path_jet(std::size_t p, int j) const { return path_jets_[p][static_cast<std::size_t>(j)]; }

  const Model& model_;
  OcpSpec spec_;
  PointGrid grid_;
  int n_ = 0, m_ = 0;

 private:
  // One term w * (x[second] - x[first])^2 of a control-smoothing penalty.
  struct SmoothingTerm {
    int first, second;
    double weight;
  };
  struct InitialTerm {
    int row, state;
    double coefficient;
  };
  struct RateRow {
    int row, first, second, duration;
    double duration_coef;  // -/+ rate * dtau
    bool upper;            // <= 0, else >= 0
    double scale;
  };

  // The nonzero entries of a terminal-rows matrix (NT x columns; empty:
  // none), as (row, column, coefficient).
  static std::vector<InitialTerm> linear_terms(const Eigen::MatrixXd& m, int columns, const std::string& wrong_size) {
    if (m.size() > 0 && (m.rows() != NT || m.cols() != columns)) throw std::invalid_argument(wrong_size);
    std::vector<InitialTerm> out;
    for (int l = 0; l < m.rows(); ++l)
      for (int k = 0; k < m.cols(); ++k)
        if (m(l, k) != 0.0) out.push_back({l, k, m(l, k)});
    return out;
  }
  // The nonzero entries of an objective vector (columns entries; empty: none).
  static std::vector<std::pair<int, double>> linear_terms(const Eigen::VectorXd& v, int columns, const std::string& wrong_size) {
    if (v.size() > 0 && v.size() != columns) throw std::invalid_argument(wrong_size);
    std::vector<std::pair<int, double>> out;
    for (int k = 0; k < v.size(); ++k)
      if (v[k] != 0.0) out.emplace_back(k, v[k]);
    return out;
  }

  void lay_out() {
    const std::size_t np = spec_.phases.size();
    const std::string name = grid_.name;
    if (np == 0) throw std::invalid_argument(name + ": no phases");
    lay_out_states(name);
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
      if (k < 1) throw std::invalid_argument(name + ": a phase needs at least one interval");
      std::vector<double> node = spec_.phases[p].mesh;
      if (node.empty()) {
        for (int i = 0; i <= k; ++i) node.push_back(static_cast<double>(i) / k);
      } else {
        bool ok = static_cast<int>(node.size()) == k + 1 && node.front() == 0.0 && node.back() == 1.0;
        for (std::size_t i = 1; ok && i < node.size(); ++i) ok = node[i] > node[i - 1];
        if (!ok) throw std::invalid_argument(name + ": a phase mesh must rise from 0 to 1 in intervals + 1 points");
      }
      node_tau_.push_back(std::move(node));
      points_[p] = grid_.points_per_interval * k + 1;
      phase_offset_[p] = n_;
      n_ += 1 + (grid_.midpoint_states ? points_[p] * stride_ : (k + 1) * stride_ + k * NU);
      defect_row_[p] = m_;
      m_ += k * grid_.defect_rows_per_interval * nzv_;
      path_row_[p] = m_;
      m_ += points_[p] * NC;
      if (p > 0) {
        link_row_[p] = m_;
        m_ += nzv_;
      }
    }
    np_ = static_cast<int>(spec_.parameter_lo.size());
    if (spec_.parameter_hi.size() != np_) throw std::invalid_argument(name + ": parameter_lo and parameter_hi differ in size");
    parameter_offset_ = n_;
    n_ += np_;
    terminal_row_ = m_;
    m_ += NT;
    for (const PhaseSpec& ph : spec_.phases)
      if (ph.jump_per_parameter.size() > 0 && (ph.jump_per_parameter.rows() != NZ || ph.jump_per_parameter.cols() != np_))
        throw std::invalid_argument(name + ": jump_per_parameter must be NZ x NP");
    parameter_terminal_ = linear_terms(spec_.terminal_per_parameter, np_, name + ": terminal_per_parameter must be NT x NP");
    parameter_objective_ = linear_terms(spec_.objective_per_parameter, np_, name + ": objective_per_parameter must have NP entries");
    initial_terminal_ = linear_terms(spec_.terminal_per_initial_state, NZ, name + ": terminal_per_initial_state must be NT x NZ");
    initial_objective_ =
        linear_terms(spec_.objective_per_initial_state, NZ, name + ": objective_per_initial_state must have NZ entries");
    // The first point is also the end point only for a one-phase, one-point
    // problem, which no transcription builds; the terms' Jacobian entries
    // would otherwise sum with the terminal jets' on one entry.
    rate_rows_.clear();
    for (std::size_t p = 0; p < np; ++p) {
      const PhaseSpec& ph = spec_.phases[p];
      for (int c = 0; c < ph.u_rate_max.size() && c < NU; ++c) {
        const double r = ph.u_rate_max[c];
        if (!std::isfinite(r)) continue;
        if (!(r >= 0.0)) throw std::invalid_argument(name + ": a control rate bound must be >= 0");
        for (int j = 0; j + 1 < points_[p]; ++j) {
          const double dtau = tau(p, j + 1) - tau(p, j);
          for (const bool upper : {true, false})
            rate_rows_.push_back({m_++, var(p, j, NZ + c), var(p, j + 1, NZ + c), duration_var(p),
                                  (upper ? -1.0 : 1.0) * r * dtau, upper, ph.u_scale[c]});
        }
      }
    }
    linear_row_ = m_;
    for (const LinearRow& r : spec_.linear_rows) {
      for (const LinearTerm& t : r.terms) {
        const int limit = t.of == LinearTerm::Of::duration ? static_cast<int>(np)
                          : t.of == LinearTerm::Of::initial_state ? NZ : np_;
        if (t.index < 0 || t.index >= limit) throw std::invalid_argument(name + ": a linear row refers to no variable");
      }
      ++m_;
    }
    path_jets_.resize(np);
    smoothing_.clear();
    for (std::size_t p = 0; p < np; ++p) {
      path_jets_[p].resize(static_cast<std::size_t>(points_[p]));
      const PhaseSpec& ph = spec_.phases[p];
      for (int c = 0; c < ph.control_smoothing.size(); ++c) {
        const double w = ph.control_smoothing[c];
        if (!(w > 0.0)) continue;
        for (int j = 0; j + 1 < points_[p]; ++j)
          smoothing_.push_back({var(p, j, NZ + c), var(p, j + 1, NZ + c), w / (tau(p, j + 1) - tau(p, j))});
      }
    }
    guess_ = Eigen::VectorXd::Zero(n_);
  }

  // Which states are variables: state_slot_[comp] is comp's place among a
  // point's state variables, -1 for a passenger.
  void lay_out_states(const std::string& name) {
    std::array<bool, NZ> passenger{};
    for (int i : spec_.passengers) {
      if (i < NX || i >= NZ) throw std::invalid_argument(name + ": a passenger must be a quadrature state");
      passenger[static_cast<std::size_t>(i)] = true;
    }
    variable_state_.clear();
    for (int i = 0; i < NZ; ++i) {
      state_slot_[static_cast<std::size_t>(i)] = passenger[static_cast<std::size_t>(i)] ? -1 : static_cast<int>(variable_state_.size());
      if (!passenger[static_cast<std::size_t>(i)]) variable_state_.push_back(i);
    }
    nzv_ = static_cast<int>(variable_state_.size());
    stride_ = nzv_ + NU;
    if (nzv_ == NZ) return;
    auto fail = [&](const std::string& why) { throw std::invalid_argument(name + ": passenger state " + why); };
    auto nonzero_in = [](const Eigen::MatrixXd& m, int row, int col) {
      bool any = false;
      for (Eigen::Index r = 0; r < m.rows(); ++r)
        for (Eigen::Index c = 0; c < m.cols(); ++c)
          if ((r == row || (col >= 0 && c == col)) && m(r, c) != 0.0) any = true;
      return any;
    };
    for (int i : spec_.passengers) {
      if (spec_.initial_lo[i] != spec_.initial_hi[i]) fail("with a free initial value");
      for (const PhaseSpec& ph : spec_.phases) {
        if (std::isfinite(ph.z_lo[i]) && ph.z_lo[i] > -kNoBound) fail("with a lower bound");
        if (std::isfinite(ph.z_hi[i]) && ph.z_hi[i] < kNoBound) fail("with an upper bound");
        if (nonzero_in(ph.jump_per_previous_state, i, i)) fail("in a jump's state terms");
        if (ph.jump_per_previous_duration.size() == NZ && ph.jump_per_previous_duration[i] != 0.0) fail("in a jump's duration term");
        if (nonzero_in(ph.jump_per_parameter, i, -1)) fail("in a jump's parameter terms");
      }
      if (nonzero_in(spec_.terminal_per_initial_state, -1, i)) fail("in a terminal row's first-point terms");
      if (spec_.objective_per_initial_state.size() == NZ && spec_.objective_per_initial_state[i] != 0.0)
        fail("in the objective's first-point terms");
      for (const LinearRow& r : spec_.linear_rows)
        for (const LinearTerm& t : r.terms)
          if (t.of == LinearTerm::Of::initial_state && t.index == i) fail("in a linear row");
    }
  }

  std::array<int, NZ> state_slot_{};
  std::vector<int> variable_state_;
  int nzv_ = NZ, stride_ = S;  // state variables and variables per point
  int terminal_row_ = 0, linear_row_ = 0, parameter_offset_ = 0, np_ = 0;
  std::vector<int> phase_offset_, points_, defect_row_, path_row_, link_row_;
  std::vector<std::vector<double>> node_tau_;  // per phase, the interval breakpoints
  Eigen::VectorXd guess_;
  std::vector<SmoothingTerm> smoothing_;
  std::vector<RateRow> rate_rows_;
  std::vector<InitialTerm> initial_terminal_;
  std::vector<InitialTerm> parameter_terminal_;  // state: the parameter's index
  std::vector<std::pair<int, double>> parameter_objective_;
  std::vector<std::pair<int, double>> initial_objective_;
  std::vector<std::vector<std::array<PointJet, (NC > 0 ? NC : 1)>>> path_jets_;
  std::array<EndJet, (NT > 0 ? NT : 1)> terminal_jets_{};
  EndJet end_objective_;
};

}  // namespace ascentopt::optim
