# Delta II Monte Carlo under its hand-tuned guidance: 1000 flights with the
# engines' thrust and Isp, the stages' inert masses, the body drag
# coefficient and the air density dispersed (1-sigma values typical of a
# launch vehicle's pre-flight dispersion analysis: thrust 1 %, Isp 0.3 %,
# inert mass 2 %, drag coefficient 5 %, density 5 %). How often does the
# guidance still reach the orbit, and with what mass?
kind: study
name: Delta II dispersions (hand-tuned guidance)
mission: ../delta2.yaml
command: simulate
monte_carlo:
  samples: 1000
  seed: 20261217
  dispersions:
    - {key: vehicle.stages.gem_ground.engine.thrust_n, distribution: normal, sigma: 0.01}
    - {key: vehicle.stages.stage1.engine.thrust_n, distribution: normal, sigma: 0.01}
    - {key: vehicle.stages.stage2.engine.thrust_n, distribution: normal, sigma: 0.01}
    - {key: vehicle.stages.gem_ground.engine.isp_s, distribution: normal, sigma: 0.003}
    - {key: vehicle.stages.stage1.engine.isp_s, distribution: normal, sigma: 0.003}
    - {key: vehicle.stages.stage2.engine.isp_s, distribution: normal, sigma: 0.003}
    - {key: vehicle.stages.stage1.empty_mass_kg, distribution: normal, sigma: 0.02}
    - {key: vehicle.stages.stage2.empty_mass_kg, distribution: normal, sigma: 0.02}
    - {key: aerodynamics.body_drag_coefficient, distribution: uniform, bounds: [-0.05, 0.05]}
    - {key: models.density_scale, distribution: normal, sigma: 0.05}
plots:
  outputs: [mass_in_orbit_kg, payload_margin_kg, lambda_P_LOSS, lost_work_drag_J]
  scatter: [lost_work_drag_J, mass_in_orbit_kg]
