//! Signals: loop ingest and Fourier harmonic extraction (the first stage of the pipeline).
//!
//! Phases are radians; a harmonic set is referenced to the pitch motion
//! `α = α0 + αv sin φ` (docs/DESIGN.md).

mod coefficient;
pub mod extract;
pub mod fourier;
pub mod glasgow;
mod harmonic_set;
pub mod ingest;
pub mod plausibility;

pub use coefficient::Coefficient;
pub use fourier::FourierSeries;
pub use harmonic_set::HarmonicSet;
