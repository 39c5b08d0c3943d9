//! Fitting the ONERA model: static curve (convex QP per break point, clarabel) and the
//! r-parabolas (bounded nonlinear least squares, Levenberg-Marquardt on argmin).

pub mod lm;
