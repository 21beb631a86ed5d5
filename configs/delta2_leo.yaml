# Delta II as a two-stage launcher to low Earth orbit: the thesis's Delta II
# (configs/delta2.yaml, Table 5.6 and the Appendix D deck) with the
# Star-48B third stage replaced by payload of the same mass, so the lift-off
# mass is unchanged, and the AJ10-118K second stage kept to the orbit where
# it gives the circularisation impulse itself. The propellant it has left
# there is the payload margin: the payload capability of this vehicle is
# payload + margin (to first order), which the payload-versus-altitude study
# (configs/studies/delta2_payload_vs_altitude.yaml) draws.
name: Delta II two-stage to LEO (thesis Table 5.6 vehicle without the Star-48B)

models:
  atmosphere: seven_region        # deck: 1 (7-part)
  earth: round                    # deck: 1
  gravity: inverse_square         # deck: 1 (g(alt), eq 46)
  wing_aerodynamics: shock_expansion   # deck: lift and drag model 1 (oblique shock + expansion)
  prandtl_meyer_inverse: exact    # the thesis used curve fits; exact is the default here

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
  payload_kg: 4173.1              # 2032.1 kg + the Star-48B's fueled 2141 kg: the same lift-off mass
  liftoff_mass_kg: 230746.1       # checked against the sum of the stages
  circularisation_stage: stage2   # the AJ10-118K restarts at the orbit (eqs 77-79)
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
      burn: [stage2]                # kept: it circularises, and its propellant left in orbit is payload margin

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
