# Power-limited mission, note eq 4 ("Mission Analysis Models
# for Power-Limited Systems"): single-stage electric with
# propellant tanks (rho = propellant / (propellant + tank)), tie-in structure
# (sigma) and thrusters (specific mass alpha_F, kg per W of input power):
#   mu_L = 1 - (1 + sigma)/rho [1 - (1 + gamma^2/(eta mu_W))^-1]
#          - (1 + sigma)(1 + alpha_F/alpha_W) mu_W,   gamma^2 = alpha_W J / 2,
# J = J_D + J_H + J_C. Eq 4 is coded as printed (sigma also multiplies the
# propellant term; see docs/power_limited.md). "The optimization must
# account for the dependence of thruster efficiency and specific mass on
# Isp": the exhaust speed comes from eq 6 (arithmetic mean) at each search
# step, and both eta(C) and alpha_F(C) follow it.
# Trajectory data as in power_limited_eq1.yaml (illustrative), with the
# eq 6 reference accelerations of power_limited_eq2.yaml at V_inf = 0.
kind: power_limited
name: Earth-Mars rendezvous, single stage with tanks, structure, thrusters (eq 4)
mode: eq4

powerplant:
  specific_mass_kg_per_w: 0.02        # alpha_W (20 kg/kW)

thruster:
  efficiency: {law: rational, peak: 0.8, characteristic_speed_m_s: 12000}
  specific_mass_kg_per_w:             # alpha_F(C): gridded ion thrusters, illustrative
    exhaust_speed_m_s: [20000, 40000, 80000, 160000]
    values: [0.005, 0.004, 0.003, 0.0025]     # held constant beyond the ends
  min_exhaust_speed_m_s: 5000
  max_exhaust_speed_m_s: 300000

exhaust_speed_relation:               # eq 6, arithmetic mean abar = (a_0 + a_1)/2
  mean: arithmetic
  initial_acceleration_m_s2:
    time_days: [150, 200, 250, 300, 400, 500]
    values: [0.0004498, 0.0003374, 0.0002699, 0.0002249, 0.0001687, 0.0001349]
  final_acceleration_m_s2:
    time_days: [150, 200, 250, 300, 400, 500]
    values: [0.0006086, 0.0004564, 0.0003652, 0.0003043, 0.0002282, 0.0001826]

structure:
  tank_fraction: 0.9                  # rho
  structure_fraction: 0.05            # sigma

trajectory:
  trip_time_days: 400
  departure:
    j_m2_s3:
      time_days: [30, 45, 60, 90, 120, 180, 240]
      values: [23.028, 15.352, 11.514, 7.676, 5.757, 3.838, 2.8785]
  heliocentric:
    j_m2_s3:
      time_days: [150, 200, 250, 300, 400, 500]
      values: [3.6296, 2.7222, 2.1778, 1.8148, 1.3611, 1.0889]
  capture:
    j_m2_s3: 3.4424
    duration_days: 40

sweep:
  trip_times_days: [300, 400, 500]
  points: 41
