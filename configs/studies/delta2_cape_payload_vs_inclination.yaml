# Delta II from Cape Canaveral (configs/delta2_cape.yaml: SLC-17, 28.45 deg N,
# the globe model with the Earth turning): the optimal ascent's payload
# capability against the orbit's inclination, from 28.7 deg (nearly due
# east, the rotation's 409 m/s almost all used) to 85 deg (the launch plane
# a few degrees east of north). Each point is one Ipopt solve of the globe
# NLP, its launch azimuth free and its inclination a terminal row, started
# from the solution of the inclination before it (the first cold). The
# capability is first order: the payload plus what the optimum has left in
# orbit. A track passing within a degree of the pole is beyond the globe
# model's spherical coordinates (docs/config.md), hence 85 deg, not 90.
kind: study
name: Delta II from the Cape, payload vs inclination
mission: ../delta2_cape.yaml
command: optimize
continuation_from: first
sweep:
  - key: target.inclination_deg
    from: 28.7
    to: 85
    count: 9
plots:
  outputs: [payload_capability_kg, mass_in_orbit_kg, lambda_P_LOSS, iterations]
