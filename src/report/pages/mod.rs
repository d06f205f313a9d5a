//! The report pages of a run: which figures and tables `report.html` has, composed from the
//! result rows ([`crate::results`]) and written next to them.
//!
//! - [`analytical`]: flutter against span extension and the V-g / V-f curves of the first and
//!   last state of each variant, with the summary table;
//! - [`cfd`]: lift during and after the morph and flutter against time, with a table of the
//!   start and end of each phase.

pub mod analytical;
pub mod cfd;

/// What a page says about the run itself.
#[derive(Debug, Clone, Copy)]
pub struct RunInfo<'a> {
    /// The pipeline's name (in the titles).
    pub name: &'a str,
    /// The pipeline's description (a note under the page title).
    pub description: Option<&'a str>,
}

impl RunInfo<'_> {
    /// The notes under the page title.
    fn notes(&self) -> Vec<String> {
        self.description.iter().map(|d| d.to_string()).collect()
    }
}

/// A table cell of an optional value: three decimals, or "–" when absent.
fn cell(v: Option<f64>) -> String {
    v.map_or("–".to_string(), |x| format!("{x:.3}"))
}

/// Column headers from string literals.
fn headers(names: &[&str]) -> Vec<String> {
    names.iter().map(|s| s.to_string()).collect()
}
