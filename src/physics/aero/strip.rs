//! Strip theory: quasi-steady (Wright & Cooper ch. 11) or Theodorsen unsteady loads on every
//! strip, integrated over the span with the modal model's integrals of the assumed modes.
//!
//! Both are written as generalised forces Q = −ρ(M_a q̈ + B_a q̇ + K_a q) with constant matrices
//! per state ([`StripTheory`]), scaled per speed ([`SpeedOperators`]) and multiplied per
//! reduced frequency by C(k).
//!
//! p-k form with complex aerodynamics: the circulatory downwash w = ḣ + Vθ + b(½−a)θ̇ is taken
//! with the root p (w̄ = p h̄ + Vθ̄ + b(½−a)p θ̄) and multiplied by the complex C(k), so that
//! K_a = V² C(k) b R_Ψ, B_a = V(B_nc + C(k) b S_w), M_a = M_nc (Theodorsen) and
//! K_a = V² b R_Ψ, B_a = V(b R_Φ + B_qs), M_a = 0 (quasi-steady). At Re p = 0 this is exactly
//! Theodorsen's harmonic load; unlike the real (Hassig) form it has no G(k)/k term, so it stays
//! continuous as k → 0 (C → 1) and heavily damped roots keep a consistent k.

use faer::c64;
use serde::Serialize;

use super::aerodynamics::{Aerodynamics, BuildAerodynamics};
use super::error::AeroError;
use super::lift_slope::LiftSlope;
use super::theodorsen::TheodorsenFunction;
use crate::physics::structure::{Matrix, ModalModel};

/// Aerodynamic model of the strips.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum AeroModel {
    /// Wright & Cooper quasi-steady: dL = ½ρV²c a_W(θ + ḣ/V), dM = ½ρV²c²[e a_W(θ + ḣ/V) + M_θ̇ θ̇c/(4V)].
    QuasiSteady {
        /// Unsteady pitch-damping derivative M_θ̇ (Wright & Cooper: −1.2).
        m_theta_dot: f64,
    },
    /// Theodorsen strip theory (circulatory part scaled by a_W/2π).
    Theodorsen {
        /// Exact C(k) or Jones' approximation.
        function: TheodorsenFunction,
    },
}

/// Aerodynamic settings of one morph state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AeroSettings {
    /// Quasi-steady or Theodorsen.
    pub model: AeroModel,
    /// Lift-curve slope.
    pub lift_slope: LiftSlope,
    /// Time of the morph state, s (for a time table).
    pub time: Option<f64>,
}

/// ρ-scaled aerodynamic damping and stiffness at one speed, split by their dependence on
/// C(k): ρB_a = `damping` + C(k)·`damping_circ`, ρK_a = C(k)·`stiffness_circ` (row-major n × n).
#[derive(Debug, Clone, Default)]
pub struct SpeedOperators {
    /// The part of ρB_a without C(k) (apparent damping or quasi-steady pitch damping).
    pub damping: Vec<f64>,
    /// The part of ρB_a multiplied by C(k) (circulatory, from the downwash rate).
    pub damping_circ: Vec<f64>,
    /// ρK_a per C(k) (circulatory, from the pitch angle).
    pub stiffness_circ: Vec<f64>,
}

impl SpeedOperators {
    /// c += ρB_a, kk += ρK_a with C(k) = `ck`.
    pub fn add(&self, ck: c64, c: &mut [c64], kk: &mut [c64]) {
        let damping = self.damping.iter().zip(&self.damping_circ);
        for (ci, (&d, &dc)) in c.iter_mut().zip(damping) {
            *ci += c64::new(d + ck.re * dc, ck.im * dc);
        }
        for (ki, &kc) in kk.iter_mut().zip(&self.stiffness_circ) {
            *ki += ck * kc;
        }
    }
}

/// The strip-theory model of one state: constant operator matrices per unit density, scaled
/// per speed and multiplied by C(k) per reduced frequency (see the module documentation).
#[derive(Debug, Clone)]
pub struct StripTheory {
    /// The model.
    pub model: AeroModel,
    /// Lift-curve slope used.
    pub lift_slope: f64,
    /// Semi-chord b, m.
    pub b: f64,
    /// Apparent mass M_nc = πb²(I_hh − ba(I_ha + I_ah) + b²(1/8 + a²) I_aa).
    pub m_nc: Matrix,
    /// Apparent damping per V: πb²(I_ha + b(½ − a) I_aa).
    pub b_nc: Matrix,
    /// R_Φ = a_W (I_hh − b(a + ½) I_ah): circulatory load from plunge rate.
    pub r_phi: Matrix,
    /// R_Ψ = a_W (I_ha − b(a + ½) I_aa): circulatory load from pitch.
    pub r_psi: Matrix,
    /// S_w = R_Φ + b(½ − a) R_Ψ (Theodorsen: ¾-chord downwash) or R_Φ (quasi-steady).
    pub s_w: Matrix,
    /// Quasi-steady pitch damping per V: −c³ M_θ̇/8 · I_aa.
    pub b_qs: Matrix,
}

impl StripTheory {
    /// The operators of a modal model: M_nc, B_nc, R_Φ, R_Ψ, S_w, B_qs from its spanwise
    /// integrals I_hh, I_ha, I_aa (see the fields).
    pub fn new(modal: &ModalModel, settings: &AeroSettings) -> Result<Self, AeroError> {
        let a_w = settings
            .lift_slope
            .resolve(modal.semi_span, modal.chord, settings.time)?;
        let b = modal.semichord();
        let a = modal.ea_position();
        let i_ah = modal.i_ha.transpose();
        let pi = std::f64::consts::PI;
        let m_nc = modal
            .i_hh
            .add_scaled(-b * a, &modal.i_ha)
            .add_scaled(-b * a, &i_ah)
            .add_scaled(b * b * (0.125 + a * a), &modal.i_aa)
            .scaled(pi * b * b);
        let b_nc = modal
            .i_ha
            .add_scaled(b * (0.5 - a), &modal.i_aa)
            .scaled(pi * b * b);
        let r_phi = modal.i_hh.add_scaled(-b * (a + 0.5), &i_ah).scaled(a_w);
        let r_psi = modal
            .i_ha
            .add_scaled(-b * (a + 0.5), &modal.i_aa)
            .scaled(a_w);
        let (s_w, b_qs) = match settings.model {
            AeroModel::QuasiSteady { m_theta_dot } => (
                r_phi.clone(),
                modal.i_aa.scaled(-modal.chord.powi(3) * m_theta_dot / 8.0),
            ),
            AeroModel::Theodorsen { .. } => (
                r_phi.add_scaled(b * (0.5 - a), &r_psi),
                Matrix::zeros(modal.n()),
            ),
        };
        Ok(Self {
            model: settings.model,
            lift_slope: a_w,
            b,
            m_nc,
            b_nc,
            r_phi,
            r_psi,
            s_w,
            b_qs,
        })
    }

    /// C(k) of the model (1 for quasi-steady).
    pub fn theodorsen(&self, k: f64) -> c64 {
        match self.model {
            AeroModel::QuasiSteady { .. } => c64::new(1.0, 0.0),
            AeroModel::Theodorsen { function } => function.eval(k),
        }
    }
}

impl Aerodynamics for StripTheory {
    type AtSpeed = SpeedOperators;

    // b = c/2 of the modal model.
    fn semichord(&self) -> f64 {
        self.b
    }

    // a_W resolved for this state.
    fn lift_slope(&self) -> f64 {
        self.lift_slope
    }

    // Theodorsen's loads depend on k through C(k); quasi-steady ones do not.
    fn depends_on_k(&self) -> bool {
        matches!(self.model, AeroModel::Theodorsen { .. })
    }

    // m += ρM_nc (Theodorsen); quasi-steady has no apparent mass.
    fn add_mass(&self, rho: f64, m: &mut [f64]) {
        if let AeroModel::Theodorsen { .. } = self.model {
            for (mi, a) in m.iter_mut().zip(&self.m_nc.data) {
                *mi += rho * a;
            }
        }
    }

    // ρB_a = ρV(B_nc + C b S_w), ρK_a = C ρV² b R_Ψ (Theodorsen);
    // ρB_a = ρV(b R_Φ + B_qs), ρK_a = ρV² b R_Ψ (quasi-steady, C ≡ 1), split by C.
    fn speed_operators(&self, rho: f64, v: f64, out: &mut SpeedOperators) {
        let b = self.b;
        let (real, circ) = match self.model {
            AeroModel::QuasiSteady { .. } => (&self.b_qs, &self.r_phi),
            AeroModel::Theodorsen { .. } => (&self.b_nc, &self.s_w),
        };
        let scaled = |m: &Matrix, s: f64, out: &mut Vec<f64>| {
            out.clear();
            out.extend(m.data.iter().map(|x| s * x));
        };
        scaled(real, rho * v, &mut out.damping);
        scaled(circ, rho * v * b, &mut out.damping_circ);
        scaled(&self.r_psi, rho * v * v * b, &mut out.stiffness_circ);
    }

    // ρB_a = damping + C(k)·damping_circ, ρK_a = C(k)·stiffness_circ.
    fn add_at_k(&self, at: &SpeedOperators, k: f64, c: &mut [c64], kk: &mut [c64]) {
        at.add(self.theodorsen(k), c, kk);
    }

    // K_s = b R_Ψ (k = 0, C = 1), the same for both models.
    fn static_stiffness(&self) -> Matrix {
        self.r_psi.scaled(self.b)
    }
}

impl BuildAerodynamics for AeroSettings {
    type Model = StripTheory;

    // The strip-theory operators of the modal model.
    fn build(&self, modal: &ModalModel) -> Result<StripTheory, AeroError> {
        StripTheory::new(modal, self)
    }
}
