# Power-limited mission, note eq 5 ("Mission Analysis Models
# for Power-Limited Systems"): a given powerplant (mass
# m_W and power P fixed, so alpha_W = m_W / P) on the mixed-thrust profile
# of power_limited_eq2.yaml; the quantity maximised is
#   m_L/m_W = [(m_W/m_0 + gamma_D^2/eta)/mu_Delta + (gamma_H^2 + gamma_C^2)/eta]^-1 - 1.
# The note: "m_0 becomes a search variable. If m_0 were also specified, e.g.
# by a given surface launch booster, then m_W/m_0 is treated as a constant."
# This file is the booster case (fixed_kg). With min_kg/max_kg instead, m_0
# is searched; at fixed power and trip time the power-limited J does not
# depend on the mass, so a heavier spacecraft only carries more propellant
# and m_L/m_W grows with m_0: the optimum is then max_kg, the largest
# booster (with eq 6 a heavier craft needs a lower C, and eta(C) falls, which
# slows the growth but for these data does not reverse it).
# Search variables here: T_D and V_inf. The exhaust speed comes from eq 6
# (arithmetic mean) with eta(C).
# Trajectory data: power_limited_eq2.yaml (illustrative).
kind: power_limited
name: Earth-Mars rendezvous, 100 kW powerplant, mixed thrust (eq 5)
mode: eq5

powerplant:
  mass_kg: 2000                       # m_W
  power_w: 100000                     # P; alpha_W = 0.02 kg/W

initial_mass:                         # m_0
  fixed_kg: 20000                     # given by the booster (or min_kg/max_kg to search it)

thruster:
  efficiency: {law: rational, peak: 0.8, characteristic_speed_m_s: 12000}
  min_exhaust_speed_m_s: 3000
  max_exhaust_speed_m_s: 300000

exhaust_speed_relation:
  mean: arithmetic
  initial_acceleration_m_s2:
    time_days: [150, 200, 250, 300, 400, 500]
    v_inf_m_s: [0, 1000, 2000, 3000, 4000]
    values:
      - [0.0004498, 0.0003695, 0.0002892, 0.0002088, 0.0001285]
      - [0.0003374, 0.0002771, 0.0002169, 0.0001566, 9.639e-05]
      - [0.0002699, 0.0002217, 0.0001735, 0.0001253, 7.711e-05]
      - [0.0002249, 0.0001848, 0.0001446, 0.0001044, 6.426e-05]
      - [0.0001687, 0.0001386, 0.0001084, 7.832e-05, 4.82e-05]
      - [0.0001349, 0.0001109, 8.675e-05, 6.265e-05, 3.856e-05]
  final_acceleration_m_s2:
    time_days: [150, 200, 250, 300, 400, 500]
    v_inf_m_s: [0, 1000, 2000, 3000, 4000]
    values:
      - [0.0006086, 0.0004999, 0.0003912, 0.0002826, 0.0001739]
      - [0.0004564, 0.0003749, 0.0002934, 0.0002119, 0.0001304]
      - [0.0003652, 0.0002999, 0.0002347, 0.0001695, 0.0001043]
      - [0.0003043, 0.00025, 0.0001956, 0.0001413, 8.694e-05]
      - [0.0002282, 0.0001875, 0.0001467, 0.000106, 6.521e-05]
      - [0.0001826, 0.00015, 0.0001174, 8.477e-05, 5.217e-05]

trajectory:
  trip_time_days: 400
  departure:
    j_m2_s3:
      time_days: [30, 45, 60, 90, 120, 180, 240]
      values: [8.3462, 5.5641, 4.1731, 2.7821, 2.0866, 1.391, 1.0432]
  heliocentric:
    j_m2_s3:
      time_days: [150, 200, 250, 300, 400, 500]
      v_inf_m_s: [0, 1000, 2000, 3000, 4000]
      values:
        - [3.6296, 2.4491, 1.5, 0.7824, 0.2963]
        - [2.7222, 1.8368, 1.125, 0.5868, 0.2222]
        - [2.1778, 1.4694, 0.9, 0.4694, 0.1778]
        - [1.8148, 1.2245, 0.75, 0.3912, 0.1481]
        - [1.3611, 0.9184, 0.5625, 0.2934, 0.1111]
        - [1.0889, 0.7347, 0.45, 0.2347, 0.0889]
  capture:
    j_m2_s3: 3.4424
    duration_days: 40

high_thrust:
  delta_v_m_s:
    v_inf_m_s: [0, 1000, 2000, 3000, 4000]
    values: [1273.6, 1387.1, 1711.5, 2208.1, 2833.6]
  specific_impulse_s: 320
  inert_fraction: 0.12

sweep:
  trip_times_days: [300, 400, 500]
  points: 41
