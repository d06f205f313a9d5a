# field: wing.typical_section.mu
# Invalid: a negative mass ratio (from pipelines/hodges_pierce.yaml, one edit).
# Hodges & Pierce typical section (Introduction to Structural Dynamics and Aeroelasticity,
# section 5.4): a = -1/5, x_theta = 1/10, mu = 20, r^2 = 6/25, sigma = 2/5, R.T. Jones' C(k).
# Speeds are in units of b*omega_theta (b = 1 m, omega_theta = 1 rad/s, rho = 1 kg/m^3).
# Published: V_F/(b w_theta) = 2.170, w_F/w_theta = 0.6443; divergence sqrt(8).
name: hodges_pierce
description: Hodges & Pierce typical section, p-k with R.T. Jones' C(k)
wing:
  typical_section: {a: -0.2, x_theta: 0.1, mu: -20.0, r2: 0.24, sigma: 0.4, semi_chord: 1.0, omega_theta: 1.0}
modes: {bending: 1, torsion: 1}
aero:
  - name: theodorsen_jones
    model: theodorsen
    theodorsen_function: jones
flight:
  density: 1.0
  speeds: {from: 0.05, to: 3.2, count: 316}
