# Power-limited mission, eq 1 of the note "Mission Analysis Models for
# Power-Limited Systems": a single-stage electric spacecraft that spirals
# out of Earth orbit, flies the heliocentric transfer and spirals down at
# the target, all at constant power:
, 11.514, 7.676, 5.757, 3.838, 2.8785]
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
