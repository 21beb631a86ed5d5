#include "core/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/errors.hpp"

namespace ascentopt::core {

void IntegratorOptions::validate() const {
  if (!(relative_tolerance > 0.0 && relative_tolerance < 1.0))
    throw std::invalid_argument("integrator relative tolerance must be in (0, 1)");
  if (!(fixed_step > 0.0)) throw std::invalid_argument("integrator fixed step must be > 0");
  if (!(initial_step > 0.0) || !(max_step >= initial_step))
    throw std::invalid_argument("integrator steps must satisfy 0 < initial_step <= max_step");
}

Integrator::Integrator(IntegratorOptions options) : options_(options) { options_.validate(); }

namespace {
// Dormand-Prince 5(4) tableau.
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                 a65 = -5103.0 / 18656;
constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84;
constexpr double d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
                 d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
                 d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                 e6 = 22.0 / 525, e7 = -1.0 / 40;

bool all_finite(const StateVector& v) { return v.allFinite(); }
}  // namespace

// The stage slopes and the stage point, allocated once per integrate call:
// a step then allocates nothing (a hand-tuned flight takes a few hundred).
struct Integrator::Workspace {
  explicit Workspace(Eigen::Index n) : k2(n), k3(n), k4(n), k5(n), k6(n), k7(n), stage(n), r1(n), r2(n), r3(n), r4(n), r5(n) {}
  StateVector k2, k3, k4, k5, k6, k7, stage;
  // The continuous extension of the last Dormand-Prince step (Hairer,
  // Norsett and Wanner, Solving ODEs I, II.6, the dense output of DOPRI5):
  // a polynomial of order 4 in theta through both ends with their slopes.
  StateVector r1, r2, r3, r4, r5;
  void prepare_dense(const StateVector& y0, const StateVector& y1, const StateVector& f0, double h) {
    r1 = y0;
    r2.noalias() = y1 - y0;
    r3.noalias() = h * f0 - r2;
    r4.noalias() = r2 - h * k7 - r3;
    r5.noalias() = h * (d1 * f0 + d3 * k3 + d4 * k4 + d5 * k5 + d6 * k6 + d7 * k7);
  }
  void dense(double theta, StateVector& out) const {
    const double u = 1.0 - theta;
    out.noalias() = r1 + theta * (r2 + u * (r3 + theta * (r4 + u * r5)));
  }
};

namespace {
// Illinois iteration for the crossing of g between step lengths a (g = ga)
// and b (g = gb, the other sign), to the event time tolerance; returns the
// end of the last bracket on b's side.
template <class G>
double illinois(double a, double b, double ga, double gb, double tolerance, const G& g) {
  int side = 0;
  for (int it = 0; it < 100 && (b - a) > tolerance; ++it) {
    double m = (a * gb - b * ga) / (gb - ga);
    if (!(m > a && m < b)) m = 0.5 * (a + b);
    const double gm = g(m);
    if ((gm < 0.0) == (ga < 0.0)) {
      a = m;
      ga = gm;
      if (side == -1) gb *= 0.5;
      side = -1;
    } else {
      b = m;
      gb = gm;
      if (side == +1) ga *= 0.5;
      side = +1;
    }
  }
  return b;
}
}  // namespace

double Integrator::step(const RightHandSide& f, double t, const StateVector& y, const StateVector& f0,
                        double h, StateVector& y_out, StateVector* f_out,
                        IntegrationStats& stats, Workspace& ws) const {
  const Eigen::Index n = y.size();
  StateVector& stage = ws.stage;
  if (options_.method == IntegrationMethod::fixed_step) {
    stage.noalias() = y + 0.5 * h * f0;
    f(t + 0.5 * h, stage, ws.k2);
    stage.noalias() = y + 0.5 * h * ws.k2;
    f(t + 0.5 * h, stage, ws.k3);
    stage.noalias() = y + h * ws.k3;
    f(t + h, stage, ws.k4);
    stats.rhs_evaluations += 3;
    y_out.noalias() = y + (h / 6.0) * (f0 + 2.0 * ws.k2 + 2.0 * ws.k3 + ws.k4);
    return 0.0;
  }
  const StateVector &k2 = ws.k2, &k3 = ws.k3, &k4 = ws.k4, &k5 = ws.k5, &k6 = ws.k6, &k7 = ws.k7;
  stage.noalias() = y + h * (a21 * f0);
  f(t + c2 * h, stage, ws.k2);
  stage.noalias() = y + h * (a31 * f0 + a32 * k2);
  f(t + c3 * h, stage, ws.k3);
  stage.noalias() = y + h * (a41 * f0 + a42 * k2 + a43 * k3);
  f(t + c4 * h, stage, ws.k4);
  stage.noalias() = y + h * (a51 * f0 + a52 * k2 + a53 * k3 + a54 * k4);
  f(t + c5 * h, stage, ws.k5);
  stage.noalias() = y + h * (a61 * f0 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5);
  f(t + h, stage, ws.k6);
  y_out.noalias() = y + h * (b1 * f0 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
  f(t + h, y_out, ws.k7);
  stats.rhs_evaluations += 6;
  double norm = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double err = h * (e1 * f0[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]);
    const double atol = abs_tol_.size() == n ? abs_tol_[i] : options_.relative_tolerance;
    const double scale = atol + options_.relative_tolerance * std::max(std::abs(y[i]), std::abs(y_out[i]));
    norm = std::max(norm, std::abs(err) / scale);
  }
  if (!all_finite(y_out) || !all_finite(k7)) return std::numeric_limits<double>::infinity();
  if (f_out) *f_out = k7;
  return norm;
}

namespace {
// The cubic Hermite basis at t, the slopes' weights times the step:
// y(t) = y0 w.y0 + f0 w.f0 + y1 w.y1 + f1 w.f1. A step of no length is its end.
struct HermiteWeights {
  double y0 = 0.0, f0 = 0.0, y1 = 1.0, f1 = 0.0;
};
HermiteWeights hermite_weights(double t0, double t1, double t) {
  const double h = t1 - t0;
  if (h <= 0.0) return {};
  const double s = (t - t0) / h;
  return {(1 + 2 * s) * (1 - s) * (1 - s), s * (1 - s) * (1 - s) * h, s * s * (3 - 2 * s), s * s * (s - 1) * h};
}
}  // namespace

StateVector hermite_interpolate(double t0, const StateVector& y0, const StateVector& f0, double t1,
                                const StateVector& y1, const StateVector& f1, double t) {
  const HermiteWeights w = hermite_weights(t0, t1, t);
  return w.y0 * y0 + w.f0 * f0 + w.y1 * y1 + w.f1 * f1;
}

double hermite_interpolate(double t0, const StateVector& y0, const StateVector& f0, double t1,
                           const StateVector& y1, const StateVector& f1, double t, Eigen::Index i) {
  const HermiteWeights w = hermite_weights(t0, t1, t);
  return w.y0 * y0[i] + w.f0 * f0[i] + w.y1 * y1[i] + w.f1 * f1[i];
}

IntegrationOutcome Integrator::integrate(const RightHandSide& f, double t0, const StateVector& y0,
                                         double t_end, const std::vector<EventFunction>& events,
                                         const StepObserver& observer, IntegrationStats& stats) const {
  const bool adaptive = options_.method == IntegrationMethod::adaptive;
  double t = t0;
  StateVector y = y0;
  StateVector f0(y.size());
  f(t, y, f0);
  ++stats.rhs_evaluations;
  if (!all_finite(f0)) throw ModelDomainError("non-finite right-hand side", t);

  std::vector<double> g_prev(events.size());
  for (std::size_t k = 0; k < events.size(); ++k) g_prev[k] = events[k].value(t, y);

  double h = adaptive ? (stats.last_step > 0.0 ? stats.last_step : options_.initial_step) : options_.fixed_step;
  StateVector y1(y.size()), f1(y.size()), ym(y.size());
  Workspace ws(y.size());
  std::vector<double> g_new(events.size());
  long fixed_steps = 0;  // fixed mode: t = t0 + n h, so no round-off sliver accumulates
  while (t < t_end) {
    double h_try = std::min(h, t_end - t);
    if (adaptive) {
      h_try = std::min(h_try, options_.max_step);
    } else {
      double t_next = t0 + static_cast<double>(fixed_steps + 1) * h;
      if (t_next >= t_end - 1e-9 * h) t_next = t_end;
      h_try = t_next - t;
    }
    double err = step(f, t, y, f0, h_try, y1, &f1, stats, ws);
    if (adaptive) {
      int rejections = 0;
      while (!(err <= 1.0)) {
        ++stats.rejected_steps;
        const double factor = std::isfinite(err) ? std::max(0.2, 0.9 * std::pow(err, -0.2)) : 0.25;
        h_try *= factor;
        if (h_try < options_.min_step || ++rejections > 200)
          throw ModelDomainError("integrator step size underflow", t);
        err = step(f, t, y, f0, h_try, y1, &f1, stats, ws);
      }
      const double grow = err > 0.0 ? std::min(5.0, 0.9 * std::pow(err, -0.2)) : 5.0;
      h = std::min(h_try * grow, options_.max_step);
      stats.last_step = h_try;
    } else if (!all_finite(y1)) {
      throw ModelDomainError("non-finite state in fixed-step integration", t);
    }
    const double t1 = t + h_try;

    // Earliest event bracketed in this step. In adaptive mode each crossing
    // is located on the step's own continuous extension (no right-hand
    // sides), then confirmed by a real step to it; only if that step has not
    // crossed does the search go on with real steps (fixed-step mode always
    // re-steps: RK4 has no such extension here).
    int hit = -1;
    double hit_time = t1;
    bool dense_ready = false;
    for (std::size_t k = 0; k < events.size(); ++k) {
      g_new[k] = events[k].value(t1, y1);
      const bool rising = g_prev[k] < 0.0 && g_new[k] >= 0.0;
      const bool falling = g_prev[k] > 0.0 && g_new[k] <= 0.0;
      const bool crossed = (events[k].direction >= 0 && rising) || (events[k].direction <= 0 && falling);
      if (!crossed) continue;
      double b = h_try;
      if (adaptive) {
        if (!dense_ready) {
          ws.prepare_dense(y, y1, f0, h_try);
          dense_ready = true;
        }
        b = illinois(0.0, h_try, g_prev[k], g_new[k], options_.event_time_tolerance, [&](double m) {
          ws.dense(m / h_try, ym);
          return events[k].value(t + m, ym);
        });
      } else {
        IntegrationStats scratch;
        b = illinois(0.0, h_try, g_prev[k], g_new[k], options_.event_time_tolerance, [&](double m) {
          step(f, t, y, f0, m, ym, nullptr, scratch, ws);
          return events[k].value(t + m, ym);
        });
        stats.rhs_evaluations += scratch.rhs_evaluations;
      }
      if (t + b < hit_time || hit < 0) {
        hit = static_cast<int>(k);
        hit_time = t + b;
      }
    }

    if (hit >= 0) {
      IntegrationStats scratch;
      const EventFunction& ev = events[static_cast<std::size_t>(hit)];
      const bool rising_side = g_prev[static_cast<std::size_t>(hit)] < 0.0;
      auto past = [&](double gv) { return rising_side ? gv >= 0.0 : gv <= 0.0; };
      step(f, t, y, f0, hit_time - t, y1, nullptr, scratch, ws);
      if (adaptive) {
        // The extension's root stands when real steps bracket it to the
        // event time tolerance; otherwise the search goes on with real steps
        // in whichever part of the step holds the crossing.
        const std::size_t e = static_cast<std::size_t>(hit);
        const double b = hit_time - t, a = b - options_.event_time_tolerance;
        auto real_g = [&](double m) {
          step(f, t, y, f0, m, ym, nullptr, scratch, ws);
          return ev.value(t + m, ym);
        };
        double located = b;
        const double g_b = ev.value(hit_time, y1);
        if (!past(g_b)) {
          if (b < h_try) located = illinois(b, h_try, g_b, g_new[e], options_.event_time_tolerance, real_g);
        } else if (a > 0.0) {
          const double g_a = real_g(a);
          if (past(g_a)) located = illinois(0.0, a, g_prev[e], g_a, options_.event_time_tolerance, real_g);
        }
        if (located != b) {
          hit_time = t + located;
          step(f, t, y, f0, hit_time - t, y1, nullptr, scratch, ws);
        }
      }
      // Rounding of t + b can land a hair before the crossing; the returned
      // state must be past it, or a restart with the same event re-fires.
      for (int nudge = 0; nudge < 8; ++nudge) {
        if (past(ev.value(hit_time, y1))) break;
        hit_time = std::nextafter(hit_time, t1 + 1.0);
        step(f, t, y, f0, hit_time - t, y1, nullptr, scratch, ws);
      }
      stats.rhs_evaluations += scratch.rhs_evaluations;
      f(hit_time, y1, f1);
      ++stats.rhs_evaluations;
      ++stats.accepted_steps;
      if (observer) observer(t, y, f0, hit_time, y1, f1);
      return {hit_time, y1, events[static_cast<std::size_t>(hit)].id};
    }

    if (!adaptive) {
      f(t1, y1, f1);
      ++stats.rhs_evaluations;
    }
    if (!all_finite(f1)) throw ModelDomainError("non-finite right-hand side", t1);
    ++stats.accepted_steps;
    if (observer) observer(t, y, f0, t1, y1, f1);
    t = t1;
    y.swap(y1);
    f0.swap(f1);
    g_prev.swap(g_new);
    ++fixed_steps;
  }
  return {t, y, -1};
}

}  // namespace ascentopt::core
