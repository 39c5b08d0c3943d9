//! The structure: wing properties, cantilever mode shapes and modal integrals.

pub mod modes;
pub mod nonlinearity;
mod wing;

pub use modes::ModalIntegrals;
pub use nonlinearity::{CubicTorsion, NonlinearityHandle, TorsionNonlinearity};
pub use wing::{Wing, CHEN1993_HARM7D1_WING, CHEN1993_WING};
