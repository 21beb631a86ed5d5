# Betts' Delta III vehicle (kind: launch3d, configs/delta3_leo.yaml) from
# 28.5 deg N over the rotating Earth into a 400 km circular orbit: the mass
# in orbit against the orbit's inclination, from 28.5 deg (a due-east
# launch, the Earth's rotation fully used) to 90 deg (polar). Each point is
# one Ipopt solve of the 3-D problem, started from the solution of the
# inclination before it (the due-east launch cold).
kind: study
name: Delta III payload vs inclination
mission: ../delta3_leo.yaml
command: optimize
continuation_from: first
sweep:
  - key: target.inclination_deg
    from: 28.5
    to: 90
    count: 8
plots:
  outputs: [mass_in_orbit_kg, payload_capability_kg, lambda_P_LOSS]
