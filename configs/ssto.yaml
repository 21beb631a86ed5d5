# Single-stage-to-orbit, minimum time, flat Earth (Longuski et al. 2014,
# pp. 222-226). States x, y, vx, vy, m;
# control: the pitch angle theta in [-90, 90] deg; constant gravity; drag per
# component as the reference statement has it: D_x = 0.5 C_D S rho vx^2,
# D_y = 0.5 C_D S rho vy^2, rho = 1.225 exp(-y/8440).
# Terminal: y = 185 km, vx = 7796.6961 m/s, vy = 0. Minimise t_f.
# vacuum: true drops the drag; the optimum then follows the linear-tangent
# law tan(theta) = a + b t exactly.
# Run: ascentopt optimize configs/ssto.yaml --out out/ssto
kind: ssto
name: ssto
description: Flat-Earth SSTO minimum time (Longuski)
reference_objective: 143.0   # t_f in s, "about 143 s" (peer tests hold it to 5 %)
constants:
  initial_mass_kg: 117000
  thrust_n: 2.1e6
  isp_s: 265.2
  g0_m_s2: 9.80665
  drag_coefficient: 0.5
  reference_area_m2: 7.069
  sea_level_density_kg_m3: 1.225
  scale_height_m: 8440
  target_altitude_m: 185000
  target_speed_m_s: 7796.6961
  vacuum: false
optimize:
  transcription: hermite_simpson_compressed
  intervals: 50
  mesh_iterations: 3       # doubles the intervals while the scaled interval error exceeds the tolerance
  mesh_tolerance: 1.0e-6
  ipopt:
    tol: 1.0e-8
    # Ipopt's adaptive barrier update without its fall-back to the monotone
    # mode: 38 iterations instead of 43, the same optimum to the digits printed
    # (docs/bench.md); not the program's default (RABCC's first mesh takes
    # 199 iterations instead of 26 with it).
    options: {adaptive_mu_globalization: never-monotone-mode}
