# Validation data for the tests: facts and figures transcribed from
#   D. Winter, "Analysis of access-to-space missions utilizing on-board energy
#   management and entropic analysis", thesis, 2008 (cited below as "the thesis").
# Each block names the table, section or appendix it comes from. Units: SI
# unless a key says otherwise. Tests compare the code's results with these
# figures; nothing here is fed to the code under test as an input.

# Appendix A (the thesis's Fortran trajectory code): its physical constants.
constants_thesis:
  g0: 9.81                   # m/s^2
  p_sl: 101325.0             # Pa
  T_sl: 288.16               # K
  rho_sl: 1.225              # kg/m^3
  R_earth: 6378137.0         # m
  G: 6.67e-11                # m^3/(kg s^2)
  M_earth: 5.97e24           # kg
  R_gas: 287.0               # J/(kg K)
  gamma: 1.4
  atmosphere_top: 105000.0   # m; density and pressure are zero above

# Section 4.2.2 and Appendix A (Atmospheric_Model): the 7-region atmosphere,
# base values of each region. kind gradient: T = T1 + a (h - h1);
# isothermal: T = T1.
atmosphere_7_region:
  - {h1: 0,     h2: 11000,  kind: gradient,   a: -6.5e-3, T1: 288.16, p1: 101325.0, rho1: 1.225}
  - {h1: 11000, h2: 25000,  kind: isothermal, T1: 216.66, p1: 22700.0,  rho1: 0.3648}
  - {h1: 25000, h2: 47000,  kind: gradient,   a: 3.0e-3,  T1: 216.66, p1: 2527.3,   rho1: 0.040639}
  - {h1: 47000, h2: 53000,  kind: isothermal, T1: 282.66, p1: 125.58,   rho1: 0.0015535}
  - {h1: 53000, h2: 79000,  kind: gradient,   a: -4.5e-3, T1: 282.66, p1: 61.493,   rho1: 0.00075791}
  - {h1: 79000, h2: 90000,  kind: isothermal, T1: 165.66, p1: 1.062,    rho1: 0.0000223398}
  - {h1: 90000, h2: 105000, kind: gradient,   a: 4.0e-3,  T1: 165.66, p1: 0.109784, rho1: 0.000002308744}

# Appendix A (Atmospheric_Model, amodel = 0): the exponential atmosphere,
# p = p_sl exp(-h / 7000 m) at a constant 230 K, rho = p / (R_gas T).
atmosphere_exponential: {scale_height: 7000.0, T: 230.0}

# Section 3.4, eqs 28-30 and Figures 3.3-3.4: the SSTO second-law limit for
# h_f = 300 km and V_f = 7900 m/s; the smallest thermodynamically possible
# propellant fraction (lambda_P,LOSS = 0). The thesis reads the minima off its
# figures as "approximately 0.75" (H2-O2) and "approximately 0.25" (H2-air);
# the four-digit values and the check points (the KE / PE / LOSS split that
# Figure 3.3 plots) are eqs 28-30 evaluated by hand with g0 = 9.81.
ssto_limit:
  h_f: 300000.0
  V_f: 7900.0
  cases:
    - {name: H2-O2 rocket, H_prop: 1.34e7, lambda_P_min: 0.7411}
    - {name: H2-air breather, H_prop: 1.2e8, lambda_P_min: 0.2237}
  check_points:   # lambda_P -> (KE, PE, LOSS), H2-O2 case
    - {lambda_P: 0.8, KE: 0.41966, PE: 0.19790, LOSS: 0.18244}
    - {lambda_P: 0.9, KE: 0.20983, PE: 0.19790, LOSS: 0.49227}

# Table 5.2: Apollo 11 flight events (from the press kit). The velocity is
# inertial: it includes the Earth's rotation, about 409 m/s at Cape Canaveral
# (latitude 28.57 deg). [t s, altitude m, range m, inertial velocity m/s]
apollo11_events:
  - {event: First Motion,                 t: 0,     h: 56,     range: 0,       v: 409}
  - {event: Maximum Dynamic Pressure,     t: 81,    h: 13218,  range: 5000,    v: 804}
  - {event: S-IC Center Engine Cutoff,    t: 135,   h: 44379,  range: 46115,   v: 1983}
  - {event: S-IC Outboard Engines Cutoff, t: 160.8, h: 66341,  range: 91859,   v: 2753}
  - {event: S-IC/S-II Separation,         t: 161.6, h: 67051,  range: 92970,   v: 2763}
  - {event: S-II Ignition,                t: 163.2, h: 67629,  range: 95007,   v: 2761}
  - {event: S-II Aft Inter-stage Jettison,t: 191.5, h: 91826,  range: 161124,  v: 2884}
  - {event: LET Jettison,                 t: 197.2, h: 96012,  range: 174645,  v: 2980}
  - {event: S-II Center Engine Cutoff,    t: 459.8, h: 179269, range: 1111200, v: 5719}
  - {event: S-II Outboard Engines Cutoff, t: 551.4, h: 185855, range: 1639020, v: 6933}
  - {event: S-II/S-IVB Separation,        t: 552.3, h: 185923, range: 1644391, v: 6936}
  - {event: S-IVB Ignition,               t: 555.4, h: 185932, range: 1645354, v: 6936}
  - {event: S-IVB First Cutoff,           t: 700.1, h: 188353, range: 2639470, v: 7791}
  - {event: Parking Orbit Insertion,      t: 710.1, h: 188285, range: 2711143, v: 7793}

# Tables 5.3 and 5.4: lost work per Saturn V stage from eq 81 on published
# stage data (Table 5.3: the stage data of Table 5.1; Table 5.4: the flight
# events of Table 5.2).
#   eq 81: LW = (H + Vf^2/2) dm - m_i (Vf^2 - Vi^2)/2 - (m_i - dm/2) g0 (hf - hi),
#   H = C^2/2, C = Isp g0, g0 = 9.81.
lost_work_eq81:
  table_5_3:
    - {H: 4417670.1, Vi: 0,         Vf: 2681.6667, dm: 2147272,   m_i: 2887051, hi: 0,      hf: 61000,  LW: 5.741e12}
    - {H: 9874256.9, Vi: 2681.6667, Vf: 6838.0556, dm: 444182,    m_i: 604221,  hi: 61000,  hf: 184000, LW: 2.356e12}
    - {H: 9874256.9, Vi: 6838.0556, Vf: 6838.0556, dm: 33045.078, m_i: 120124,  hi: 184000, hf: 185000, LW: 1.098e12}
    - {total_LW: 9.194e12}
  table_5_4:
    - {H: 4417670.1, Vi: 0,       Vf: 2761.21, dm: 2147272,   m_i: 2887051, hi: 0,      hf: 67629,  LW: 5.463e12}
    - {H: 9874256.9, Vi: 2761.21, Vf: 6936.24, dm: 444182,    m_i: 604221,  hi: 67629,  hf: 185932, LW: 2.396e12}
    - {H: 9874256.9, Vi: 6936.24, Vf: 7791.42, dm: 33045.078, m_i: 120124,  hi: 185932, hf: 188353, LW: 5.704e11}
    - {total_LW: 8.429e12}

# Table 5.5: the thesis's own simulated Apollo 11 per stage (its trajectory
# code; lost work summed along the trajectory, not from eq 81). Its stage 3
# starts at stage 2's end mass (no S-II inert mass dropped) and is the
# impulsive circularisation; its stage 2 burns 15.3 t more than the S-II's
# 444182 kg of Table 5.1.
apollo11_simulated_thesis:
  - {stage: 1, Vi: 0,       Vf: 2894.61,   dm: 2145517,   m_i: 2887051,   hi: 0,         hf: 98176.71,  LW: 5.907e12}
  - {stage: 2, Vi: 2894.61, Vf: 6501.71,   dm: 459504.78, m_i: 603367.46, hi: 98176.71,  hf: 189994.39, LW: 2.937e12}
  - {stage: 3, Vi: 6501.71, Vf: 7786.2612, dm: 65634.131, m_i: 143862.68, hi: 189994.39, hf: 190000.27, LW: 1.318e12}

# Section 5.2.3 and Figure 5.16 (Delta II, the Table 5.6 vehicle): "only 8.2 %
# of the mass of the Delta vehicle is structural", propellant "nearly 91 %".
delta_ii_reported: {structural_fraction: 0.082, propellant_fraction: 0.91}

# Section 5.2.3 and Figure 5.17 (the rocket/air-breathing combined cycle, the
# Table 5.7 vehicle): 40 % structural, propellant "nearly 60 %".
rabcc_reported: {structural_fraction: 0.40, propellant_fraction: 0.60}
