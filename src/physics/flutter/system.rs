//! One morph state's aeroelastic system: the structure, the aerodynamic model and the density,
//! and the scratch matrices M, C(V, k), K(V, k), Z(p) the root finders share.

use faer::c64;

use super::settings::SolverSettings;
use crate::physics::aero::Aerodynamics;
use crate::physics::structure::ModalModel;

/// Scratch space of one state's solution: M = A + ρM_a (set once), C = D + ρB_a and
/// K = E + ρK_a (rebuilt per (V, k)), Z(p) = p²M + pC + K and Z'(p) = 2pM + C, a vector u,
/// and the aerodynamic operators of the last speed built.
pub(super) struct Work<A: Aerodynamics> {
    pub m: Vec<f64>,
    pub c: Vec<c64>,
    pub k: Vec<c64>,
    pub z: Vec<c64>,
    pub dz: Vec<c64>,
    pub u: Vec<c64>,
    // The speed whose aerodynamic operators `at_speed` holds (NaN: none yet).
    speed: f64,
    at_speed: A::AtSpeed,
}

/// A morph state's aeroelastic system at one density.
pub(super) struct System<'a, A: Aerodynamics> {
    pub modal: &'a ModalModel,
    pub aero: &'a A,
    pub rho: f64,
    pub n: usize,
    /// Semi-chord b of the reduced frequency k = Im(p)·b/V.
    pub b: f64,
    pub settings: SolverSettings,
}

impl<'a, A: Aerodynamics> System<'a, A> {
    /// The system of one state at density ρ.
    pub(super) fn new(
        modal: &'a ModalModel,
        aero: &'a A,
        rho: f64,
        settings: SolverSettings,
    ) -> Self {
        Self {
            modal,
            aero,
            rho,
            n: modal.n(),
            b: aero.semichord(),
            settings,
        }
    }

    // Scratch space; the mass A + ρM_a is constant per state and set here once.
    pub(super) fn work(&self) -> Work<A> {
        let n2 = self.n * self.n;
        let mut m = self.modal.mass.data.clone();
        self.aero.add_mass(self.rho, &mut m);
        Work {
            m,
            c: vec![c64::new(0.0, 0.0); n2],
            k: vec![c64::new(0.0, 0.0); n2],
            z: vec![c64::new(0.0, 0.0); n2],
            dz: vec![c64::new(0.0, 0.0); n2],
            u: vec![c64::new(0.0, 0.0); self.n],
            speed: f64::NAN,
            at_speed: A::AtSpeed::default(),
        }
    }

    // C = D + ρB_a, K = E + ρK_a at (V, k); M = A + ρM_a is set once by `work`, the
    // speed's operators once per speed.
    pub(super) fn build(&self, v: f64, k: f64, w: &mut Work<A>) {
        if w.speed != v {
            self.aero.speed_operators(self.rho, v, &mut w.at_speed);
            w.speed = v;
        }
        for (z, &d) in w.c.iter_mut().zip(&self.modal.damping.data) {
            *z = c64::new(d, 0.0);
        }
        for (z, &e) in w.k.iter_mut().zip(&self.modal.stiffness.data) {
            *z = c64::new(e, 0.0);
        }
        self.aero.add_at_k(&w.at_speed, k, &mut w.c, &mut w.k);
    }

    // k = |Im p| b/V (0 for a real root).
    pub(super) fn k_of(&self, p: c64, v: f64) -> f64 {
        if p.im * p.im <= 1e-24 * p.norm_sqr() {
            0.0
        } else {
            p.im.abs() * self.b / v
        }
    }

    // |a − b| ≤ tol·(max(|a|, |b|) + 10⁻⁶): two k iterates agree.
    pub(super) fn k_close(&self, a: f64, b: f64) -> bool {
        (a - b).abs() <= self.settings.k_tolerance * (a.abs().max(b.abs()) + 1e-6)
    }

    // Z = p²M + pC + K and Z' = 2pM + C from the built matrices.
    pub(super) fn fill_z(&self, p: c64, w: &mut Work<A>) {
        let p2 = p * p;
        for i in 0..w.m.len() {
            let (m, c) = (w.m[i], w.c[i]);
            w.z[i] = p2 * m + p * c + w.k[i];
            w.dz[i] = 2.0 * p * m + c;
        }
    }
}
