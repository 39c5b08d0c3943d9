//! The Beddoes-Leishman dynamic-stall model in the variant of dos Santos and Marques (2021),
//! beside ONERA.
//!
//! L. G. P. dos Santos and F. D. Marques, "Improvements on the Beddoes-Leishman dynamic
//! stall model for low speed applications", J. Fluids Struct. 106 (2021) 103375 ("D&M"),
//! after J. G. Leishman and T. S. Beddoes, "A semi-empirical model for dynamic stall",
//! J. Am. Helicopter Soc. 34(3) (1989) 3-17 ("L&B").
//!
//! The model is continuous state space ([`equations`]): 8 linear indicial states of the
//! attached flow (circulatory and impulsive, for `C_N` and `C_M`), the lagged incidence
//! that decides stall onset, three lagged separation points (Kirchhoff's, one each for
//! `C_N`, `C_M` and `C_C`, the departure from L&B's one) and two lagged reduced pitch
//! rates; with a discrete memory ([`memory`]) of the last stall onset and the last extremes
//! of the stall ratio, updated once a time step. The vortex loads are algebraic in the time
//! since onset. Time is `τ = U t / b` and angles are radians, as in the rest of the crate.
//!
//! The implementation is ours, from the paper's equations and a reading of the authors'
//! public MATLAB code (luizpancini/BL-DSM-JFS-2021, commit 84e7945) for what the paper
//! leaves open; tests check it against that code's own output
//! (`shared/reference/bl-dsm2021`).

pub mod equations;
pub mod fit_file;
pub mod memory;
pub mod parameters;
pub mod response;

pub use equations::{BeddoesLeishman, BlInput, BlLoads, BlState};
pub use fit_file::{BlFit, Column, BL_SCHEMA_VERSION, DSM2021_NACA0012, MODEL_TAG};
pub use memory::StallMemory;
pub use parameters::{BlParameters, IndicialConstants, Unit};
pub use response::{BlRun, BlSample, PitchCycle, PitchRunSettings};
