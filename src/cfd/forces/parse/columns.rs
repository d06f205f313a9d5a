//! The columns a header names: vectors (force or moment, total or a part, one axis), the
//! `CofR` of Foundation `movingForces`, and named scalars (coefficients).

use serde::Serialize;

use super::header::FileKind;

/// What a vector column measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Quantity {
    /// Force, N.
    Force,
    /// Moment about the CofR, N·m.
    Moment,
    /// Force in the local coordinate system (Foundation v5–v8 `localForces`).
    LocalForce,
    /// Moment in the local coordinate system.
    LocalMoment,
}

/// Contribution a vector column holds.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub enum Component {
    /// Total = pressure + viscous (+ porous).
    Total,
    /// Pressure part.
    Pressure,
    /// Viscous part.
    Viscous,
    /// Porous-media part.
    Porous,
    /// Anything else, by its header name.
    Other(String),
}

/// One numeric column of a file (the time column excluded), as named by its header.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Column {
    /// One axis (0 = x, 1 = y, 2 = z) of a vector.
    Vector {
        quantity: Quantity,
        component: Component,
        axis: usize,
    },
    /// Centre of rotation of Foundation `movingForces`, m.
    CofR { axis: usize },
    /// A named scalar (force coefficients: `Cd`, `Cl(f)`, …).
    Scalar(String),
}

impl Column {
    /// Flat name: `force_total_x`, `moment_pressure_z`, `cofr_y`, `Cl(f)`.
    pub fn name(&self) -> String {
        const AX: [&str; 3] = ["x", "y", "z"];
        match self {
            Column::Vector {
                quantity,
                component,
                axis,
            } => {
                let q = match quantity {
                    Quantity::Force => "force",
                    Quantity::Moment => "moment",
                    Quantity::LocalForce => "localForce",
                    Quantity::LocalMoment => "localMoment",
                };
                let c = match component {
                    Component::Total => "total",
                    Component::Pressure => "pressure",
                    Component::Viscous => "viscous",
                    Component::Porous => "porous",
                    Component::Other(s) => s.as_str(),
                };
                format!("{q}_{c}_{}", AX[*axis])
            }
            Column::CofR { axis } => format!("cofr_{}", AX[*axis]),
            Column::Scalar(s) => s.clone(),
        }
    }
}

pub(super) fn component_from(s: &str) -> Component {
    match s {
        "total" => Component::Total,
        "pressure" => Component::Pressure,
        "viscous" => Component::Viscous,
        "porous" => Component::Porous,
        other => Component::Other(other.to_string()),
    }
}

/// `total_x` in a force/moment file → a vector column; anything else → a scalar.
pub(super) fn column_from_name(name: &str, kind: FileKind) -> Column {
    let quantity = match kind {
        FileKind::Force => Quantity::Force,
        FileKind::Moment => Quantity::Moment,
        FileKind::Coefficients => return Column::Scalar(name.to_string()),
    };
    if let Some((comp, ax)) = name.rsplit_once('_') {
        let axis = match ax {
            "x" => Some(0),
            "y" => Some(1),
            "z" => Some(2),
            _ => None,
        };
        if let Some(axis) = axis
            && !comp.is_empty()
        {
            return Column::Vector {
                quantity,
                component: component_from(comp),
                axis,
            };
        }
    }
    Column::Scalar(name.to_string())
}
