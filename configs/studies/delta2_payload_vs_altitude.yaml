# Delta II (two stages, configs/delta2_leo.yaml) payload capability against
# circular orbit altitude, 150-400 km:
# each point the optimal ascent (Ipopt) into that
# orbit, the burnout altitude and the upper stages' altitude target moved
# with it. Along the curve each solve starts from its converged neighbour
# (continuation), the middle point cold.
kind: study
name: Delta II payload vs circular orbit altitude
mission: ../delta2_leo.yaml
command: optimize
sweep:
  - key: target.orbital_altitude_m
    also: [target.burnout_altitude_m]
    from: 150000
    to: 400000
    count: 21
plots:
  outputs: [payload_capability_kg, mass_in_orbit_kg, lambda_P_LOSS, iterations]
