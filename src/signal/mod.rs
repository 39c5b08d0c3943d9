//! Signals: the harmonic representation of periodic loops.
//!
//! Loop ingest and harmonic extraction from measured data build on [`HarmonicSet`].

mod harmonic_set;

pub use harmonic_set::HarmonicSet;
