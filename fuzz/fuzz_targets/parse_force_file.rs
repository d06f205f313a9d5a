//! Fuzz the force-file parser: arbitrary bytes must give rows or a typed error, never a
//! panic. The first byte picks the file name (dialect hint) and the request; the rest is fed
//! through a small BufReader so lines straddle buffer refills.
//!
//! `cargo +nightly fuzz run parse_force_file` (from the crate root; seeds: the fixtures).
#![no_main]

use std::io::BufReader;
use std::path::Path;

use libfuzzer_sys::fuzz_target;
use pipeline::forces::Request;
use pipeline::forces::parse::parse_reader;

const NAMES: [&str; 6] = [
    "force.dat",
    "moment.dat",
    "forces.dat",
    "coefficient.dat",
    "forceCoeffs.dat",
    "force_0.5.dat",
];

fuzz_target!(|data: &[u8]| {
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
    };
    let cap = 1 + (sel as usize >> 6) * 37;
    let mut rows = 0usize;
    let width = req.output_names().len();
    let r = parse_reader(
        BufReader::with_capacity(cap, body),
        Path::new(name),
        &req,
        |t, v| {
            assert!(t.is_finite());
            assert_eq!(v.len(), width);
            rows += 1;
        },
    );
    if let Ok(s) = r {
        assert_eq!(s.rows, rows);
    }
});
