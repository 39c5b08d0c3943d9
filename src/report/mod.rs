//! Reports: the thesis's tables regenerated, and the writers that print them.

pub mod figures;
pub mod fit;
pub mod fit_figures;
pub mod folder;
pub mod harmonics;
pub mod mach_figures;
pub mod model;
pub mod output;
pub mod simulation;
pub mod tables;
pub mod validation;

pub use output::{
    check_file_target, write_atomically, AtomicFile, Cell, CsvRows, OutputFormat, Table,
};
