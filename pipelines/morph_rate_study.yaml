# The paper's case (span_extension.yaml) as a study of the morph's motion: the same extension
# 1.5 -> 2.0 m in 0.4, 0.8 and 1.6 s, with the paper's constant tip speed and with a
# minimum-jerk profile (S(t) = S0 + (S1 - S0)(10 tau^3 - 15 tau^4 + 6 tau^5), zero tip speed
# and acceleration at both ends). The mesh and the steady initialisation do not depend on the
# morph, so all six cases share them; each settle ends when the lift has settled.
# Each case runs serial (cfd.parallel.np 1), two cases at a time on a 2-core workstation: no MPI
# ranks compete for a core (on a loaded machine two 2-rank cases took 7.7 s per step instead of
# 0.18). Measured on a 2-core workstation (v1912, 2026-12-22): 23 minutes (mesh + init 35 s;
# 2 x (400 + 800 + 1600) morph steps at about 0.34 s/step serial, two at a time; settles
# 0.5-2 min each). Findings in the README, "Morph rate and profile".
# The paper's section 5: a 0.6 m chord NACA 0012 wing extends its semi-span from 1.5 m to
# 2.0 m in 0.8 s (tip rigid at constant speed, the rest of the wing stretching), then the flow
# settles for 2.2 s with the mesh held. OpenFOAM: snappyHexMesh, simpleFoam (Spalart-Allmaras,
# far-field nuTilda = 5 nu), pimpleFoam in PISO mode on a moving mesh (velocityLaplacian,
# quadratic inverseDistance diffusivity), then pimpleFoam with the mesh held.
#
# The paper gives neither the flow speed nor the angle of attack: 20 m/s and 4 degrees are
# this project's choice (sea-level air). The structural model is the paper's Table 1
# telescopic box beam on the CFD wing's planform (chord 0.6 m, baseline semi-span 1.5 m);
# p(t) = S(t)/S0 - 1 drives its three sections during the morph.
#
# Workstation mesh: about 40k cells (40 183).
# Quick start without OpenFOAM: pipeline run pipelines/span_extension.yaml --aero canned
name: morph_rate_study
description: Morph duration and profile study of the paper case (1.5 -> 2.0 m in 0.4, 0.8, 1.6 s; constant and minimum-jerk tip motion)
wing:
  telescopic:
    semi_span: 1.5           # m, structural baseline semi-span (= the CFD wing's S0)
    chord: 0.6               # m
    elastic_axis: 0.25       # x_f / c
    mass_per_length: 17.65   # kg/m, Table 1
    mass_fractions: {outer: 0.5, inner: 0.5}
    box: {breadth: 0.200, depth: 0.030, thickness: 0.0038, youngs_modulus: 200.0e9, shear_modulus: 5.0e9}
    ei: 80000.0
    gj: 6570.8
modes: {bending: 1, torsion: 1, shapes: polynomial}
aero:
  - name: quasi_steady       # the paper's thin-airfoil model, with the slope replaced by CFD's
    model: quasi_steady
    m_thetadot: -1.2
    # The CFD slope is measured at 20 m/s (Mach 0.06) and applied unchanged at the flutter
    # speeds found (about 90-175 m/s, Mach 0.26-0.51): incompressible on purpose, so the
    # result compares with the paper's; the run warns where a flutter speed exceeds Mach 0.3.
    # `prandtl_glauert` would scale the slope by 1/sqrt(1 - M^2) at each speed.
    compressibility: none
flight:
  density: 1.225
  speeds: {from: 5.0, to: 800.0, count: 800}
cfd:
  backend: openfoam          # openfoam | canned | stub; `--aero` overrides
  wing: {naca: "0012", chord: 0.6, semi_span: 1.5, alpha_deg: 4.0}
  morph: {final_semi_span: 2.0, duration: 0.8, settle: {max: 2.2, until: {lift_change: 1.0e-3, over: 0.2}}}
  flow: {speed: 20.0, density: 1.225, viscosity: 1.5e-5}
  mesh: {preset: workstation}
  solver: {init_iterations: 200, time_step: 0.001, write_interval: 0.1}
  slopes: {window: 0.02, evaluate_every: 0.05}
  parallel: {np: 1}
study:
  vary:
    cfd.morph.duration: [0.4, 0.8, 1.6]            # s
    cfd.morph.profile: [constant, minimum_jerk]
