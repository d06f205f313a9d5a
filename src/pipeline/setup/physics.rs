//! The analytical side of the spec resolved into physics types: the wing's structure (which
//! builds the modal model of any morph state), the assumed modes, the damping, the
//! aerodynamic variants, the flight condition, the morph states and the solver settings.

use serde::Serialize;

use crate::physics::aero::{AeroModel, AeroSettings, CompressibilitySettings, LiftSlope};
use crate::physics::flutter::{Flight, SolverSettings};
use crate::physics::structure::{
    self, Damping, ModalModel, ModeSet, StructureError, TelescopicWing, TypicalSection, UniformWing,
};
use crate::pipeline::model;
use crate::spec::{Spec, WingSpec};

/// The wing's structure.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Structure {
    /// A uniform cantilever wing.
    Uniform(UniformWing),
    /// The telescopic box-beam wing (its sections follow the span extension p).
    Telescopic(TelescopicWing),
    /// A two-degree-of-freedom typical section.
    TypicalSection(TypicalSection),
}

/// One aerodynamic variant.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Variant {
    /// Its name in result files.
    pub name: String,
    /// Quasi-steady or Theodorsen strip theory.
    pub model: AeroModel,
    /// The lift-curve slope model.
    pub lift_slope: LiftSlope,
    /// Compressibility (none or Prandtl-Glauert) and the speed of sound.
    pub compressibility: CompressibilitySettings,
}

impl Variant {
    /// The aerodynamic settings of this variant at a morph state (with its time, for tables
    /// against time).
    pub fn settings(&self, time: Option<f64>) -> AeroSettings {
        AeroSettings {
            model: self.model,
            lift_slope: self.lift_slope.clone(),
            time,
        }
    }
}

/// Everything the flutter stage solves, resolved from the spec.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlutterSetup {
    /// The structure.
    pub structure: Structure,
    /// The assumed modes.
    pub modes: ModeSet,
    /// Modal structural damping.
    pub damping: Damping,
    /// The aerodynamic variants, in spec order.
    pub variants: Vec<Variant>,
    /// Density and the speeds of the sweep.
    pub flight: Flight,
    /// The morph states p of an analytical sweep (a single p = 0 without a `morph` section).
    pub extensions: Vec<f64>,
    /// The p-k solver settings.
    pub solver: SolverSettings,
    /// Threads for independent states (0 = all cores). Not serialised: it does not change
    /// a result, so it is not a fingerprint input.
    #[serde(skip_serializing)]
    pub threads: usize,
}

impl FlutterSetup {
    /// Resolve the analytical sections of a validated spec.
    pub fn resolve(spec: &Spec) -> Result<FlutterSetup, StructureError> {
        Ok(FlutterSetup {
            structure: Structure::resolve(spec)?,
            modes: model::modes(spec),
            damping: model::damping(spec),
            variants: spec
                .aero
                .iter()
                .map(|a| Variant {
                    name: a.name.clone(),
                    model: model::aero_model(a),
                    lift_slope: model::lift_slope(a),
                    compressibility: model::compressibility(a),
                })
                .collect(),
            flight: model::flight(spec),
            extensions: spec.extensions(),
            solver: model::solver_settings(spec),
            threads: spec.flutter.threads.unwrap_or(0),
        })
    }

    /// The modal model at span extension `p` (p = 0 for a wing that does not morph).
    pub fn modal_model(&self, p: f64) -> Result<ModalModel, StructureError> {
        self.structure.modal_model(p, &self.modes, &self.damping)
    }
}

impl Structure {
    fn resolve(spec: &Spec) -> Result<Structure, StructureError> {
        Ok(match &spec.wing {
            WingSpec::Uniform(w) => Structure::Uniform(model::uniform(w)),
            WingSpec::Telescopic(w) => Structure::Telescopic(model::telescopic(w)?),
            WingSpec::TypicalSection(t) => {
                Structure::TypicalSection(model::typical_section(t, spec.flight.density))
            }
        })
    }

    /// The modal model at span extension `p` (Rayleigh-Ritz, paper eq. 2-4).
    pub fn modal_model(
        &self,
        p: f64,
        modes: &ModeSet,
        damping: &Damping,
    ) -> Result<ModalModel, StructureError> {
        match self {
            Structure::Uniform(w) => structure::assemble(&structure::uniform(w)?, modes, damping),
            Structure::Telescopic(w) => {
                structure::assemble(&structure::telescopic(w, p)?, modes, damping)
            }
            Structure::TypicalSection(t) => t.to_modal(damping),
        }
    }

    /// Semi-span at extension `p`, m: (1 + p)·S for the telescopic wing (1 for a typical
    /// section, whose results are per unit span).
    pub fn semi_span(&self, p: f64) -> f64 {
        match self {
            Structure::Uniform(w) => w.semi_span,
            Structure::Telescopic(w) => (1.0 + p) * w.semi_span,
            Structure::TypicalSection(_) => 1.0,
        }
    }
}
