//! Fourier harmonics of measured loops, referenced to the pitch motion.
//!
//! Three kinds of file (see [`super::ingest`]):
//! - **phase histories** (`phase_deg`): the phase is given; the record is cut into cycles of
//!   2π from its first sample and streamed cycle by cycle;
//! - **time histories** (`time_s` with `alpha_deg`): a first pass finds the range of α, a
//!   second cuts cycles at the upward crossings of its mid value (with hysteresis against noise),
//!   sets the phase linearly in time within each cycle and turns each cycle's harmonics so that
//!   α is a pure sine, `α = α0 + αv sin φ`;
//! - **traced loops** (`alpha_deg` in traversal order, no abscissa): the phase is recovered from
//!   `α = α0 + αv sin φ`, `φ = asin(δ)` on the upstroke and `π - asin(δ)` on the downstroke.
//!
//! Cycles with a uniform phase grid go through the FFT; others through a weighted
//! least-squares fit. Results are averaged over whole cycles; the cycle-to-cycle scatter
//! (standard error of the mean) is the uncertainty, or the least-squares standard error when
//! there is one cycle. Memory is one cycle, except for traced loops (one loop).

use super::fourier::{phase_weights, CycleDesign, CycleFit, FourierSeries, UniformCycleFft};
use super::ingest::{Abscissa, AngleUnit, InputFormat, LoopReader, Sample};
use crate::error::{Error, Result};
use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::path::{Path, PathBuf};

mod cycle;
mod phase;
mod time;
mod traced;

pub use cycle::SINGLE_CYCLE_RESIDUAL_SHARE;

/// Settings of the harmonic extraction.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ExtractionSettings {
    /// Number of harmonics fitted (2 by default: the thesis's set).
    pub harmonics: usize,
    /// Coefficient columns to analyse; all known ones when empty.
    pub coefficients: Vec<String>,
    /// Mean angle of the motion, radians, when known: used where the file has no α column,
    /// checked against it where it has one (see [`MOTION_TOLERANCE_DEG`]).
    pub alpha0_rad: Option<f64>,
    /// Amplitude of the motion, radians, when known (used or checked as `alpha0_rad`).
    pub alphav_rad: Option<f64>,
    /// Semi-chord `b`, metres, to turn a measured frequency into `k = ω b / U`.
    pub semichord_m: Option<f64>,
    /// Flow speed `U`, m/s.
    pub speed_mps: Option<f64>,
    /// Smallest share of a cycle a stretch of phase history must cover to count (0.9).
    pub min_cycle_coverage: f64,
    /// The reader to use ([`InputFormat::Auto`]: from the file's content).
    pub input_format: InputFormat,
}

impl Default for ExtractionSettings {
    fn default() -> Self {
        Self {
            harmonics: 2,
            coefficients: Vec::new(),
            alpha0_rad: None,
            alphav_rad: None,
            semichord_m: None,
            speed_mps: None,
            min_cycle_coverage: 0.9,
            input_format: InputFormat::Auto,
        }
    }
}

/// The harmonics of one coefficient of one file.
#[derive(Debug, Clone, PartialEq)]
pub struct CoefficientHarmonics {
    /// Column name (`cl`, `cm`, ...).
    pub name: String,
    /// Fourier series, averaged over the cycles.
    pub series: FourierSeries,
    /// Standard error of each coefficient (order `a0, s1, c1, ...`).
    pub standard_error: Vec<f64>,
    /// rms of the data minus the fitted series, pooled over the cycles: the floor any model
    /// of this many harmonics has on the loop.
    pub rms_residual: f64,
    /// The loop's range: largest minus smallest sample (over all cycles used).
    pub range: f64,
}

/// The result of analysing one loop file.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopHarmonics {
    /// The file.
    pub path: PathBuf,
    /// Kind of file.
    pub kind: Abscissa,
    /// Mean angle `α0`, radians (from the data or the settings).
    pub alpha0_rad: Option<f64>,
    /// Amplitude `αv`, radians (from the data or the settings).
    pub alphav_rad: Option<f64>,
    /// Oscillation frequency, Hz (time histories).
    pub frequency_hz: Option<f64>,
    /// Reduced frequency `k = ω b / U` (time histories with semi-chord and speed).
    pub reduced_frequency: Option<f64>,
    /// Whole cycles used.
    pub cycles: usize,
    /// Stretches of less than a cycle left out.
    pub partial_cycles_dropped: usize,
    /// One entry per coefficient column.
    pub coefficients: Vec<CoefficientHarmonics>,
    /// The flow the record was measured in, where the file says (a Glasgow run's record).
    pub flow: FlowConditions,
}

/// The flow an oscillation was measured in, each where known.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FlowConditions {
    /// Free-stream Mach number.
    pub mach: Option<f64>,
    /// Reynolds number on the chord.
    pub reynolds: Option<f64>,
    /// Free-stream speed, m/s.
    pub speed_mps: Option<f64>,
}

pub(super) fn data_error(path: &Path, line: u64, message: String) -> Error {
    crate::error::data_error(path, line, None, message)
}

/// Largest backward step of phase (radians) taken as tracing noise: a thousandth of a cycle.
pub(super) const PHASE_NOISE: f64 = TAU * 1e-3;

/// Puts a cycle's samples in phase order (stable; a no-op for ordered records).
pub(super) fn sort_by_phase(buf: &mut CycleBuffer) {
    if buf.abscissa.windows(2).all(|w| w[0] <= w[1]) {
        return;
    }
    let mut order: Vec<usize> = (0..buf.len()).collect();
    order.sort_by(|&a, &b| buf.abscissa[a].total_cmp(&buf.abscissa[b]));
    let permute = |v: &mut Vec<f64>| *v = order.iter().map(|&i| v[i]).collect();
    permute(&mut buf.abscissa);
    permute(&mut buf.alpha);
    buf.values.iter_mut().for_each(permute);
}

/// One cycle's samples, in phase order.
#[derive(Default)]
pub(super) struct CycleBuffer {
    pub(super) first_line: u64,
    pub(super) abscissa: Vec<f64>,
    pub(super) alpha: Vec<f64>,
    pub(super) values: Vec<Vec<f64>>,
}

impl CycleBuffer {
    pub(super) fn new(channels: usize) -> Self {
        Self::with_capacity(channels, 0)
    }
    pub(super) fn push(&mut self, s: &Sample) {
        if self.abscissa.is_empty() {
            self.first_line = s.line;
        }
        self.abscissa.push(s.abscissa);
        self.alpha.push(s.alpha);
        for (v, x) in self.values.iter_mut().zip(&s.values) {
            v.push(*x);
        }
    }
    /// An empty buffer with room for `samples` samples of `channels` coefficients.
    pub(super) fn with_capacity(channels: usize, samples: usize) -> Self {
        Self {
            first_line: 0,
            abscissa: Vec::with_capacity(samples),
            alpha: Vec::with_capacity(samples),
            values: vec![Vec::with_capacity(samples); channels],
        }
    }
    pub(super) fn len(&self) -> usize {
        self.abscissa.len()
    }
    pub(super) fn clear(&mut self) {
        self.abscissa.clear();
        self.alpha.clear();
        self.values.iter_mut().for_each(Vec::clear);
    }
}

/// Fits of one cycle: α (when present) and every coefficient.
pub(super) struct CycleResult {
    pub(super) alpha: Option<FourierSeries>,
    pub(super) fits: Vec<CycleFit>,
    /// Smallest and largest sample of each coefficient.
    pub(super) extremes: Vec<(f64, f64)>,
}

/// Smallest and largest of some samples.
pub(super) fn extremes(values: &[f64]) -> (f64, f64) {
    values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(*v), hi.max(*v))
        })
}

/// Running mean and scatter of one signal's cycle fits (Welford's update), so that memory
/// does not grow with the number of cycles.
pub(super) struct RunningSeries {
    pub(super) cycles: usize,
    pub(super) mean: Vec<f64>,
    m2: Vec<f64>,
    /// Least-squares standard errors of the first cycle (used when there is only one).
    pub(super) first_standard_error: Vec<f64>,
    pub(super) weighted_ssr: f64,
    pub(super) samples: usize,
    /// Smallest and largest sample seen.
    pub(super) extremes: (f64, f64),
}

impl Default for RunningSeries {
    fn default() -> Self {
        Self {
            cycles: 0,
            mean: Vec::new(),
            m2: Vec::new(),
            first_standard_error: Vec::new(),
            weighted_ssr: 0.0,
            samples: 0,
            extremes: (f64::INFINITY, f64::NEG_INFINITY),
        }
    }
}

impl RunningSeries {
    pub(super) fn add(&mut self, fit: &CycleFit) {
        let x = fit.series.to_vec();
        if self.cycles == 0 {
            self.mean = vec![0.0; x.len()];
            self.m2 = vec![0.0; x.len()];
            self.first_standard_error = fit.standard_error.clone();
        }
        self.cycles += 1;
        let n = self.cycles as f64;
        for ((m, m2), xi) in self.mean.iter_mut().zip(&mut self.m2).zip(&x) {
            let d = xi - *m;
            *m += d / n;
            *m2 += d * (xi - *m);
        }
        self.weighted_ssr += fit.rms_residual.powi(2) * fit.samples as f64;
        self.samples += fit.samples;
    }

    pub(super) fn series(&self) -> FourierSeries {
        FourierSeries::from_slice(&self.mean)
    }

    /// Standard error of the mean over cycles, or the least-squares one for a single cycle.
    pub(super) fn standard_error(&self) -> Vec<f64> {
        let n = self.cycles;
        if n >= 2 {
            self.m2
                .iter()
                .map(|m2| (m2 / (n - 1) as f64 / n as f64).sqrt())
                .collect()
        } else {
            self.first_standard_error.clone()
        }
    }
}

/// Accumulates cycle results into averages and scatter.
pub(super) struct Accumulator {
    pub(super) names: Vec<String>,
    pub(super) harmonics: usize,
    pub(super) alpha: RunningSeries,
    pub(super) fits: Vec<RunningSeries>,
    pub(super) fft: Option<(usize, UniformCycleFft)>,
}

impl Accumulator {
    pub(super) fn new(names: Vec<String>, harmonics: usize) -> Self {
        let n = names.len();
        Self {
            names,
            harmonics,
            alpha: RunningSeries::default(),
            fits: (0..n).map(|_| RunningSeries::default()).collect(),
            fft: None,
        }
    }

    /// Fits one cycle given its phases (radians, increasing). `uniform` allows the FFT path
    /// when the phases lie on a uniform grid over the cycle.
    pub(super) fn fit(
        &mut self,
        path: &Path,
        line: u64,
        phases: &[f64],
        buf: &CycleBuffer,
        uniform: bool,
    ) -> Result<CycleResult> {
        let h = self.harmonics;
        let n = phases.len();
        if n <= 1 + 2 * h {
            return Err(data_error(
                path,
                line,
                format!(
                    "a cycle has {n} points, too few for {} Fourier coefficients",
                    1 + 2 * h
                ),
            ));
        }
        let grid = uniform && {
            let step = TAU / n as f64;
            phases
                .iter()
                .enumerate()
                .all(|(j, p)| (p - phases[0] - step * j as f64).abs() < 1e-9)
        };
        let weights = phase_weights(phases);
        let design = CycleDesign::new(phases, &weights, h).ok_or_else(|| {
            data_error(
                path,
                line,
                "the cycle's phases do not determine the harmonics (too few distinct phases)"
                    .into(),
            )
        })?;
        let mut one = |values: &[f64]| -> Result<CycleFit> {
            let ls = design.fit(values);
            if !grid {
                return Ok(ls);
            }
            // Uniform grid: the FFT gives the coefficients; keep the residual statistics.
            let fft = match &mut self.fft {
                Some((len, f)) if *len == n => f,
                slot => {
                    *slot = Some((n, UniformCycleFft::new(n)));
                    &mut slot.as_mut().expect("just set").1
                }
            };
            let series = fft.series(values, phases[0], h);
            Ok(CycleFit { series, ..ls })
        };
        let alpha = if buf.alpha.iter().all(|a| a.is_finite()) {
            Some(one(&buf.alpha)?.series)
        } else {
            None
        };
        let fits = buf
            .values
            .iter()
            .map(|v| one(v))
            .collect::<Result<Vec<_>>>()?;
        let extremes = buf.values.iter().map(|v| extremes(v)).collect();
        Ok(CycleResult {
            alpha,
            fits,
            extremes,
        })
    }

    pub(super) fn add(&mut self, r: CycleResult) {
        if let Some(a) = r.alpha {
            self.alpha.add(&CycleFit {
                series: a,
                rms_residual: 0.0,
                standard_error: Vec::new(),
                samples: 0,
            });
        }
        for ((store, f), (lo, hi)) in self.fits.iter_mut().zip(&r.fits).zip(&r.extremes) {
            store.add(f);
            store.extremes = (store.extremes.0.min(*lo), store.extremes.1.max(*hi));
        }
    }

    pub(super) fn cycles(&self) -> usize {
        self.fits.first().map_or(0, |f| f.cycles)
    }

    /// Averages: (α series, coefficient harmonics).
    pub(super) fn finish(self) -> (Option<FourierSeries>, Vec<CoefficientHarmonics>) {
        let alpha = (self.alpha.cycles > 0).then(|| self.alpha.series());
        let coefficients = self
            .names
            .into_iter()
            .zip(self.fits)
            .map(|(name, run)| CoefficientHarmonics {
                name,
                series: run.series(),
                standard_error: run.standard_error(),
                rms_residual: (run.weighted_ssr / run.samples.max(1) as f64).sqrt(),
                range: run.extremes.1 - run.extremes.0,
            })
            .collect();
        (alpha, coefficients)
    }
}

/// Extracts the harmonics of every coefficient column of a loop file.
///
/// ```
/// use stallfit::prelude::*;
///
/// // An exact phase history of the published model at Table 6's case 1
/// // (α = 9.8 + 9.9 sin kτ deg, k = 0.104; data/synthetic/README.md).
/// let file = concat!(env!("CARGO_MANIFEST_DIR"), "/data/synthetic/case1_phase_exact.csv");
/// let h = extract_harmonics(file.as_ref(), &ExtractionSettings::default())?;
/// assert!((h.alpha0_rad.unwrap().to_degrees() - 9.8).abs() < 1e-6);
/// let cl = h.coefficients.iter().find(|c| c.name == "cl").unwrap();
/// // The thesis's analytical C_L of case 1 (Table 7): C0 0.632, S1 0.688, C1 0.316.
/// let printed = [0.632, 0.688, 0.316, 0.121, 0.012];
/// for (ours, theirs) in cl.series.to_harmonic_set().to_array().iter().zip(printed) {
///     assert!((ours - theirs).abs() < 0.0025);
/// }
/// # Ok::<(), stallfit::Error>(())
/// ```
pub fn extract_harmonics(path: &Path, settings: &ExtractionSettings) -> Result<LoopHarmonics> {
    settings.validate()?;
    let reader = LoopReader::open_as(path, &settings.coefficients, settings.input_format)?;
    extract_from(reader, settings)
}

/// Extracts the harmonics of a record held in memory, by the same path as a file's
/// ([`extract_harmonics`]): the table is read as the file with its column names for a header
/// would be ([`crate::signal::ingest::LoopReader::from_table`]).
///
/// ```
/// use stallfit::prelude::*;
/// use stallfit::signal::extract::extract_harmonics_of_table;
/// use stallfit::signal::ingest::LoopTable;
///
/// // C_L = 0.5 + 0.3 sin φ + 0.1 cos φ on a uniform phase grid.
/// let phase: Vec<f64> = (0..72).map(|i| 5.0 * i as f64).collect();
/// let cl = phase.iter().map(|p| {
///     let r = p.to_radians();
///     0.5 + 0.3 * r.sin() + 0.1 * r.cos()
/// }).collect();
/// let table = LoopTable::new("<arrays>", vec![("phase_deg".into(), phase), ("cl".into(), cl)]);
/// let h = extract_harmonics_of_table(table, &ExtractionSettings::default())?;
/// let got = h.coefficients[0].series.to_harmonic_set().to_array();
/// for (g, want) in got.iter().zip([0.5, 0.3, 0.1, 0.0, 0.0]) {
///     assert!((g - want).abs() < 1e-12);
/// }
/// # Ok::<(), stallfit::Error>(())
/// ```
pub fn extract_harmonics_of_table(
    table: crate::signal::ingest::LoopTable,
    settings: &ExtractionSettings,
) -> Result<LoopHarmonics> {
    settings.validate()?;
    let reader = LoopReader::from_table(table, &settings.coefficients)?;
    extract_from(reader, settings)
}

/// The extraction of [`extract_harmonics`] from an open reader.
fn extract_from(reader: LoopReader, settings: &ExtractionSettings) -> Result<LoopHarmonics> {
    let path = reader.path().to_path_buf();
    let path = path.as_path();
    let alpha_unit = reader.columns().alpha_unit();
    let h = match reader.columns().abscissa {
        Abscissa::Phase => phase::phase_history(reader, settings),
        Abscissa::CycleAngle => cycle::cycle_angle(reader, settings),
        Abscissa::Time => time::time_history(reader, settings),
        Abscissa::Traced => traced::traced_loop(reader, settings),
    }?;
    // Finite cells can still sum past the largest double (values near 1e308): say so rather
    // than print inf or NaN.
    for c in &h.coefficients {
        let s = &c.series;
        let finite = s.mean.is_finite()
            && s.sin.iter().chain(&s.cos).all(|x| x.is_finite())
            && c.rms_residual.is_finite()
            && c.standard_error.iter().all(|x| x.is_finite());
        if !finite {
            return Err(crate::error::data_error(
                path,
                1,
                Some(&c.name),
                "the harmonics overflow: the values are too large to sum in double precision"
                    .into(),
            ));
        }
    }
    for (name, v) in [("alpha0", h.alpha0_rad), ("alphav", h.alphav_rad)] {
        if v.is_some_and(|x| !x.is_finite()) {
            return Err(crate::error::data_error(
                path,
                1,
                Some(name),
                "the motion's harmonics overflow: the angles are too large".into(),
            ));
        }
    }
    check_plausible(&h, alpha_unit)?;
    Ok(h)
}

/// Refuses a record whose motion, coefficients or reduced frequency no airfoil test gives
/// (the table of [`super::plausibility`]); `alpha_unit` is the α column's unit, if it has one.
fn check_plausible(h: &LoopHarmonics, alpha_unit: Option<AngleUnit>) -> Result<()> {
    use super::plausibility as p;
    if let (Some(a0), Some(av)) = (h.alpha0_rad, h.alphav_rad) {
        p::check_motion_peak(&h.path, a0, av, alpha_unit == Some(AngleUnit::Radians))?;
    }
    for c in &h.coefficients {
        p::check_coefficient_peak(&h.path, 1, &c.name, c.series.mean.abs() + c.range / 2.0)?;
    }
    if let Some(av) = h.alphav_rad.filter(|_| alpha_unit.is_some()) {
        for c in &h.coefficients {
            p::check_swing_against_motion(
                &h.path,
                &c.name,
                c.range,
                av,
                alpha_unit == Some(AngleUnit::Degrees),
            )?;
        }
    }
    if let Some(k) = h.reduced_frequency {
        if let Some(reason) = p::reduced_frequency_problem(k) {
            return Err(crate::error::data_error(
                &h.path,
                1,
                Some("time_s"),
                format!(
                    "the time history's {:.4} Hz gives k = {k:.3e} with the semi-chord and speed given: {reason}",
                    h.frequency_hz.unwrap_or(f64::NAN),
                ),
            ));
        }
    }
    Ok(())
}

impl ExtractionSettings {
    /// Refuses no harmonics, a semichord, speed or amplitude that is not positive, and a mean
    /// angle that is not finite.
    pub fn validate(&self) -> Result<()> {
        use crate::error::invalid;
        if self.harmonics == 0 {
            return Err(invalid("harmonics", 0.0, "at least one harmonic is needed"));
        }
        for (name, v) in [
            ("semichord_m", self.semichord_m),
            ("speed_mps", self.speed_mps),
            ("alphav", self.alphav_rad),
        ] {
            if let Some(v) = v {
                if !(v.is_finite() && v > 0.0) {
                    return Err(invalid(name, v, "must be a positive number"));
                }
            }
        }
        if let Some(a) = self.alpha0_rad {
            crate::error::finite("alpha0", a)?;
        }
        Ok(())
    }
}

pub(super) fn names(reader: &LoopReader) -> Vec<String> {
    reader.columns().coefficient_names()
}

/// How far a given mean angle or amplitude may be from the one the file's α column measures:
/// 0.5 deg plus 5 % of the measured amplitude (traced McAlister frames agree with their
/// nominal motion to 0.05 deg; a different test case is degrees away).
pub const MOTION_TOLERANCE_DEG: f64 = 0.5;

/// Share of the measured amplitude added to [`MOTION_TOLERANCE_DEG`].
pub const MOTION_TOLERANCE_SHARE: f64 = 0.05;

/// How far a given reduced frequency may be from the one a time history measures, relative.
pub const REDUCED_FREQUENCY_TOLERANCE: f64 = 0.03;

/// Refuses a given mean angle `α0` or amplitude `αv` (radians) that conflicts with the one the
/// file's α column measures, with both values.
pub(super) fn check_motion(
    path: &Path,
    given: (Option<f64>, Option<f64>),
    measured: (f64, f64),
) -> Result<()> {
    let tolerance = MOTION_TOLERANCE_DEG.to_radians() + MOTION_TOLERANCE_SHARE * measured.1.abs();
    for (name, g, m) in [
        ("alpha0_deg", given.0, measured.0),
        ("alphav_deg", given.1, measured.1),
    ] {
        if let Some(g) = g {
            if (g - m).abs() > tolerance {
                return Err(crate::error::data_error(
                    path,
                    1,
                    Some(name),
                    format!(
                        "the motion given ({name} = {:.3}) conflicts with the file's alpha column, which measures {:.3} \
                         (the tolerance is {MOTION_TOLERANCE_DEG} deg + {:.0} % of the amplitude): give the file's motion or none",
                        g.to_degrees(),
                        m.to_degrees(),
                        100.0 * MOTION_TOLERANCE_SHARE
                    ),
                ));
            }
        }
    }
    Ok(())
}

impl LoopHarmonics {
    /// Refuses a reduced frequency `k` that conflicts (beyond
    /// [`REDUCED_FREQUENCY_TOLERANCE`]) with the one this record measures (a time history
    /// with the semi-chord and speed), naming both.
    pub fn check_reduced_frequency(&self, k: f64) -> Result<()> {
        if let Some(measured) = self.reduced_frequency {
            if (k - measured).abs() > REDUCED_FREQUENCY_TOLERANCE * measured {
                return Err(crate::error::data_error(
                    &self.path,
                    1,
                    Some("k"),
                    format!(
                        "the reduced frequency given (k = {k}) conflicts with the one the time history measures \
                         with the semi-chord and speed, k = {measured:.5} (the tolerance is {:.0} %)",
                        100.0 * REDUCED_FREQUENCY_TOLERANCE
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// Refuses a phase column that is not the pitch phase: where α's first harmonic is shifted
/// from `sin φ` by more than the motion tolerance allows at its amplitude (a shift `ξ` moves α
/// by up to `αv ξ`), naming the shift. A phase history's phase is the pitch phase by
/// definition; a column whose zero is elsewhere is a cycle angle (`cycle_angle_rad`).
fn check_pitch_phase(path: &Path, alpha: &FourierSeries) -> Result<()> {
    let amplitude = alpha.sin[0].hypot(alpha.cos[0]);
    let xi = alpha.cos[0].atan2(alpha.sin[0]);
    let tolerance = MOTION_TOLERANCE_DEG.to_radians() + MOTION_TOLERANCE_SHARE * amplitude;
    if amplitude * xi.abs() > tolerance {
        return Err(crate::error::data_error(
            path,
            1,
            Some("phase"),
            format!(
                "the phase column is not the pitch phase: the alpha column's first harmonic is shifted {:.2} deg from it                  (alpha = {:.3} + {:.3} sin(phase + {:.2} deg)); name the column cycle_angle_rad (or cycle_angle_deg)                  to have the harmonics referenced to the pitch motion",
                xi.to_degrees(),
                alpha.mean.to_degrees(),
                amplitude.to_degrees(),
                xi.to_degrees()
            ),
        ));
    }
    Ok(())
}

/// α0 and αv: the settings' where given (checked against the measured α series when the
/// file has one), else the measured α series'.
pub(super) fn motion(
    path: &Path,
    settings: &ExtractionSettings,
    alpha: Option<&FourierSeries>,
) -> Result<(Option<f64>, Option<f64>)> {
    let measured = alpha.map(|a| (a.mean, a.sin[0].hypot(a.cos[0])));
    if let Some(a) = alpha {
        check_pitch_phase(path, a)?;
    }
    if let Some(m) = measured {
        check_motion(path, (settings.alpha0_rad, settings.alphav_rad), m)?;
    }
    let a0 = settings.alpha0_rad.or(measured.map(|m| m.0));
    let av = settings.alphav_rad.or(measured.map(|m| m.1));
    Ok((a0, av))
}
