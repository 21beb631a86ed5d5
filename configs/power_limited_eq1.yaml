# Power-limited mission, eq 1 of the note "Mission Analysis Models for
# Power-Limited Systems": a single-stage electric spacecraft that spirals
# out of Earth orbit, flies the heliocentric transfer and spirals down at
# the target, all at constant power:
#   mu_L = [1 + alpha_W (J_D + J_H + J_C) / (2 eta mu_W)]^-1 - mu_W.
# Search variables: the powerplant fraction mu_W and the departure spiral
# time T_D (T_H = T - T_D - T_C follows from the fixed trip time T).
#
# The note prints no numbers (its trajectory data are in its Ref. 2). The
# tables below are an illustrative Earth-Mars rendezvous, computed from
# simple approximations so they can be reproduced:
#   departure: LEO (6678 km) to escape, Edelbaum dV = 7726 m/s at constant
#              acceleration: J_D = dV^2 / T_D;
#   heliocentric: J_H = 1.5 (5600 m/s)^2 / T_H (V_inf = 0 after the spiral);
#   capture: to a 3600 km circular Mars orbit, dV = 3449 m/s in 40 days.
# Units: SI, except durations in days (key names say so); alpha_W in kg/W
# (0.02 kg/W = 20 kg/kW).
kind: power_limited
name: Earth-Mars rendezvous, single-stage electric (eq 1)
mode: eq1

powerplant:
  specific_mass_kg_per_w: 0.02        # alpha_W

thruster:
  efficiency: 0.7                     # eta, constant (no exhaust-speed dependence)

trajectory:
  trip_time_days: 400                 # T = T_D + T_H + T_C
  departure:
    j_m2_s3:                          # J_D over the spiral time T_D (searched in 30..240 days)
      time_days: [30, 45, 60, 90, 120, 180, 240]
      values: [23.028, 15.352, 11.514, 7.676, 5.757, 3.838, 2.8785]
  heliocentric:
    j_m2_s3:                          # J_H over the heliocentric time T_H
      time_days: [150, 200, 250, 300, 400, 500]
      values: [3.6296, 2.7222, 2.1778, 1.8148, 1.3611, 1.0889]
  capture:
    j_m2_s3: 3.4424                   # J_C = 3449^2 / (40 d)
    duration_days: 40                 # T_C

optimizer:
  local: bobyqa                       # after a DIRECT-L global pass
  global_search: true

sweep:                                # the note's Fig. 2: mu_L against alpha_W
  trip_times_days: [300, 400, 500]
  points: 41                          # alpha_W grid up to 1.05 x the largest alpha_W,max
