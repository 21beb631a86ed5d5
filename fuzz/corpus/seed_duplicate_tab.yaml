name: x
name: y
target:
	orbital_altitude_m: 1
