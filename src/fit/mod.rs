//! Fitting the ONERA model: static curve (convex QP per break point, clarabel) and the
//! r-parabolas (bounded nonlinear least squares, Levenberg-Marquardt on argmin).

pub mod attached;
pub mod beddoes_leishman;
mod break_search;
pub mod cases;
pub mod dynamic;
pub mod hinges;
pub mod lm;
pub mod mach_nodes;
pub mod moment_form;
pub mod outcome;
pub mod polar;
mod provenance;
pub mod published;
pub mod r_mode_choice;
pub mod refit;
pub mod settings;
pub mod static_fit;
pub mod uncertainty;
pub mod validate;
