// The 3-D point mass over the rotating Earth (core/dynamics3d.hpp): the
// rotating-frame identities of the launch site, drag on the air-relative
// velocity, two-body conservation laws in a vacuum coast, and the 3-D
// energy ledger against the planar one of core/energy.hpp.
#include "core/dynamics3d.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/energy.hpp"

namespace {
using namespace ascentopt;
using core::kDegToRad;
using V3 = core::Vec3T<double>;

// Betts' Earth (Practical Methods for Optimal Control, 2nd ed., ex. 6.15).
core::PointMass3d betts() {
  core::PointMass3d b;
  b.earth.mu = 3.986012e14;
  b.earth.radius = 6378145.0;
  b.earth.rotation_rate = 7.29211585e-5;
  b.atmosphere.surface_density = 1.225;
  b.atmosphere.scale_height = 7200.0;
  b.drag_area = 0.5 * 4.0 * core::kPi;
  return b;
}

double norm(const V3& a) { return std::sqrt(core::dot3(a, a)); }

TEST(Dynamics3d, LaunchSiteMovesWithTheEarth) {
  // Betts: v0 = omega x r0, about 408.7 m/s at 28.5 deg; exactly
  // omega R cos(latitude) = 408.76 m/s, horizontal and due east.
  const core::PointMass3d b = betts();
  const core::CartesianState s = b.earth.site(28.5 * kDegToRad, 0.0);
  const double expected = 7.29211585e-5 * 6378145.0 * std::cos(28.5 * kDegToRad);
  EXPECT_NEAR(norm(s.velocity), expected, 1e-9);
  EXPECT_NEAR(norm(s.velocity), 408.7, 0.1);
  EXPECT_NEAR(core::dot3(s.velocity, s.position), 0.0, 1e-6);  // horizontal
  EXPECT_GT(s.velocity[1], 0.0);                              // east at longitude 0 is +y
  // The site's velocity is the time derivative of its position as the Earth
  // turns: r(t) = Rz(omega t) r0. Central difference over +-1 s: truncation
  // omega^2 |v| / 6 ~ 4e-7 m/s.
  const double w = b.earth.rotation_rate, dt = 1.0;
  auto at = [&](double t) {
    const V3& r = s.position;
    return V3{std::cos(w * t) * r[0] - std::sin(w * t) * r[1], std::sin(w * t) * r[0] + std::cos(w * t) * r[1], r[2]};
  };
  const V3 rp = at(dt), rm = at(-dt);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR((rp[j] - rm[j]) / (2 * dt), s.velocity[j], 1e-6);
  // Anywhere on the turning Earth the air is still relative to the ground.
  const V3 later = at(3600.0);
  const V3 vr = b.earth.air_relative_velocity(later, b.earth.surface_velocity(later));
  for (double c : vr) EXPECT_EQ(c, 0.0);
}

TEST(Dynamics3d, DragActsOnTheAirRelativeVelocity) {
  const core::PointMass3d b = betts();
  const core::CartesianState s = b.earth.site(28.5 * kDegToRad, 0.0);
  // At rest on the pad: no drag at all, although |v| = 408.7 m/s.
  const V3 d0 = b.drag(s.position, s.velocity);
  for (double c : d0) EXPECT_EQ(c, 0.0);
  // Rising at 100 m/s relative to the air at sea level: D = 1/2 rho V^2 C_D S
  // = 0.5 * 1.225 * 100^2 * 0.5 * 4 pi = 38484.5 N, straight down
  // (round-off and the 1e-6 m/s speed floor: 1e-12 relative).
  const V3 up = {s.position[0] / 6378145.0, s.position[1] / 6378145.0, s.position[2] / 6378145.0};
  V3 v = s.velocity;
  for (int j = 0; j < 3; ++j) v[j] += 100.0 * up[j];
  const V3 d = b.drag(s.position, v);
  const double expected = 0.5 * 1.225 * 100.0 * 100.0 * 0.5 * 4.0 * core::kPi;
  EXPECT_NEAR(norm(d) / expected, 1.0, 1e-12);
  EXPECT_NEAR(core::dot3(d, up) / norm(d), -1.0, 1e-12);
  // Through the rhs: dv/dt = gravity + D/m (no thrust), m' = -mdot.
  const core::PointMass3dRates<double> k = b.rhs(s.position, v, 1000.0, V3{1, 0, 0}, core::Propulsion3d{0.0, 2.5});
  const double g = 3.986012e14 / (6378145.0 * 6378145.0);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(k.velocity_rate[j], -g * up[j] + d[j] / 1000.0, 1e-12);
  EXPECT_EQ(k.mass_rate, -2.5);
  // One scale height up the density is 1/e of the sea-level value.
  const V3 high = {s.position[0] + 7200.0 * up[0], s.position[1] + 7200.0 * up[1], s.position[2] + 7200.0 * up[2]};
  V3 vh = b.earth.surface_velocity(high);
  for (int j = 0; j < 3; ++j) vh[j] += 100.0 * up[j];
  EXPECT_NEAR(norm(b.drag(high, vh)) / expected, std::exp(-1.0), 1e-9);
}

TEST(Dynamics3d, VacuumCoastConservesEnergyAndAngularMomentum) {
  // One period of the Delta III target orbit (a = 24361 km, e = 0.7308) from
  // its perigee with no thrust and no air: the specific energy -mu/(2a) and
  // the angular momentum r x v are constants of the two-body problem, and
  // after the period T = 2 pi sqrt(a^3/mu) the state returns (closed form).
  // Fixed-step RK4, 200000 steps (0.19 s; the perigee passage takes ~600 s):
  // observed drift 8e-14 (energy) and 5e-14 (momentum) relative and a return
  // within 5e-6 m and 5e-9 m/s; bounds 1e-12 on the invariants and 1e-3 m /
  // 1e-6 m/s on the return (a sign slip or a wrong exponent in the gravity
  // term breaks them by orders of magnitude).
  core::PointMass3d b = betts();
  b.atmosphere.surface_density = 0.0;
  const double mu = b.earth.mu, a = 24361140.0, e = 0.7308;
  core::OrbitalElements<double> el{a, e, 28.5 * kDegToRad, 269.8 * kDegToRad, 130.5 * kDegToRad, 0.0};
  const core::CartesianState s0 = core::elements_to_cartesian(el, mu);
  const double period = 2 * core::kPi * std::sqrt(a * a * a / mu);
  const int steps = 200000;
  const double h = period / steps;
  std::array<double, 6> y{s0.position[0], s0.position[1], s0.position[2], s0.velocity[0], s0.velocity[1], s0.velocity[2]};
  auto f = [&](const std::array<double, 6>& z) {
    const core::PointMass3dRates<double> k =
        b.rhs(V3{z[0], z[1], z[2]}, V3{z[3], z[4], z[5]}, 1000.0, V3{1, 0, 0}, core::Propulsion3d{});
    return std::array<double, 6>{k.position_rate[0], k.position_rate[1], k.position_rate[2],
                                 k.velocity_rate[0], k.velocity_rate[1], k.velocity_rate[2]};
  };
  auto energy = [&](const std::array<double, 6>& z) {
    return 0.5 * (z[3] * z[3] + z[4] * z[4] + z[5] * z[5]) - mu / std::sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
  };
  auto momentum = [](const std::array<double, 6>& z) { return core::cross3(V3{z[0], z[1], z[2]}, V3{z[3], z[4], z[5]}); };
  const double e0 = energy(y);
  EXPECT_NEAR(e0 / (-mu / (2 * a)), 1.0, 1e-13);  // vis-viva at the start
  const V3 h0 = momentum(y);
  double worst_energy = 0.0, worst_momentum = 0.0;
  for (int n = 0; n < steps; ++n) {
    auto add = [](const std::array<double, 6>& z, const std::array<double, 6>& k, double c) {
      std::array<double, 6> o;
      for (int i = 0; i < 6; ++i) o[i] = z[i] + c * k[i];
      return o;
    };
    const auto k1 = f(y), k2 = f(add(y, k1, h / 2)), k3 = f(add(y, k2, h / 2)), k4 = f(add(y, k3, h));
    for (int i = 0; i < 6; ++i) y[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    worst_energy = std::max(worst_energy, std::abs(energy(y) / e0 - 1.0));
    const V3 hn = momentum(y);
    worst_momentum = std::max(worst_momentum, norm(V3{hn[0] - h0[0], hn[1] - h0[1], hn[2] - h0[2]}) / norm(h0));
  }
  EXPECT_LT(worst_energy, 1e-12);
  EXPECT_LT(worst_momentum, 1e-12);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(y[j], s0.position[j], 1e-3);
    EXPECT_NEAR(y[3 + j], s0.velocity[j], 1e-6);
  }
}

TEST(Dynamics3d, EnergyLedgerReducesToThePlanarLedger) {
  // In a plane, with the Earth not turning (so drag is along -v), the 3-D
  // ledger must give the planar core::energy_rates term for term (thesis eqs
  // 5, 14 and the dm_KE/dm_PE allocations); round-off only, 1e-12 relative.
  core::PointMass3d b = betts();
  b.earth.rotation_rate = 0.0;
  const double gamma = 20.0 * kDegToRad, eps = 7.0 * kDegToRad, speed = 2500.0, alt = 30000.0, mass = 150000.0;
  const V3 r{6378145.0 + alt, 0.0, 0.0};
  const V3 v{speed * std::sin(gamma), speed * std::cos(gamma), 0.0};  // x radial, y horizontal
  const double th = gamma + eps;                                      // thrust above the velocity by eps
  const V3 u{std::sin(th), std::cos(th), 0.0};
  const std::vector<core::RocketFlow3d> flows = {{1357.2, 2778.5, 1.0}, {366.1, 2958.5, 0.95}};
  core::Propulsion3d p;
  for (const auto& f : flows) {
    p.thrust += f.mass_flow * f.exhaust_speed;
    p.mass_flow += f.mass_flow;
  }
  const core::PointMass3dRates<double> d = b.rhs(r, v, mass, u, p);
  const core::EnergyRates3d<double> e3 = core::energy_rates_3d(r, v, mass, u, d, flows);
  std::vector<core::EngineFlow<double>> planar;
  for (const auto& f : flows) {
    core::EngineFlow<double> g;
    g.mass_flow = f.mass_flow;
    g.thrust = f.mass_flow * f.exhaust_speed;
    g.exhaust_speed = f.exhaust_speed;
    g.heating_value = f.heating_value();
    planar.push_back(g);
  }
  const double climb = core::dot3(r, v) / norm(r);
  const double speed_rate = core::dot3(v, d.velocity_rate) / speed;
  const core::EnergyRates<double> e2 =
      core::energy_rates(mass, speed, climb, speed_rate, d.gravity, eps, norm(d.drag), planar);
  auto close = [](double a, double b) { EXPECT_NEAR(a, b, 1e-12 * std::max(1.0, std::abs(b))); };
  close(e3.fuel_power, e2.fuel_power);
  close(e3.lost_work_rate, e2.lost_work_rate);
  close(e3.exhaust, e2.exhaust);
  close(e3.steering, e2.steering);
  close(e3.drag, e2.drag);
  close(e3.accelerator, e2.accelerator);
  close(e3.propellant_to_kinetic, e2.propellant_to_kinetic);
  close(e3.propellant_to_potential, e2.propellant_to_potential);
}

TEST(Dynamics3d, LostWorkMechanismsSumToTheLostWorkRate) {
  // Out of plane, turning Earth, air-relative drag: the mechanisms (wake,
  // steering, drag, accelerator) still add up to eq 14's lost-work rate, and
  // dm_KE + dm_PE = W / (H + V^2/2). Round-off, 1e-12 relative.
  const core::PointMass3d b = betts();
  const V3 r{4.0e6, 3.0e6, 3.5e6};
  const V3 v{-1200.0, 2100.0, 900.0};
  const double un = std::sqrt(0.2 * 0.2 + 0.9 * 0.9 + 0.3 * 0.3);
  const V3 u{-0.2 / un, 0.9 / un, 0.3 / un};
  const std::vector<core::RocketFlow3d> flows = {{24.03, 4581.8, 0.9}};
  const core::Propulsion3d p{24.03 * 4581.8, 24.03};
  const core::PointMass3dRates<double> d = b.rhs(r, v, 20000.0, u, p);
  const core::EnergyRates3d<double> e = core::energy_rates_3d(r, v, 20000.0, u, d, flows);
  const double sum = e.exhaust + e.steering + e.drag + e.accelerator;
  EXPECT_NEAR(sum / e.lost_work_rate, 1.0, 1e-12);
  EXPECT_GT(e.accelerator, 0.0);  // (1 - rae) H with the second-law booking
  const double h = 4581.8 * 4581.8 / 2 / 0.9, v2 = core::dot3(v, v);
  EXPECT_NEAR((e.propellant_to_kinetic + e.propellant_to_potential) * (h + v2 / 2) / e.useful_power, 1.0, 1e-12);
}

}  // namespace
