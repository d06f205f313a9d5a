//! What program computed a result: the crate version and the build identity (a hash of the
//! sources, templates and lock file taken at build time by `build.rs`).

/// The crate version, e.g. `0.1.0`.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The build identity: 16 hex digits of a SHA-256 over the sources, templates, assets,
/// `Cargo.toml` and `Cargo.lock`.
pub const BUILD_ID: &str = env!("PIPELINE_BUILD_ID");

/// Version and build identity as one string, e.g. `0.1.0+3f2a…`: what stage fingerprints
/// and provenance records name as the program.
pub fn identity() -> String {
    format!("{VERSION}+{BUILD_ID}")
}
