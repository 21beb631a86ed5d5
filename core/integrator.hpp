#pragma once
// Explicit Runge-Kutta integration with event location: Dormand-Prince 5(4)
// with error control, or classical RK4 at a fixed step (to compare with the
// thesis's dt = 0.01 s). Events are zero crossings of scalar functions of the
// state. In adaptive mode a crossing is located (Illinois iteration) on the
// step's own continuous extension and confirmed by real steps from the
// start of the step that bracket it to event_time_tolerance; in fixed-step
// mode by re-stepping alone. Either way its time is as accurate as the steps.
#include <Eigen/Dense>
#include <functional>
#include <vector>

namespace ascentopt::core {

using StateVector = Eigen::VectorXd;
using RightHandSide = std::function<void(double t, const StateVector& y, StateVector& dy)>;

enum class IntegrationMethod { adaptive, fixed_step };

struct IntegratorOptions {
  IntegrationMethod method = IntegrationMethod::adaptive;
  double relative_tolerance = 1e-10;
  double fixed_step = 0.01;      // s, fixed-step mode
  double initial_step = 1e-3;    // s, adaptive mode
  double max_step = 10.0;        // s, adaptive mode
  double min_step = 1e-10;       // s, below this the step is refused
  double event_time_tolerance = 1e-9;  // s
  void validate() const;
};

struct EventFunction {
  int id = 0;
  int direction = 0;  // +1 only rising crossings, -1 only falling, 0 both
  std::function<double(double t, const StateVector& y)> value;
};

struct IntegrationStats {
  long rhs_evaluations = 0;
  long accepted_steps = 0;
  long rejected_steps = 0;
  double last_step = 0.0;  // carried into the next call (adaptive mode)
};

struct IntegrationOutcome {
  double t = 0.0;
  StateVector y;
  int event_id = -1;  // -1: reached t_end
};

// Called after every accepted step with the step's end points and slopes,
// so the caller can sample a cubic Hermite interpolant between them.
using StepObserver = std::function<void(double t0, const StateVector& y0, const StateVector& f0,
                                        double t1, const StateVector& y1, const StateVector& f1)>;

class Integrator {
 public:
  explicit Integrator(IntegratorOptions options);

  // Per-component absolute tolerances (adaptive mode); the error of component
  // i is scaled by abs_tol[i] + rtol |y_i|.
  void set_absolute_tolerances(StateVector abs_tol) { abs_tol_ = std::move(abs_tol); }

  IntegrationOutcome integrate(const RightHandSide& f, double t0, const StateVector& y0,
                               double t_end, const std::vector<EventFunction>& events,
                               const StepObserver& observer, IntegrationStats& stats) const;

  const IntegratorOptions& options() const { return options_; }

 private:
  // One explicit step of size h; returns the new state and, in adaptive mode,
  // the scaled error norm (0 in fixed-step mode). f0 is the slope at (t, y).
  // In adaptive mode f_out receives the slope at the new point (FSAL).
  struct Workspace;
  double step(const RightHandSide& f, double t, const StateVector& y, const StateVector& f0,
              double h, StateVector& y_out, StateVector* f_out, IntegrationStats& stats, Workspace& ws) const;

  IntegratorOptions options_;
  StateVector abs_tol_;
};

// Cubic Hermite interpolation of a step (for output sampling).
StateVector hermite_interpolate(double t0, const StateVector& y0, const StateVector& f0, double t1,
                                const StateVector& y1, const StateVector& f1, double t);
// Component i of the same interpolant, for a caller that needs a few
// components of a state and not the whole vector.
double hermite_interpolate(double t0, const StateVector& y0, const StateVector& f0, double t1,
                           const StateVector& y1, const StateVector& f1, double t, Eigen::Index i);

}  // namespace ascentopt::core
