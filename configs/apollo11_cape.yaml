# Apollo 11 (Saturn V) from Kennedy Space Center's Launch Complex 39A
# (28.608 deg N, 80.604 deg W) at the press kit's launch azimuth of 72 deg,
# over the rotating Earth (the globe model, docs/config.md): the thesis's
# vehicle of configs/apollo11.yaml (Table 5.1, section 5.1.1) with the
# Apollo spacecraft on top, which Table 5.1 leaves out. The spacecraft is
# about 49.7 t (Apollo 11 press kit, NASA release 69-83K, and "Apollo by
# the Numbers", NASA SP-2000-4029): command and service module 28.8 t,
# lunar module 15.1 t, spacecraft-LM adapter 1.8 t, all carried to orbit,
# and the launch escape tower 4.0 t, jettisoned at 197.2 s (here with the
# S-II aft interstage, 6 s earlier). With it the liftoff mass is 2936.8 t
# against the press kit's 2941.2 t (6,484,280 lb at ignition), and Table
# 5.2's inertial velocity is met to 17 m/s at S-IVB ignition and 4 m/s at
# insertion, where the stack of Table 5.1 alone, 50 t lighter, ends its
# S-II 889 m/s fast (issue 19 item 5). Flight events to compare with:
# Table 5.2 (press kit); tests/core/simulate_test.cpp prints them.
name: Apollo 11 from LC-39A (Saturn V of Table 5.1 with its spacecraft, globe model)

models:
  atmosphere: seven_region
  earth: rotating                 # the globe model
  gravity: inverse_square
  wing_aerodynamics: shock_expansion

launch:
  altitude_m: 0.0
  speed_m_s: 1.0
  latitude_deg: 28.608            # LC-39A
  longitude_deg: -80.604
  azimuth_deg: 72.0               # press kit: launch azimuth 72 deg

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
  payload_kg: 47653                # the instrument unit (1953, Table 5.1) and the CSM, LM and SLA (45700)
  liftoff_mass_kg: 2936751        # Table 5.1's 2887051 and the spacecraft's 49700
  circularisation_stage: s_ivb
  stages:
    - name: s_ic                   # 5 F-1, RP-1/LOX
      fueled_mass_kg: 2278247
      empty_mass_kg: 130975
      engine: {type: rocket, isp_s: 303, burn_time_s: 170}
    - name: les                    # launch escape system, jettisoned at 197.2 s (Table 5.2)
      fueled_mass_kg: 4000
      empty_mass_kg: 4000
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
      drop: [interstage_1, les]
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
  # As configs/apollo11.yaml: multiple shooting flies every segment with the
  # adaptive integrator (the S-IC pitch-over is sensitive to the control
  # between collocation points).
  transcription: multiple_shooting
  intervals_per_phase: 40
  vertical_rise_s: 20             # liftoff T/W 1.30: 20 s of vertical climb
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
