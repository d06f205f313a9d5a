//! The fuzzing harness of the parser.

use std::path::Path;

use super::{Request, parse_reader};

/// The fuzzing harness (shared by `fuzz/fuzz_targets/parse_force_file.rs` and the stable
/// stand-in `tests/it/forces_fuzz.rs`): arbitrary bytes must give rows or a typed error, never a
/// panic, and times strictly increase. The first byte picks the file name (dialect hint), the
/// request (columns, `until`, a row limit) and the buffer size, so lines straddle buffer refills; the rest
/// is the file.
#[doc(hidden)]
pub fn fuzz_one(data: &[u8]) {
    const NAMES: [&str; 6] = [
        "force.dat",
        "moment.dat",
        "forces.dat",
        "coefficient.dat",
        "forceCoeffs.dat",
        "force_0.5.dat",
    ];
    let Some((&sel, body)) = data.split_first() else {
        return;
    };
    let name = NAMES[(sel as usize) % NAMES.len()];
    let req = Request {
        force: sel & 0x08 != 0,
        moment: sel & 0x10 != 0,
        coefficients: if sel & 0x20 != 0 {
            vec!["Cl".into(), "Cd(f)".into()]
        } else {
            vec![]
        },
        until: (sel & 0x04 != 0).then_some(0.1),
        row_limit: (sel & 0x02 != 0).then_some(3),
    };
    let cap = 1 + (sel as usize >> 6) * 37;
    let mut rows = 0usize;
    let mut last = f64::NEG_INFINITY;
    let width = req.output_names().len();
    let r = parse_reader(
        std::io::BufReader::with_capacity(cap, body),
        Path::new(name),
        &req,
        |t, v| {
            assert!(t.is_finite() && t > last, "time {t} after {last}");
            assert!(
                req.until.is_none_or(|u| t <= u + 1e-9),
                "time {t} after until"
            );
            last = t;
            assert_eq!(v.len(), width);
            rows += 1;
        },
    );
    if let Ok(s) = r {
        assert_eq!(s.rows, rows);
        assert!(req.row_limit.is_none_or(|n| rows <= n), "{rows} rows");
    }
}
