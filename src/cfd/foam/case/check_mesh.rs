//! Reading a checkMesh log: checkMesh exits 0 even when mesh checks fail, so the log is the
//! verdict.

use super::CaseError;

/// Parse a checkMesh log: the cell count when it ends with `Mesh OK.`, else the number of
/// failed checks (checkMesh exits 0 even when checks fail).
pub fn check_mesh_log(log: &str) -> Result<u64, CaseError> {
    let cells = log
        .lines()
        .find_map(|l| l.trim().strip_prefix("cells:"))
        .and_then(|s| s.trim().parse::<u64>().ok());
    if let Some(n) = log.lines().find_map(|l| {
        l.trim()
            .strip_prefix("Failed ")
            .and_then(|r| r.strip_suffix(" mesh checks."))
            .and_then(|r| r.parse::<u64>().ok())
    }) {
        return Err(CaseError::MeshCheck {
            failed: n,
            message: format!("checkMesh: Failed {n} mesh checks"),
        });
    }
    match cells {
        Some(c) if log.contains("Mesh OK.") => Ok(c),
        _ => Err(CaseError::MeshCheck {
            failed: 0,
            message: "checkMesh log has no `Mesh OK.` and no cell count (expected a complete checkMesh log)".into(),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_mesh_logs() {
        let ok = "    cells:            42507\n...\nMesh OK.\n\nEnd\n";
        assert_eq!(check_mesh_log(ok).unwrap(), 42507);
        let bad = "    cells:            42507\n ***Zero or negative cell volume detected.\nFailed 2 mesh checks.\n\nEnd\n";
        assert!(matches!(
            check_mesh_log(bad),
            Err(CaseError::MeshCheck { failed: 2, .. })
        ));
        assert!(check_mesh_log("    cells: 10\n").is_err());
    }
}
