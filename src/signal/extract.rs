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

use super::fourier::{
    fit_cycle, phase_weights, CycleDesign, CycleFit, FourierSeries, UniformCycleFft,
};
use super::ingest::{Abscissa, LoopReader, Sample};
use crate::error::{Error, Result};
use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::path::{Path, PathBuf};

/// Settings of the harmonic extraction.
#[derive(Debug, Clone, PartialEq)]
pub struct ExtractionSettings {
    /// Number of harmonics fitted (2 by default: the thesis's set).
    pub harmonics: usize,
    /// Coefficient columns to analyse; all known ones when empty.
    pub coefficients: Vec<String>,
    /// Mean angle of the motion, radians, when known (overrides the data's).
    pub alpha0_rad: Option<f64>,
    /// Amplitude of the motion, radians, when known (overrides the data's).
    pub alphav_rad: Option<f64>,
    /// Semi-chord `b`, metres, to turn a measured frequency into `k = ω b / U`.
    pub semichord_m: Option<f64>,
    /// Flow speed `U`, m/s.
    pub speed_mps: Option<f64>,
    /// Smallest share of a cycle a stretch of phase history must cover to count (0.9).
    pub min_cycle_coverage: f64,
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
    /// rms of the data minus the fitted series, pooled over the cycles.
    pub rms_residual: f64,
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
}

fn data_error(path: &Path, line: u64, message: String) -> Error {
    crate::error::data_error(path, line, None, message)
}

/// Largest backward step of phase (radians) taken as tracing noise: a thousandth of a cycle.
const PHASE_NOISE: f64 = TAU * 1e-3;

/// Puts a cycle's samples in phase order (stable; a no-op for ordered records).
fn sort_by_phase(buf: &mut CycleBuffer) {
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
struct CycleBuffer {
    first_line: u64,
    abscissa: Vec<f64>,
    alpha: Vec<f64>,
    values: Vec<Vec<f64>>,
}

impl CycleBuffer {
    fn new(channels: usize) -> Self {
        Self {
            values: vec![Vec::new(); channels],
            ..Default::default()
        }
    }
    fn push(&mut self, s: &Sample) {
        if self.abscissa.is_empty() {
            self.first_line = s.line;
        }
        self.abscissa.push(s.abscissa);
        self.alpha.push(s.alpha);
        for (v, x) in self.values.iter_mut().zip(&s.values) {
            v.push(*x);
        }
    }
    fn len(&self) -> usize {
        self.abscissa.len()
    }
    fn clear(&mut self) {
        self.abscissa.clear();
        self.alpha.clear();
        self.values.iter_mut().for_each(Vec::clear);
    }
}

/// Fits of one cycle: α (when present) and every coefficient.
struct CycleResult {
    alpha: Option<FourierSeries>,
    fits: Vec<CycleFit>,
}

/// Running mean and scatter of one signal's cycle fits (Welford's update), so that memory
/// does not grow with the number of cycles.
#[derive(Default)]
struct RunningSeries {
    cycles: usize,
    mean: Vec<f64>,
    m2: Vec<f64>,
    /// Least-squares standard errors of the first cycle (used when there is only one).
    first_standard_error: Vec<f64>,
    weighted_ssr: f64,
    samples: usize,
}

impl RunningSeries {
    fn add(&mut self, fit: &CycleFit) {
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

    fn series(&self) -> FourierSeries {
        FourierSeries::from_slice(&self.mean)
    }

    /// Standard error of the mean over cycles, or the least-squares one for a single cycle.
    fn standard_error(&self) -> Vec<f64> {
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
struct Accumulator {
    names: Vec<String>,
    harmonics: usize,
    alpha: RunningSeries,
    fits: Vec<RunningSeries>,
    fft: Option<(usize, UniformCycleFft)>,
}

impl Accumulator {
    fn new(names: Vec<String>, harmonics: usize) -> Self {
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
    fn fit(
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
        Ok(CycleResult { alpha, fits })
    }

    fn add(&mut self, r: CycleResult) {
        if let Some(a) = r.alpha {
            self.alpha.add(&CycleFit {
                series: a,
                rms_residual: 0.0,
                standard_error: Vec::new(),
                samples: 0,
            });
        }
        for (store, f) in self.fits.iter_mut().zip(&r.fits) {
            store.add(f);
        }
    }

    fn cycles(&self) -> usize {
        self.fits.first().map_or(0, |f| f.cycles)
    }

    /// Averages: (α series, coefficient harmonics).
    fn finish(self) -> (Option<FourierSeries>, Vec<CoefficientHarmonics>) {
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
            })
            .collect();
        (alpha, coefficients)
    }
}

/// Extracts the harmonics of every coefficient column of a loop file.
pub fn extract_harmonics(path: &Path, settings: &ExtractionSettings) -> Result<LoopHarmonics> {
    validate(settings)?;
    let reader = LoopReader::open(path, &settings.coefficients)?;
    match reader.columns().abscissa {
        Abscissa::Phase => phase_history(reader, settings),
        Abscissa::Time => time_history(reader, path, settings),
        Abscissa::Traced => traced_loop(reader, settings),
    }
}

fn validate(s: &ExtractionSettings) -> Result<()> {
    use crate::error::invalid;
    if s.harmonics == 0 {
        return Err(invalid("harmonics", 0.0, "at least one harmonic is needed"));
    }
    for (name, v) in [
        ("semichord_m", s.semichord_m),
        ("speed_mps", s.speed_mps),
        ("alphav", s.alphav_rad),
    ] {
        if let Some(v) = v {
            if !(v.is_finite() && v > 0.0) {
                return Err(invalid(name, v, "must be a positive number"));
            }
        }
    }
    if let Some(a) = s.alpha0_rad {
        crate::error::finite("alpha0", a)?;
    }
    Ok(())
}

fn names(reader: &LoopReader) -> Vec<String> {
    reader
        .columns()
        .coefficients
        .iter()
        .map(|(n, _)| n.clone())
        .collect()
}

/// α0 and αv: the settings' where given, else the measured α series'.
fn motion(
    settings: &ExtractionSettings,
    alpha: Option<&FourierSeries>,
) -> (Option<f64>, Option<f64>) {
    let a0 = settings.alpha0_rad.or(alpha.map(|a| a.mean));
    let av = settings
        .alphav_rad
        .or(alpha.map(|a| a.sin[0].hypot(a.cos[0])));
    (a0, av)
}

fn phase_history(mut reader: LoopReader, settings: &ExtractionSettings) -> Result<LoopHarmonics> {
    let path = reader.path().to_path_buf();
    let channels = reader.columns().coefficients.len();
    let mut acc = Accumulator::new(names(&reader), settings.harmonics);
    let mut buf = CycleBuffer::new(channels);
    let mut sample = Sample::default();
    let (mut first, mut last) = (None::<f64>, f64::NEG_INFINITY);
    let mut cycle_index = 0i64;
    let mut dropped = 0usize;
    let close = |buf: &mut CycleBuffer, acc: &mut Accumulator, dropped: &mut usize| -> Result<()> {
        let n = buf.len();
        if n == 0 {
            return Ok(());
        }
        let span = buf.abscissa[n - 1] - buf.abscissa[0];
        let coverage = if n > 1 {
            span * n as f64 / (n - 1) as f64
        } else {
            0.0
        };
        if coverage >= settings.min_cycle_coverage * TAU {
            sort_by_phase(buf);
            let phases = buf.abscissa.clone();
            let r = acc.fit(&path, buf.first_line, &phases, buf, true)?;
            acc.add(r);
        } else {
            *dropped += 1;
        }
        buf.clear();
        Ok(())
    };
    while reader.next_sample(&mut sample)? {
        // Traced phase histories carry tracing noise: a step back of less than a thousandth
        // of a cycle is noise (the cycle is sorted before fitting); more is an error.
        if sample.abscissa < last - PHASE_NOISE {
            return Err(data_error(
                &path,
                sample.line,
                format!(
                    "the phase goes backwards ({:.4} deg after {:.4} deg)",
                    sample.abscissa.to_degrees(),
                    last.to_degrees()
                ),
            ));
        }
        last = last.max(sample.abscissa);
        let start = *first.get_or_insert(sample.abscissa);
        let j = ((sample.abscissa - start) / TAU + 1e-9).floor() as i64;
        if j != cycle_index {
            close(&mut buf, &mut acc, &mut dropped)?;
            cycle_index = j;
        }
        buf.push(&sample);
    }
    close(&mut buf, &mut acc, &mut dropped)?;
    if acc.cycles() == 0 {
        return Err(data_error(
            &path,
            0,
            format!(
                "no whole cycle: the phase spans {:.1} deg",
                (last - first.unwrap_or(last)).to_degrees()
            ),
        ));
    }
    let cycles = acc.cycles();
    let (alpha, coefficients) = acc.finish();
    let (alpha0_rad, alphav_rad) = motion(settings, alpha.as_ref());
    Ok(LoopHarmonics {
        path,
        kind: Abscissa::Phase,
        alpha0_rad,
        alphav_rad,
        frequency_hz: None,
        reduced_frequency: None,
        cycles,
        partial_cycles_dropped: dropped,
        coefficients,
    })
}

fn time_history(
    mut reader: LoopReader,
    path: &Path,
    settings: &ExtractionSettings,
) -> Result<LoopHarmonics> {
    // Pass 1: the range of α, and time must increase.
    let mut sample = Sample::default();
    let (mut amin, mut amax) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut last_t = f64::NEG_INFINITY;
    let mut count = 0usize;
    while reader.next_motion(&mut sample)? {
        if sample.abscissa <= last_t {
            return Err(data_error(
                path,
                sample.line,
                format!(
                    "time does not increase ({} s after {} s)",
                    sample.abscissa, last_t
                ),
            ));
        }
        last_t = sample.abscissa;
        amin = amin.min(sample.alpha);
        amax = amax.max(sample.alpha);
        count += 1;
    }
    if count == 0 {
        return Err(data_error(path, 1, "the file has no data rows".into()));
    }
    if amax - amin < 1e-9 {
        return Err(data_error(path, 0, format!("alpha is constant ({:.6} deg): there is no pitch oscillation to reference the phase to", amin.to_degrees())));
    }
    let mid = 0.5 * (amax + amin);
    let band = 0.25 * (amax - amin);

    // Pass 2: cycles between upward crossings of the mid value.
    let mut reader = LoopReader::open(path, &settings.coefficients)?;
    let channels = reader.columns().coefficients.len();
    let mut acc = Accumulator::new(names(&reader), settings.harmonics);
    let mut buf = CycleBuffer::new(channels);
    let mut armed = false;
    let mut prev: Option<(f64, f64)> = None;
    let mut crossings: Vec<f64> = Vec::new();
    let mut periods = (f64::INFINITY, 0.0f64);
    let mut period_sum = 0.0;
    let mut dropped_head = false;
    while reader.next_sample(&mut sample)? {
        if sample.alpha < mid - band {
            armed = true;
        }
        if armed && sample.alpha >= mid {
            if let Some((t0, a0)) = prev {
                let tc = t0 + (mid - a0) / (sample.alpha - a0) * (sample.abscissa - t0);
                if let Some(&start) = crossings.last() {
                    let period = refine_period(
                        &buf.abscissa,
                        &buf.alpha,
                        start,
                        tc - start,
                        settings.harmonics,
                    );
                    periods = (periods.0.min(period), periods.1.max(period));
                    period_sum += period;
                    let phases: Vec<f64> = buf
                        .abscissa
                        .iter()
                        .map(|t| TAU * (t - start) / period)
                        .collect();
                    let mut r = acc.fit(path, buf.first_line, &phases, &buf, false)?;
                    // Re-reference to α = α0 + αv sin φ: φ_new = φ + ξ.
                    if let Some(a) = &r.alpha {
                        let xi = a.cos[0].atan2(a.sin[0]);
                        r.alpha = Some(a.shifted(-xi));
                        for f in &mut r.fits {
                            f.series = f.series.shifted(-xi);
                        }
                    }
                    acc.add(r);
                } else {
                    dropped_head = !buf.abscissa.is_empty();
                }
                buf.clear();
                crossings.push(tc);
            }
            armed = false;
        }
        prev = Some((sample.abscissa, sample.alpha));
        buf.push(&sample);
    }
    let dropped_tail = !buf.abscissa.is_empty();
    if acc.cycles() == 0 {
        return Err(data_error(
            path,
            0,
            format!("not periodic: alpha crosses its mid value upward {} time(s); a whole cycle needs two", crossings.len()),
        ));
    }
    if periods.1 > 1.05 * periods.0 {
        return Err(data_error(
            path,
            0,
            format!(
                "not periodic: cycle periods range from {:.6} s to {:.6} s",
                periods.0, periods.1
            ),
        ));
    }
    let cycles = acc.cycles();
    let frequency = cycles as f64 / period_sum;
    let k = match (settings.semichord_m, settings.speed_mps) {
        (Some(b), Some(u)) => Some(TAU * frequency * b / u),
        _ => None,
    };
    let (alpha, coefficients) = acc.finish();
    let (alpha0_rad, alphav_rad) = motion(settings, alpha.as_ref());
    Ok(LoopHarmonics {
        path: path.to_path_buf(),
        kind: Abscissa::Time,
        alpha0_rad,
        alphav_rad,
        frequency_hz: Some(frequency),
        reduced_frequency: k,
        cycles,
        partial_cycles_dropped: dropped_head as usize + dropped_tail as usize,
        coefficients,
    })
}

/// Refines the period of one cycle of a time history by Gauss-Newton on the fit of α:
/// α(t) ≈ Fourier series in `φ = 2π (t - start) / T`, with the series' coefficients and `T`
/// as unknowns (the crossing times only start it). The phase offset left is removed later by
/// turning the harmonics so that α is a pure sine. Returns `period0` if the fit fails.
fn refine_period(times: &[f64], alpha: &[f64], start: f64, period0: f64, harmonics: usize) -> f64 {
    use faer::prelude::*;
    use faer::Mat;
    let n = times.len();
    let m = 1 + 2 * harmonics;
    if n <= m + 1 {
        return period0;
    }
    let mut period = period0;
    for _ in 0..8 {
        let phases: Vec<f64> = times.iter().map(|t| TAU * (t - start) / period).collect();
        let Some(fit) = fit_cycle(&phases, alpha, &vec![1.0; n], harmonics) else {
            return period0;
        };
        let a = &fit.series;
        // Columns: the Fourier basis, then d(series)/dT = Σ m (s_m cos mφ - c_m sin mφ) (-φ/T).
        let design = Mat::<f64>::from_fn(n, m + 1, |i, j| {
            let phi = phases[i];
            if j == 0 {
                1.0
            } else if j <= 2 * harmonics {
                let h = j.div_ceil(2) as f64;
                if j % 2 == 1 {
                    (h * phi).sin()
                } else {
                    (h * phi).cos()
                }
            } else {
                let mut d = 0.0;
                for (k, (s, c)) in a.sin.iter().zip(&a.cos).enumerate() {
                    let h = (k + 1) as f64;
                    d += h * (s * (h * phi).cos() - c * (h * phi).sin());
                }
                -d * phi / period
            }
        });
        let residual = Mat::<f64>::from_fn(n, 1, |i, _| alpha[i] - a.evaluate(phases[i]));
        let step = design.qr().solve_lstsq(&residual);
        let dt = step[(m, 0)];
        if !dt.is_finite() || dt.abs() > 0.05 * period {
            return period0;
        }
        period += dt;
        if dt.abs() < 1e-14 * period {
            break;
        }
    }
    period
}

fn traced_loop(mut reader: LoopReader, settings: &ExtractionSettings) -> Result<LoopHarmonics> {
    let path = reader.path().to_path_buf();
    let channels = reader.columns().coefficients.len();
    let mut buf = CycleBuffer::new(channels);
    let mut sample = Sample::default();
    while reader.next_sample(&mut sample)? {
        buf.push(&sample);
    }
    let n = buf.len();
    let needed = 2 + 2 * settings.harmonics;
    if n < needed {
        return Err(data_error(
            &path,
            0,
            format!(
                "the traced loop has {n} points; {needed} are needed for {} harmonics",
                settings.harmonics
            ),
        ));
    }
    let (imin, amin) =
        buf.alpha
            .iter()
            .copied()
            .enumerate()
            .fold(
                (0, f64::INFINITY),
                |m, (i, a)| if a < m.1 { (i, a) } else { m },
            );
    let (imax, amax) =
        buf.alpha
            .iter()
            .copied()
            .enumerate()
            .fold(
                (0, f64::NEG_INFINITY),
                |m, (i, a)| if a > m.1 { (i, a) } else { m },
            );
    if amax - amin < 1e-9 {
        return Err(data_error(
            &path,
            0,
            "alpha is constant: a traced loop needs the pitch motion".into(),
        ));
    }
    let alpha0 = settings.alpha0_rad.unwrap_or(0.5 * (amax + amin));
    let alphav = settings.alphav_rad.unwrap_or(0.5 * (amax - amin));
    // The loop must close: its last point returns near its first.
    let span_alpha = amax - amin;
    let gap_alpha = (buf.alpha[n - 1] - buf.alpha[0]).abs() / span_alpha;
    let mut gap_value: f64 = 0.0;
    for v in &buf.values {
        let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |m, &x| {
            (m.0.min(x), m.1.max(x))
        });
        if hi > lo {
            gap_value = gap_value.max((v[n - 1] - v[0]).abs() / (hi - lo));
        }
    }
    if gap_alpha > 0.15 || gap_value > 0.25 {
        return Err(data_error(
            &path,
            0,
            format!(
                "the traced loop does not close: its last point is {:.0} % of the alpha range and {:.0} % of the coefficient range from its first",
                100.0 * gap_alpha,
                100.0 * gap_value
            ),
        ));
    }
    // Upstroke: the points from the minimum forward to the maximum (cyclically).
    let rising = |i: usize| -> bool {
        let from_min = (i + n - imin) % n;
        let max_from_min = (imax + n - imin) % n;
        from_min <= max_from_min
    };
    let mut phases: Vec<f64> = (0..n)
        .map(|i| {
            let d = ((buf.alpha[i] - alpha0) / alphav).clamp(-1.0, 1.0);
            let p = d.asin();
            if rising(i) {
                p
            } else {
                PI - p
            }
        })
        .collect();
    // Order by phase in [-π/2, 3π/2), carrying the data along.
    let mut order: Vec<usize> = (0..n).collect();
    for p in &mut phases {
        if *p < -FRAC_PI_2 {
            *p += TAU;
        }
    }
    order.sort_by(|&a, &b| phases[a].total_cmp(&phases[b]));
    let mut sorted = CycleBuffer::new(channels);
    for &i in &order {
        sorted.abscissa.push(phases[i]);
        sorted.alpha.push(buf.alpha[i]);
        for (dst, src) in sorted.values.iter_mut().zip(&buf.values) {
            dst.push(src[i]);
        }
    }
    sorted.first_line = buf.first_line;
    let mut acc = Accumulator::new(names(&reader), settings.harmonics);
    let phases = sorted.abscissa.clone();
    // α is traced, not measured in time: its series is the assumed sine by construction.
    sorted.alpha.iter_mut().for_each(|a| *a = f64::NAN);
    let r = acc.fit(&path, sorted.first_line, &phases, &sorted, false)?;
    acc.add(r);
    let (_, coefficients) = acc.finish();
    Ok(LoopHarmonics {
        path,
        kind: Abscissa::Traced,
        alpha0_rad: Some(alpha0),
        alphav_rad: Some(alphav),
        frequency_hz: None,
        reduced_frequency: None,
        cycles: 1,
        partial_cycles_dropped: 0,
        coefficients,
    })
}
