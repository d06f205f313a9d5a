//! YAML to typed spec: serde-saphyr (a maintained, panic-free parser that locates every error
//! class, missing fields and duplicate keys included) with serde_path_to_error for the field
//! path. Both stay behind this module.

use std::cell::RefCell;
use std::path::Path;

use super::SpecError;

/// Deserialize YAML into `T`, turning every error into a located [`SpecError`].
pub(super) fn parse_yaml<T: serde::de::DeserializeOwned>(
    text: &str,
    file: &Path,
) -> Result<T, SpecError> {
    let path = RefCell::new(None::<String>);
    let result = serde_saphyr::with_deserializer_from_str(text, |de| {
        serde_path_to_error::deserialize::<_, T>(de).map_err(|e| {
            let p = e.path().to_string();
            if p != "?" && p != "." {
                *path.borrow_mut() = Some(p);
            }
            e.into_inner()
        })
    });
    result.map_err(|e| {
        let loc = e.location();
        SpecError {
            file: file.to_path_buf(),
            line: loc.map(|l| l.line()),
            column: loc.map(|l| l.column()),
            field: path.into_inner(),
            message: bare_message(&e.to_string()),
        }
    })
}

/// The first line of a serde-saphyr message without its `error: line L column C: ` prefix.
fn bare_message(rendered: &str) -> String {
    let first = rendered.lines().next().unwrap_or("invalid YAML").trim();
    let first = first.strip_prefix("error: ").unwrap_or(first);
    let msg = match first.find(": ") {
        Some(i) if first[..i].starts_with("line ") => &first[i + 2..],
        _ => first,
    };
    let msg = msg.replace(", set DuplicateKeyPolicy in Options if acceptable", "");
    if msg.starts_with("multiple YAML documents detected") {
        return "a second YAML document starts here (`---`); a spec is one document".to_string();
    }
    if let Some(what) = msg.strip_prefix("budget breached: ") {
        return format!(
            "the YAML is beyond the parser's limits ({what}); a pipeline spec is far smaller (is this the right file?)"
        );
    }
    match msg.as_str() {
        "invalid floating point" => "expected a number".to_string(),
        "expected string scalar" => "expected a single value, found a list or map".to_string(),
        _ => msg,
    }
}
