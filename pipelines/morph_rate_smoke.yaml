# A reduced morph_rate_study.yaml on the smoke mesh of span_extension_smoke.yaml (about 13k
# cells): the semi-span 1.5 -> 1.75 m in 0.2 s and in 0.4 s (mean tip speed 1.25 and 0.625 m/s,
# the paper's), with the paper's constant tip speed and with a minimum-jerk profile; one shared
# mesh and init (100 SIMPLE iterations), each settle ended when the lift has settled. Coarse:
# for the trends of lift transient and flutter speed against morph rate and profile, not for
# numbers to quote.
name: morph_rate_smoke
description: Morph duration and profile study on the smoke mesh (1.5 -> 1.75 m in 0.2 and 0.4 s; constant and minimum-jerk tip motion)
wing:
  telescopic:
    semi_span: 1.5
    chord: 0.6
    elastic_axis: 0.25
    mass_per_length: 17.65
    mass_fractions: {outer: 0.5, inner: 0.5}
    box: {breadth: 0.200, depth: 0.030, thickness: 0.0038, youngs_modulus: 200.0e9, shear_modulus: 5.0e9}
    ei: 80000.0
    gj: 6570.8
modes: {bending: 1, torsion: 1, shapes: polynomial}
aero:
  - name: quasi_steady
    model: quasi_steady
    m_thetadot: -1.2
    # The CFD slope is measured at 20 m/s (Mach 0.06) and applied unchanged at the flutter
    # speeds found (about 90-175 m/s, Mach 0.26-0.51): incompressible on purpose, so the
    # result compares with the paper's; the run warns where a flutter speed exceeds Mach 0.3.
    # `prandtl_glauert` would scale the slope by 1/sqrt(1 - M^2) at each speed.
    compressibility: none
flight:
  density: 1.225
  speeds: {from: 5.0, to: 800.0, count: 400}
cfd:
  backend: openfoam
  wing: {naca: "0012", chord: 0.6, semi_span: 1.5, alpha_deg: 4.0, chord_panels: 30, span_panels: 10}
  morph: {final_semi_span: 1.75, duration: 0.4, settle: {max: 0.4, until: {lift_change: 1.0e-3, over: 0.05}}}
  flow: {speed: 20.0, density: 1.225, viscosity: 1.5e-5}
  mesh: {preset: smoke, surface_level: 4}   # level 4 resolves the 72 mm thick section
  solver: {init_iterations: 100, time_step: 0.001, write_interval: 0.1}
  slopes: {window: 0.01, evaluate_every: 0.025}
study:
  vary:
    cfd.morph.duration: [0.2, 0.4]                 # s
    cfd.morph.profile: [constant, minimum_jerk]
