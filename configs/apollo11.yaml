# Apollo 11 (Saturn V) launch to the parking orbit, the thesis's validation
# mission (section 5.1). Stage data: Table 5.1 (fueled and empty masses,
# Isp, burn times); interstages and instrument unit: section 5.1.1. The
# thesis's own deck for this mission is lost from the scan (Appendix D), so
# the guidance constants here are hand-tuned as the thesis describes: a
# launch angle slightly off vertical, the wing-angle limiter, and thrust-
# vector altitude targeting (see the guidance section).
# Flight events to compare with: Table 5.2 (press kit).
name: Apollo 11 (Saturn V, thesis Table 5.1)

models:
  atmosphere: seven_region
  earth: round
  gravity: inverse_square
  wing_aerodynamics: shock_expansion

launch:
  altitude_m: 0.0
  speed_m_s: 1.0

target:
  orbital_altitude_m: 189000.0      # section 5.1.3: circular orbit of 189000 m
  burnout_altitude_m: 189000.0

guidance:
  launch_angle_deg: 89.99
  initial_wing_angle_deg: 0.0
  max_wing_angle_deg: 30.0
  max_horizon_angle_deg: 90.0
  min_horizon_angle_deg: 0.0
  wing_correction_rate_deg_s: 5.7296   # dac = 0.001 rad per 0.01 s step
  # Thesis 5.1.2: the vehicle "targeted an ideal altitude" by thrust
  # vectoring. The thesis turned it on above 105 km; here it runs from
  # liftoff, because in an exact integration an uncontrolled gravity turn of
  # the Saturn V (liftoff T/W 1.32) is unstable: a deviation from vertical
  # grows like (1 + a t)^(g/a) with g/a near 3, so 1e-4 deg off vertical is
  # horizontal within 50 s. The climb-rate bound makes it the pitch program
  # (commanded flight-path angle asin(550 m/s / V) until the target nears).
  thrust_vector_control:
    start_altitude_m: 10
    target_altitude_m: 189500        # just above the orbit, so the orbital altitude is crossed
    altitude_time_constant_s: 140
    path_time_constant_s: 10
    max_climb_rate_m_s: 550
    max_angle_deg: 30

aerodynamics:
  wing_area_m2: 100.0              # notional: the limiter's control surface
  cross_section_m2: 78.54          # 10 m diameter
  body_drag_coefficient: 0.34

vehicle:
  payload_kg: 1953                 # the instrument unit is the top of the stack in Table 5.1
  liftoff_mass_kg: 2887051         # Table 5.1 liftoff total
  circularisation_stage: s_ivb
  stages:
    - name: s_ic                   # 5 F-1, RP-1/LOX
      fueled_mass_kg: 2278247
      empty_mass_kg: 130975
      engine: {type: rocket, isp_s: 303, burn_time_s: 170}
    - name: interstage_1           # S-IC/S-II aft interstage, jettisoned 28 s after S-II ignition
      fueled_mass_kg: 4583
      empty_mass_kg: 4583
    - name: s_ii                   # 5 J-2, LH2/LOX
      fueled_mass_kg: 480432
      empty_mass_kg: 36250
      engine: {type: rocket, isp_s: 453, burn_time_s: 395}
    - name: interstage_2           # S-II/S-IVB interstage
      fueled_mass_kg: 3665
      empty_mass_kg: 3665
    - name: s_ivb                  # 1 J-2, LH2/LOX; also the circularisation burn
      fueled_mass_kg: 118171
      empty_mass_kg: 11340
      engine: {type: rocket, isp_s: 453, thrust_n: 890000}
  phases:
    - name: S-IC
      burn: [s_ic]
      drop: [s_ic]
    - name: S-II (aft interstage attached)
      burn: [s_ii]
      end: {depletion: true, duration_s: 28.3}   # Table 5.2: ignition 163.2 s, jettison 191.5 s
      drop: [interstage_1]
    - name: S-II
      burn: [s_ii]
      drop: [s_ii, interstage_2]
    - name: S-IVB
      burn: [s_ivb]
      end: {depletion: true, speed_m_s: 7790}   # first-burn cut-off at orbital speed; the rest is for TLI

simulation:
  method: adaptive
  relative_tolerance: 1.0e-10
  max_time_s: 10000.0
  output_interval_s: 1.0

optimize:
  # Multiple shooting flies every segment with the adaptive integrator: the
  # S-IC pitch-over is sensitive to the control between collocation points
  # (Hermite-Simpson re-simulates 3.2 km off at insertion, shooting 7 m).
  transcription: multiple_shooting
  intervals_per_phase: 40
  vertical_rise_s: 20             # liftoff T/W 1.32: 20 s of vertical climb reach about 90 m/s
  max_thrust_angle_deg: 30
  terminal: circular
  mesh_iterations: 3

# NLopt outer tuning (ascentopt tune / compare; docs/tune.md).
tune:
  algorithm: sbplx
  max_evaluations: 200
  seed: 1
  parameters:
    - {key: guidance.launch_angle_deg, lo: 89.9, hi: 90.0}
    - {key: target.burnout_altitude_m, lo: 170000, hi: 189000}
    - {key: guidance.thrust_vector_control.target_altitude_m, lo: 189000, hi: 200000}
    - {key: guidance.thrust_vector_control.altitude_time_constant_s, lo: 60, hi: 300}
    - {key: guidance.thrust_vector_control.max_climb_rate_m_s, lo: 400, hi: 800}
