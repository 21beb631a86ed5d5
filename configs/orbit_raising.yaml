# Maximum-radius orbit transfer (Bryson and Ho, Applied Optimal Control,
# 1975; dimensionless, mu = 1): start on the circular orbit r = 1,
# thrust 0.1405 at the angle phi, mass rate 0.0749, t_f = 3.32; maximise the
# final radius on a circular orbit (u = 0, v = sqrt(1/r)).
# Run: ascentopt optimize configs/orbit_raising.yaml --out out/orbit_raising
kind: orbit_raising
name: orbit_raising
description: Maximum-radius orbit transfer (Bryson and Ho)
reference_objective: 1.5252777   # r_f
constants:
  thrust: 0.1405
  mass_rate: 0.0749
  duration: 3.32
optimize:
  transcription: hermite_simpson_compressed
  intervals: 100
  mesh_iterations: 1
  ipopt:
    tol: 1.0e-8
