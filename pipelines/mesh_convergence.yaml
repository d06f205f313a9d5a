# Mesh convergence of the paper's case (pipelines/span_extension.yaml): the steady state at
# t = 0 on four systematically refined meshes, cfd.mesh.refinement 1, 2, 3 and 4 (every cell
# dimension divided by sqrt(2) per level: background, surface, transition bands and prism
# layers together; level 1 is the workstation mesh): 40 183, 103 230, 305 786 and 866 832
# cells, 25 minutes on 2 cores (measured 2026-12-22). The steady lift is enough for the slope
# a = C_L/alpha at t = 0, so the cases stop after the steady initialisation (cfd.run: steady).
# The study writes results/mesh_convergence.csv from the three finest levels: the observed
# order, the Richardson-extrapolated C_L and slope and the grid convergence index (Celik et
# al. 2008). Results, and why level 2 does not belong to the family (its edge refinement did
# not take hold), in the README, "Mesh convergence".
#
#   pipeline run pipelines/mesh_convergence.yaml
name: mesh_convergence
description: The paper's case at four systematic mesh refinements, steady state at t = 0; grid convergence index of C_L and the slope from the three finest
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
    compressibility: none
flight:
  density: 1.225
  speeds: {from: 5.0, to: 800.0, count: 800}
cfd:
  backend: openfoam
  run: steady                # mesh + steady initialisation only
  wing: {naca: "0012", chord: 0.6, semi_span: 1.5, alpha_deg: 4.0}
  morph: {final_semi_span: 2.0, duration: 0.8, settle: 2.2}   # sizes the domain as in the paper case
  flow: {speed: 20.0, density: 1.225, viscosity: 1.5e-5}
  mesh: {preset: workstation}
  solver: {init_iterations: 200, time_step: 0.001, write_interval: 0.1}   # C_L settles to 1e-4 in ~100
  parallel: {np: 2}
  slopes: {window: 0.02, evaluate_every: 0.05}
study:
  vary:
    cfd.mesh.refinement: [1, 2, 3, 4]
