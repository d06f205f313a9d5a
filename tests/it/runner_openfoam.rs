//! The supervisor with the real OpenFOAM (Debian v1912) on a tiny lid-driven cavity written by
//! `benches/supervisor.sh write-case`: a normal run, the graceful SIGUSR1 stop
//! (`stopAtWriteNowSignal 10`) and resume from the written time, a real FOAM FATAL ERROR, and
//! a 2-rank MPI run. Each test prints a message and passes when OpenFOAM is absent.

use pipeline::cfd::foam::log::{FoamLog, LogFailure};
use pipeline::engine::runner::{CancelToken, Job, Reason, RunError, Supervision, supervise};
use std::path::{Path, PathBuf};
use std::time::Duration;

use crate::util::have_foam_app as have;

/// Write the cavity case with `steps` icoFoam steps (dt 0.005) into `dir`.
fn cavity(dir: &Path, steps: u32) -> PathBuf {
    let script = crate::util::repo().join("benches/supervisor.sh");
    let case = dir.join("cavity");
    let st = std::process::Command::new("/bin/sh")
        .arg(script)
        .args(["write-case", case.to_str().unwrap(), &steps.to_string()])
        .status()
        .unwrap();
    assert!(st.success());
    case
}

/// An OpenFOAM job (watched by [`FoamLog`], stopped by SIGUSR1); `-parallel` is the
/// caller's.
fn job(app: &str, args: &[&str], case: &Path) -> Job {
    FoamLog::default().attach(
        Job::new(app, args, case, &case.join("log"))
            .inherit_env(&pipeline::cfd::foam::version::environment()),
    )
}

async fn run_ok(j: &Job) -> pipeline::engine::runner::Finished {
    match supervise(j, &Supervision::default(), &CancelToken::new()).await {
        Ok(f) => f,
        Err(e) => panic!("{e}"),
    }
}

/// Time directories other than 0 (names that parse as numbers).
fn time_dirs(case: &Path) -> Vec<f64> {
    let mut v: Vec<f64> = std::fs::read_dir(case)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().to_str()?.parse::<f64>().ok())
        .filter(|t| *t > 0.0)
        .collect();
    v.sort_by(f64::total_cmp);
    v
}

#[tokio::test]
async fn blockmesh_and_icofoam_run_to_the_end() {
    if !have("icoFoam") || !have("blockMesh") {
        return;
    }
    let d = tempfile::tempdir().unwrap();
    let case = cavity(d.path(), 200);
    let b = run_ok(&job("blockMesh", &[], &case)).await;
    assert_eq!(b.steps, 0);
    let blog = std::fs::read_to_string(&b.log).unwrap();
    assert!(!blog.contains("PWD is invalid"), "{blog:.1500}");
    let f = run_ok(&job("icoFoam", &[], &case).end_time(1.0)).await;
    // 200 steps of dt = 0.005 end at t = 1.
    assert_eq!(f.steps, 200);
    assert!(
        (f.last_time.unwrap() - 1.0).abs() < 1e-12,
        "{:?}",
        f.last_time
    );
    let log = std::fs::read_to_string(&f.log).unwrap();
    assert!(
        log.trim_end().ends_with("End"),
        "{}",
        &log[log.len().saturating_sub(300)..]
    );
    assert!(log.contains("sigStopAtWriteNow : Enabling writing and stopping upon signal 10"));
}

#[tokio::test]
async fn sigusr1_writes_the_current_time_and_the_run_resumes_from_it() {
    if !have("icoFoam") || !have("blockMesh") {
        return;
    }
    let d = tempfile::tempdir().unwrap();
    // Far more steps than we let it run; writeInterval 1000 steps, so any early time directory
    // was written by the graceful stop.
    let case = cavity(d.path(), 100_000);
    run_ok(&job("blockMesh", &[], &case)).await;
    let cancel = CancelToken::new();
    let c2 = cancel.clone();
    tokio::spawn(async move {
        tokio::time::sleep(Duration::from_millis(800)).await;
        c2.cancel();
    });
    let r = supervise(
        &job("icoFoam", &[], &case),
        &Supervision::default(),
        &cancel,
    )
    .await;
    let (stopped_at, log) = match r {
        Err(RunError::Cancelled {
            graceful: true,
            last_time: Some(t),
            log,
            ..
        }) => (t, log),
        other => panic!("expected a graceful stop, got {other:?}"),
    };
    let text = std::fs::read_to_string(&log).unwrap();
    assert!(
        text.contains("sigStopAtWriteNow : setting up write and stop"),
        "{text:.2000}"
    );
    assert!(text.trim_end().ends_with("End"));
    let written = time_dirs(&case);
    // The latest time directory is the step at which it stopped (within one step of the last
    // `Time =` seen), not a regular write (every 1000 steps = 5 s).
    let t0 = *written.last().unwrap();
    assert!(
        (t0 - stopped_at).abs() <= 0.005 + 1e-9,
        "{written:?} vs {stopped_at}"
    );
    // Resume: startFrom latestTime, 10 more steps.
    let dict = case.join("system/controlDict");
    let cd = std::fs::read_to_string(&dict).unwrap();
    let cd = cd.replace("endTime 500;", &format!("endTime {};", t0 + 0.05));
    assert!(cd.contains(&format!("endTime {};", t0 + 0.05)));
    std::fs::write(&dict, cd).unwrap();
    let f = run_ok(&job("icoFoam", &[], &case)).await;
    assert_eq!(f.log.file_name().unwrap(), "icoFoam.2.log");
    assert_eq!(f.steps, 10);
    assert!(
        (f.last_time.unwrap() - (t0 + 0.05)).abs() < 1e-9,
        "{:?}",
        f.last_time
    );
}

#[tokio::test]
async fn a_missing_field_is_a_foam_fatal_error_with_its_message() {
    if !have("icoFoam") || !have("blockMesh") {
        return;
    }
    let d = tempfile::tempdir().unwrap();
    let case = cavity(d.path(), 10);
    run_ok(&job("blockMesh", &[], &case)).await;
    std::fs::remove_file(case.join("0/p")).unwrap();
    let e = supervise(
        &job("icoFoam", &[], &case),
        &Supervision::default(),
        &CancelToken::new(),
    )
    .await
    .unwrap_err();
    match &e {
        RunError::Failed(f)
            if matches!(&f.reason, Reason::Log(l)
                if matches!(l.downcast_ref(), Some(LogFailure::FoamFatal(_)))) =>
        {
            let tail = &f.tail;
            assert!(
                tail.contains("cannot find file") && tail.contains("0/p"),
                "{tail}"
            );
            assert!(tail.contains("FOAM exiting"), "{tail}");
            let msg = e.to_string();
            assert!(
                msg.starts_with("icoFoam failed: FOAM FATAL ERROR: cannot find file \""),
                "{msg}"
            );
            assert!(msg.lines().next().unwrap().ends_with("0/p\""), "{msg}");
        }
        other => panic!("{other:?}"),
    }
}

#[tokio::test]
async fn two_mpi_ranks() {
    if !have("icoFoam") || !have("decomposePar") || !have("mpirun") {
        return;
    }
    let d = tempfile::tempdir().unwrap();
    let case = cavity(d.path(), 40);
    std::fs::write(
        case.join("system/decomposeParDict"),
        "FoamFile { version 2.0; format ascii; class dictionary; object decomposeParDict; }\n\
         numberOfSubdomains 2;\nmethod simple;\nsimpleCoeffs { n (2 1 1); delta 0.001; }\n",
    )
    .unwrap();
    run_ok(&job("blockMesh", &[], &case)).await;
    run_ok(&job("decomposePar", &[], &case)).await;
    let j = job("icoFoam", &["-parallel"], &case).mpi(2);
    assert_eq!(j.program, "mpirun");
    assert_eq!(j.args.last().map(String::as_str), Some("-parallel"));
    assert_eq!(j.cores, 2);
    let f = run_ok(&j).await;
    assert_eq!(f.steps, 40);
    let log = std::fs::read_to_string(&f.log).unwrap();
    assert!(log.contains("nProcs : 2"), "{log:.1500}");
    assert!(log.contains("Finalising parallel run"));
}

/// Live (non-zombie) processes whose working directory is `case`.
fn processes_in(case: &Path) -> Vec<(i32, String)> {
    let case = case.canonicalize().unwrap();
    let mut out = Vec::new();
    for e in std::fs::read_dir("/proc").unwrap().flatten() {
        let Ok(pid) = e.file_name().to_string_lossy().parse::<i32>() else {
            continue;
        };
        let Ok(cwd) = std::fs::read_link(e.path().join("cwd")) else {
            continue;
        };
        let stat = std::fs::read_to_string(e.path().join("stat")).unwrap_or_default();
        let zombie = stat
            .rsplit(')')
            .next()
            .and_then(|r| r.split_whitespace().next())
            == Some("Z");
        if cwd == case && !zombie {
            let comm = std::fs::read_to_string(e.path().join("comm")).unwrap_or_default();
            out.push((pid, comm.trim().to_string()));
        }
    }
    out
}

#[tokio::test]
async fn cancelling_an_mpi_run_stops_every_rank_gracefully() {
    if !have("icoFoam") || !have("decomposePar") || !have("mpirun") {
        return;
    }
    let d = tempfile::tempdir().unwrap();
    let case = cavity(d.path(), 100_000);
    std::fs::write(
        case.join("system/decomposeParDict"),
        "FoamFile { version 2.0; format ascii; class dictionary; object decomposeParDict; }\n\
         numberOfSubdomains 2;\nmethod simple;\nsimpleCoeffs { n (2 1 1); delta 0.001; }\n",
    )
    .unwrap();
    run_ok(&job("blockMesh", &[], &case)).await;
    run_ok(&job("decomposePar", &[], &case)).await;
    let cancel = CancelToken::new();
    let (c2, case2) = (cancel.clone(), case.clone());
    let watcher = tokio::spawn(async move {
        // Wait until both ranks run and the solver is time-stepping (its stop-signal handler
        // is installed only after start-up, which takes longer on a loaded machine).
        let deadline = std::time::Instant::now() + Duration::from_secs(60);
        // Ranks step together, so once the master has logged a few steps every rank is past
        // its start-up.
        let stepping = || {
            std::fs::read_to_string(case2.join("log/icoFoam.1.log"))
                .is_ok_and(|l| l.matches("\nTime = ").count() >= 3)
        };
        let ranks = loop {
            let ranks: Vec<_> = processes_in(&case2)
                .into_iter()
                .filter(|(_, c)| c == "icoFoam")
                .collect();
            if (ranks.len() >= 2 && stepping()) || std::time::Instant::now() > deadline {
                break ranks;
            }
            tokio::time::sleep(Duration::from_millis(100)).await;
        };
        c2.cancel();
        ranks
    });
    let r = supervise(
        &job("icoFoam", &["-parallel"], &case).mpi(2),
        &Supervision::default(),
        &cancel,
    )
    .await;
    let ranks = watcher.await.unwrap();
    assert_eq!(ranks.len(), 2, "two ranks were running: {ranks:?}");
    match r {
        Err(RunError::Cancelled { graceful: true, .. }) => {}
        other => panic!("expected a graceful stop, got {other:?}"),
    }
    // Both ranks wrote the stop time.
    for p in ["processor0", "processor1"] {
        assert!(
            !time_dirs(&case.join(p)).is_empty(),
            "{p} wrote no time directory"
        );
    }
    let left = processes_in(&case);
    assert!(left.is_empty(), "processes left behind: {left:?}");
}

#[test]
fn detects_the_installed_openfoam() {
    if !have("foamDictionary") {
        return;
    }
    let inst = pipeline::cfd::foam::version::detect().unwrap();
    // Debian bookworm ships ESI OpenFOAM v1912 (1912.200626).
    assert_eq!(
        inst.version.tag(),
        pipeline::cfd::foam::version::FoamVersion::parse("v1912")
            .unwrap()
            .tag()
    );
}
