//! Throughput and peak memory of the force parser on a large force.dat.
//!
//! `cargo bench --bench force_parse -- [--mb N] [--plain] [--file PATH] [--out PATH]`
//!
//! Without `--file`, writes a v1912-layout (parenthesised; `--plain`: v2206 plain columns)
//! `force.dat` of at least N MB (default 512) with realistic 8-digit values into a temp dir
//! (`--out PATH` writes it there and keeps it, for `scripts/bench_forces.sh`). Then parses it
//! twice through the real reader (`stitch::stitch_files`, total force kept, 3 columns) and
//! once streaming into a running sum (nothing kept), printing MB/s and the peak resident
//! memory (VmHWM of /proc/self/status, reset before each run through /proc/self/clear_refs).

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use pipeline::cfd::forces::parse::parse_reader;
use pipeline::cfd::forces::tree::Disk;
use pipeline::cfd::forces::{Request, stitch};

fn vm_hwm_kb() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    s.lines()
        .find(|l| l.starts_with("VmHWM:"))?
        .split_whitespace()
        .nth(1)?
        .parse()
        .ok()
}

fn vm_rss_kb() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    s.lines()
        .find(|l| l.starts_with("VmRSS:"))?
        .split_whitespace()
        .nth(1)?
        .parse()
        .ok()
}

/// Process CPU time, s (the machine is shared: wall time alone mixes in other load).
fn cpu_s() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes into the timespec we own.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    if rc != 0 {
        return f64::NAN;
    }
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

/// Reset the peak-RSS counter (Linux: writing 5 to clear_refs).
fn reset_hwm() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// C-style exponent (`e+01`) of Rust's `{:.8e}`.
fn push_sci(out: &mut String, v: f64) {
    use std::fmt::Write as _;
    let start = out.len();
    let _ = write!(out, "{v:.8e}");
    if let Some(p) = out[start..].find('e') {
        let e = start + p + 1;
        let neg = out.as_bytes().get(e) == Some(&b'-');
        let digits_at = if neg { e + 1 } else { e };
        let nd = out.len() - digits_at;
        if !neg {
            out.insert(e, '+');
        }
        if nd < 2 {
            out.insert(e + 1, '0');
        }
    }
}

fn generate(path: &Path, min_bytes: u64, plain: bool) -> std::io::Result<u64> {
    let f = File::create(path)?;
    let mut w = BufWriter::with_capacity(1 << 20, f);
    let head = if plain {
        "# Force         \n# CofR          : (1.50000000e-01 0.00000000e+00 0.00000000e+00)\n#\n# Time          \ttotal_x total_y total_z\tpressure_x pressure_y pressure_z\tviscous_x viscous_y viscous_z\n"
    } else {
        "# Force         \n# CofR          : (1.50000000e-01 0.00000000e+00 0.00000000e+00)\n#\n# Time          \t(total_x total_y total_z)\t(pressure_x pressure_y pressure_z)\t(viscous_x viscous_y viscous_z)\n"
    };
    w.write_all(head.as_bytes())?;
    let mut written = head.len() as u64;
    let mut line = String::with_capacity(256);
    let mut seed: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut rnd = move || {
        // xorshift64*: deterministic pseudo-random digits
        seed ^= seed >> 12;
        seed ^= seed << 25;
        seed ^= seed >> 27;
        (seed.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut i: u64 = 0;
    while written < min_bytes {
        i += 1;
        // Time names as OpenFOAM writes them (shortest text of i·1e-5).
        let t = i as f64 / 1e5;
        line.clear();
        let _ = std::fmt::Write::write_fmt(&mut line, format_args!("{:<16}", format!("{t}")));
        let p = [10.0 + rnd(), 0.1 * (rnd() - 0.5), 55.0 + 5.0 * rnd()];
        let v = [1.6 + 0.1 * rnd(), -0.02 * rnd(), 0.01 * rnd()];
        let tot = [p[0] + v[0], p[1] + v[1], p[2] + v[2]];
        for vec in [tot, p, v] {
            line.push('\t');
            if !plain {
                line.push('(');
            }
            for (k, x) in vec.iter().enumerate() {
                if k > 0 {
                    line.push(' ');
                }
                push_sci(&mut line, *x);
            }
            if !plain {
                line.push(')');
            }
        }
        line.push('\n');
        w.write_all(line.as_bytes())?;
        written += line.len() as u64;
    }
    w.flush()?;
    Ok(written)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut mb: u64 = 512;
    let mut plain = false;
    let mut file: Option<PathBuf> = None;
    let mut out: Option<PathBuf> = None;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--mb" => mb = it.next().and_then(|s| s.parse().ok()).unwrap_or(mb),
            "--plain" => plain = true,
            "--file" => file = it.next().map(PathBuf::from),
            "--out" => out = it.next().map(PathBuf::from),
            _ => {} // `--bench` from cargo
        }
    }
    let tmp = tempfile::tempdir().expect("temp dir");
    let path = match (&file, &out) {
        (Some(f), _) => f.clone(),
        (None, Some(o)) => o.clone(),
        (None, None) => tmp.path().join("0").join("force.dat"),
    };
    if file.is_none() {
        if let Some(d) = path.parent() {
            std::fs::create_dir_all(d).expect("mkdir");
        }
        let t0 = Instant::now();
        let n = generate(&path, mb * 1_000_000, plain).expect("write force.dat");
        eprintln!(
            "generated {} ({:.1} MB) in {:.1} s",
            path.display(),
            n as f64 / 1e6,
            t0.elapsed().as_secs_f64()
        );
        if args.iter().any(|a| a == "--generate-only") {
            return;
        }
    }
    let bytes = std::fs::metadata(&path).expect("stat").len() as f64;
    let baseline = vm_rss_kb().unwrap_or(0);
    println!("file {} : {:.1} MB", path.display(), bytes / 1e6);
    for run in 0..2 {
        reset_hwm();
        let c0 = cpu_s();
        let t0 = Instant::now();
        let h = stitch::stitch_files(&Disk, &[(0.0, None, path.clone())], &Request::force())
            .expect("parse");
        let dt = t0.elapsed().as_secs_f64();
        let dc = cpu_s() - c0;
        let hwm = vm_hwm_kb().unwrap_or(0);
        println!(
            "kept (Fx Fy Fz), run {run}: {} rows in {:.3} s wall = {:.0} MB/s, {:.3} s CPU = {:.0} MB/s; peak RSS {:.1} MB (baseline {:.1} MB; kept data {:.1} MB)",
            h.len(),
            dt,
            bytes / 1e6 / dt,
            dc,
            bytes / 1e6 / dc,
            hwm as f64 / 1024.0,
            baseline as f64 / 1024.0,
            (h.time.capacity() + h.values.capacity()) as f64 * 8.0 / 1e6
        );
        drop(h);
    }
    reset_hwm();
    let c0 = cpu_s();
    let t0 = Instant::now();
    let f = File::open(&path).expect("open");
    let mut sum = 0.0;
    let s = parse_reader(
        std::io::BufReader::with_capacity(1 << 17, f),
        &path,
        &Request::force(),
        |_, v| sum += v[2],
    )
    .expect("parse");
    let dt = t0.elapsed().as_secs_f64();
    let dc = cpu_s() - c0;
    println!(
        "streaming (nothing kept): {} rows in {:.3} s wall = {:.0} MB/s, {:.3} s CPU = {:.0} MB/s; peak RSS {:.1} MB; mean Fz {:.6}",
        s.rows,
        dt,
        bytes / 1e6 / dt,
        dc,
        bytes / 1e6 / dc,
        vm_hwm_kb().unwrap_or(0) as f64 / 1024.0,
        sum / s.rows as f64
    );
}
