//! Build identity: a hash of everything that decides what the program computes (its sources,
//! templates, manifest and lock file), embedded as `PIPELINE_BUILD_ID`. Stage fingerprints
//! include it, so a work directory's cached results are redone after the code changed even
//! when the crate version did not.

use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

/// What the identity covers, relative to the crate root.
const INPUTS: &[&str] = &[
    "src",
    "templates",
    "assets",
    "Cargo.toml",
    "Cargo.lock",
    "build.rs",
];

fn main() {
    let root = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let mut files = Vec::new();
    for input in INPUTS {
        let path = root.join(input);
        println!("cargo:rerun-if-changed={}", path.display());
        collect(&path, &mut files);
    }
    files.sort();
    let mut hash = Sha256::new();
    for f in &files {
        let rel = f.strip_prefix(&root).unwrap_or(f);
        hash.update(rel.to_string_lossy().as_bytes());
        hash.update([0]);
        hash.update(std::fs::read(f).unwrap_or_default());
        hash.update([0]);
    }
    let digest = hash.finalize();
    let hex: String = digest.iter().take(8).map(|b| format!("{b:02x}")).collect();
    println!("cargo:rustc-env=PIPELINE_BUILD_ID={hex}");
}

/// Every regular file under `path` (or `path` itself).
fn collect(path: &Path, out: &mut Vec<PathBuf>) {
    let Ok(meta) = std::fs::metadata(path) else {
        return;
    };
    if meta.is_file() {
        out.push(path.to_path_buf());
    } else if meta.is_dir() {
        let Ok(entries) = std::fs::read_dir(path) else {
            return;
        };
        for e in entries.flatten() {
            collect(&e.path(), out);
        }
    }
}
