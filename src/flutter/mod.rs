//! Flutter analyses of the wing: linear flutter and divergence, the harmonic-balance
//! equations of stall flutter with their branches and boundary, and the time-domain
//! simulation that checks them.

pub mod branches;
pub mod harmonic_balance;
pub mod linear;
pub mod section;
pub mod simulate;
pub mod time_domain;

pub use linear::{
    divergence_speed, linear_flutter_table, pade_eigenvalues, pade_flutter, ug_flutter, ug_sweep,
    FlutterPoint, LinearFlutterResult, LinearSettings, UgBranch, UgPoint,
};
pub use section::{AeroelasticSection, SectionModel};
