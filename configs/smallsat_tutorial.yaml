# Tutorial vehicle (docs/tutorial.md): a two-stage kerosene/oxygen small
# launcher with a solid kick motor, 300 kg to a 200 km circular orbit.
# Made-up but self-consistent figures in the class of today's small
# launchers; not a thesis vehicle.
name: Smallsat launcher (tutorial)

models:
  atmosphere: seven_region
  earth: round
  gravity: inverse_square
  wing_aerodynamics: shock_expansion

launch:
  altitude_m: 0.0
  speed_m_s: 1.0

target:
  orbital_altitude_m: 200000.0
  burnout_altitude_m: 200000.0

guidance:
  launch_angle_deg: 89.95
  initial_wing_angle_deg: 0.0
  max_wing_angle_deg: 30.0
  max_horizon_angle_deg: 90.0
  min_horizon_angle_deg: 0.0
  wing_correction_rate_deg_s: 5.7296
  thrust_vector_control:
    start_altitude_m: 50000
    target_altitude_m: 205000
    altitude_time_constant_s: 150
    path_time_constant_s: 10
    max_climb_rate_m_s: 400
    max_angle_deg: 30

aerodynamics:
  wing_area_m2: 4.0
  cross_section_m2: 2.5
  body_drag_coefficient: 0.30

vehicle:
  payload_kg: 300
  circularisation_stage: kick
  stages:
    - name: first                 # nine kerosene/oxygen engines
      fueled_mass_kg: 40000
      empty_mass_kg: 3200
      engine: {type: rocket, isp_s: 300, thrust_n: 700000}
    - name: second                # one vacuum engine
      fueled_mass_kg: 3000
      empty_mass_kg: 400
      engine: {type: rocket, isp_s: 340, thrust_n: 60000}
    - name: kick                  # solid kick motor, circularisation
      fueled_mass_kg: 150
      empty_mass_kg: 30
      engine: {type: rocket, isp_s: 290, thrust_n: 5000}
  phases:
    - name: first stage
      burn: [first]
      drop: [first]
    - name: second stage
      burn: [second]
      drop: [second]

simulation:
  method: adaptive
  relative_tolerance: 1.0e-10
  max_time_s: 5000.0
  output_interval_s: 1.0

optimize:
  transcription: hermite_simpson_compressed
  intervals_per_phase: 20
  max_thrust_angle_deg: 30
  mesh_iterations: 3
  terminal: circular

tune:
  algorithm: sbplx
  max_evaluations: 200
  seed: 1
  parameters:
    - {key: guidance.launch_angle_deg, lo: 89.5, hi: 90.0}
    - {key: target.burnout_altitude_m, lo: 150000, hi: 200000}
    - {key: guidance.thrust_vector_control.target_altitude_m, lo: 200000, hi: 260000}
    - {key: guidance.thrust_vector_control.altitude_time_constant_s, lo: 50, hi: 400}
