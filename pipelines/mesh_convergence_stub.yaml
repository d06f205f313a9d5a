# A mesh study on the `stub` backend (CI, no OpenFOAM): pipelines/mesh_convergence.yaml over
# cfd.mesh.refinement 1, 2, 3, the full chain (morph and settle), so that mesh_convergence.csv
# has the steady state and the end of the morph. The stub has no mesh: it models a
# second-order discretisation error, lift x (1 - 0.05 (1 - f^-2)) with f = sqrt(2)^(L - 1),
# and takes the estimated cells of the unrefined mesh times f^3 as the cell count, so the
# observed order is 2 and the extrapolated lift 0.95 of the unrefined one (about 2 s).
#
#   pipeline run pipelines/mesh_convergence_stub.yaml
name: mesh_convergence_stub
description: Mesh convergence of the span extension on the stub backend (modelled second-order error)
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
  speeds: {from: 5.0, to: 800.0, count: 400}
cfd:
  backend: stub
  wing: {naca: "0012", chord: 0.6, semi_span: 1.5, alpha_deg: 4.0}
  morph: {final_semi_span: 2.0, duration: 0.8, settle: 2.2}
  flow: {speed: 20.0, density: 1.225, viscosity: 1.5e-5}
  mesh: {preset: workstation}
  solver: {init_iterations: 200, time_step: 0.001, write_interval: 0.1}
  slopes: {window: 0.02, evaluate_every: 0.05}
study:
  vary:
    cfd.mesh.refinement: [1, 2, 3]
