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
name: RABCC (thesis Table 5.7)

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
      drop: [initial_rockets]                      # the thesis's AB initial-rocket structural drop
    - name: air-breathing accelerated climb
      burn: [airbreather]
      end: {depletion: true, mach: 10.0, altitude_m: 80000}   # deck: AB-R transition Mach and altitude
      drop: [airbreather]
      min_altitude_m: 20000                        # thesis: "dropped below transition altitude"
      wing: {law: track, angle_deg: 1.0, rate_deg_s: 0.05}  # deck: AB wing angle 1 deg, R-AB rate 0.0005 deg per step
    - name: final rocket
      burn: [final_rocket]
      wing: {law: transition, peak_deg: 16.5, hold_deg: 6.0, rate_deg_s: 0.8, decay_s: 100}  # deck: 2.75 x 6 deg, 0.008 deg per step

simulation:
  method: adaptive
  relative_tolerance: 1.0e-10
  max_time_s: 10000.0
  output_interval_s: 1.0

# NLopt outer tuning (ascentopt tune / compare; docs/tune.md): launch angle,
# burnout altitude and the thesis deck's transition constants.
tune:
  algorithm: sbplx
  max_evaluations: 200
  seed: 1
  parameters:
    - {key: guidance.launch_angle_deg, lo: 35, hi: 45}                # the body-angle limit is 45 deg
    - {key: target.burnout_altitude_m, lo: 100000, hi: 189000}      # the final rocket circularises: it may coast up
    - {key: "vehicle.phases[0].end.altitude_m", lo: 12000, hi: 30000}     # R-AB transition altitude
    - {key: "vehicle.phases[1].end.mach", lo: 7, hi: 12}                 # AB-R transition Mach
    - {key: "vehicle.phases[1].wing.angle_deg", lo: 0, hi: 4}            # AB climb wing angle

# The optimal ascent (ascentopt optimize / compare; docs/config.md). The
# leg lengths are free: the optimum switches to the air-breather early (eq
# 54's ideal ramjet gives thrust from Mach 0.7) and drops the initial rockets
# with propellant left. The thesis's zero-incidence and regime switches are
# sharp where this vehicle crosses them at several g, so the NLP's blends are
# narrow and its mesh is refined where the error is.
optimize:
  transcription: hermite_simpson
  # Separated, the ledger's states in the NLP: the smaller NLPs (compressed,
  # or the ledger integrated after the solve) end on other local optima of
  # this winged ascent (7171.4-7171.6 kg) after 9.2-19.7 s against 8.4 s
  # (docs/bench.md).
  ledger_after_solve: false
  intervals_per_phase: 20
  vertical_rise_s: 0                  # launched at 150 m/s: the launch angle is free
  min_wing_angle_deg: -5
  max_wing_angle_deg: 20
  max_thrust_angle_deg: 30
  max_dynamic_pressure_pa: 400000
  # The coast to the orbit is a flat direction of the optimum (the final
  # rocket is near circular speed at burn-out); at a 300 s bound it turned
  # a 0.05 deg replay error in the flight-path angle into 3-17 km at the
  # orbit. 30 s costs 13 kg.
  max_coast_s: 30
  terminal: circular
  # At Tt0 = Tt4 eq 54 still gives thrust for no fuel (the free stream's
  # static enthalpy): a margin keeps every second of air-breathing costed.
  max_inlet_temperature_ratio: 0.95
  control_smoothing_kg: 10            # the subsonic wing is linear in |alpha|: singular without it
  mach_blend: 0.02
  mesh_refinement: bisect
  mesh_iterations: 16                 # stops once every interval meets mesh_tolerance (11 here)
  ipopt: {max_iter: 1000, tol: 1.0e-6, options: {acceptable_tol: 1.0e-3, acceptable_iter: 10}}
