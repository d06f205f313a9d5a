//! Static divergence: the speed where E + ρV²K_s turns singular, inside the speed range (sign
//! change of its determinant) and anywhere (eigenvalues of E⁻¹K_s).

use super::error::FlutterError;
use super::linalg;
use super::system::System;
use crate::physics::aero::Aerodynamics;

impl<A: Aerodynamics> System<'_, A> {
    // det(E + ρV²s(V)K_s): zero at static divergence (s ≡ 1 unless compressible).
    pub(super) fn static_det(&self, v: f64, ks: &[f64]) -> f64 {
        let e = &self.modal.stiffness.data;
        let s = self.rho * v * v * self.aero.static_scale(v);
        let m: linalg::Scratch<f64> = e.iter().zip(ks).map(|(a, b)| a + s * b).collect();
        linalg::det_real(&m, self.n)
    }
}

// First sign change of det(E + ρV²K_s) over the speeds, refined by bisection.
pub(super) fn sweep_divergence<A: Aerodynamics>(
    sys: &System<A>,
    speeds: &[f64],
    ks: &[f64],
) -> Option<f64> {
    let mut prev = sys.static_det(speeds[0], ks);
    for w in speeds.windows(2) {
        let d = sys.static_det(w[1], ks);
        if prev.signum() != d.signum() || d == 0.0 {
            let (mut a, mut b) = (w[0], w[1]);
            let fa = prev;
            for _ in 0..200 {
                let m = 0.5 * (a + b);
                let fm = sys.static_det(m, ks);
                if fm.signum() == fa.signum() && fm != 0.0 {
                    a = m;
                } else {
                    b = m;
                }
                if b - a <= sys.settings.refine_tolerance * b {
                    break;
                }
            }
            return Some(0.5 * (a + b));
        }
        prev = d;
    }
    None
}

// Lowest V with E + ρV²s(V)K_s singular: μ eigenvalue of E⁻¹K_s, real and negative,
// V0 = √(−1/(ρμ)), V from V0 by the model's s(V).
pub(super) fn static_divergence<A: Aerodynamics>(
    sys: &System<A>,
    ks: &[f64],
) -> Result<Option<f64>, FlutterError> {
    let n = sys.n;
    let mut x = ks.to_vec();
    if !linalg::solve_real(&sys.modal.stiffness.data, n, &mut x, n) {
        return Ok(None);
    }
    let m = faer::Mat::from_fn(n, n, |i, j| x[i * n + j]);
    let mu = m.eigenvalues().map_err(|e| FlutterError::Eigen {
        speed: 0.0,
        reason: format!("divergence eigenvalues: {e:?}"),
    })?;
    Ok(mu
        .iter()
        .filter(|z| z.im.abs() <= 1e-9 * z.norm() && z.re < 0.0)
        .map(|z| (-1.0 / (sys.rho * z.re)).sqrt())
        .min_by(f64::total_cmp)
        .map(|v0| sys.aero.static_speed(v0)))
}
