//! The work directory's path, checked before any stage runs against what OpenFOAM accepts in
//! a file name: OpenFOAM's `fileName` drops whitespace and quotes, its dictionaries read `;`,
//! `{` and `}` as syntax, `$` as a variable and `#` as a directive, so a case under such a
//! path fails deep inside blockMesh with a cryptic fatal error.

use std::path::{Path, PathBuf};

/// The work directory cannot hold an OpenFOAM case.
#[derive(Debug, thiserror::Error)]
pub enum WorkDirError {
    /// The path holds a character OpenFOAM's file names reject.
    #[error(
        "work directory {path}: OpenFOAM cannot use a path containing {what} (character {index}); choose a --work-dir whose absolute path has only ASCII letters, digits and characters such as `/`, `.`, `_`, `-`"
    )]
    Character {
        /// The absolute path.
        path: PathBuf,
        /// The character, described.
        what: String,
        /// Its 1-based position in the absolute path.
        index: usize,
    },
    /// The absolute path could not be formed.
    #[error("work directory {path}: {source}")]
    Io {
        /// The path as given.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
}

/// Why OpenFOAM rejects `c` in a file name, or `None` when it accepts it.
pub fn foam_rejects(c: char) -> Option<String> {
    let named = match c {
        ' ' => "a space",
        '\t' => "a tab",
        '"' | '\'' => "a quote",
        ';' => "`;` (ends a dictionary entry)",
        '{' | '}' => "a brace (opens or closes a sub-dictionary)",
        '$' => "`$` (starts a variable)",
        '#' => "`#` (starts a directive)",
        '\\' => "a backslash",
        _ if c.is_whitespace() || c.is_control() => "whitespace or a control character",
        _ if !c.is_ascii() => return Some(format!("the non-ASCII character {c:?}")),
        _ => return None,
    };
    Some(named.to_string())
}

/// Check the absolute form of `dir` (it need not exist yet) character by character.
pub fn check_foam_path(dir: &Path) -> Result<(), WorkDirError> {
    let abs = std::path::absolute(dir).map_err(|source| WorkDirError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let text = abs.to_string_lossy();
    match text
        .chars()
        .enumerate()
        .find_map(|(i, c)| foam_rejects(c).map(|w| (i, w)))
    {
        Some((i, what)) => Err(WorkDirError::Character {
            path: abs.clone(),
            what,
            index: i + 1,
        }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_openfoam_rejects_are_refused() {
        assert!(check_foam_path(Path::new("/tmp/runs/span_extension-1.5")).is_ok());
        for bad in [
            "/tmp/a b",
            "/tmp/a;b",
            "/tmp/{a}",
            "/tmp/$HOME",
            "/tmp/#x",
            "/tmp/é",
            "/tmp/'q'",
        ] {
            assert!(check_foam_path(Path::new(bad)).is_err(), "{bad}");
        }
        let e = check_foam_path(Path::new("/tmp/my runs"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("a space") && e.contains("character 8"), "{e}");
    }
}
