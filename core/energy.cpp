#include "core/energy.hpp"

#include <array>
#include <cmath>
#include <stdexcept>

namespace ascentopt::core {

double specific_potential(const GravityModel& gravity, double altitude, double reference_altitude) {
  if (gravity.kind == GravityModel::Kind::constant) return gravity.g0 * (altitude - reference_altitude);
  return gravity.mu() * (1.0 / (gravity.earth_radius + reference_altitude) - 1.0 / (gravity.earth_radius + altitude));
}

namespace {
// 20-point Gauss-Legendre nodes and weights on [-1, 1] (positive half).
constexpr std::array<double, 10> kNodes = {0.0765265211334973, 0.2277858511416451, 0.3737060887154195,
                                           0.5108670019508271, 0.6360536807265150, 0.7463319064601508,
                                           0.8391169718222188, 0.9122344282513259, 0.9639719272779138,
                                           0.9931285991850949};
constexpr std::array<double, 10> kWeights = {0.1527533871307258, 0.1491729864726037, 0.1420961093183820,
                                             0.1316886384491766, 0.1181945319615184, 0.1019301198172404,
                                             0.0832767415767048, 0.0626720483341091, 0.0406014298003869,
                                             0.0176140071391521};
}  // namespace

ImpulseLedger impulse_ledger(double initial_mass, double speed, double flight_path_angle, double target_speed,
                             double exhaust_speed, double heating_value) {
  // Velocity components (along the local horizontal and vertical).
  const double vx = speed * std::cos(flight_path_angle), vy = speed * std::sin(flight_path_angle);
  const double dx = target_speed - vx, dy = -vy;
  const double dv = std::hypot(dx, dy);
  ImpulseLedger out;
  out.final_mass = initial_mass * std::exp(-dv / exhaust_speed);
  out.propellant = initial_mass - out.final_mass;
  const double h = heating_value;
  out.fuel = h * out.propellant;
  out.ideal_delta_v = dv;
  out.steering_delta_v = dv - (target_speed - speed);
  if (dv <= 0.0) return out;
  const double ux = dx / dv, uy = dy / dv;
  const double c = exhaust_speed;
  // Integrate over s in [0, dv]: v(s) = v + u s, m(s) = m0 exp(-s/C), dm_p = m ds / C.
  for (std::size_t i = 0; i < kNodes.size(); ++i) {
    for (int sign : {-1, 1}) {
      const double s = 0.5 * dv * (1.0 + sign * kNodes[i]);
      const double w = 0.5 * dv * kWeights[i];
      const double px = vx + ux * s, py = vy + uy * s;
      const double v = std::hypot(px, py);
      const double along = ux * px + uy * py;  // u . v = V cos(eps)
      const double m = initial_mass * std::exp(-s / c);
      const double dm = m / c * w;  // propellant in this slice
      out.exhaust += 0.5 * (c - v) * (c - v) * dm;
      out.steering += c * (v - along) * dm;  // T V (1 - cos eps) dt with T dt = C dm
      out.accelerator += (h - 0.5 * c * c) * dm;
      out.propellant_to_kinetic += m * along * w / (h + 0.5 * v * v);
    }
  }
  out.lost_work = out.exhaust + out.steering + out.accelerator;
  return out;
}

LambdaBreakdown lambda_breakdown(const MassBudget& m) {
  LambdaBreakdown out;
  out.P = m.propellant_burned / m.liftoff;
  out.P_KE = m.propellant_to_kinetic / m.liftoff;
  out.P_PE = m.propellant_to_potential / m.liftoff;
  out.P_LOSS = out.P - out.P_KE - out.P_PE;
  out.UP = m.unused_propellant / m.liftoff;
  out.D = m.structural / m.liftoff;
  out.PL = m.payload / m.liftoff;
  return out;
}

LambdaBreakdown velocity_change_breakdown(const LambdaBreakdown& e, double heating_value, double vi, double vf,
                                          double hi, double hf, double g0, double lost_work, double initial_mass) {
  const double denom_energy = heating_value + 0.5 * vf * vf;
  const double scale = 1.0 + g0 * (hf - hi) / (2.0 * denom_energy);
  LambdaBreakdown out = e;
  out.P_KE = (0.5 * vf * vf - 0.5 * vi * vi) / denom_energy / scale;
  out.P_PE = g0 * (hf - hi) / denom_energy / scale;
  out.P_LOSS = lost_work / (initial_mass * denom_energy) / scale;
  out.P = out.P_KE + out.P_PE + out.P_LOSS;
  return out;
}

double lost_work_eq81(double heating_value, double vi, double vf, double propellant_used, double initial_mass,
                      double hi, double hf, double g0) {
  return (heating_value + 0.5 * vf * vf) * propellant_used - initial_mass * 0.5 * (vf * vf - vi * vi) -
         (initial_mass - propellant_used / 2.0) * g0 * (hf - hi);
}

SstoBreakdown ssto_breakdown(double lambda_p, double heating_value, double hf, double vf, double g0) {
  const double denom = heating_value + 0.5 * g0 * hf;
  SstoBreakdown out;
  out.P = lambda_p;
  out.P_KE = (1.0 - lambda_p) * 0.5 * vf * vf / denom;
  out.P_PE = g0 * hf / denom;
  out.P_LOSS = lambda_p - out.P_KE - out.P_PE;
  return out;
}

double ssto_minimum_propellant_fraction(double heating_value, double hf, double vf, double g0) {
  if (!(heating_value > 0.0)) throw std::invalid_argument("heating value must be > 0");
  return (0.5 * vf * vf + g0 * hf) / (heating_value + 0.5 * g0 * hf + 0.5 * vf * vf);
}

}  // namespace ascentopt::core
