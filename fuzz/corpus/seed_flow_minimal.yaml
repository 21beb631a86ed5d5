name: x
vehicle: {payload_kg: 1, stages: [{name: a, fueled_mass_kg: 2, empty_mass_kg: 1, engine: {type: rocket, isp_s: 300, thrust_n: 10}}], phases: [{name: p, burn: [a]}], circularisation_stage: a}
target: {orbital_altitude_m: 200000}
guidance: {launch_angle_deg: 90}
aerodynamics: {wing_area_m2: 0, cross_section_m2: 1}
