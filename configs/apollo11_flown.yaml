# Apollo 11 from LC-39A on the press kit's timeline (Table 5.2): the Saturn V
# of configs/apollo11_cape.yaml (Table 5.1 with its 49.7 t spacecraft, the
# globe model, azimuth 72 deg), with its engines flown as Table 5.2 times
# them instead of Table 5.1's burn times:
#   - the S-IC's centre F-1 stops at 135.0 s, the outboard four at 160.8 s
#     (Table 5.1: one 170 s burn). Table 5.1's 2147.3 t of propellant over
#     these 778.2 engine-seconds is 2759 kg/s per F-1;
#   - the S-II's centre J-2 stops at 459.8 s, the outboard four at 551.4 s,
#     from ignition at 163.2 s (Table 5.1: one 395 s burn): 444.2 t over
#     1849.4 engine-seconds, 240.2 kg/s per J-2;
#   - the J-2's vacuum specific impulse, 421 s ("Stages to Saturn", NASA
#     SP-4206, appendix; Table 5.1 gives 453 s). With the flow above it
#     makes 0.99 MN per J-2, the engine's rated 1.0 MN; at 453 s the S-II
#     ends 440 m/s faster than Table 5.2 (issue 19 item 5).
# The S-II ignites at the S-IC's cut-off, 2.4 s before Table 5.2's 163.2 s
# (a phase burns at least one stage), so its cut-offs come 2.4 s early too.
# The thesis's thrust-vector law keeps its form; its two time constants
# (altitude 200 s, path 12 s) are the best of a grid (climb rate 500-600
# m/s, altitude constant 160-400 s, path constant 8-15 s) against Table
# 5.2's ranges. tests/core/simulate_test.cpp prints the event table.
name: Apollo 11 from LC-39A on Table 5.2's engine timeline (globe model)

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
    altitude_time_constant_s: 200
    path_time_constant_s: 12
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
    - name: s_ic_centre            # the centre F-1's share of the S-IC's propellant
      fueled_mass_kg: 372503
      empty_mass_kg: 0
      engine: {type: rocket, isp_s: 303, burn_time_s: 135.0}
    - name: s_ic                   # the outboard 4 F-1, RP-1/LOX, and the stage's inert mass
      fueled_mass_kg: 1905744
      empty_mass_kg: 130975
      engine: {type: rocket, isp_s: 303, burn_time_s: 160.8}
    - name: les                    # launch escape system, jettisoned at 197.2 s (Table 5.2)
      fueled_mass_kg: 4000
      empty_mass_kg: 4000
    - name: interstage_1           # S-IC/S-II aft interstage, jettisoned 28 s after S-II ignition
      fueled_mass_kg: 4583
      empty_mass_kg: 4583
    - name: s_ii_centre            # the centre J-2's share of the S-II's propellant
      fueled_mass_kg: 71237
      empty_mass_kg: 0
      engine: {type: rocket, isp_s: 421, burn_time_s: 296.6}
    - name: s_ii                   # the outboard 4 J-2, LH2/LOX, and the stage's inert mass
      fueled_mass_kg: 409195
      empty_mass_kg: 36250
      engine: {type: rocket, isp_s: 421, burn_time_s: 388.2}
    - name: interstage_2           # S-II/S-IVB interstage
      fueled_mass_kg: 3665
      empty_mass_kg: 3665
    - name: s_ivb                  # 1 J-2, LH2/LOX; also the circularisation burn
      fueled_mass_kg: 118171
      empty_mass_kg: 11340
      engine: {type: rocket, isp_s: 421, thrust_n: 890000}
  phases:
    - name: S-IC
      burn: [s_ic_centre, s_ic]
      drop: [s_ic_centre]          # centre engine cut-off, 135.0 s
    - name: S-IC outboard
      burn: [s_ic]
      drop: [s_ic]
    - name: S-II (aft interstage attached)
      burn: [s_ii_centre, s_ii]
      end: {depletion: true, duration_s: 28.3}   # Table 5.2: ignition 163.2 s, jettison 191.5 s
      drop: [interstage_1, les]
    - name: S-II
      burn: [s_ii_centre, s_ii]
      drop: [s_ii_centre]          # centre engine cut-off
    - name: S-II outboard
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

