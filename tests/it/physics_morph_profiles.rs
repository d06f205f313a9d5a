//! The morph profiles of `cfd.morph.profile` (physics::morph): φ(0) = 0 and φ(1) = 1, zero
//! tip speed at both ends for the smooth ones, their values at τ = 1/4 and 1/2 worked by hand,
//! φ' against a central difference of φ, and the per-step mesh motion that the OpenFOAM case
//! is built from (tip travel and stretch multiply up to S1 − S0 and S1/S0).

use pipeline::physics::morph::{
    MorphProfile, MorphSchedule, Phase, profile_fraction, profile_rate,
};

const ALL: [MorphProfile; 3] = [
    MorphProfile::Constant,
    MorphProfile::Cosine,
    MorphProfile::MinimumJerk,
];

fn paper(profile: MorphProfile) -> MorphSchedule {
    MorphSchedule {
        profile,
        ..MorphSchedule::constant(1.5, 2.0, 0.8)
    }
}

#[test]
fn every_profile_starts_at_zero_and_ends_at_one() {
    for p in ALL {
        assert_eq!(profile_fraction(p, 0.0), 0.0, "{p:?}");
        assert!((profile_fraction(p, 1.0) - 1.0).abs() < 1e-15, "{p:?}");
        // Clamped outside the morph.
        assert_eq!(profile_fraction(p, -0.5), 0.0, "{p:?}");
        assert!((profile_fraction(p, 3.0) - 1.0).abs() < 1e-15, "{p:?}");
        assert_eq!(profile_rate(p, 1.5), 0.0, "{p:?}");
    }
}

#[test]
fn smooth_profiles_start_and_stop_at_rest() {
    for p in [MorphProfile::Cosine, MorphProfile::MinimumJerk] {
        assert!(profile_rate(p, 0.0).abs() < 1e-15, "{p:?}");
        assert!(profile_rate(p, 1.0).abs() < 1e-15, "{p:?}");
    }
    assert_eq!(profile_rate(MorphProfile::Constant, 0.0), 1.0);
    assert_eq!(profile_rate(MorphProfile::Constant, 1.0), 1.0);
}

#[test]
fn profile_values_worked_by_hand() {
    // Cosine: (1 − cos(π/4))/2 = (1 − √2/2)/2; (1 − cos(π/2))/2 = 1/2; peak rate π/2 at τ = 1/2.
    let c = MorphProfile::Cosine;
    assert!((profile_fraction(c, 0.25) - (1.0 - 0.5f64.sqrt()) / 2.0).abs() < 1e-15);
    assert!((profile_fraction(c, 0.5) - 0.5).abs() < 1e-15);
    assert!((profile_rate(c, 0.5) - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    // Minimum jerk: 10/64 − 15/256 + 6/1024 = 0.103515625; 10/8 − 15/16 + 6/32 = 1/2;
    // peak rate 30·(1/4)·(1/4) = 1.875 at τ = 1/2.
    let m = MorphProfile::MinimumJerk;
    assert!((profile_fraction(m, 0.25) - 0.103515625).abs() < 1e-15);
    assert!((profile_fraction(m, 0.5) - 0.5).abs() < 1e-15);
    assert!((profile_rate(m, 0.5) - 1.875).abs() < 1e-15);
    // Both are symmetric: φ(1 − τ) = 1 − φ(τ).
    for p in [c, m] {
        for &x in &[0.1, 0.3, 0.45] {
            let s = profile_fraction(p, 1.0 - x) + profile_fraction(p, x);
            assert!((s - 1.0).abs() < 1e-14, "{p:?} τ={x}");
        }
    }
}

#[test]
fn the_rate_is_the_derivative_of_the_fraction() {
    let h = 1e-6;
    for p in ALL {
        for k in 1..20 {
            let x = k as f64 / 20.0;
            let fd = (profile_fraction(p, x + h) - profile_fraction(p, x - h)) / (2.0 * h);
            assert!((fd - profile_rate(p, x)).abs() < 1e-8, "{p:?} τ={x}");
        }
    }
}

#[test]
fn the_schedule_follows_the_profile() {
    // The constant profile keeps its arithmetic: S0 + V_tip·t.
    let c = paper(MorphProfile::Constant);
    for &t in &[0.0, 0.1, 0.3, 0.8, 2.0] {
        assert_eq!(c.span(t), 1.5 + 0.625 * t.min(0.8));
    }
    let m = paper(MorphProfile::MinimumJerk);
    assert!((m.span(0.2) - (1.5 + 0.5 * 0.103515625)).abs() < 1e-15);
    assert!((m.span(0.4) - 1.75).abs() < 1e-15);
    assert!((m.span(0.8) - 2.0).abs() < 1e-15);
    assert!((m.extension(0.8) - 1.0 / 3.0).abs() < 1e-15);
    // Peak tip speed (S1 − S0)·1.875/T at mid-morph; at rest at both ends.
    assert!((m.tip_velocity(0.4) - 0.5 * 1.875 / 0.8).abs() < 1e-14);
    assert!(m.tip_velocity(0.0).abs() < 1e-15 && m.tip_velocity(0.8).abs() < 1e-15);
    // A stretching point keeps its fraction of the span: v_y = Ṡ·y0/S0.
    assert!((m.point_velocity(0.75, 0.4) - m.tip_velocity(0.4) / 2.0).abs() < 1e-15);
    assert_eq!(m.point_velocity(0.75, 0.9), 0.0);
    assert_eq!(m.phase(0.8), Phase::Morph);
}

#[test]
fn step_rates_add_up_to_the_extension() {
    for p in ALL {
        let s = paper(p);
        let dt = 1e-3;
        let rates = s.step_rates(dt);
        assert_eq!(rates.len(), 800);
        assert!((rates[799].end - 0.8).abs() < 1e-12);
        // Tip travel Σ dt·v_n telescopes to S1 − S0; a point's stretch Π(1 + dt·h_n) to S1/S0.
        let travel: f64 = rates.iter().map(|r| r.tip_speed * dt).sum();
        let stretch: f64 = rates.iter().map(|r| 1.0 + r.stretch_rate * dt).product();
        assert!((travel - 0.5).abs() < 1e-12, "{p:?}: {travel}");
        assert!((stretch - 2.0 / 1.5).abs() < 1e-12, "{p:?}: {stretch}");
        // And the step speeds sample Ṡ: the mean over a step is Ṡ at its middle to O(dt²).
        for r in rates.iter().step_by(97) {
            let mid = s.tip_velocity(r.end - dt / 2.0);
            assert!((r.tip_speed - mid).abs() < 1e-5, "{p:?} t={}", r.end);
        }
    }
}
