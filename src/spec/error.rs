//! Located spec errors: `file:line:col: field `path`: message`, one line each.

use std::fmt;
use std::path::PathBuf;

/// One located problem of a spec: `file:line:col: field `path`: message`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct SpecError {
    /// The spec file as given by the user.
    pub file: PathBuf,
    /// 1-based line, when known.
    pub line: Option<u64>,
    /// 1-based column, when known.
    pub column: Option<u64>,
    /// Field path such as `aero[1].model`, when known.
    pub field: Option<String>,
    /// What is wrong and what was expected.
    pub message: String,
}

impl SpecError {
    /// A problem of the file as a whole (no position, no field).
    pub fn file(file: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        SpecError {
            file: file.into(),
            line: None,
            column: None,
            field: None,
            message: message.into(),
        }
    }
}

impl fmt::Display for SpecError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
            if let Some(col) = self.column {
                write!(f, ":{col}")?;
            }
        }
        write!(f, ": ")?;
        if let Some(field) = &self.field {
            write!(f, "field `{field}`: ")?;
        }
        write!(f, "{}", self.message)
    }
}

/// Every problem found in a spec, in file order (never empty); displayed one per line.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct SpecErrors(Vec<SpecError>);

impl SpecErrors {
    /// The problems, sorted by position (problems without a line first, in the order found).
    pub fn new(mut problems: Vec<SpecError>) -> Self {
        assert!(
            !problems.is_empty(),
            "SpecErrors needs at least one problem"
        );
        problems.sort_by_key(|p| (p.line.is_some(), p.line, p.column));
        SpecErrors(problems)
    }

    /// The first problem (the one a reader meets first in the file).
    pub fn first(&self) -> &SpecError {
        &self.0[0]
    }

    /// All problems.
    pub fn all(&self) -> &[SpecError] {
        &self.0
    }
}

impl From<SpecError> for SpecErrors {
    fn from(e: SpecError) -> Self {
        SpecErrors(vec![e])
    }
}

impl fmt::Display for SpecErrors {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, p) in self.0.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "{p}")?;
        }
        Ok(())
    }
}
