description: |
  text
  more
name: "esc \u00e9 \x41"
launch: {altitude_m: .nan, speed_m_s: 1e999}
