# Constant-altitude variant of configs/rabcc.yaml: the thesis's first RABCC
# trajectory (section 4.2.8, trajectory model 1 "SA CAA"): rocket to the
# transition altitude, nose over to the horizontal on the air-breather, then
# accelerate at (nearly) constant altitude with the wing angle that balances
# lift and weight, rotate the wing up at the transition Mach number (the
# progressive smoothing of Fig 4.8) and light the final rocket once the body
# is 10 deg above the horizon.
#
# Rocket/air-breathing combined-cycle vehicle (Quicksat-like), thesis
# section 5.2.2 and Table 5.7, flying the Delta II mission: 2032 kg to a
# 189 km circular orbit. Three legs: eight JP-7/H2O2 rockets to the rocket-
# to-air-breather transition altitude (their structure is dropped there), the
# ram/scramjet accelerated climb to Mach 10 (the air-breathing vehicle then
# separates and returns), and the final JP-7/H2O2 rocket to the burnout
# altitude, which also gives the circularisation impulse.
# Engine and transition constants: the air-breather defaults of the thesis's
# Appendix D Delta II deck. The thesis's
# RABCC deck itself is lost from the scan; geometry and launch are hand-tuned.
name: RABCC constant-altitude leg (thesis Table 5.7)

models:
  atmosphere: seven_region
  earth: round
  gravity: inverse_square
  wing_aerodynamics: shock_expansion

launch:
  altitude_m: 0.0
  speed_m_s: 150.0                 # the vehicle is started at a speed (section 4.2.8)

target:
  orbital_altitude_m: 189000.0
  burnout_altitude_m: 189000.0

guidance:
  launch_angle_deg: 45.0
  initial_wing_angle_deg: 4.0
  max_wing_angle_deg: 30.0
  max_horizon_angle_deg: 45.0
  min_horizon_angle_deg: 0.0
  wing_correction_rate_deg_s: 5.7296   # dac = 0.001 rad per 0.01 s step
  thrust_vector_control:           # acts on rocket legs only (air-breathers do not gimbal)
    start_altitude_m: 15000
    target_altitude_m: 195000
    altitude_time_constant_s: 60
    path_time_constant_s: 10
    max_climb_rate_m_s: 800
    max_angle_deg: 30

aerodynamics:
  wing_area_m2: 300.0
  cross_section_m2: 2.0
  body_drag_coefficient: 0.34
  airbreather_body_factor: 0.25    # eq 65, deck default

vehicle:
  payload_kg: 2032
  liftoff_mass_kg: 332192
  circularisation_stage: final_rocket
  stages:
    - name: initial_rockets        # 8 JP-7/H2O2 rockets (Table 5.7 gives the total)
      fueled_mass_kg: 122574
      empty_mass_kg: 4311
      engine: {type: rocket, isp_s: 329.9, thrust_n: 3.82e6}
    - name: airbreather            # ram/scramjet leg, JP-7 with atmospheric oxygen
      fueled_mass_kg: 172921
      empty_mass_kg: 125811
      engine:
        type: air_breather
        capture_to_cross_section: 10.0     # deck default
        burner_exit_temperature_k: 5000.0  # deck default Tt4
        cp_j_kg_k: 1005.0
        heating_value_j_kg: 1.32e8         # deck default
    - name: final_rocket           # JP-7/H2O2 upper stage
      fueled_mass_kg: 34665
      empty_mass_kg: 2764
      engine: {type: rocket, isp_s: 336.1, thrust_n: 457900}
  phases:
    - name: initial rockets
      burn: [initial_rockets]
      end: {depletion: true, altitude_m: 20000}   # deck: R-AB transition altitude
      drop: [initial_rockets]
    - name: air-breathing nose-over
      burn: [airbreather]
      end: {horizon_angle_below_deg: 0.5}         # thesis: level within (89.5, 91) deg of the vertical
      min_altitude_m: 20000
      wing: {law: track, angle_deg: -2.0, rate_deg_s: 0.05}
    - name: air-breathing constant altitude
      burn: [airbreather]
      end: {mach: 10.0}                           # deck: AB-R transition Mach
      min_altitude_m: 20000
      wing: {law: balance_weight, rate_deg_s: 1.0}
    - name: air-breathing pull-up
      burn: [airbreather]
      end: {horizon_angle_above_deg: 10.0}        # deck: AB-R transition max horizon vehicle angle
      drop: [airbreather]
      wing: {law: transition, peak_deg: 16.5, hold_deg: 6.0, rate_deg_s: 0.8, decay_s: 100}
    - name: final rocket
      burn: [final_rocket]
      wing: {law: transition, peak_deg: 16.5, hold_deg: 6.0, rate_deg_s: 0.8, decay_s: 100}

simulation:
  method: adaptive
  relative_tolerance: 1.0e-10
  max_time_s: 10000.0
  output_interval_s: 1.0
