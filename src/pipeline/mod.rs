//! One run from measured loops to a flutter boundary: harmonics of every loop, the ONERA fit,
//! linear flutter, limit-cycle branches and the boundary with the fitted model, and a report
//! folder with tables, figures and an `index.md` that states the provenance.
//!
//! The report is written into a fresh folder beside the target and renamed into place at the
//! end: an interrupted run leaves the previous report (or nothing) behind, never half a
//! report.

mod bundled;
mod compute;
mod index;
mod loops;
pub mod manifest;
pub mod scan;
mod settings;
pub mod summary;
pub mod traced;
mod write;

pub use bundled::{bundled_manifest, BundledLoops};
pub use compute::{compute, FamilyBands, PipelineReport, PREDICTION_FOLDS, STAGES};
pub use loops::{cases_from_file, fit_cases_of, loop_harmonics_of};
pub use manifest::{parse_manifest, read_manifest, LoopSpec};
pub use settings::PipelineSettings;
pub use write::run;
