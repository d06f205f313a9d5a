//! Stub and canned backends end to end: materialise postProcessing/, parse it back with the
//! real reader, derive C_L(t) and a(t), write forces.csv / slopes.csv.

use std::f64::consts::PI;
use std::path::Path;

use pipeline::cfd::forces::{
    self, Dialect, ForceError, ForceQuery, ForceSource, Origin, canned, stub,
};
use pipeline::cfd::slopes::{self, EvalTimes, SlopeConfig};
use pipeline::physics::morph::{MorphSchedule, Phase};

fn paper() -> MorphSchedule {
    // Paper section 5: semi-span 1.5 → 2.0 m in 0.8 s.
    MorphSchedule::constant(1.5, 2.0, 0.8)
}

fn slope_cfg(alpha_deg: f64) -> SlopeConfig {
    SlopeConfig {
        rho: 1.225,
        speed: 20.0,
        mean_chord: 0.6,
        schedule: paper(),
        alpha_deg,
        lift_direction: [0.0, 0.0, 1.0],
        window_s: 0.02,
        eval: EvalTimes::Every(0.1),
    }
}

/// Prandtl lifting line a = 2π/(1 + 2π/(π AR)) with AR = 2S/c.
fn a_ll(semi_span: f64) -> f64 {
    let ar = 2.0 * semi_span / 0.6;
    2.0 * PI / (1.0 + 2.0 / ar)
}

fn stub_case(dir: &Path, alpha_deg: f64) -> forces::History {
    let cfg = stub::StubConfig {
        alpha_deg,
        ..stub::StubConfig::paper_case()
    };
    let out = stub::materialise(dir, &paper(), &cfg).unwrap();
    assert_eq!(out.rows, [800, 2000]);
    forces::read_case(
        dir,
        &ForceQuery {
            function_object: None,
            moments: true,
            ..Default::default()
        },
    )
    .unwrap()
}

#[test]
fn stub_history_reads_back_and_gives_lifting_line_slopes() {
    let tmp = tempfile::tempdir().unwrap();
    let h = stub_case(tmp.path(), 4.0);
    assert_eq!(h.len(), 2800);
    // force.dat and moment.dat, each split at the morph end.
    assert_eq!(h.segments.len(), 4);
    assert!(
        h.segments
            .iter()
            .all(|s| s.dialect == Some(Dialect::EsiVectorParenthesised))
    );
    assert!(
        h.segments[1]
            .path
            .ends_with("postProcessing/forces/0.8/force.dat")
    );
    assert!(h.warnings.is_empty(), "{:?}", h.warnings);

    let d = slopes::derive(&h, &slope_cfg(4.0), None).unwrap();
    let at = |t: f64| {
        d.slopes
            .iter()
            .find(|r| (r.time_s - t).abs() < 1e-9)
            .copied()
            .unwrap()
    };
    // Start: the steady state of the 1.5 m wing (the lag has had 1 ms only).
    let first = d.forces[0];
    assert!((first.cl / (4f64.to_radians()) - a_ll(1.5)).abs() < 2e-3 * a_ll(1.5));
    // End of the settle run: Wagner lag decayed (0.165 e^(-0.0455*133) ≈ 4e-4 of the change).
    let end = at(2.8);
    assert_eq!(end.phase, Phase::Settle);
    assert!(
        (end.slope_per_rad - a_ll(2.0)).abs() < 1e-3 * a_ll(2.0),
        "{end:?}"
    );
    // During the morph the lift lags the growing aspect ratio.
    for t in [0.2, 0.4, 0.6, 0.8] {
        let r = at(t);
        assert_eq!(r.phase, Phase::Morph);
        let span = paper().span(t);
        assert!((r.span_m - span).abs() < 1e-12);
        assert!(
            r.slope_per_rad < a_ll(span) && r.slope_per_rad > a_ll(1.5),
            "{r:?}"
        );
    }
    // ... and keeps growing after the stop.
    assert!(at(1.2).slope_per_rad > at(0.8).slope_per_rad);
    // C_L uses the instantaneous area: L = C_L q S(t) c.
    let q = 0.5 * 1.225 * 400.0;
    for r in &d.forces {
        assert!((r.lift_n - r.cl * q * r.span_m * 0.6).abs() < 1e-9 * r.lift_n.abs());
        assert!((r.area_m2 - r.span_m * 0.6).abs() < 1e-12);
    }
    // Moments about the origin: Mx = y_cp Fz with y_cp = 4S/(3π) (elliptic loading),
    // to the 8 printed digits.
    let last = h.row(h.len() - 1);
    let ycp = 4.0 * 2.0 / (3.0 * PI);
    assert!((last[3] / last[2] - ycp).abs() < 1e-7);

    // The two CSV files, atomically written, with the documented columns.
    let fcsv = tmp.path().join("out/forces.csv");
    let scsv = tmp.path().join("out/slopes.csv");
    pipeline::results::write_csv(&fcsv, &d.forces).unwrap();
    pipeline::results::write_csv(&scsv, &d.slopes).unwrap();
    let mut r = csv::Reader::from_path(&fcsv).unwrap();
    assert_eq!(
        r.headers().unwrap().iter().collect::<Vec<_>>(),
        [
            "time_s", "span_m", "area_m2", "fx_n", "fy_n", "fz_n", "lift_n", "cl", "phase"
        ]
    );
    assert_eq!(r.records().count(), 2800);
    let mut r = csv::Reader::from_path(&scsv).unwrap();
    assert_eq!(
        r.headers().unwrap().iter().collect::<Vec<_>>(),
        ["time_s", "span_m", "cl", "slope_per_rad", "phase"]
    );
    let rows: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
    assert_eq!(rows.len(), 28); // 0.1 … 2.8
    assert_eq!(&rows[7][4], "morph");
    assert_eq!(&rows[8][4], "settle");
}

#[test]
fn pair_of_runs_gives_the_same_slope_for_a_linear_section() {
    let t2 = tempfile::tempdir().unwrap();
    let t4 = tempfile::tempdir().unwrap();
    let h2 = stub_case(t2.path(), 2.0);
    let h4 = stub_case(t4.path(), 4.0);
    let pair = slopes::derive(&h2, &slope_cfg(2.0), Some((&h4, 4.0))).unwrap();
    let single = slopes::derive(&h4, &slope_cfg(4.0), None).unwrap();
    for (p, s) in pair.slopes.iter().zip(&single.slopes) {
        // Linear in α: ΔC_L/Δα = C_L/α to the 8 printed digits.
        assert!((p.slope_per_rad - s.slope_per_rad).abs() < 1e-6 * s.slope_per_rad);
    }
    // Same angle twice is refused.
    assert!(slopes::derive(&h2, &slope_cfg(2.0), Some((&h2, 2.0))).is_err());
}

/// The times the format fixtures cover: rows every 0.01 s from 0.01 to 0.25 s.
const FIXTURE_RUN: forces::RunTimes = forces::RunTimes {
    duration: 0.2,
    settle: 0.05,
    time_step: 0.01,
};

#[test]
fn canned_replays_a_recording_with_its_provenance() {
    let rec = crate::util::repo().join("openfoam_cases/fixtures/esi-v1912");
    let tmp = tempfile::tempdir().unwrap();
    // A stale segment of an earlier run must not survive the replay.
    std::fs::create_dir_all(tmp.path().join("postProcessing/forces/0.2")).unwrap();
    std::fs::write(
        tmp.path().join("postProcessing/forces/0.2/force.dat"),
        "junk",
    )
    .unwrap();
    let out = canned::materialise(tmp.path(), &rec, &FIXTURE_RUN).unwrap();
    assert!(out.provenance.openfoam_version.contains("synthetic"));
    assert!(
        out.files
            .iter()
            .any(|f| f.ends_with("forces/0.1/force.dat"))
    );
    let replayed = forces::read_case(tmp.path(), &ForceQuery::default()).unwrap();
    let direct = forces::read_case(&rec, &ForceQuery::default()).unwrap();
    assert_eq!(replayed.time, direct.time);
    assert_eq!(replayed.values, direct.values);

    // No provenance: refused, naming the recording.
    let bare = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(bare.path().join("postProcessing/forces/0")).unwrap();
    let e = canned::materialise(tmp.path(), bare.path(), &FIXTURE_RUN).unwrap_err();
    assert!(matches!(e, ForceError::NotFound { .. }), "{e}");
    assert!(e.to_string().contains("provenance"), "{e}");
}

#[test]
fn stub_source_reads_what_materialise_writes() {
    let cfg = stub::StubConfig::paper_case();
    let tmp = tempfile::tempdir().unwrap();
    stub::materialise(tmp.path(), &paper(), &cfg).unwrap();
    let source = stub::Stub {
        schedule: paper(),
        config: cfg.clone(),
    };
    for moments in [false, true] {
        let query = ForceQuery {
            function_object: None,
            moments,
            ..Default::default()
        };
        let from_files = forces::read_case(tmp.path(), &query).unwrap();
        let read = source.read(&query).unwrap();
        let h = &read.history;
        assert_eq!(h.columns, from_files.columns);
        assert_eq!(h.time, from_files.time);
        // Bit for bit: the same text through the same parser.
        assert!(
            h.values
                .iter()
                .zip(&from_files.values)
                .all(|(a, b)| a.to_bits() == b.to_bits())
        );
        assert_eq!(h.segments.len(), from_files.segments.len());
        for (a, b) in h.segments.iter().zip(&from_files.segments) {
            assert!(b.path.ends_with(&a.path), "{:?} vs {:?}", a.path, b.path);
            assert_eq!((a.rows_kept, a.dialect), (b.rows_kept, b.dialect));
        }
        assert_eq!(
            read.origin,
            Origin::Stub {
                config: cfg.clone(),
                schedule: paper()
            }
        );
    }
}

#[test]
fn canned_source_reads_the_recording_in_place() {
    let rec = crate::util::repo().join("openfoam_cases/fixtures/esi-v1912");
    let read = canned::Recording::new(&rec)
        .read(&ForceQuery::default())
        .unwrap();
    let direct = forces::read_case(&rec, &ForceQuery::default()).unwrap();
    assert_eq!(read.history, direct);
    let Origin::Canned {
        recording,
        provenance_file,
        provenance,
    } = read.origin
    else {
        panic!("{:?}", read.origin)
    };
    assert_eq!(recording, rec);
    assert!(provenance_file.starts_with(&rec));
    assert!(provenance.openfoam_version.contains("synthetic"));

    // Only postProcessing/ counts: force output beside it (as Foundation 2.1 wrote it, which
    // the OpenFOAM case reader accepts) is not a recording.
    let bare = tempfile::tempdir().unwrap();
    std::fs::copy(
        rec.join("provenance.yaml"),
        bare.path().join("provenance.yaml"),
    )
    .unwrap();
    std::fs::create_dir_all(bare.path().join("forces/0")).unwrap();
    std::fs::copy(
        rec.join("postProcessing/forces/0/force.dat"),
        bare.path().join("forces/0/force.dat"),
    )
    .unwrap();
    assert!(forces::read_case(bare.path(), &ForceQuery::default()).is_ok());
    let e = canned::Recording::new(bare.path())
        .read(&ForceQuery::default())
        .unwrap_err();
    assert!(matches!(e, ForceError::NotFound { .. }), "{e}");
    assert!(e.to_string().contains("postProcessing"), "{e}");

    // No provenance: refused, naming the recording.
    std::fs::remove_file(bare.path().join("provenance.yaml")).unwrap();
    let e = canned::Recording::new(bare.path())
        .read(&ForceQuery::default())
        .unwrap_err();
    assert!(e.to_string().contains("provenance"), "{e}");
}

#[test]
fn openfoam_source_reads_the_case_directory() {
    let case = crate::util::repo().join("openfoam_cases/fixtures/org-v8");
    let read = forces::OpenFoamCase {
        case_dir: case.clone(),
        steady_dir: None,
    }
    .read(&ForceQuery::default())
    .unwrap();
    assert_eq!(
        read.history,
        forces::read_case(&case, &ForceQuery::default()).unwrap()
    );
    assert_eq!(read.origin, Origin::Openfoam { case_dir: case });
}
