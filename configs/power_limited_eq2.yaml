# Power-limited mission, note eqs 2, 3 and 6 ("Mission Analysis
# Models for Power-Limited Systems"): mixed thrust. The
# electric stage spirals from LEO to a circular orbit at r_1 = 42164 km, a
# chemical stage then gives the impulse dV that leaves Earth with the
# hyperbolic excess speed V_inf, and the electric stage flies the
# heliocentric transfer and the capture spiral:
#   mu_L = (1 - gamma_D^2/(eta mu_WH mu_Delta)) mu_Delta
#          [(1 + (gamma_H^2 + gamma_C^2)/(eta mu_WH))^-1 - mu_WH],
#   gamma^2 = alpha_W J / 2,  mu_Delta = (1 - mu_h beta)/((1 - beta) mu_h),
#   mu_h = exp(dV / (Isp g0)).
# The exhaust speed C follows from mu_WH through eq 6 (geometric-mean form)
# with eta(C) = b / (1 + (d/C)^2).
# Search variables: mu_WH, the departure time T_D and V_inf.
#
# Illustrative data (the note prints none), reproducible from:
#   departure: J_D = (7726 - 3075 m/s)^2 / T_D (LEO to r_1 circular);
#   impulse: dV = sqrt(V_inf^2 + 2 mu/r_1) - sqrt(mu/r_1) at r_1;
#   heliocentric: J_H = 1.5 (5600 m/s - V_inf)^2 / T_H;
#   reference accelerations: abar = sqrt(J_H / T_H), a_0 = 0.85 abar,
#   a_1 = 1.15 abar (constant thrust over the whole heliocentric phase);
#   capture: as in power_limited_eq1.yaml.
kind: power_limited
name: Earth-Mars rendezvous, mixed thrust (eqs 2, 3, 6)
mode: eq2

powerplant:
  specific_mass_kg_per_w: 0.02        # alpha_W (20 kg/kW)

thruster:
  efficiency:                         # eta(C) = peak / (1 + (characteristic_speed / C)^2)
    law: rational
    peak: 0.8
    characteristic_speed_m_s: 12000
  min_exhaust_speed_m_s: 5000         # bracket of eq 6's root
  max_exhaust_speed_m_s: 300000

exhaust_speed_relation:               # eq 6
  mean: geometric                     # abar = sqrt(a_0 a_1)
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
    j_m2_s3:                          # J_D over T_D (searched)
      time_days: [30, 45, 60, 90, 120, 180, 240]
      values: [8.3462, 5.5641, 4.1731, 2.7821, 2.0866, 1.391, 1.0432]
  heliocentric:
    j_m2_s3:                          # J_H over (T_H, V_inf); rows: T_H, columns: V_inf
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

high_thrust:                          # eq 3
  delta_v_m_s:                        # impulse at r_1 for each V_inf
    v_inf_m_s: [0, 1000, 2000, 3000, 4000]
    values: [1273.6, 1387.1, 1711.5, 2208.1, 2833.6]
  specific_impulse_s: 320             # storable bipropellant
  g0_m_s2: 9.80665
  inert_fraction: 0.12                # beta = inert / (inert + propellant)

sweep:
  trip_times_days: [300, 400, 500]
  points: 41
