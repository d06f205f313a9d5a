//! Published benchmarks of the analytical core. Every reference number comes from
//! the literature or from a closed form, never from this program's output.

use std::f64::consts::PI;

use pipeline::physics::aero::{
    AeroModel, AeroSettings, LiftSlope, TheodorsenFunction, theodorsen_exact, theodorsen_jones,
};
use pipeline::physics::flutter::{
    Flight, SolverSettings, StateInput, StateResult, Tracking, solve_state, solve_states,
};
use pipeline::physics::structure::{
    BoxSection, Damping, ModeFamily, ModeSet, TelescopicStiffness, TelescopicWing, TypicalSection,
    UniformWing, assemble, telescopic, uniform,
};

use crate::util::rel;

pub(crate) fn theodorsen(function: TheodorsenFunction) -> AeroSettings {
    AeroSettings {
        model: AeroModel::Theodorsen { function },
        lift_slope: LiftSlope::Constant { value: 2.0 * PI },
        time: None,
    }
}

pub(crate) fn quasi_steady() -> AeroSettings {
    AeroSettings {
        model: AeroModel::QuasiSteady { m_theta_dot: -1.2 },
        lift_slope: LiftSlope::Constant { value: 2.0 * PI },
        time: None,
    }
}

// Goland wing (Goland 1945; Goland & Luke 1948): 6.096 m × 1.8288 m, EA 33 %, CG 43 %.
pub(crate) fn goland() -> UniformWing {
    let c = 1.8288;
    UniformWing {
        semi_span: 6.096,
        chord: c,
        x_f: 0.33 * c,
        mass_per_length: 35.71,
        x_cg: 0.43 * c,
        pitch_inertia: 8.64,
        ei: 9.77e6,
        gj: 0.987e6,
    }
}

fn goland_flutter(family: ModeFamily, n: usize) -> StateResult {
    let beam = uniform(&goland()).unwrap();
    let modes = ModeSet {
        family,
        bending: n,
        torsion: n,
    };
    let modal = assemble(&beam, &modes, &Damping::None).unwrap();
    let flight = Flight::linspace(1.225, 20.0, 200.0, 61);
    solve_state(
        &modal,
        &theodorsen(TheodorsenFunction::Exact),
        &flight,
        &SolverSettings::default(),
    )
    .unwrap()
}

#[test]
fn theodorsen_function_matches_tabulated_values() {
    // Bisplinghoff, Ashley & Halfman, table 5-1: C(0.1) = 0.8319 − 0.1723i, C(1) = 0.5394 − 0.1003i.
    let c01 = theodorsen_exact(0.1);
    let c1 = theodorsen_exact(1.0);
    assert!(
        (c01.re - 0.8319).abs() < 6e-5 && (c01.im + 0.1723).abs() < 6e-5,
        "{c01}"
    );
    assert!(
        (c1.re - 0.5394).abs() < 6e-5 && (c1.im + 0.1003).abs() < 6e-5,
        "{c1}"
    );
    // Jones' approximation is within about 1 % of the exact function at k = 0.1 … 1.
    for k in [0.1, 0.3, 1.0] {
        let d = (theodorsen_jones(k) - theodorsen_exact(k)).norm();
        assert!(d < 0.02, "k = {k}: |Jones − exact| = {d}");
    }
}

#[test]
fn goland_natural_frequencies() {
    // Goland: first bending 7.66 Hz, first torsion 15.24 Hz (within 0.5 %).
    let beam = uniform(&goland()).unwrap();
    for family in [ModeFamily::BeamEigen, ModeFamily::Polynomial] {
        let modes = ModeSet {
            family,
            bending: 4,
            torsion: 4,
        };
        let m = assemble(&beam, &modes, &Damping::None).unwrap();
        let f: Vec<f64> = m
            .natural_frequencies
            .iter()
            .map(|w| w / (2.0 * PI))
            .collect();
        assert!(rel(f[0], 7.66) < 0.005, "{family:?} bending {}", f[0]);
        assert!(rel(f[1], 15.24) < 0.005, "{family:?} torsion {}", f[1]);
    }
}

#[test]
fn goland_flutter_with_theodorsen_strip_theory() {
    // Goland & Luke: 137.2 m/s, 70.7 rad/s (within 1 %); strip theory converges to about
    // 136.9-137.0 m/s and 70.0 rad/s.
    let r = goland_flutter(ModeFamily::BeamEigen, 2);
    let c = r.flutter.expect("Goland wing flutters below 200 m/s");
    assert!(rel(c.speed, 137.2) < 0.01, "V_F = {}", c.speed);
    assert!(
        rel(c.frequency_rad_s, 70.7) < 0.01,
        "ω_F = {}",
        c.frequency_rad_s
    );
    assert!((136.85..137.05).contains(&c.speed), "V_F = {}", c.speed);
    assert!(
        rel(c.frequency_rad_s, 70.0) < 0.002,
        "ω_F = {}",
        c.frequency_rad_s
    );
    assert_eq!(r.unconverged, 0);
    // No divergence below 200 m/s; the sweep detection and the static eigenvalue agree on that.
    assert!(r.divergence.is_none());
    assert!(r.divergence_static.unwrap() > 200.0);
}

#[test]
fn goland_flutter_converges_with_the_number_of_modes() {
    // 1+1 polynomial modes: 138.6 m/s (Wright & Cooper's 2-mode model); converged ≈ 136.95 m/s.
    let v: Vec<f64> = (1..=3)
        .map(|n| {
            goland_flutter(ModeFamily::Polynomial, n)
                .flutter
                .unwrap()
                .speed
        })
        .collect();
    assert!(rel(v[0], 138.6) < 0.001, "1+1: {}", v[0]);
    assert!(v[0] > v[1] && v[1] > v[2], "not monotone: {v:?}");
    assert!(rel(v[2], 136.95) < 0.001, "3+3: {}", v[2]);
    // Beam eigenfunctions: settling increments shrink and the value stays at 136.95 m/s.
    let b: Vec<f64> = (1..=4)
        .map(|n| {
            goland_flutter(ModeFamily::BeamEigen, n)
                .flutter
                .unwrap()
                .speed
        })
        .collect();
    assert!((b[3] - b[2]).abs() < (b[1] - b[0]).abs(), "{b:?}");
    for x in &b[1..] {
        assert!(rel(*x, 136.95) < 0.001, "{b:?}");
    }
    assert!((b[3] - b[1]).abs() < 0.01, "{b:?}");
}

#[test]
fn tracking_methods_agree_on_goland() {
    let beam = uniform(&goland()).unwrap();
    let modes = ModeSet {
        family: ModeFamily::BeamEigen,
        bending: 2,
        torsion: 2,
    };
    let modal = assemble(&beam, &modes, &Damping::None).unwrap();
    let flight = Flight::linspace(1.225, 20.0, 200.0, 31);
    let aero = theodorsen(TheodorsenFunction::Exact);
    let cont = solve_state(&modal, &aero, &flight, &SolverSettings::default()).unwrap();
    let full = solve_state(
        &modal,
        &aero,
        &flight,
        &SolverSettings {
            tracking: Tracking::FullEigen,
            ..Default::default()
        },
    )
    .unwrap();
    for (a, b) in cont.points.iter().zip(&full.points) {
        assert_eq!(a.mode, b.mode);
        assert!((a.damping - b.damping).abs() < 1e-7, "{a:?} vs {b:?}");
        assert!((a.frequency_rad_s - b.frequency_rad_s).abs() < 1e-6 * b.frequency_rad_s);
    }
    let (fa, fb) = (cont.flutter.unwrap(), full.flutter.unwrap());
    assert!(rel(fa.speed, fb.speed) < 1e-8);
}

#[test]
fn hodges_pierce_typical_section() {
    // Hodges & Pierce, Introduction to Structural Dynamics and Aeroelasticity, §5.5 with
    // R.T. Jones' C(k): V_F/(bω_θ) = 2.170, ω_F/ω_θ = 0.6443 (within 0.5 %); divergence √8.
    let ts = TypicalSection::hodges_pierce();
    let modal = ts.to_modal(&Damping::None).unwrap();
    let flight = Flight::linspace(1.0, 0.05, 3.0, 120);
    let r = solve_state(
        &modal,
        &theodorsen(TheodorsenFunction::Jones),
        &flight,
        &SolverSettings::default(),
    )
    .unwrap();
    let c = r.flutter.unwrap();
    assert!(rel(c.speed, 2.170) < 0.005, "{}", c.speed);
    assert!(
        rel(c.frequency_rad_s, 0.6443) < 0.005,
        "{}",
        c.frequency_rad_s
    );
    assert_eq!(c.mode, 1, "the pitch mode flutters");
    let vd = 8f64.sqrt();
    assert!(rel(r.divergence.unwrap(), vd) < 1e-7);
    assert!(rel(r.divergence_static.unwrap(), vd) < 1e-10);
}

#[test]
fn wright_cooper_divergence_closed_form() {
    // Wright & Cooper §7: s = 7.5 m, c = 2 m, x_f = 0.48c, EI = 2e7, GJ = 2e6, m = 100 kg/m²,
    // a_W = 2π: V_div = √(π²GJ/(2ρ e c² s² a_W)) = 157.4 m/s. The first sine torsion mode is
    // the exact divergence shape of a uniform wing, so the match is to rounding.
    let (s, c, ef) = (7.5, 2.0, 0.48);
    let w = UniformWing::from_mass_per_area(s, c, ef * c, 100.0, 2e7, 2e6);
    let beam = uniform(&w).unwrap();
    let modes = ModeSet {
        family: ModeFamily::BeamEigen,
        bending: 2,
        torsion: 2,
    };
    let modal = assemble(&beam, &modes, &Damping::None).unwrap();
    let rho = 1.225;
    let e = ef - 0.25;
    let closed = (PI * PI * 2e6 / (2.0 * rho * e * c * c * s * s * 2.0 * PI)).sqrt();
    assert!((closed - 157.4).abs() < 0.05);
    let flight = Flight::linspace(rho, 5.0, 200.0, 80);
    let r = solve_state(&modal, &quasi_steady(), &flight, &SolverSettings::default()).unwrap();
    assert!(rel(r.divergence_static.unwrap(), closed) < 1e-9);
    assert!(rel(r.divergence.unwrap(), closed) < 1e-6);
    assert!(rel(r.divergence.unwrap(), 157.4) < 0.001);
}

#[test]
fn telescopic_bending_ratios_table1() {
    // Paper eq. 9 with d = 30 mm, t = 3.8 mm: 0.6634 and 0.3366.
    let bx = BoxSection {
        breadth: 0.2,
        depth: 0.03,
        thickness: 0.0038,
    };
    let (o, i) = bx.bending_ratios().unwrap();
    assert!(
        (o - 0.6634).abs() < 5e-5 && (i - 0.3366).abs() < 5e-5,
        "{o} {i}"
    );
    // Closed form in n = d/t.
    let n: f64 = 0.03 / 0.0038;
    let den = n.powi(3) - (n - 4.0).powi(3);
    assert!((o - (n.powi(3) - (n - 2.0).powi(3)) / den).abs() < 1e-12);
    // Bredt-Batho with G = 5 GPa reproduces Table 1's GJ = 6570.8 N·m² (0.1 %), and E·I_c
    // with E = 200 GPa gives Table 1's EI = 80 000 N·m² as rounded (1.1 %).
    let w = TelescopicWing {
        stiffness: TelescopicStiffness::Material {
            youngs_modulus: 200e9,
            shear_modulus: 5e9,
        },
        ..TelescopicWing::table1(10.0)
    };
    let (ei, gj) = w.combined_stiffness().unwrap();
    assert!(rel(gj, 6570.8) < 1e-3, "GJ {gj}");
    assert!(rel(ei, 80_000.0) < 0.011, "EI {ei}");
    let (go, gi) = bx.torsion_ratios().unwrap();
    assert!(go > 0.5 && go < 1.0 && gi > 0.0 && gi < go, "{go} {gi}");
}

#[test]
fn telescopic_mass_is_conserved_at_every_extension() {
    // Eq. 10: m_I pS + m_II (1 − p)S + m_III pS = M_B S for p = 0 … 0.9, also with other fractions.
    for (fo, fi) in [(0.5, 0.5), (0.3, 0.6)] {
        let w = TelescopicWing {
            mass_fraction_outer: fo,
            mass_fraction_inner: fi,
            ..TelescopicWing::table1(13.5)
        };
        for i in 0..=90 {
            let p = i as f64 / 100.0;
            let beam = telescopic(&w, p).unwrap();
            assert!(rel(beam.total_mass(), 17.65 * 13.5) < 1e-12, "p = {p}");
            assert!(rel(beam.span(), 13.5 * (1.0 + p)) < 1e-12);
            if fo == 0.5 && p > 0.0 {
                let m: Vec<f64> = beam.segments.iter().map(|s| s.mass_per_length).collect();
                assert!(rel(m[0], 8.825) < 1e-12 && rel(m[1], 17.65) < 1e-12);
            }
        }
    }
    assert!(telescopic(&TelescopicWing::table1(13.5), 1.0).is_err());
    assert!(telescopic(&TelescopicWing::table1(13.5), -0.1).is_err());
}

#[test]
fn parallel_states_equal_sequential() {
    let wing = TelescopicWing::table1(13.5);
    let modes = ModeSet {
        family: ModeFamily::Polynomial,
        bending: 1,
        torsion: 1,
    };
    let states: Vec<StateInput> = [0.0, 0.2, 0.4, 0.6]
        .iter()
        .map(|&p| StateInput {
            modal: assemble(&telescopic(&wing, p).unwrap(), &modes, &Damping::None).unwrap(),
            aero: quasi_steady(),
        })
        .collect();
    let flight = Flight::linspace(1.225, 1.0, 50.0, 50);
    let par = solve_states(&states, &flight, &SolverSettings::default(), 2);
    for (s, r) in states.iter().zip(&par) {
        let seq = solve_state(&s.modal, &s.aero, &flight, &SolverSettings::default()).unwrap();
        assert_eq!(&seq, r.as_ref().unwrap());
    }
}

#[test]
fn bad_inputs_are_errors_not_panics() {
    let modal = TypicalSection::hodges_pierce()
        .to_modal(&Damping::None)
        .unwrap();
    let aero = theodorsen(TheodorsenFunction::Exact);
    let s = SolverSettings::default();
    for flight in [
        Flight {
            density: 1.0,
            speeds: vec![],
        },
        Flight {
            density: 1.0,
            speeds: vec![0.0, 1.0],
        },
        Flight {
            density: 1.0,
            speeds: vec![2.0, 1.0],
        },
        Flight {
            density: -1.0,
            speeds: vec![1.0],
        },
    ] {
        assert!(solve_state(&modal, &aero, &flight, &s).is_err());
    }
    let table = AeroSettings {
        lift_slope: LiftSlope::TimeTable {
            points: vec![(0.0, 5.0), (1.0, 5.5)],
        },
        ..aero
    };
    let f = Flight::linspace(1.0, 0.1, 1.0, 3);
    assert!(
        solve_state(&modal, &table, &f, &s).is_err(),
        "no time given"
    );
    let beam = uniform(&goland()).unwrap();
    let none = ModeSet {
        family: ModeFamily::Polynomial,
        bending: 0,
        torsion: 0,
    };
    assert!(assemble(&beam, &none, &Damping::None).is_err());
    let neg = UniformWing {
        chord: -1.0,
        ..goland()
    };
    assert!(uniform(&neg).is_err());
}

#[test]
fn modal_structural_damping_appears_in_vacuo() {
    // At V → 0 the p-k damping of each mode is the prescribed modal ratio ζ (or g/2); the
    // aerodynamic share ρVb a_W/(2mω) is below 1e-5 at V = 1e-4 b ω_θ. Quasi-steady aerodynamics
    // (Theodorsen's apparent mass, 1/μ = 5 % of the mass, would lower ζ by about 2.5 %).
    let ts = TypicalSection::hodges_pierce();
    let aero = quasi_steady();
    let flight = Flight::linspace(1.0, 1e-4, 2e-4, 2);
    for (damping, zeta) in [
        (
            Damping::ModalRatio {
                ratios: vec![0.02, 0.03],
            },
            [0.02, 0.03],
        ),
        (Damping::Structural { g: 0.04 }, [0.02, 0.02]),
    ] {
        let modal = ts.to_modal(&damping).unwrap();
        let r = solve_state(&modal, &aero, &flight, &SolverSettings::default()).unwrap();
        for p in r.points.iter().take(2) {
            assert!(
                (p.damping - zeta[p.mode]).abs() < 1e-4,
                "{damping:?}: {p:?}"
            );
        }
    }
}
