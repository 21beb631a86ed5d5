// Tests for core/integrator.hpp / core/integrator.cpp: Dormand-Prince 5(4)
// with error control and per-component absolute tolerances, fixed-step
// classical RK4, event location by Illinois re-stepping, the step observer,
// cubic Hermite interpolation and the statistics. References are closed-form
// ODE solutions, convergence orders, Kepler-orbit invariants of the planar
// equations (core/dynamics.hpp with thesis eq 46 gravity).
#include "core/integrator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/dynamics.hpp"
#include "core/errors.hpp"
#include "core/gravity.hpp"

namespace {

using ascentopt::core::EarthShape;
using ascentopt::core::EventFunction;
using ascentopt::core::GravityModel;
using ascentopt::core::hermite_interpolate;
using ascentopt::core::IntegrationMethod;
using ascentopt::core::IntegrationOutcome;
using ascentopt::core::IntegrationStats;
using ascentopt::core::Integrator;
using ascentopt::core::IntegratorOptions;
using ascentopt::core::ModelDomainError;
using ascentopt::core::planar_rhs;
using ascentopt::core::PlanarForces;
using ascentopt::core::PlanarState;
using ascentopt::core::RightHandSide;
using ascentopt::core::StateVector;
using ascentopt::core::StepObserver;

constexpr double kPi = 3.14159265358979323846;

StateVector vec(std::initializer_list<double> v) {
  StateVector out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

IntegratorOptions adaptive(double rtol) {
  IntegratorOptions o;
  o.method = IntegrationMethod::adaptive;
  o.relative_tolerance = rtol;
  return o;
}

IntegratorOptions fixed(double h) {
  IntegratorOptions o;
  o.method = IntegrationMethod::fixed_step;
  o.fixed_step = h;
  return o;
}

// y' = -y, y(0) = 1: y = exp(-t).
const RightHandSide kDecay = [](double, const StateVector& y, StateVector& dy) { dy = -y; };
// x' = v, v' = -x, (x, v)(0) = (1, 0): x = cos t, v = -sin t.
const RightHandSide kOscillator = [](double, const StateVector& y, StateVector& dy) {
  dy.resize(2);
  dy[0] = y[1];
  dy[1] = -y[0];
};
// y' = y cos t, y(0) = 1: y = exp(sin t) (non-autonomous: exercises the c_i nodes).
const RightHandSide kSinExp = [](double t, const StateVector& y, StateVector& dy) { dy = y * std::cos(t); };

// ------------------------------------------------------ adaptive accuracy --

// y' = -y against exp(-t) at every accepted step, t in [0, 10], for
// rtol = 1e-6, 1e-8, 1e-10 (atol defaults to rtol). Bound: one unit of
// (atol + rtol |y|) -- the controller holds the embedded 4th-order error
// estimate below one unit per step, the propagated 5th-order solution is
// more accurate than that, and this decaying problem damps earlier errors.
// The error must also fall as the tolerance is tightened (>= 30x per 100x).
TEST(AdaptiveIntegrator, ExponentialDecayMeetsTolerance) {
  double previous_max = std::numeric_limits<double>::infinity();
  for (double rtol : {1e-6, 1e-8, 1e-10}) {
    SCOPED_TRACE(rtol);
    Integrator integ(adaptive(rtol));
    IntegrationStats stats;
    double worst_ratio = 0.0, max_err = 0.0;
    const StepObserver obs = [&](double, const StateVector&, const StateVector&, double t1,
                                 const StateVector& y1, const StateVector&) {
      const double err = std::abs(y1[0] - std::exp(-t1));
      max_err = std::max(max_err, err);
      worst_ratio = std::max(worst_ratio, err / (rtol + rtol * std::exp(-t1)));
    };
    const auto out = integ.integrate(kDecay, 0.0, vec({1.0}), 10.0, {}, obs, stats);
    EXPECT_EQ(out.t, 10.0);
    EXPECT_EQ(out.event_id, -1);
    EXPECT_LT(worst_ratio, 1.0);
    EXPECT_LT(max_err * 30.0, previous_max);
    std::printf("  [decay] rtol %.0e: max |err| %.3e, worst err/(atol+rtol|y|) %.3f, %ld steps\n", rtol,
                max_err, worst_ratio, stats.accepted_steps);
    previous_max = max_err;
  }
}

// Harmonic oscillator over 10 periods against (cos t, -sin t), and the
// invariant x^2 + v^2 = 1. rtol = atol = 1e-10: the oscillator does not damp
// errors, so the global error grows ~linearly with the number of steps
// (~1500 here); bound 1e-8 absolute (100 tolerance units), and the
// invariant x^2 + v^2 to 1e-8 likewise.
TEST(AdaptiveIntegrator, HarmonicOscillatorMeetsToleranceOverTenPeriods) {
  Integrator integ(adaptive(1e-10));
  IntegrationStats stats;
  double max_err = 0.0, max_drift = 0.0;
  const StepObserver obs = [&](double, const StateVector&, const StateVector&, double t1, const StateVector& y1,
                               const StateVector&) {
    max_err = std::max({max_err, std::abs(y1[0] - std::cos(t1)), std::abs(y1[1] + std::sin(t1))});
    max_drift = std::max(max_drift, std::abs(y1.squaredNorm() - 1.0));
  };
  const double t_end = 20.0 * kPi;
  const auto out = integ.integrate(kOscillator, 0.0, vec({1.0, 0.0}), t_end, {}, obs, stats);
  EXPECT_EQ(out.t, t_end);
  EXPECT_LT(max_err, 1e-8);
  EXPECT_LT(max_drift, 1e-8);
  std::printf("  [oscillator] 10 periods: max |err| %.3e, max |x^2+v^2-1| %.3e, %ld steps, %ld rejected\n",
              max_err, max_drift, stats.accepted_steps, stats.rejected_steps);
}

// Per-component absolute tolerances: a tiny oscillation (amplitude 1e-8,
// x = 1e-8 sin 20t) beside an O(1) decay. With the default atol (= rtol =
// 1e-10) the tiny component is only resolved to ~1e-10 absolute, i.e. ~1e-2
// of its size; with atol = 1e-20 on it the relative error must drop below
// 1e-8 (100 units of rtol 1e-10, as for the oscillator above) and be at
// least 100x smaller than with the default, at the cost of more steps.
TEST(AdaptiveIntegrator, PerComponentAbsoluteToleranceControlsSmallComponents) {
  const RightHandSide rhs = [](double, const StateVector& y, StateVector& dy) {
    dy.resize(3);
    dy[0] = 20.0 * y[1];
    dy[1] = -20.0 * y[0];
    dy[2] = -y[2];
  };
  const double amplitude = 1e-8, t_end = 2.0;
  auto run = [&](bool tight, IntegrationStats& stats) {
    Integrator integ(adaptive(1e-10));
    if (tight) integ.set_absolute_tolerances(vec({1e-20, 1e-20, 1e-10}));
    const auto out = integ.integrate(rhs, 0.0, vec({0.0, amplitude, 1.0}), t_end, {}, nullptr, stats);
    return std::max(std::abs(out.y[0] - amplitude * std::sin(20.0 * t_end)),
                    std::abs(out.y[1] - amplitude * std::cos(20.0 * t_end))) /
           amplitude;
  };
  IntegrationStats loose_stats, tight_stats;
  const double loose = run(false, loose_stats);
  const double tight = run(true, tight_stats);
  std::printf("  [atol] small-component rel err: default atol %.3e (%ld rhs), per-component %.3e (%ld rhs)\n",
              loose, loose_stats.rhs_evaluations, tight, tight_stats.rhs_evaluations);
  EXPECT_LT(tight, 1e-8);
  EXPECT_LT(tight * 100.0, loose);
  EXPECT_GT(tight_stats.rhs_evaluations, loose_stats.rhs_evaluations);
}

// An initial step far too large (1 s on y' = -y at rtol 1e-12 with a
// per-step error ~1e-4) is rejected and shrunk, not accepted: rejected_steps
// > 0 and the result still meets 10 tolerance units.
TEST(AdaptiveIntegrator, RejectsOversizedStepAndStillMeetsTolerance) {
  IntegratorOptions o = adaptive(1e-12);
  o.initial_step = 1.0;
  o.max_step = 1.0;
  Integrator integ(o);
  IntegrationStats stats;
  const auto out = integ.integrate(kDecay, 0.0, vec({1.0}), 3.0, {}, nullptr, stats);
  EXPECT_GT(stats.rejected_steps, 0);
  EXPECT_LT(std::abs(out.y[0] - std::exp(-3.0)), 10.0 * (1e-12 + 1e-12 * std::exp(-3.0)));
}

// ----------------------------------------------------- convergence orders --

// Classical RK4 is 4th order: halving h divides the global error at t = 2 on
// y' = y cos t by 2^4 = 16. h = 1/8 ... 1/64 (exact binary steps, so every
// run ends on t = 2 without a clipped step). Accept ratios in [14, 18]: the
// asymptotic ratio is approached as O(h), and errors (1e-6 .. 4e-10) stay far
// above roundoff.
TEST(FixedStepIntegrator, RungeKutta4ConvergesAtFourthOrder) {
  const double t_end = 2.0, exact = std::exp(std::sin(2.0));
  std::vector<double> errors;
  for (double h : {1.0 / 8, 1.0 / 16, 1.0 / 32, 1.0 / 64}) {
    Integrator integ(fixed(h));
    IntegrationStats stats;
    const auto out = integ.integrate(kSinExp, 0.0, vec({1.0}), t_end, {}, nullptr, stats);
    EXPECT_EQ(out.t, t_end);
    EXPECT_EQ(stats.accepted_steps, std::lround(t_end / h));
    errors.push_back(std::abs(out.y[0] - exact));
  }
  for (std::size_t i = 1; i < errors.size(); ++i) {
    const double ratio = errors[i - 1] / errors[i];
    std::printf("  [rk4] error %.3e -> %.3e, ratio %.3f\n", errors[i - 1], errors[i], ratio);
    EXPECT_GT(ratio, 14.0);
    EXPECT_LT(ratio, 18.0);
  }
}

// The Dormand-Prince propagating solution is 5th order: with error control
// disabled (huge absolute tolerance, max_step = initial_step = h, so every
// step is h and none is rejected) halving h divides the error by 2^5 = 32.
// h = 1/4 .. 1/32 keeps the errors (4e-7 .. 7e-12) far above roundoff; the
// ratios still approach 32 from above (pre-asymptotic), so accept an
// observed order log2(ratio) in [4.7, 5.5] (a 4th-order method gives 4.0).
TEST(AdaptiveIntegrator, DormandPrinceSolutionConvergesAtFifthOrder) {
  const double t_end = 2.0, exact = std::exp(std::sin(2.0));
  std::vector<double> errors;
  for (double h : {1.0 / 4, 1.0 / 8, 1.0 / 16, 1.0 / 32}) {
    IntegratorOptions o = adaptive(0.5);
    o.initial_step = h;
    o.max_step = h;
    Integrator integ(o);
    integ.set_absolute_tolerances(vec({1e6}));
    IntegrationStats stats;
    const auto out = integ.integrate(kSinExp, 0.0, vec({1.0}), t_end, {}, nullptr, stats);
    EXPECT_EQ(stats.rejected_steps, 0);
    EXPECT_EQ(stats.accepted_steps, std::lround(t_end / h));
    errors.push_back(std::abs(out.y[0] - exact));
  }
  for (std::size_t i = 1; i < errors.size(); ++i) {
    const double ratio = errors[i - 1] / errors[i];
    std::printf("  [dopri5] error %.3e -> %.3e, ratio %.3f\n", errors[i - 1], errors[i], ratio);
    EXPECT_GT(std::log2(ratio), 4.7);
    EXPECT_LT(std::log2(ratio), 5.5);
  }
}

// ------------------------------------------------------------ events --

struct EventCase {
  const char* name;
  IntegratorOptions options;
};

std::vector<EventCase> both_modes() { return {{"adaptive", adaptive(1e-10)}, {"fixed_step", fixed(0.01)}}; }

// x = cos t crosses zero falling at pi/2: located within 1e-8 s of the
// closed form in both modes (event_time_tolerance 1e-9 s plus the RK4
// h = 0.01 solution error ~1e-10 / |x'| = 1), and the returned state is on
// the crossing (|x| < 1e-8).
TEST(IntegratorEvents, ZeroCrossingLocatedAtClosedFormTimeInBothModes) {
  for (const auto& c : both_modes()) {
    SCOPED_TRACE(c.name);
    Integrator integ(c.options);
    IntegrationStats stats;
    const std::vector<EventFunction> events{{7, 0, [](double, const StateVector& y) { return y[0]; }}};
    const auto out = integ.integrate(kOscillator, 0.0, vec({1.0, 0.0}), 10.0, events, nullptr, stats);
    EXPECT_EQ(out.event_id, 7);
    EXPECT_NEAR(out.t, kPi / 2.0, 1e-8);
    EXPECT_NEAR(out.y[0], 0.0, 1e-8);
    EXPECT_NEAR(out.y[1], -1.0, 1e-8);
    std::printf("  [event] %s: |t - pi/2| = %.2e s\n", c.name, std::abs(out.t - kPi / 2.0));
  }
}

// exp(-t) falling through the level 0.25 at t = ln 4 (a level, not a zero, and
// a non-oscillatory solution); tolerance 1e-8 s as above (|y'| = 0.25 here,
// so the solution error maps to 4x more time error, still ~1e-9).
TEST(IntegratorEvents, LevelCrossingLocatedAtClosedFormTimeInBothModes) {
  for (const auto& c : both_modes()) {
    SCOPED_TRACE(c.name);
    Integrator integ(c.options);
    IntegrationStats stats;
    const std::vector<EventFunction> events{{3, -1, [](double, const StateVector& y) { return y[0] - 0.25; }}};
    const auto out = integ.integrate(kDecay, 0.0, vec({1.0}), 10.0, events, nullptr, stats);
    EXPECT_EQ(out.event_id, 3);
    EXPECT_NEAR(out.t, std::log(4.0), 1e-8);
  }
}

// Direction filter: x = cos t falls through 0 at pi/2 and rises at 3 pi/2.
// A rising-only event ignores the first and stops at 3 pi/2; a falling-only
// event stops at pi/2; a rising-only event over [0, 3] (falling crossing only)
// never fires and the run reaches t_end. 1e-8 s as above.
TEST(IntegratorEvents, DirectionFlagSelectsRisingOrFallingCrossings) {
  const auto cos_zero = [](double, const StateVector& y) { return y[0]; };
  for (const auto& c : both_modes()) {
    SCOPED_TRACE(c.name);
    Integrator integ(c.options);
    IntegrationStats stats;
    const auto rising =
        integ.integrate(kOscillator, 0.0, vec({1.0, 0.0}), 10.0, {{1, +1, cos_zero}}, nullptr, stats);
    EXPECT_EQ(rising.event_id, 1);
    EXPECT_NEAR(rising.t, 1.5 * kPi, 1e-8);
    const auto falling =
        integ.integrate(kOscillator, 0.0, vec({1.0, 0.0}), 10.0, {{2, -1, cos_zero}}, nullptr, stats);
    EXPECT_EQ(falling.event_id, 2);
    EXPECT_NEAR(falling.t, 0.5 * kPi, 1e-8);
    const auto none =
        integ.integrate(kOscillator, 0.0, vec({1.0, 0.0}), 3.0, {{1, +1, cos_zero}}, nullptr, stats);
    EXPECT_EQ(none.event_id, -1);
    EXPECT_EQ(none.t, 3.0);
  }
}

// Two events bracketed by the same step (time events at t = 1 and t = 1.004,
// inside one 0.01 s RK4 step and one adaptive step on a slow problem): the
// earlier one is returned whatever its position in the list, at its time
// (1e-8 s; time-valued events are linear so only the 1e-9 s bisection
// tolerance matters).
TEST(IntegratorEvents, EarliestOfSeveralEventsInOneStepWins) {
  for (const auto& c : both_modes()) {
    SCOPED_TRACE(c.name);
    Integrator integ(c.options);
    IntegrationStats stats;
    const std::vector<EventFunction> events{{20, +1, [](double t, const StateVector&) { return t - 1.004; }},
                                            {10, +1, [](double t, const StateVector&) { return t - 1.0; }}};
    const auto out = integ.integrate(kDecay, 0.0, vec({1.0}), 5.0, events, nullptr, stats);
    EXPECT_EQ(out.event_id, 10);
    EXPECT_NEAR(out.t, 1.0, 1e-8);
    EXPECT_NEAR(out.y[0], std::exp(-1.0), 1e-8);
  }
}

// The state returned at an event must lie on the far side of the crossing
// (g >= 0 for a rising event): the bracket's right end b satisfies this by
// construction, and a caller that restarts from the returned state with the
// same event active (a new phase keeping e.g. an altitude event) must not
// see it fire again at once. Missions run for hundreds of seconds, so the
// crossings here are at t ~ 1000 s (y' = 0.5, level in (0.1, 0.9)); the sign
// check is exact, and the restart must run to its t_end.
TEST(IntegratorEvents, ReturnedStateLiesPastTheCrossingSoARestartDoesNotRefire) {
  const RightHandSide ramp = [](double, const StateVector& y, StateVector& dy) {
    dy = StateVector::Constant(y.size(), 0.5);
  };
  for (const auto& c : both_modes()) {
    SCOPED_TRACE(c.name);
    Integrator integ(c.options);
    int before_crossing = 0, refired = 0;
    double worst = 0.0;
    for (int i = 0; i < 200; ++i) {
      const double t0 = 1000.0 + 0.37 * i;
      const double level = 0.1 + 0.8 * ((i * 7919) % 1000) / 1000.0;
      const std::vector<EventFunction> events{{1, +1, [level](double, const StateVector& y) { return y[0] - level; }}};
      IntegrationStats stats;
      const auto out = integ.integrate(ramp, t0, vec({0.0}), t0 + 5.0, events, nullptr, stats);
      ASSERT_EQ(out.event_id, 1);
      ASSERT_NEAR(out.t, t0 + 2.0 * level, 1e-8);
      const double g = out.y[0] - level;
      if (g < 0.0) {
        ++before_crossing;
        worst = std::min(worst, g);
      }
      const auto again = integ.integrate(ramp, out.t, out.y, out.t + 1.0, events, nullptr, stats);
      if (again.event_id != -1) ++refired;
    }
    std::printf("  [event side] %s: %d/200 returned states before the crossing (worst g %.2e), %d re-fired\n",
                c.name, before_crossing, worst, refired);
    EXPECT_EQ(before_crossing, 0);
    EXPECT_EQ(refired, 0);
  }
}

// ------------------------------------------------- observer and stats --

// The observer sees every accepted step once, in order, contiguous
// (t0 = previous t1, y0 = previous y1, f0 = previous f1, all bit-identical),
// from t0 to the stopping time, with slopes equal to the right-hand side at
// the end points (bit-identical: same function, same arguments), and the
// number of calls equals accepted_steps. Checked with and without an event
// stop in both modes.
TEST(IntegratorObserver, SeesMonotoneContiguousStepsWithMatchingSlopes) {
  for (const auto& c : both_modes()) {
    for (bool with_event : {false, true}) {
      SCOPED_TRACE(std::string(c.name) + (with_event ? " +event" : ""));
      Integrator integ(c.options);
      IntegrationStats stats;
      int calls = 0;
      bool ok_contiguous = true, ok_monotone = true, ok_slopes = true;
      double first_t0 = std::numeric_limits<double>::quiet_NaN(), last_t1 = first_t0;
      StateVector last_y1, last_f1;
      const StepObserver obs = [&](double t0, const StateVector& y0, const StateVector& f0, double t1,
                                   const StateVector& y1, const StateVector& f1) {
        if (calls == 0) {
          first_t0 = t0;
        } else {
          ok_contiguous &= t0 == last_t1 && y0 == last_y1 && f0 == last_f1;
        }
        ok_monotone &= t1 > t0;
        StateVector r0(2), r1(2);
        kOscillator(t0, y0, r0);
        kOscillator(t1, y1, r1);
        ok_slopes &= r0 == f0 && r1 == f1;
        last_t1 = t1;
        last_y1 = y1;
        last_f1 = f1;
        ++calls;
      };
      std::vector<EventFunction> events;
      if (with_event) events.push_back({5, -1, [](double, const StateVector& y) { return y[0] + 0.5; }});
      const auto out = integ.integrate(kOscillator, 0.25, vec({std::cos(0.25), -std::sin(0.25)}), 4.0, events,
                                       obs, stats);
      EXPECT_TRUE(ok_contiguous);
      EXPECT_TRUE(ok_monotone);
      EXPECT_TRUE(ok_slopes);
      EXPECT_EQ(first_t0, 0.25);
      EXPECT_EQ(last_t1, out.t);
      EXPECT_TRUE(last_y1 == out.y);
      EXPECT_EQ(calls, stats.accepted_steps);
      EXPECT_GT(calls, 5);
      if (with_event) {
        EXPECT_EQ(out.event_id, 5);
        EXPECT_NEAR(out.t, 2.0 * kPi / 3.0, 1e-8);  // cos t = -1/2
      } else {
        EXPECT_EQ(out.t, 4.0);
      }
    }
  }
}

// Evaluation counts: RK4 uses 4 evaluations per step plus 1 at the start;
// DOPRI5 (FSAL) uses 6 per attempted step plus 1 at the start. Exact counts,
// no events.
TEST(IntegrationStats, RightHandSideEvaluationsMatchMethodCosts) {
  long calls = 0;
  const RightHandSide counted = [&](double t, const StateVector& y, StateVector& dy) {
    ++calls;
    kSinExp(t, y, dy);
  };
  {
    Integrator integ(fixed(1.0 / 16));
    IntegrationStats stats;
    integ.integrate(counted, 0.0, vec({1.0}), 2.0, {}, nullptr, stats);
    EXPECT_EQ(stats.accepted_steps, 32);
    EXPECT_EQ(stats.rejected_steps, 0);
    EXPECT_EQ(stats.rhs_evaluations, 1 + 4 * 32);
    EXPECT_EQ(calls, stats.rhs_evaluations);
  }
  calls = 0;
  {
    IntegratorOptions o = adaptive(1e-10);
    o.initial_step = 1.0;  // force some rejections
    Integrator integ(o);
    IntegrationStats stats;
    integ.integrate(counted, 0.0, vec({1.0}), 20.0, {}, nullptr, stats);
    EXPECT_GT(stats.rejected_steps, 0);
    EXPECT_EQ(stats.rhs_evaluations, 1 + 6 * (stats.accepted_steps + stats.rejected_steps));
    EXPECT_EQ(calls, stats.rhs_evaluations);
    EXPECT_GT(stats.last_step, 0.0);
  }
}

// Fixed-step mode takes whole steps of h: 1 s at h = 0.1 is 10 steps of
// 0.1 s (as the thesis's t = n dt), not 10 steps plus a sliver caused by
// accumulating t += h in floating point. Checked for h = 0.1 and 0.01 over
// spans the thesis uses; every observed step must be within 1e-9 s of h.
TEST(FixedStepIntegrator, TakesWholeStepsWithoutRoundoffSliver) {
  for (double h : {0.1, 0.01}) {
    for (double span : {1.0, 3.0, 10.0, 100.0}) {
      SCOPED_TRACE("h=" + std::to_string(h) + " span=" + std::to_string(span));
      Integrator integ(fixed(h));
      IntegrationStats stats;
      double shortest = std::numeric_limits<double>::infinity();
      const StepObserver obs = [&](double t0, const StateVector&, const StateVector&, double t1,
                                   const StateVector&, const StateVector&) {
        shortest = std::min(shortest, t1 - t0);
      };
      const auto out = integ.integrate(kDecay, 0.0, vec({1.0}), span, {}, obs, stats);
      EXPECT_EQ(out.t, span);
      EXPECT_EQ(stats.accepted_steps, std::lround(span / h));
      EXPECT_NEAR(shortest, h, 1e-9);
    }
  }
}

// ------------------------------------------------------------ hermite --

// The cubic Hermite interpolant reproduces any cubic exactly from its end
// values and slopes: p(t) = 2 - 3t + 0.5t^2 + 0.25t^3 (and a second
// component 1 + t^3) on [0.5, 2.5] at interior and end points. rel 1e-14
// (a dozen roundings on O(1..10) values).
TEST(HermiteInterpolate, ExactForCubics) {
  auto p = [](double t) { return vec({2.0 - 3.0 * t + 0.5 * t * t + 0.25 * t * t * t, 1.0 + t * t * t}); };
  auto dp = [](double t) { return vec({-3.0 + t + 0.75 * t * t, 3.0 * t * t}); };
  const double t0 = 0.5, t1 = 2.5;
  for (double t : {0.5, 0.7, 1.0, 1.5, 2.2, 2.5}) {
    SCOPED_TRACE(t);
    const StateVector got = hermite_interpolate(t0, p(t0), dp(t0), t1, p(t1), dp(t1), t);
    const StateVector want = p(t);
    for (Eigen::Index i = 0; i < 2; ++i) EXPECT_NEAR(got[i], want[i], 1e-14 * (1.0 + std::abs(want[i])));
  }
  // A quartic is not reproduced: the interpolant error at the midpoint of
  // [0, 1] for t^4 is h^4/16 = 1/16 (closed form of the Hermite remainder,
  // f''''/4! (t-t0)^2 (t-t1)^2 at s = 1/2), exact to rounding.
  const StateVector mid = hermite_interpolate(0.0, vec({0.0}), vec({0.0}), 1.0, vec({1.0}), vec({4.0}), 0.5);
  EXPECT_NEAR(std::pow(0.5, 4) - mid[0], 1.0 / 16.0, 1e-15);
}

// --------------------------------------------------- ballistic coast orbit --

// Planar coast (no thrust or aero) under eq 46 gravity, mu = g0 Re^2, with the
// adaptive integrator: the specific energy V^2/2 - mu/r and angular momentum
// r V cos(gamma) of the Kepler orbit are invariants of the exact flow; at
// rtol 1e-12 with atol scaled per component they must hold to 1e-9 relative
// over a full orbit (~5800 s). The apoapsis (gamma falling through 0) must be
// reached at the Kepler radius a (1 + e) (rel 1e-9) and at the Kepler time
// from the mean anomaly (within 1e-5 s: at the allowed 1e-9 energy error
// the period shifts by 1.5e-9 of ~5800 s, i.e. ~9e-6 s).
TEST(AdaptiveIntegrator, BallisticCoastConservesKeplerInvariants) {
  GravityModel gravity;
  gravity.validate();
  const double re = gravity.earth_radius;
  const double mu = gravity.g0 * re * re;
  const RightHandSide coast = [&](double, const StateVector& y, StateVector& dy) {
    const PlanarState<double> s{y[0], y[1], y[2], y[3], y[4]};
    const PlanarForces<double> f{0.0, 0.0, 0.0, 0.0, gravity.at(y[0] - re), 0.0};
    const auto d = planar_rhs(s, f, EarthShape::round, re);
    dy.resize(5);
    dy << d.radius, d.range_angle, d.speed, d.flight_path_angle, d.mass;
  };
  auto energy = [&](const StateVector& y) { return 0.5 * y[2] * y[2] - mu / y[0]; };
  auto momentum = [](const StateVector& y) { return y[0] * y[2] * std::cos(y[3]); };

  const StateVector y0 = vec({re + 300000.0, 0.0, 7900.0, 0.02, 1000.0});
  const double e0 = energy(y0), h0 = momentum(y0);
  const double a = -mu / (2.0 * e0);
  const double ecc = std::sqrt(1.0 + 2.0 * e0 * h0 * h0 / (mu * mu));
  ASSERT_GT(a * (1.0 - ecc), re + 100000.0);  // perigee well above the ground
  const double period = 2.0 * kPi * std::sqrt(a * a * a / mu);

  IntegratorOptions o = adaptive(1e-12);
  o.max_step = 100.0;
  Integrator integ(o);
  integ.set_absolute_tolerances(vec({1e-3, 1e-12, 1e-6, 1e-12, 1e-6}));

  double max_de = 0.0, max_dh = 0.0;
  const StepObserver obs = [&](double, const StateVector&, const StateVector&, double, const StateVector& y1,
                               const StateVector&) {
    max_de = std::max(max_de, std::abs(energy(y1) / e0 - 1.0));
    max_dh = std::max(max_dh, std::abs(momentum(y1) / h0 - 1.0));
  };
  IntegrationStats stats;
  const auto orbit = integ.integrate(coast, 0.0, y0, period, {}, obs, stats);
  std::printf("  [coast] one orbit (%.1f s, %ld steps): max rel energy drift %.2e, momentum drift %.2e\n", period,
              stats.accepted_steps, max_de, max_dh);
  EXPECT_LT(max_de, 1e-9);
  EXPECT_LT(max_dh, 1e-9);
  // After one Kepler period the orbit closes: same radius (rel 1e-7; the
  // radius changes at ~15 m/s here, so 1e-6 s of phase error is ~1e-5 m) and
  // the range angle has advanced by 2 pi (1e-8 rad).
  EXPECT_LT(std::abs(orbit.y[0] / y0[0] - 1.0), 1e-7);
  EXPECT_NEAR(orbit.y[1], 2.0 * kPi, 1e-8);

  // Apoapsis event against Kepler's equation: eccentric anomaly E0 at the
  // start from r = a (1 - e cos E), rising (gamma > 0) so E0 in (0, pi).
  const double ecc_anom = std::acos((1.0 - y0[0] / a) / ecc);
  const double mean_anom = ecc_anom - ecc * std::sin(ecc_anom);
  const double t_apo = (kPi - mean_anom) * std::sqrt(a * a * a / mu);
  IntegrationStats apo_stats;
  const std::vector<EventFunction> events{{1, -1, [](double, const StateVector& y) { return y[3]; }}};
  const auto apo = integ.integrate(coast, 0.0, y0, period, events, nullptr, apo_stats);
  ASSERT_EQ(apo.event_id, 1);
  std::printf("  [coast] apoapsis: |t - t_Kepler| %.2e s, |r/r_a - 1| %.2e\n", std::abs(apo.t - t_apo),
              std::abs(apo.y[0] / (a * (1.0 + ecc)) - 1.0));
  EXPECT_NEAR(apo.t, t_apo, 1e-5);
  EXPECT_LT(std::abs(apo.y[0] / (a * (1.0 + ecc)) - 1.0), 1e-9);
}

// ------------------------------------------------------------- errors --

// y' = 1/(1 - t) blows up at t = 1; the adaptive integrator must refuse
// (ModelDomainError: step underflow or non-finite rhs) rather than step past
// the singularity. A fixed-step run that produces a non-finite state (y' = y^2
// from y = 1, blow-up at t = 1) must also throw.
// The rhs counts its calls and gives up after 1e6 with a different exception
// type, so an integrator that loops instead of refusing fails, not hangs.
TEST(IntegratorErrors, SingularRightHandSideThrowsModelDomainError) {
  long calls = 0;
  const RightHandSide singular = [&calls](double t, const StateVector&, StateVector& dy) {
    if (++calls > 1000000) throw std::runtime_error("integrator did not give up");
    dy.resize(1);
    dy[0] = 1.0 / (1.0 - t);
  };
  Integrator integ(adaptive(1e-8));
  IntegrationStats stats;
  EXPECT_THROW(integ.integrate(singular, 0.0, vec({0.0}), 2.0, {}, nullptr, stats), ModelDomainError);

  const RightHandSide quadratic = [](double, const StateVector& y, StateVector& dy) { dy = y.cwiseProduct(y); };
  Integrator rk4(fixed(0.1));
  IntegrationStats rk4_stats;
  EXPECT_THROW(rk4.integrate(quadratic, 0.0, vec({1.0}), 3.0, {}, nullptr, rk4_stats), ModelDomainError);
}

// Option checks: rtol in (0, 1), fixed step > 0, 0 < initial_step <= max_step.
TEST(IntegratorErrors, InvalidOptionsAreRejected) {
  auto bad = [](auto edit) {
    IntegratorOptions o;
    edit(o);
    return o;
  };
  EXPECT_NO_THROW(Integrator(IntegratorOptions{}));
  EXPECT_THROW(Integrator(bad([](IntegratorOptions& o) { o.relative_tolerance = 0.0; })), std::invalid_argument);
  EXPECT_THROW(Integrator(bad([](IntegratorOptions& o) { o.relative_tolerance = 1.0; })), std::invalid_argument);
  EXPECT_THROW(Integrator(bad([](IntegratorOptions& o) { o.fixed_step = 0.0; })), std::invalid_argument);
  EXPECT_THROW(Integrator(bad([](IntegratorOptions& o) { o.initial_step = -1.0; })), std::invalid_argument);
  EXPECT_THROW(Integrator(bad([](IntegratorOptions& o) {
                 o.initial_step = 2.0;
                 o.max_step = 1.0;
               })),
               std::invalid_argument);
}

}  // namespace
