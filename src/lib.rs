//! # stallfit
//!
//! Fit ONERA dynamic-stall models to oscillating-airfoil data and predict stall flutter, after
//! W. C. Chen, *A Formulation of Nonlinear Limit Cycle Oscillation Problems in Aircraft
//! Flutter*, MIT 1993 ("the thesis").
//!
//! Conventions: radians inside the library, degrees only in names that say so; time
//! `τ = U t / b`; reduced frequency `k = ω b / U`; a [`signal::HarmonicSet`] is
//! `c0 + s1 sin kτ + c1 cos kτ + s2 sin 2kτ + c2 cos 2kτ` with the pitch motion
//! `α = α0 + αv sin kτ` as the phase reference.
//!
//! ## Example: one row of the thesis's Table 7
//!
//! The published parameters (Tables 2 and 5) predict the lift harmonics of case 1 of Table 6
//! (α0 = 9.8°, αv = 9.9°, k = 0.104); the thesis prints C0 = 0.632, S1 = 0.688, C1 = 0.316,
//! S2 = 0.121, C2 = 0.012.
//!
//! ```
//! use stallfit::aero::FitTable;
//!
//! let model = FitTable::chen1993_table5().model();
//! let response = model.pitch_response(9.8f64.to_radians(), 9.9f64.to_radians(), 0.104);
//! let cl = response.lift.total;
//! let thesis = [0.632, 0.688, 0.316, 0.121, 0.012];
//! for (ours, printed) in cl.to_array().iter().zip(thesis) {
//!     assert!((ours - printed).abs() < 0.0025);
//! }
//! // The moment uses the lift's r values and its own deviation slope b1 = 0.40.
//! assert!(response.moment.total.c0 < 0.0);
//! ```
//!
//! ## Modules
//!
//! Dependence runs one way: [`signal`] (loop files, harmonics) and [`aero`] (the ONERA model)
//! know nothing of fitting or flutter; [`fit`] fits the model to harmonics; [`structure`]
//! holds the wing and its modes; [`flutter`] has linear flutter, the harmonic balance with its
//! branches and boundary, the time-domain simulation, and the stability of every limit cycle
//! (Floquet multipliers of its time-domain orbit, [`flutter::floquet`]); [`report`] writes tables and
//! figures; [`pipeline`] joins every stage from loops to a report folder; the `stallfit` binary
//! only parses arguments and prints. [`numeric`] holds the shared numerical pieces
//! (quadrature, roots, the Dormand-Prince integrator, small stack LU solves).
#![deny(missing_docs)]

pub mod aero;
pub mod error;
pub mod fit;
pub mod flutter;
pub mod numeric;
pub mod pipeline;
pub mod reference;
pub mod report;
pub mod signal;
pub mod structure;

pub use error::{Error, Result};

/// The types and entry points of the path from measured loops to a flutter boundary, for one
/// `use stallfit::prelude::*;`: reading loops and their harmonics, the ONERA model and its fit,
/// the wing, linear flutter, limit-cycle branches and the boundary, the time domain.
pub mod prelude {
    pub use crate::aero::{
        AirfoilModel, FitTable, HarmonicMotion, PitchOscillation, RMode, StaticCurve,
    };
    pub use crate::error::{Error, Result};
    pub use crate::fit::cases::{read_fit_cases, FitCase};
    pub use crate::fit::dynamic::DynamicFitSettings;
    pub use crate::fit::refit::{refit, Refit};
    pub use crate::fit::validate::{validate, Validation};
    pub use crate::flutter::branches::{
        flutter_boundary_of, limit_cycle_branch, BranchFamily, BranchSettings, LimitCyclePoint,
    };
    pub use crate::flutter::harmonic_balance::FlutterModel;
    pub use crate::flutter::linear::{linear_flutter_table, LinearSettings};
    pub use crate::flutter::simulate::{simulate_wing, SimulationSettings};
    pub use crate::numeric::newton::NewtonSettings;
    pub use crate::pipeline::{fit_cases_of, read_manifest, BundledLoops};
    pub use crate::signal::extract::{extract_harmonics, ExtractionSettings};
    pub use crate::signal::{Coefficient, HarmonicSet};
    pub use crate::structure::Wing;
}
