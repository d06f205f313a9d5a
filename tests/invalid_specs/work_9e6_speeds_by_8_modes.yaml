# field: flight.speeds
# Invalid: 9 million speeds × 8 modes × 50 iterations (from pipelines/goland.yaml, one edit).
# Goland wing (Goland & Luke 1948): the classic flutter benchmark of a uniform cantilever.
# Published: 137.2 m/s and 70.7 rad/s; strip theory with Theodorsen aerodynamics converges
# near 136.9-137.0 m/s and 70.0 rad/s. First bending and torsion: 7.66 Hz and 15.24 Hz.
name: goland
description: Goland wing, Theodorsen strip theory
wing:
  uniform:
    semi_span: 6.096         # m
    chord: 1.8288            # m
    elastic_axis: 0.33       # x_f / c
    mass_per_length: 35.71   # kg/m
    centre_of_mass: 0.43     # x_cg / c
    pitch_inertia: 8.64      # kg m, about the elastic axis, per unit span
    ei: 9.77e6               # N m^2
    gj: 0.987e6              # N m^2
modes: {bending: 4, torsion: 4, shapes: beam}
aero:
  - name: theodorsen
    model: theodorsen
flight:
  density: 1.225
  speeds: {from: 20.0, to: 200.0, count: 9000000}
