# Betts' Delta III launch (kind: launch3d, configs/delta3_free_node.yaml:
# the same vehicle and transfer orbit with the node free) from 28.5 deg N
# over the rotating Earth: the mass in orbit against the orbit's
# inclination, 28.5 deg (a due-east launch) to 60 deg. Each point is one
# Ipopt solve of the 3-D problem.
kind: study
name: Delta III payload vs inclination
mission: ../delta3_free_node.yaml
command: optimize
sweep:
  - key: target.inclination_deg
    from: 28.5
    to: 60
    count: 8
plots:
  outputs: [mass_in_orbit_kg, payload_capability_kg, lambda_P_LOSS]
