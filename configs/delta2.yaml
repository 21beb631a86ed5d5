# Delta II, GPS-class mission: 2032.1 kg payload to a 189 km circular orbit.
# Vehicle data: thesis Table 5.6 (per booster for the GEMs); guidance and
# model choices: the thesis's Appendix D input deck (the Delta II deck).
# Six GEMs burn with the RS-27A from the ground, are
# dropped, then the three air-lit GEMs; the RS-27A burns on alone, then the
# AJ10-118K second stage; the Star-48B gives the circularisation impulse
# (eqs 77-79) at the orbital altitude.
name: Delta II (thesis Table 5.6, Appendix D deck)

models:
  atmosphere: seven_region        # deck: 1 (7-part)
  earth: round                    # deck: 1
  gravity: inverse_square         # deck: 1 (g(alt), eq 46)
  wing_aerodynamics: shock_expansion   # deck: lift and drag model 1 (oblique shock + expansion)
  prandtl_meyer_inverse: exact    # the thesis used curve fits; exact is the default here
  density_scale: 1.0              # air density and pressure factor (1: the 7-region model; a Monte Carlo disperses it)

launch:
  altitude_m: 0.0
  speed_m_s: 1.0                  # deck: initial velocity

target:
  orbital_altitude_m: 189000.0
  burnout_altitude_m: 189000.0    # deck: burn to the orbital altitude

guidance:
  launch_angle_deg: 89.983        # from the horizon
  initial_wing_angle_deg: 0.0
  max_wing_angle_deg: 30.0
  max_horizon_angle_deg: 90.0
  min_horizon_angle_deg: 0.0
  wing_correction_rate_deg_s: 5.7296   # deck: dac = 0.001 rad per 0.01 s step
  # The deck's pure gravity turn with burnout at the orbital altitude is a
  # knife edge in an exact integration (89.983 deg turns the vehicle
  # horizontal at 81 km, 89.988 deg reaches 189 km at 5.3 km/s). Above 60 km
  # the upper stages therefore use the thesis's Apollo 11 control: thrust-
  # vector altitude targeting, climbing slowly toward a target just above the
  # orbit so the orbital altitude is crossed near circular speed.
  thrust_vector_control:
    start_altitude_m: 60000
    target_altitude_m: 195000
    altitude_time_constant_s: 200     # commanded climb rate = (h_t - h) / 200 s
    path_time_constant_s: 10
    max_climb_rate_m_s: 400
    max_angle_deg: 30

aerodynamics:
  wing_area_m2: 92.64
  cross_section_m2: 15.2053
  body_drag_coefficient: 0.34

vehicle:
  payload_kg: 2032.1
  liftoff_mass_kg: 230746.1       # checked against the sum of the stages
  circularisation_stage: star48b
  stages:
    - name: gem_ground            # GEM boosters lit on the ground
      count: 6
      fueled_mass_kg: 13080
      empty_mass_kg: 1314
      engine: {type: rocket, isp_s: 273.8, thrust_n: 499100}
    - name: gem_air               # GEM boosters lit in the air
      count: 3
      fueled_mass_kg: 13080
      empty_mass_kg: 1314
      engine: {type: rocket, isp_s: 273.8, thrust_n: 499100}
    - name: stage1                # RS-27A, RP-1/LOX
      fueled_mass_kg: 101900
      empty_mass_kg: 6100
      engine: {type: rocket, isp_s: 301.7, thrust_n: 889600}
    - name: stage2                # AJ10-118K, N2O4/A-50
      fueled_mass_kg: 6953
      empty_mass_kg: 949
      engine: {type: rocket, isp_s: 319.2, thrust_n: 43580}
    - name: star48b               # Star-48B solid motor, circularisation
      fueled_mass_kg: 2141
      empty_mass_kg: 132
      engine: {type: rocket, isp_s: 292.2, thrust_n: 66367}
  phases:
    - name: ground-lit GEMs + RS-27A
      burn: [gem_ground, stage1]
      drop: [gem_ground]
    - name: air-lit GEMs + RS-27A
      burn: [gem_air, stage1]
      drop: [gem_air]
    - name: RS-27A
      burn: [stage1]
      drop: [stage1]
    - name: AJ10-118K
      burn: [stage2]
      drop: [stage2]

simulation:
  method: adaptive
  relative_tolerance: 1.0e-10
  max_time_s: 10000.0             # deck: total time
  output_interval_s: 1.0

optimize:
  transcription: hermite_simpson_compressed
  intervals_per_phase: 20
  max_thrust_angle_deg: 30
  mesh_iterations: 3
  terminal: circular

# NLopt outer tuning (ascentopt tune / compare; docs/tune.md): the thesis's
# hand-tuned constants (section 4.2.8) searched for the largest final mass.
tune:
  algorithm: sbplx
  max_evaluations: 300
  seed: 1
  parameters:
    - {key: guidance.launch_angle_deg, lo: 89.95, hi: 90.0}           # a few hundredths of a degree off vertical
    - {key: target.burnout_altitude_m, lo: 150000, hi: 189000}        # cut-off at or below the orbit, then coast
    - {key: guidance.thrust_vector_control.target_altitude_m, lo: 189000, hi: 230000}
    - {key: guidance.thrust_vector_control.altitude_time_constant_s, lo: 50, hi: 400}
