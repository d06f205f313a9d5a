//! The column header of a file (the last `# Time ...` comment line): its items expanded to
//! columns, the file kind (title line or file name), and the dialect it shows.

use std::path::Path;

use serde::Serialize;

use super::columns::{Column, Quantity, column_from_name, component_from};
use crate::cfd::forces::ForceError;

/// The file layout, detected from the header (informational: parsing is by column name).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Dialect {
    /// ESI v1606–v2112 `force.dat`/`moment.dat`: `(total_x total_y total_z) (pressure_…) …`.
    EsiVectorParenthesised,
    /// ESI v2206+ `force.dat`/`moment.dat`: plain `total_x total_y total_z …`.
    EsiVectorPlain,
    /// ESI v1606–v1812 `coefficient.dat`: `Cm Cd Cl Cl(f) Cl(r)`.
    EsiCoefficientV1606,
    /// ESI v1906–v2112 `coefficient.dat`: fixed `Cd Cs Cl CmRoll CmPitch CmYaw Cd(f) …`.
    EsiCoefficientV1906,
    /// ESI v2206+ `coefficient.dat`: user-selected, alphabetically sorted coefficients.
    EsiCoefficientV2206,
    /// Foundation 2.1/2.2 `forces.dat` with commas / nested tuples.
    FoundationForcesComma,
    /// Foundation 2.3–v8 (and v9+ with porosity): `forces(pressure viscous porous) moment(s)(…)`.
    FoundationForces3Group,
    /// Foundation v9+: `forces(pressure viscous) moments(pressure viscous)`.
    FoundationForces2Group,
    /// Foundation v12+ `movingForces`: a `CofR` column before the groups.
    FoundationMovingForces,
    /// Foundation `forceCoeffs.dat`: `Cm Cd Cl Cl(f) Cl(r)`.
    FoundationForceCoeffs,
    /// Foundation 2.3–v4 `forceCoeffs.dat` whose header lists the names twice.
    FoundationForceCoeffsDuplicatedHeader,
    /// Anything else with a parseable `# Time` header.
    Generic,
}

/// What the file kind is, from its title line or its name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum FileKind {
    Force,
    Moment,
    Coefficients,
}

/// The parsed column header of one file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Header {
    /// Detected layout.
    pub dialect: Dialect,
    /// Columns after the time, in file order.
    pub columns: Vec<Column>,
    /// Line of the `# Time` header (1-based).
    pub line: usize,
    /// `key : value` comment lines before the header (`CofR`, `Aref`, `liftDir`, …).
    pub meta: Vec<(String, String)>,
}

/// `Time ...` → the rest after the word `Time`.
pub(super) fn strip_time_word(text: &str) -> Option<&str> {
    let rest = text.strip_prefix("Time")?;
    if rest.is_empty() || rest.starts_with([' ', '\t', '(']) {
        Some(rest)
    } else {
        None
    }
}

pub(super) fn kind_from_title_text(text: &str) -> Option<FileKind> {
    let t = text.to_ascii_lowercase();
    if t.starts_with("force coeff") {
        Some(FileKind::Coefficients)
    } else if t.starts_with("moment") {
        Some(FileKind::Moment)
    } else if t.starts_with("force") {
        Some(FileKind::Force)
    } else {
        None
    }
}

pub(super) fn kind_from_name(stem: &str) -> FileKind {
    if stem.starts_with("moment") {
        FileKind::Moment
    } else if stem.starts_with("coefficient") || stem.starts_with("forceCoeffs") {
        FileKind::Coefficients
    } else {
        FileKind::Force
    }
}

/// Parse the text after `# Time` into columns and detect the dialect. `col0` is the byte
/// column of that text on the line, for messages.
pub(super) fn parse_header(
    text: &str,
    kind: FileKind,
    stem: &str,
    path: &Path,
    line: usize,
    col0: usize,
    meta: &[(String, String)],
) -> Result<Header, ForceError> {
    let bad = |Bad { at, reason }| ForceError::BadHeader {
        path: path.to_path_buf(),
        line,
        column: col0 + at + 1,
        reason,
    };
    let chars: Vec<char> = text.chars().collect();
    let mut items = Items {
        chars: &chars,
        kind,
        cols: Vec::new(),
        seen: Seen::default(),
    };
    items.scan().map_err(bad)?;
    let Items { mut cols, seen, .. } = items;
    if cols.is_empty() {
        return Err(bad(Bad {
            at: 0,
            reason: "no columns after `Time`".into(),
        }));
    }
    // Foundation 2.3–v4 forceCoeffs: every name written twice on the header line.
    let mut duplicated = false;
    if kind == FileKind::Coefficients && cols.len().is_multiple_of(2) {
        let h = cols.len() / 2;
        if cols[..h] == cols[h..] {
            cols.truncate(h);
            duplicated = true;
        }
    }
    let dialect = dialect_of(&cols, &seen, duplicated, kind, stem);
    Ok(Header {
        dialect,
        columns: cols,
        line,
        meta: meta.to_vec(),
    })
}

/// A malformed header at character `at` of the text after `Time`.
struct Bad {
    at: usize,
    reason: String,
}

/// What the header's items showed about the layout.
#[derive(Debug, Default)]
struct Seen {
    /// Commas between or inside items (Foundation 2.x).
    comma: bool,
    /// An anonymous group `(total_x total_y total_z)` (ESI ≤ v2112).
    anon: bool,
    /// A named group `forces(…)`, `moment(…)` (Foundation).
    group: bool,
    /// A `CofR` item (Foundation v12 `movingForces`).
    cofr: bool,
    /// A plain vector name `total_x` (ESI ≥ v2206).
    plain_vec: bool,
    /// Members of the force group (pressure, viscous[, porous]).
    group_members: usize,
}

/// The header items, read left to right into columns.
struct Items<'a> {
    chars: &'a [char],
    kind: FileKind,
    cols: Vec<Column>,
    seen: Seen,
}

/// Blanks between header items (commas in Foundation 2.x).
fn is_blank(c: char) -> bool {
    c.is_whitespace() || c == ','
}

impl Items<'_> {
    /// Every item of the header.
    fn scan(&mut self) -> Result<(), Bad> {
        let mut i = 0;
        while i < self.chars.len() {
            let c = self.chars[i];
            if is_blank(c) {
                if c == ',' {
                    self.seen.comma = true;
                }
                i += 1;
                continue;
            }
            if c == ')' {
                return Err(Bad {
                    at: i,
                    reason: "`)` without a matching `(`".into(),
                });
            }
            i = if c == '(' {
                self.anonymous_group(i)?
            } else {
                self.named(i)?
            };
        }
        Ok(())
    }

    /// Inner text of the parenthesised list opening at `open`, and the index after its `)`.
    fn close_of(&self, open: usize) -> Result<(String, usize), Bad> {
        let mut depth = 0usize;
        for (k, &c) in self.chars.iter().enumerate().skip(open) {
            if c == '(' {
                depth += 1;
            } else if c == ')' {
                depth -= 1;
                if depth == 0 {
                    return Ok((self.chars[open + 1..k].iter().collect(), k + 1));
                }
            }
        }
        Err(Bad {
            at: open,
            reason: "`(` without a matching `)`".into(),
        })
    }

    /// `(total_x total_y total_z)` at `open`: a column per name. Returns the index after it.
    fn anonymous_group(&mut self, open: usize) -> Result<usize, Bad> {
        let (inner, next) = self.close_of(open)?;
        self.seen.anon = true;
        self.seen.comma |= inner.contains(',');
        for name in inner.split(|c: char| is_blank(c) || c == '(' || c == ')') {
            if !name.is_empty() {
                self.cols.push(column_from_name(name, self.kind));
            }
        }
        Ok(next)
    }

    /// A plain name, `CofR`, or a named group `forces(pressure viscous)` starting at `s`.
    /// Returns the index after it.
    fn named(&mut self, s: usize) -> Result<usize, Bad> {
        let chars = self.chars;
        let mut i = s;
        while i < chars.len() && !is_blank(chars[i]) && chars[i] != '(' && chars[i] != ')' {
            i += 1;
        }
        let ident: String = chars[s..i].iter().collect();
        if i < chars.len() && chars[i] == '(' {
            let (inner, next) = self.close_of(i)?;
            self.group(&ident, &inner, s)?;
            return Ok(next);
        }
        if ident == "CofR" {
            self.seen.cofr = true;
            self.cols.extend((0..3).map(|axis| Column::CofR { axis }));
            return Ok(i);
        }
        let col = column_from_name(&ident, self.kind);
        self.seen.plain_vec |= matches!(col, Column::Vector { .. });
        self.cols.push(col);
        Ok(i)
    }

    /// `ident(inner)` at `at`: 3 columns per member of a force or moment group, else one
    /// scalar named `ident(inner)` (a coefficient such as `Cl(f)`).
    fn group(&mut self, ident: &str, inner: &str, at: usize) -> Result<(), Bad> {
        let quantity = match ident {
            "forces" | "force" => Quantity::Force,
            "moment" | "moments" => Quantity::Moment,
            "localForces" => Quantity::LocalForce,
            "localMoments" => Quantity::LocalMoment,
            _ => {
                self.cols.push(Column::Scalar(format!("{ident}({inner})")));
                return Ok(());
            }
        };
        self.seen.group = true;
        self.seen.comma |= inner.contains(',');
        let members: Vec<&str> = inner.split(is_blank).filter(|s| !s.is_empty()).collect();
        if members.is_empty() {
            return Err(Bad {
                at,
                reason: format!("group `{ident}()` lists no members"),
            });
        }
        if quantity == Quantity::Force {
            self.seen.group_members = members.len();
        }
        for m in members {
            let component = component_from(m);
            for axis in 0..3 {
                self.cols.push(Column::Vector {
                    quantity,
                    component: component.clone(),
                    axis,
                });
            }
        }
        Ok(())
    }
}

/// The dialect a header shows: Foundation groups (comma, moving, 3 or 2 members), ESI
/// vectors (parenthesised or plain), or a coefficient layout recognised by its names.
fn dialect_of(
    cols: &[Column],
    seen: &Seen,
    duplicated: bool,
    kind: FileKind,
    stem: &str,
) -> Dialect {
    if seen.group {
        if seen.comma {
            Dialect::FoundationForcesComma
        } else if seen.cofr {
            Dialect::FoundationMovingForces
        } else if seen.group_members >= 3 {
            Dialect::FoundationForces3Group
        } else {
            Dialect::FoundationForces2Group
        }
    } else if seen.anon {
        Dialect::EsiVectorParenthesised
    } else if seen.plain_vec {
        Dialect::EsiVectorPlain
    } else if kind == FileKind::Coefficients {
        coefficient_dialect(cols, duplicated, stem)
    } else {
        Dialect::Generic
    }
}

/// The dialect of a coefficient file, from its column names.
fn coefficient_dialect(cols: &[Column], duplicated: bool, stem: &str) -> Dialect {
    let names: Vec<String> = cols.iter().map(Column::name).collect();
    let foundation = stem.starts_with("forceCoeffs");
    let is = |list: &[&str]| names.iter().map(String::as_str).eq(list.iter().copied());
    if duplicated {
        Dialect::FoundationForceCoeffsDuplicatedHeader
    } else if is(&["Cm", "Cd", "Cl", "Cl(f)", "Cl(r)"]) {
        if foundation {
            Dialect::FoundationForceCoeffs
        } else {
            Dialect::EsiCoefficientV1606
        }
    } else if names.len() == 12 && names[..4] == ["Cd", "Cs", "Cl", "CmRoll"] {
        Dialect::EsiCoefficientV1906
    } else if names.windows(2).all(|w| w[0] <= w[1]) {
        Dialect::EsiCoefficientV2206
    } else {
        Dialect::Generic
    }
}
