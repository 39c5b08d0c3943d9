//! The ONERA dynamic-stall model (thesis sections 3.2-3.3, Appendices A, B and D).
//!
//! Radians inside; reduced frequency `k = ω b / U`; time `τ = U t / b`.

pub mod beddoes_leishman;
mod coefficients;
mod data_range;
mod fit_table;
mod loops;
mod mach_nodes;
mod motion;
mod onera;
mod parameter_ranges;
mod scalar;
mod stall_model;
mod static_curve;
mod synth;
pub mod theodorsen;
mod varying_r;

pub use coefficients::{LinearCoefficients, R3Form, RParabolas, RValues};
pub use data_range::{Condition, OutsideSpan};
pub use fit_table::{
    BreakPoint, DataRange, FitTable, ForceSection, Provenance, CHEN1993_HARM7D1, CHEN1993_TABLE5,
    MOMENT_SLOPE_LIMIT_PER_RAD, PARAMETER_RANGES, SCHEMA_VERSION, ZERO_ANGLE_LIFT_LIMIT,
    ZERO_ANGLE_MOMENT_LIMIT,
};
pub use loops::LoopPoint;
pub use mach_nodes::MachNode;
pub use motion::{
    check_amplitude_deg, check_amplitude_rad, check_angle_deg, AngleOfAttack, HarmonicMotion,
    PitchOscillation,
};
pub use onera::{
    stall_response_in_alpha_phase, to_motion_phase, AirfoilModel, AirfoilResponse, ForceModel,
    ForceResponse, MomentR,
};
pub use scalar::{constant, Scalar};
pub use stall_model::StallModelFit;
pub use static_curve::{Hinge, StallDeviation, StaticCurve, MAX_HINGES, NO_FURTHER_HINGES};
pub use synth::{
    synthesize, synthesize_into, synthesize_loop, synthesize_loop_into, PitchLoop, SynthLayout,
    SynthSample, SynthSettings,
};
pub use varying_r::{
    stall_response_varying_r, stall_responses_varying_r_shared, RMode,
    HARMONICS as VARYING_R_HARMONICS,
};
