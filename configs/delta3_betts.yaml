# Betts' Delta III launch vehicle ascent (J. T. Betts, Practical Methods for
# Optimal Control and Estimation Using Nonlinear Programming, 2nd ed., 2010,
# example 6.15): a 3-D point
# mass in Earth-centred inertial coordinates over a spherical, rotating Earth
# with an exponential atmosphere, four phases, maximise the mass delivered to
# the target orbit (true anomaly free). Reported optimum 7529.712 kg, t_f
# about 924.14 s. `ascentopt optimize configs/delta3_betts.yaml`.
kind: launch3d
name: Delta III (Betts ex. 6.15)

earth:
  mu_m3_s2: 3.986012e14
  radius_m: 6378145
  rotation_rate_rad_s: 7.29211585e-5
  g0_m_s2: 9.80665                # for the Isp values

atmosphere:
  model: exponential              # rho = 1.225 exp(-h / 7200), h = |r| - R_e
  surface_density_kg_m3: 1.225
  scale_height_m: 7200

launch:                           # at rest on the rotating Earth: v0 = omega x r0
  latitude_deg: 28.5
  longitude_deg: 0

vehicle:
  payload_kg: 4164
  liftoff_mass_kg: 301454         # checked against the stages and payload
  drag_coefficient: 0.5
  reference_area_m2: 12.566370614359172   # 4 pi
  # Per unit: loaded mass, propellant, thrust, burn time, Isp. The mass flow
  # is the propellant over the burn time (the statement's Isp values are that
  # flow rounded to 0.01 s: 283.3336, 301.6878, 467.2131 s; the loader checks
  # them to 1e-4). The nine solid boosters are two groups of identical units:
  # six burn from lift-off, three in the second phase, as in the statement.
  stages:
    - name: boosters_first_six
      count: 6
      total_mass_kg: 19290
      propellant_kg: 17010
      thrust_n: 628500
      burn_time_s: 75.2
      isp_s: 283.33
    - name: boosters_last_three
      count: 3
      total_mass_kg: 19290
      propellant_kg: 17010
      thrust_n: 628500
      burn_time_s: 75.2
      isp_s: 283.33
    - name: stage1
      total_mass_kg: 104380
      propellant_kg: 95550
      thrust_n: 1083100
      burn_time_s: 261
      isp_s: 301.68
    - name: stage2
      total_mass_kg: 19300
      propellant_kg: 16820
      thrust_n: 110094
      burn_time_s: 700             # "up to 700 s": the whole load at full thrust
      isp_s: 467.21
  # A stage dropped at a phase end leaves with what propellant it has left:
  # here each burns out first, so the boosters and stage 1 drop dry.
  phases:
    - name: six boosters + stage 1
      burn: [boosters_first_six, stage1]
      drop: [boosters_first_six]
      duration_s: 75.2              # [0, 75.2] s
    - name: three boosters + stage 1
      burn: [boosters_last_three, stage1]
      drop: [boosters_last_three]
      duration_s: 75.2              # [75.2, 150.4] s
    - name: stage 1
      burn: [stage1]
      drop: [stage1]
      duration_s: 110.6             # [150.4, 261] s
    - name: stage 2
      burn: [stage2]
      max_duration_s: 700           # [261, t_f], t_f <= 961 s and free

target:                             # the five elements; the true anomaly is free
  semi_major_axis_m: 24361140
  eccentricity: 0.7308
  inclination_deg: 28.5
  raan_deg: 269.8
  argument_of_periapsis_deg: 130.5

optimize:
  # The midpoint states eliminated: 19 iterations as separated, each a
  # smaller factorisation (docs/bench.md).
  transcription: hermite_simpson_compressed
  ipopt:
    # Ipopt's adaptive barrier update without its fall-back to the monotone
    # mode: 19 iterations instead of 24 on this problem, the same optimum to
    # the digits printed (docs/bench.md). Not the program's default: RABCC's
    # first mesh takes 199 iterations instead of 26 with it.
    options: {adaptive_mu_globalization: never-monotone-mode}
