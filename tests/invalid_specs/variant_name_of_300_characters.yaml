# field: aero[0].name
# Invalid: a variant name too long for a file name (from pipelines/wright_cooper.yaml, one edit).
# Wright & Cooper's flexible wing (Introduction to Aircraft Aeroelasticity and Loads, ch. 11):
# s = 7.5 m, c = 2 m, x_f = 0.48c, m = 100 kg/m^2, EI = 2e7, GJ = 2e6, M_thetadot = -1.2,
# quasi-steady strip theory with the book's two assumed modes (y/s)^2 and y/s.
name: wright_cooper
description: Wright & Cooper flexible wing, quasi-steady strip theory, 1+1 polynomial modes
wing:
  uniform:
    semi_span: 7.5
    chord: 2.0
    elastic_axis: 0.48
    mass_per_area: 100.0     # kg/m^2, uniform over the chord
    ei: 2.0e7
    gj: 2.0e6
modes: {bending: 1, torsion: 1, shapes: polynomial}
aero:
  - name: qqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqqq
    model: quasi_steady
    m_thetadot: -1.2
flight:
  density: 1.225
  speeds: {from: 5.0, to: 250.0, count: 491}
