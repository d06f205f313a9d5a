//! Lift, C_L(t) and the lift-curve slope a(t) from a stitched force history.
//!
//! * lift L = F·ê along the configured lift direction ê (default (0, 0, 1));
//! * C_L(t) = L / (q A(t)) with q = ½ρU² and the **instantaneous** planform area
//!   A(t) = S(t)·c̄ of the modelled semi-wing from [`MorphSchedule`] (OpenFOAM's forceCoeffs
//!   divides by a fixed Aref, which is wrong while the span grows);
//! * smoothing: a centred moving average over a window of `window_s` seconds that never
//!   crosses the impulsive morph start (t = 0) or stop (t = T): near those instants (and the
//!   ends of the data) the window shrinks symmetrically, so it stays centred (a linear trend
//!   is preserved exactly on uniform steps) and the jump is not smeared into either phase;
//! * resampling: linear interpolation of the smoothed C_L onto the evaluation times (no
//!   extrapolation: times outside the data are an error);
//! * slope: from one run of a symmetric section a = C_L/α (α in radians; C_L(0) = 0 by
//!   symmetry), or from a pair of runs a = ΔC_L/Δα.
//!
//! The rows produced are those of `forces.csv` ([`ForceRow`]) and `slopes.csv` ([`SlopeRow`]),
//! written by the `slopes` stage through [`crate::results`].

use serde::Serialize;

use crate::cfd::forces::{History, SteadyForce};
use crate::physics::morph::{MorphSchedule, Phase};
use crate::results::{ForceRow, SlopeRow};

/// Errors of the derivations.
#[derive(Debug, thiserror::Error)]
pub enum SlopeError {
    /// The force history lacks a column.
    #[error("force history has no column `{0}` (read it with the total force)")]
    MissingColumn(String),
    /// An input value is out of its physical range.
    #[error("invalid {what}: {value} ({expected})")]
    BadInput {
        what: &'static str,
        value: f64,
        expected: &'static str,
    },
    /// An evaluation time outside the force history.
    #[error(
        "evaluation time {t} s is outside the force history [{first}, {last}] s; expected times inside it (no extrapolation)"
    )]
    OutOfRange { t: f64, first: f64, last: f64 },
    /// The history has no rows.
    #[error("force history is empty")]
    Empty,
}

/// Where the slopes are evaluated.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EvalTimes {
    /// Every `step` seconds from the first to the last force time (both included when they fall
    /// on the grid).
    Every(f64),
    /// At these times, s.
    At(Vec<f64>),
}

/// Inputs of the derivations (the lead maps the YAML spec onto this).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SlopeConfig {
    /// Air density ρ, kg/m³.
    pub rho: f64,
    /// Free-stream speed U, m/s.
    pub speed: f64,
    /// Mean chord c̄, m (A(t) = S(t)·c̄).
    pub mean_chord: f64,
    /// The morph (span S(t), phase).
    pub schedule: MorphSchedule,
    /// Angle of attack of the run, degrees.
    pub alpha_deg: f64,
    /// Lift direction ê (normalised here), default (0, 0, 1).
    pub lift_direction: [f64; 3],
    /// Moving-average window, s (0 = no smoothing).
    pub window_s: f64,
    /// Evaluation times of the slope.
    pub eval: EvalTimes,
}

/// L = F·ê with ê = d/|d|.
pub fn lift(force: [f64; 3], direction: [f64; 3]) -> f64 {
    let n = norm(direction);
    (force[0] * direction[0] + force[1] * direction[1] + force[2] * direction[2]) / n
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// q = ½ρU², Pa.
pub fn dynamic_pressure(rho: f64, speed: f64) -> f64 {
    0.5 * rho * speed * speed
}

/// C_L = L/(q A).
pub fn lift_coefficient(lift: f64, q: f64, area: f64) -> f64 {
    lift / (q * area)
}

/// a = C_L/α for a symmetric section (C_L = 0 at α = 0), α in radians.
pub fn slope_single(cl: f64, alpha_rad: f64) -> f64 {
    cl / alpha_rad
}

/// a = (C_L2 − C_L1)/(α2 − α1), α in radians.
pub fn slope_pair(cl1: f64, alpha1_rad: f64, cl2: f64, alpha2_rad: f64) -> f64 {
    (cl2 - cl1) / (alpha2_rad - alpha1_rad)
}

/// Centred moving average ȳ_i = mean{y_j : |t_j − t_i| ≤ h_i}, h_i = min(w/2, t_i − t_lo,
/// t_hi − t_i), where [t_lo, t_hi] is the run of samples sharing the phase of sample i (so no
/// window crosses a phase boundary). `t` must be increasing.
pub fn moving_average(t: &[f64], y: &[f64], window: f64, phase: &[Phase]) -> Vec<f64> {
    let n = t.len().min(y.len()).min(phase.len());
    let mut out = Vec::with_capacity(n);
    let mut prefix = Vec::with_capacity(n + 1);
    prefix.push(0.0);
    for &v in &y[..n] {
        prefix.push(prefix.last().copied().unwrap_or(0.0) + v);
    }
    let mut block_start = 0;
    while block_start < n {
        let mut block_end = block_start;
        while block_end + 1 < n && phase[block_end + 1] == phase[block_start] {
            block_end += 1;
        }
        let (t_lo, t_hi) = (t[block_start], t[block_end]);
        let bt = &t[block_start..=block_end];
        for (k, &ti) in bt.iter().enumerate() {
            let i = block_start + k;
            let h = (0.5 * window).min(ti - t_lo).min(t_hi - ti).max(0.0);
            let eps = 1e-9 * h.max(ti.abs()).max(1e-12);
            let lo = block_start + bt.partition_point(|&x| x < ti - h - eps);
            let hi = block_start + bt.partition_point(|&x| x <= ti + h + eps);
            let hi = hi.max(i + 1);
            let lo = lo.min(i);
            out.push((prefix[hi] - prefix[lo]) / (hi - lo) as f64);
        }
        block_start = block_end + 1;
    }
    out
}

/// Linear interpolation y(at) on increasing `t`; times outside [t_0, t_n] are an error.
pub fn resample(t: &[f64], y: &[f64], at: &[f64]) -> Result<Vec<f64>, SlopeError> {
    let (Some(&first), Some(&last)) = (t.first(), t.last()) else {
        return Err(SlopeError::Empty);
    };
    let span = (last - first).abs().max(1.0);
    at.iter()
        .map(|&x| {
            if !(x >= first - 1e-9 * span && x <= last + 1e-9 * span) {
                return Err(SlopeError::OutOfRange { t: x, first, last });
            }
            let k = t.partition_point(|&v| v < x);
            if k == 0 {
                return Ok(y[0]);
            }
            if k >= t.len() {
                return Ok(y[t.len() - 1]);
            }
            let (t0, t1) = (t[k - 1], t[k]);
            let w = if t1 > t0 { (x - t0) / (t1 - t0) } else { 1.0 };
            // y = y0 + (y1 − y0)(x − t0)/(t1 − t0)
            Ok(y[k - 1] + (y[k] - y[k - 1]) * w)
        })
        .collect()
}

fn check(cfg: &SlopeConfig) -> Result<(), SlopeError> {
    let positive = |what, value: f64| {
        if value.is_finite() && value > 0.0 {
            Ok(())
        } else {
            Err(SlopeError::BadInput {
                what,
                value,
                expected: "expected a finite value > 0",
            })
        }
    };
    positive("air density rho (kg/m^3)", cfg.rho)?;
    positive("speed U (m/s)", cfg.speed)?;
    positive("mean chord (m)", cfg.mean_chord)?;
    positive("initial semi-span (m)", cfg.schedule.span0)?;
    positive("morph duration (s)", cfg.schedule.duration)?;
    let n = norm(cfg.lift_direction);
    if !(n.is_finite() && n > 0.0) {
        return Err(SlopeError::BadInput {
            what: "lift direction length",
            value: n,
            expected: "expected a non-zero vector",
        });
    }
    if !(cfg.window_s.is_finite() && cfg.window_s >= 0.0) {
        return Err(SlopeError::BadInput {
            what: "smoothing window (s)",
            value: cfg.window_s,
            expected: "expected a finite value >= 0",
        });
    }
    Ok(())
}

/// Per-row lift and C_L of a history (needs columns `Fx Fy Fz`).
pub fn force_rows(history: &History, cfg: &SlopeConfig) -> Result<Vec<ForceRow>, SlopeError> {
    check(cfg)?;
    let col = |name: &str| {
        history
            .columns
            .iter()
            .position(|c| c == name)
            .ok_or_else(|| SlopeError::MissingColumn(name.into()))
    };
    let (ix, iy, iz) = (col("Fx")?, col("Fy")?, col("Fz")?);
    let q = dynamic_pressure(cfg.rho, cfg.speed);
    Ok((0..history.len())
        .map(|i| {
            let t = history.time[i];
            let r = history.row(i);
            force_row(t, [r[ix], r[iy], r[iz]], cfg, q, cfg.schedule.phase(t))
        })
        .collect())
}

// A row of `forces.csv`: force `f` at time `t`, with lift L = F·ê and C_L = L/(q A(t)).
fn force_row(t: f64, f: [f64; 3], cfg: &SlopeConfig, q: f64, phase: Phase) -> ForceRow {
    let area = cfg.schedule.planform_area(cfg.mean_chord, t);
    let l = lift(f, cfg.lift_direction);
    ForceRow {
        time_s: t,
        span_m: cfg.schedule.span(t),
        area_m2: area,
        fx_n: f[0],
        fy_n: f[1],
        fz_n: f[2],
        lift_n: l,
        cl: lift_coefficient(l, q, area),
        phase,
    }
}

/// The row of `forces.csv` at t = 0 from the converged steady initialisation (phase
/// `initial`; the initial span's area).
pub fn initial_row(steady: &SteadyForce, cfg: &SlopeConfig) -> Result<ForceRow, SlopeError> {
    check(cfg)?;
    let q = dynamic_pressure(cfg.rho, cfg.speed);
    Ok(force_row(0.0, steady.force, cfg, q, Phase::Initial))
}

/// The evaluation times for a history spanning [first, last].
pub fn eval_times(eval: &EvalTimes, first: f64, last: f64) -> Result<Vec<f64>, SlopeError> {
    match eval {
        EvalTimes::At(v) => Ok(v.clone()),
        EvalTimes::Every(step) => {
            if !(step.is_finite() && *step > 0.0) {
                return Err(SlopeError::BadInput {
                    what: "evaluation step (s)",
                    value: *step,
                    expected: "expected a finite value > 0",
                });
            }
            let k0 = (first / step - 1e-9).ceil() as i64;
            let k1 = (last / step + 1e-9).floor() as i64;
            // k·step rounded to 12 decimals, so 3 × 0.05 prints as 0.15, not 0.15000000000000002.
            Ok((k0..=k1)
                .map(|k| (k as f64 * step * 1e12).round() / 1e12)
                .collect())
        }
    }
}

/// Smoothed C_L of a run resampled onto `at`.
fn smoothed_cl(rows: &[ForceRow], window: f64, at: &[f64]) -> Result<Vec<f64>, SlopeError> {
    if rows.is_empty() {
        return Err(SlopeError::Empty);
    }
    let t: Vec<f64> = rows.iter().map(|r| r.time_s).collect();
    let cl: Vec<f64> = rows.iter().map(|r| r.cl).collect();
    let ph: Vec<Phase> = rows.iter().map(|r| r.phase).collect();
    let s = moving_average(&t, &cl, window, &ph);
    resample(&t, &s, at)
}

/// Everything the `slopes` stage produces.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Derived {
    /// Rows of `forces.csv` (of the first run).
    pub forces: Vec<ForceRow>,
    /// Rows of `slopes.csv`.
    pub slopes: Vec<SlopeRow>,
}

/// Derive lift, C_L and a(t) from one run of a symmetric section (`pair = None`, a = C_L/α) or
/// from a pair of runs (`pair = Some((history2, alpha2_deg))`, a = ΔC_L/Δα).
pub fn derive(
    history: &History,
    cfg: &SlopeConfig,
    pair: Option<(&History, f64)>,
) -> Result<Derived, SlopeError> {
    let forces = force_rows(history, cfg)?;
    let pair_rows = match pair {
        Some((h2, alpha2_deg)) => Some((force_rows(h2, cfg)?, alpha2_deg)),
        None => None,
    };
    let second = pair_rows.as_ref().map(|(r, a)| (r.as_slice(), *a));
    let slopes = slope_rows(&forces, cfg, second)?;
    Ok(Derived { forces, slopes })
}

/// C_L and a(t) at the evaluation times from the rows of `forces.csv` of one run (`pair =
/// None`, a = C_L/α) or of a pair of runs (`pair = Some((rows2, alpha2_deg))`, a = ΔC_L/Δα).
pub fn slope_rows(
    forces: &[ForceRow],
    cfg: &SlopeConfig,
    pair: Option<(&[ForceRow], f64)>,
) -> Result<Vec<SlopeRow>, SlopeError> {
    check(cfg)?;
    let (Some(first), Some(last)) = (forces.first(), forces.last()) else {
        return Err(SlopeError::Empty);
    };
    let at = eval_times(&cfg.eval, first.time_s, last.time_s)?;
    let cl1 = smoothed_cl(forces, cfg.window_s, &at)?;
    let a1 = cfg.alpha_deg.to_radians();
    let slope: Vec<f64> = match pair {
        None => {
            if a1 == 0.0 || !a1.is_finite() {
                return Err(SlopeError::BadInput {
                    what: "angle of attack (deg) for a single-run slope",
                    value: cfg.alpha_deg,
                    expected: "expected a non-zero angle (a = C_L/alpha)",
                });
            }
            cl1.iter().map(|&c| slope_single(c, a1)).collect()
        }
        Some((rows2, alpha2_deg)) => {
            let a2 = alpha2_deg.to_radians();
            if !(a2 - a1).is_finite() || a2 == a1 {
                return Err(SlopeError::BadInput {
                    what: "second angle of attack (deg)",
                    value: alpha2_deg,
                    expected: "expected an angle different from the first run's",
                });
            }
            let cl2 = smoothed_cl(rows2, cfg.window_s, &at)?;
            cl1.iter()
                .zip(&cl2)
                .map(|(&c1, &c2)| slope_pair(c1, a1, c2, a2))
                .collect()
        }
    };
    // t = 0 is the steady initial state when the history starts with it.
    let initial = first.phase == Phase::Initial;
    Ok(at
        .iter()
        .zip(cl1.iter().zip(&slope))
        .map(|(&t, (&cl, &a))| SlopeRow {
            time_s: t,
            span_m: cfg.schedule.span(t),
            cl,
            slope_per_rad: a,
            phase: if initial && t <= first.time_s {
                Phase::Initial
            } else {
                cfg.schedule.phase(t)
            },
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sched() -> MorphSchedule {
        MorphSchedule::constant(1.5, 2.0, 0.8)
    }

    #[test]
    fn moving_average_keeps_linear_trends_and_does_not_cross_the_stop() {
        let t: Vec<f64> = (0..=200).map(|i| i as f64 * 0.01).collect();
        let s = sched();
        // y = 3t during the morph, a jump of +10 at the stop, then flat.
        let y: Vec<f64> = t
            .iter()
            .map(|&x| if x <= 0.8 { 3.0 * x } else { 12.4 })
            .collect();
        let ph: Vec<Phase> = t.iter().map(|&x| s.phase(x)).collect();
        let m = moving_average(&t, &y, 0.2, &ph);
        for (i, &x) in t.iter().enumerate() {
            let exact = if x <= 0.8 { 3.0 * x } else { 12.4 };
            assert!((m[i] - exact).abs() < 1e-9, "t {x}: {} vs {exact}", m[i]);
        }
    }

    #[test]
    fn moving_average_removes_zero_mean_oscillation() {
        // A 20 Hz oscillation averaged over exactly one period (0.05 s) vanishes.
        let t: Vec<f64> = (0..=400).map(|i| i as f64 * 0.0025).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&x| 1.0 + (2.0 * std::f64::consts::PI * 20.0 * x).sin())
            .collect();
        let ph = vec![Phase::Morph; t.len()];
        let m = moving_average(&t, &y, 0.05, &ph);
        // Interior samples: 21 points over one period minus one duplicated endpoint -> small residue.
        for i in 40..360 {
            assert!((m[i] - 1.0).abs() < 0.06, "{} at {}", m[i], t[i]);
        }
    }

    #[test]
    fn resample_interpolates_and_refuses_extrapolation() {
        let t = [0.0, 1.0, 2.0];
        let y = [0.0, 10.0, 30.0];
        assert_eq!(
            resample(&t, &y, &[0.5, 1.5, 2.0]).unwrap(),
            [5.0, 20.0, 30.0]
        );
        assert!(matches!(
            resample(&t, &y, &[2.5]),
            Err(SlopeError::OutOfRange { .. })
        ));
    }
}
