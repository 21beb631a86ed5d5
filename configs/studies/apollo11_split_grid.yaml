# Apollo 11 (configs/apollo11.yaml): the mass in orbit of the optimal
# ascent over a grid of the S-II/S-IVB propellant split (the S-II's share of
# the two stages' fueled mass, at a fixed sum, each stage keeping its inert
# fraction and its engines' mass flow) and the S-II's J-2 specific impulse.
# The file's split is 0.8026; along each line of the grid the optimum
# starts from its converged neighbour.
kind: study
name: Apollo 11 S-II/S-IVB split grid
mission: ../apollo11.yaml
command: optimize
sweep:
  - key: vehicle.stages.s_ii.engine.isp_s
    values: [445, 453, 461]
  - split: [s_ii, s_ivb]
    from: 0.76
    to: 0.84
    count: 9
plots:
  outputs: [mass_in_orbit_kg, payload_capability_kg, lambda_P_LOSS]
