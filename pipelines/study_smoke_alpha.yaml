# A four-case study with the real OpenFOAM on the smoke mesh of span_extension_smoke.yaml:
# the same extension (1.5 -> 1.5125 m) in 0.02 s and in 0.04 s, at -2 and at +2 degrees. The
# angle pitches the wing, so each angle has its own mesh and steady initialisation, shared by
# its two durations: two stores in runs/study_smoke_alpha/shared/ run side by side on 2 cores,
# then the four morphs (and settles), two at a time. The cases that differ only in the angle
# give the slope dCL/dalpha of a pair of real CFD runs about alpha = 0 beside each angle's own
# CL/alpha: for the symmetric NACA 0012, CL(-alpha) = -CL(alpha), so the two agree up to the
# asymmetry of the two separately snapped (mirror-image) meshes. Also the study of
# benches/study.sh whose wall time is bound by its work over the cores rather than by its
# longest chain.
name: study_smoke_alpha
description: Smoke study of the morph duration and angle of attack (coarse mesh, real OpenFOAM, a shared mesh and init per angle, alpha pairs)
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
  morph: {final_semi_span: 1.5125, duration: 0.02, settle: 0.02}
  flow: {speed: 20.0, density: 1.225, viscosity: 1.5e-5}
  mesh: {preset: smoke, surface_level: 4}   # level 4 resolves the 72 mm thick section
  solver: {init_iterations: 30, time_step: 0.001, write_interval: 0.01}
  slopes: {window: 0.004, evaluate_every: 0.005}
study:
  vary:
    cfd.morph.duration: [0.02, 0.04]   # s
    cfd.wing.alpha_deg: [-2.0, 2.0]    # degrees
  combine: product
  slope_from_alpha_pairs: true
