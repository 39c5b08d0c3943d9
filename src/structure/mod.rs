//! The structure: wing properties, cantilever mode shapes and modal integrals.

pub mod modes;
mod wing;

pub use modes::ModalIntegrals;
pub use wing::{Wing, CHEN1993_WING};
