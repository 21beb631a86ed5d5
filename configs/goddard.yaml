# Goddard rocket, maximum altitude (COPS problem 10, Dolan, More and Munson,
# "Benchmarking optimization software with COPS 3.0", 2004; dimensionless):
#   h' = v, v' = (T - D)/m - 1/h^2, m' = -T/c, D = 310 v^2 exp(-500 (h - 1)),
#   0 <= T <= 3.5, h(0) = 1, v(0) = 0, m(0) = 1, m(t_f) = 0.6, t_f free.
# Maximise h(t_f); the thrust is bang-singular-bang.
# Run: ascentopt optimize configs/goddard.yaml --out out/goddard
kind: goddard
name: goddard
description: Goddard rocket, maximum altitude (COPS 10)
reference_objective: 1.01283   # h_f; finer meshes converge to 1.012836
constants:
  drag_coefficient: 310    # D = drag_coefficient v^2 exp(-drag_scale (h - 1))
  drag_scale: 500
  exhaust_speed: 0.5       # c in m' = -T/c
  max_thrust: 3.5
  final_mass: 0.6
optimize:
  transcription: hermite_simpson_compressed
  intervals: 200
  mesh_iterations: 1       # the singular arc keeps the interval error from vanishing; one solve on 200 intervals
  ipopt:
    tol: 1.0e-8
    # Ipopt's adaptive barrier update without its fall-back to the monotone
    # mode: 69 iterations instead of 82, the same optimum to the digits printed
    # (docs/bench.md); not the program's default (RABCC's first mesh takes
    # 199 iterations instead of 26 with it).
    options: {adaptive_mu_globalization: never-monotone-mode}
    max_iter: 3000
